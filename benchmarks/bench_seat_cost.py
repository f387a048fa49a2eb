"""The ranking's cost with the seat against the ranking's before the seat existed (commit 966a28e).

    python benchmarks/bench_seat_cost.py [--draws 20] [--repeats 2] [--suppliers tablone softgrip]
                                         [--results results] [--base 966a28e] [--profile FILE]

The base commit is checked out into a temporary git worktree (removed at the end). In one run, side by
side and alternating (a b c a b c ...), each of three variants times
:func:`forkride.compare.robust.evaluate_supplier` of the given suppliers at ``--draws`` draws, each in a
subprocess of its own (``PYTHONPATH=<checkout>/scripts``, one BLAS thread, each checkout's own
config.yaml):

(a) the base commit, no seat (the configured truck, the seat point a rigid point of the body);
(b) this checkout, no seat;
(c) this checkout on the calibrated truck with its seat: the truck record of
    ``<results>/truck/calibration.json`` as the ranking rule hands it over (``truck=`` of
    :func:`forkride.pipeline.stages.robust_supplier`).

The tires are the suppliers' fits of a demo run, ``<results>/fits/<supplier>/{front,rear}.json`` (run the
workflow first, or copy a run's results). The child measures CPU with ``time.process_time`` around the
calls only (the module imports excluded; the solvers' lazy imports in the first call count alike in every
variant) and wall with ``time.perf_counter``; the best of the repeats is printed with the ratios b/a and
c/a (target for c/a: at most 1.2, issue 28). ``--profile FILE`` also writes a cProfile of (c) to FILE
(one more, untimed child).

Measured on 2026-12-23 (x86_64 AMD EPYC, 2 cores shared with other work, so single figures scatter by
+-20 %; tablone and softgrip, 20 draws, best of 2 per run): with the configured truck's side runs (the
identified tires at the seat base, beside the seat pad's ranking) in passes of their own, one per load
case, c/a = 1.35 and 1.71 (b/a 1.00-1.02); with them riding in the first batch, c/a = 1.21, 1.10 and 0.89
in three runs (b/a 0.90-0.98), 1.11 and 1.07 at best of 3 and 4 (b/a 0.95 and 1.25: the scatter). Without
a seat every number is as at 966a28e (the scores printed agree). On 2026-12-24, with the held parameters
drawn along their valleys (the same machine; load 1.46 during the first round): c/a = 1.188 (CPU) and
1.179 (wall), b/a 1.144, at best of 2.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BASE = "966a28e"


def child(args) -> None:
    """One timed variant (run in a subprocess with the checkout's package on PYTHONPATH)."""
    import time

    import yaml

    from forkride.compare import robust
    from forkride.compare.uncertainty import tire_uncertainty
    from forkride.study import Ranking, Vehicle

    cfg = yaml.safe_load((Path(args.checkout) / "config.yaml").read_text(encoding="utf-8"))
    vehicle = Vehicle.coerce(cfg["vehicle"])
    ranking = Ranking.coerce({**cfg["ranking"], "draws": args.draws})
    truck = json.loads(Path(args.truck).read_text(encoding="utf-8")) if args.truck else None
    jobs = []
    for s in args.suppliers:
        fits = {pos: json.loads((Path(args.results) / "fits" / s / f"{pos}.json").read_text(encoding="utf-8"))
                for pos in ("front", "rear")}
        sigmas = {pos: tire_uncertainty(fits[pos], ranking.uncertainty) for pos in ("front", "rear")}
        kw = {"truck": truck} if truck is not None else {}
        jobs.append((s, fits["front"]["tire"], fits["rear"]["tire"], sigmas, kw))

    def run():
        return [robust.evaluate_supplier(s, fr, rr, sg, vehicle=vehicle, ranking=ranking, **kw)
                for s, fr, rr, sg, kw in jobs]

    if args.profile:
        import cProfile

        cProfile.runctx("run()", globals(), {"run": run}, args.profile)
        return
    c0, w0 = time.process_time(), time.perf_counter()
    out = run()
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    print(json.dumps({"cpu_s": cpu, "wall_s": wall,
                      "scores": {r["supplier"]: r["score"]["median_m_s2"] for r in out},
                      "evaluation_point": [r.get("evaluation_point", "seat_base") for r in out]}))


def run_child(checkout: Path, argv: list[str]) -> dict:
    env = {**os.environ, "PYTHONPATH": str(checkout / "scripts"),
           "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}
    cmd = [sys.executable, str(Path(__file__).resolve()), "--child", "--checkout", str(checkout), *argv]
    res = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if res.returncode != 0:
        raise SystemExit(f"variant in {checkout} failed:\n{res.stderr[-3000:]}")
    lines = res.stdout.strip().splitlines()
    return json.loads(lines[-1]) if lines else {}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--draws", type=int, default=20)
    ap.add_argument("--repeats", type=int, default=2, help="rounds of a b c (best of them printed)")
    ap.add_argument("--suppliers", nargs="+", default=["tablone", "softgrip"])
    ap.add_argument("--results", default=str(ROOT / "results"), help="a demo run's results folder")
    ap.add_argument("--base", default=BASE, help="the commit before the seat")
    ap.add_argument("--profile", help="write a cProfile of (c) to this file")
    # the child's own arguments
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--checkout", help=argparse.SUPPRESS)
    ap.add_argument("--truck", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        child(args)
        return 0
    results = Path(args.results).resolve()
    truck = results / "truck" / "calibration.json"
    missing = [s for s in args.suppliers for pos in ("front", "rear")
               if not (results / "fits" / s / f"{pos}.json").is_file()]
    if missing or not truck.is_file():
        raise SystemExit(f"{results}: needs fits/<supplier>/front.json, rear.json of {sorted(set(missing))} and "
                         "truck/calibration.json: run the demo workflow first (docs/truck.md)")
    if json.loads(truck.read_text(encoding="utf-8")).get("status") != "calibrated":
        print(f"note: {truck} is not a calibrated truck: (c) then rides the configured truck")
    common = ["--draws", str(args.draws), "--results", str(results), "--suppliers", *args.suppliers]
    tmp = Path(tempfile.mkdtemp(prefix="forkride-base-"))
    base = tmp / "base"
    subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(base), args.base],
                   check=True, capture_output=True)
    try:
        variants = {"a": (base, common), "b": (ROOT, common), "c": (ROOT, [*common, "--truck", str(truck)])}
        times = {k: [] for k in variants}
        seen = {}
        for rep in range(args.repeats):
            for k, (checkout, av) in variants.items():
                r = run_child(checkout, av)
                times[k].append((r["cpu_s"], r["wall_s"]))
                seen[k] = r
                print(f"  round {rep + 1} ({k}): {r['cpu_s']:.2f} s CPU, {r['wall_s']:.2f} s wall", flush=True)
        if args.profile:
            run_child(ROOT, [*variants["c"][1], "--profile", str(Path(args.profile).resolve())])
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(base)], capture_output=True)
        shutil.rmtree(tmp, ignore_errors=True)
    best = {k: min(v) for k, v in times.items()}
    print(f"machine: {platform.machine()} {platform.processor() or ''} {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, load {os.getloadavg()[0]:.2f}")
    print(f"suppliers {' '.join(args.suppliers)}, {args.draws} draws, best of {args.repeats} (CPU; wall)")
    labels = {"a": f"(a) {args.base}, no seat", "b": "(b) this checkout, no seat",
              "c": "(c) this checkout, calibrated truck and seat"}
    for k, (cpu, wall) in best.items():
        print(f"{labels[k]:48s} {cpu:7.2f} s CPU {wall:7.2f} s wall  scores "
              + " ".join(f"{s}={v:.6f}" for s, v in seen[k]["scores"].items())
              + f"  [{', '.join(sorted(set(seen[k]['evaluation_point'])))}]")
    print(f"b/a = {best['b'][0] / best['a'][0]:.3f} (CPU), {best['b'][1] / best['a'][1]:.3f} (wall)")
    print(f"c/a = {best['c'][0] / best['a'][0]:.3f} (CPU), {best['c'][1] / best['a'][1]:.3f} (wall)"
          "   target: c/a <= 1.2")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
