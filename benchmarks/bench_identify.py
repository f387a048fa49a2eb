"""Speed of reading and fitting one drop record, and the paper method's errors on the acceptance grid.

Run: ``python benchmarks/bench_identify.py`` (one core: set OMP_NUM_THREADS=1 etc. for a fair
single-core figure). Prints

1. the time to read a 2.5 s record at 51.2 kHz (delimited text, PULSE ASCII, UFF 58b) and to fit
   it by all three methods (target: at most 0.5 s in all, issue 2);
2. per case of the acceptance grid of ``tests/test_identify.py``: the errors of the seed paper's
   method (Eq. 5-7) beside those of the flight-time and waveform methods and the recommendation.
"""

from __future__ import annotations

import importlib.util
import os
import sys
import tempfile
import time
from pathlib import Path

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402

from forkride import exports, identify
from forkride.identify import bounce
from forkride.exports import readers  # noqa: E402

HERE = Path(__file__).resolve().parent


def _grid():
    spec = importlib.util.spec_from_file_location("grid_source", HERE.parent / "tests" / "test_identify.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.GRID


def speed(repeats=5):
    k, c, m = 2.053e6, 2497.0, 58.1  # paper Table 1, front
    rec = bounce.synthesise(k, c, m, 0.25, fs_hz=51200, duration_s=2.5, noise_rms=1.0, highpass_hz=0.7)
    print(f"speed: one 2.5 s record at 51.2 kHz ({len(rec.a)} samples), best of {repeats}")
    with tempfile.TemporaryDirectory() as d:
        for name, write in [("delimited", lambda p: exports.write_delimited(p, rec)),
                            ("pulse", lambda p: exports.write_pulse(p, rec)),
                            ("uff58b", lambda p: exports.write_uff(p, rec, binary=True))]:
            p = Path(d) / f"drop_{name}"
            write(p)
            readers.read(p)  # warm imports (pandas, pyuff) outside the timing
            t_read, t_fit = [], []
            for _ in range(repeats):
                t0 = time.perf_counter()
                r = readers.read(p)
                t1 = time.perf_counter()
                res = identify.identify_record(r, m, 0.25)
                t2 = time.perf_counter()
                t_read.append(t1 - t0)
                t_fit.append(t2 - t1)
            total = min(a + b for a, b in zip(t_read, t_fit))
            print(f"  {name:<10} read {min(t_read):.3f} s + fit (paper, impacts, waveform) {min(t_fit):.3f} s"
                  f" = {total:.3f} s  [{'OK' if total <= 0.5 else 'OVER'} target 0.5 s]"
                  f"  recommended k {res['recommended']['k'] / 1e6:.4f} MN/m")


def grid():
    rows = _grid()
    print(f"\nacceptance grid ({len(rows)} cases): errors in % of the truth (k | c)")
    print(f"{'#':>2} {'k MN/m':>7} {'c kN s/m':>8} {'m':>5} {'h':>5} {'fs':>6} {'noise':>5} {'HP':>4} {'unit':>5}"
          f" | {'paper k':>8} {'paper c':>8} | {'impacts k':>9} {'impacts c':>9} | {'wave k':>7} {'wave c':>7}"
          f" | recommended")
    errs = {m: [] for m in ("paper", "impacts", "waveform", "recommended")}
    for i, (k, c, m, h, fs, noise, hp, unit) in enumerate(rows):
        rec = bounce.synthesise(k, c, m, h, fs_hz=fs, noise_rms=noise, highpass_hz=hp, units=unit, seed=i)
        res = identify.identify_record(rec, m, h)
        cells = []
        for meth in ("paper", "impacts", "waveform"):
            r = res["methods"][meth]
            if "k" in r:
                ek, ec = 100 * (r["k"] / k - 1), 100 * (r["c"] / c - 1)
                errs[meth].append((ek, ec))
                cells.append((ek, ec))
            else:
                cells.append((np.nan, np.nan))
        rr = res["recommended"]
        errs["recommended"].append((100 * (rr["k"] / k - 1), 100 * (rr["c"] / c - 1)))
        print(f"{i:2d} {k / 1e6:7.3f} {c / 1e3:8.3f} {m:5.1f} {h:5.3f} {fs:6d} {noise:5.2f} {hp:4.2f} {unit:>5}"
              f" | {cells[0][0]:+8.2f} {cells[0][1]:+8.2f} | {cells[1][0]:+9.2f} {cells[1][1]:+9.2f}"
              f" | {cells[2][0]:+7.3f} {cells[2][1]:+7.3f} | {rr['method']}"
              f" {errs['recommended'][-1][0]:+.3f} {errs['recommended'][-1][1]:+.3f}")
    print("\nworst |error| over the grid (k %, c %):")
    for meth, e in errs.items():
        a = np.abs(np.array(e))
        print(f"  {meth:<12} k {a[:, 0].max():6.2f}  c {a[:, 1].max():7.2f}   (median k {np.median(a[:, 0]):.2f},"
              f" c {np.median(a[:, 1]):.2f}; {len(e)} cases)")
    a = np.abs(np.array(errs["recommended"]))
    ok = bool(np.all(a[:, 0] < 2.0) and np.all(a[:, 1] < 8.0))
    print(f"acceptance (recommended k within 2 %, c within 8 % on every case): {'PASS' if ok else 'FAIL'}")
    return ok


if __name__ == "__main__":
    speed()
    sys.exit(0 if grid() else 1)
