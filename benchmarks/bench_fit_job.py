"""CPU of the tire fits and the ranking on the demo data, side by side with an earlier checkout.

Run: ``python benchmarks/bench_fit_job.py --baseline DIR [--repeat 3] [--only SUPPLIER ...] [--fits-only]``, where ``DIR`` is another
checkout (e.g. ``git worktree add /tmp/forkride-base <commit>``). For every demo supplier (raw_data/) it
runs, in a fresh interpreter with this checkout's package and then with the baseline's, alternately
``--repeat`` times: the fit stage of both tire positions (manifest to fit record) and the ranking's
Monte Carlo of the supplier; it prints the best CPU seconds (process time) of each and their ratios, per
supplier and in total. The targets of the contact law's issue: fits at most 2 x, the ranking at most
1.5 x the earlier code on the demo data.
"""

from __future__ import annotations

import argparse
import os
import platform
import json
import subprocess
import sys
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]

JOB = r"""
import json, sys, time, yaml
from forkride.pipeline.manifest import manifest_record
from forkride.pipeline import stages
cfg = yaml.safe_load(open(sys.argv[1]))
man = manifest_record(sys.argv[2], sys.argv[3], max_file_bytes=64 * 2**20)
kw = dict(reference_tires=cfg["reference_tires"], protocol=cfg["protocol"], max_file_bytes=64 * 2**20)
fits, out = {}, {}
for pos in ("front", "rear"):
    t0 = time.process_time()
    try:
        fits[pos] = stages.fit_position(man, pos, vehicle=cfg["vehicle"], **kw)[0]
    except TypeError:  # an earlier fit stage, without the vehicle
        fits[pos] = stages.fit_position(man, pos, **kw)[0]
    out[pos] = time.process_time() - t0
t0 = time.process_time()
if sys.argv[5] == "rank":
    stages.robust_supplier(fits, sys.argv[4], vehicle=cfg["vehicle"], ranking=cfg["ranking"])
out["rank"] = time.process_time() - t0
out["imports"] = t0 - sum(out[p] for p in ("front", "rear"))
print(json.dumps(out))
"""


def timings(checkout: Path, supplier: Path, rank: bool = True) -> dict:
    """CPU seconds of one supplier's two fits and its ranking Monte Carlo, in a fresh interpreter."""
    env = {**os.environ, "PYTHONPATH": str(checkout / "scripts"), "OMP_NUM_THREADS": "1",
           "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "MPLBACKEND": "Agg"}
    res = subprocess.run([sys.executable, "-c", JOB, str(checkout / "config.yaml"), str(supplier),
                          str(checkout / "workflow" / "schemas" / "supplier.schema.yaml"), supplier.name,
                          "rank" if rank else "no-rank"],
                         check=True, env=env, cwd=ROOT, capture_output=True, text=True)
    return json.loads(res.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--baseline", type=Path, required=True)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--only", nargs="+", default=None, help="these demo suppliers only")
    ap.add_argument("--fits-only", action="store_true", help="time the fits, not the ranking")
    args = ap.parse_args()
    print(f"machine: {platform.machine()} {platform.processor() or ''}, {os.cpu_count()} CPUs, "
          f"Python {platform.python_version()}; baseline {args.baseline}")
    suppliers = sorted(f for f in (ROOT / "raw_data").iterdir() if (f / "supplier.yaml").is_file()
                       and (args.only is None or f.name in args.only))
    if not suppliers:
        ap.error(f"no demo supplier folder in raw_data/ matches --only {' '.join(args.only)}")
    tot = {k: {"this": 0.0, "baseline": 0.0} for k in ("fit", "rank")}
    print(f"{'supplier':12s} {'fit (both positions, s)':>26s} {'ranking Monte Carlo (s)':>26s}")
    print(f"{'':12s} {'this':>8s} {'base':>8s} {'ratio':>8s} {'this':>8s} {'base':>8s} {'ratio':>8s}")
    stages_shown = ("fit",) if args.fits_only else ("fit", "rank")
    jobs = []
    for folder in suppliers:
        runs = {"this": [], "baseline": []}
        for _ in range(args.repeat):  # alternately, so that a change of machine load falls on both
            runs["this"].append(timings(ROOT, folder, not args.fits_only))
            runs["baseline"].append(timings(args.baseline.resolve(), folder, not args.fits_only))
        best = {k: {"fit": min(r["front"] + r["rear"] for r in v), "rank": max(1e-9, min(r["rank"] for r in v)),
                    # a fit job of the workflow: one position, with the interpreter's start-up and imports
                    **{f"job_{pos}": min(r["imports"] + r[pos] for r in v) for pos in ("front", "rear")}}
                for k, v in runs.items()}
        jobs.append((folder.name, best))
        for stage in tot:
            for k in ("this", "baseline"):
                tot[stage][k] += best[k][stage]
        print(f"{folder.name:12s} " + " ".join(
            f"{best['this'][st]:8.2f} {best['baseline'][st]:8.2f} {best['this'][st] / best['baseline'][st]:8.2f}"
            for st in stages_shown))
    print(f"{'all':12s} " + " ".join(f"{tot[st]['this']:8.2f} {tot[st]['baseline']:8.2f} "
                                      f"{tot[st]['this'] / tot[st]['baseline']:8.2f}" for st in stages_shown))
    print("fit jobs (one position each, start-up and imports included), CPU s: this / base = ratio")
    for name, best in jobs:
        print(f"  {name:12s} " + "  ".join(
            f"{pos} {best['this'][f'job_{pos}']:.2f} / {best['baseline'][f'job_{pos}']:.2f} = "
            f"{best['this'][f'job_{pos}'] / best['baseline'][f'job_{pos}']:.2f}" for pos in ("front", "rear")))
    print("fit: CPU of fit_position for both tire positions (the law's fit included), imports excluded; "
          "ranking: robust_supplier (config.yaml ranking)")

if __name__ == "__main__":
    main()
