"""Cost of the truck's calibration against the ranking's, from one run's Snakemake benchmark files.

    python benchmarks/bench_truck.py [RUN ...]     # run folders (default: this folder) in which the workflow ran

The calibration's job (``rule truck``) writes ``results/benchmarks/truck/calibration.tsv``, each supplier's
ranking job ``results/benchmarks/robust/<supplier>.tsv``. Printed per run: the calibration's CPU, the
ranking's (the sum over the suppliers' jobs and the reference's), and their ratio (target: at most 1). Runs
given side by side (e.g. one of this checkout and one of an earlier one, each in its own copy of the
repository) print the ranking's CPU ratio against the first. Measured on 2026-12-24 (x86_64, 2 cores, a fresh
clone's ``make report`` on the demo data with its truck folder), with the valleys of the two held parameters
traced (twelve more designs of 40 runs, three at each end of each range: 6340 evaluations against 5860): the
calibration took 225.0 s of CPU, the ranking's seven jobs 284.1 s (0.79 x), on a run in which the machine was
slow (the calibration's test, side by side with the code before the valleys, took 250 s against 242 s).
Before, with the fit judging the other parameters again after a weak one (two more fits on the demo, each with
a parameter held): the calibration took 165.0 s of CPU, the ranking's seven jobs 223.0 s (0.74 x). Before that
change, 151.0 s against 343.6 s (0.44 x) on another such run: the ranking's CPU differs between runs on this
machine by more than the calibration's change, so the ratio is a bound, not a constant. Before the mount fit
compared its ends on check designs and costed its profile, the calibration took 75.2 s against the ranking's
283.9 s (0.26 x) on another such run. The demo's calibration is accepted, so its ranking rides the calibrated
truck at the seat pad:
``benchmarks/bench_seat_cost.py`` times that ranking against the one of 966a28e (before the seat) in one run,
alternating, which is fairer on a shared machine than benchmark files of separate runs.
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path


def cpu_s(path: Path) -> float:
    """The cpu_time column of a Snakemake benchmark file (the mean over its repeats), s."""
    with path.open(encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh, delimiter="\t"))
    return sum(float(r["cpu_time"]) for r in rows) / max(len(rows), 1)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="*", default=["."], help="run folders (default: .)")
    args = ap.parse_args(argv)
    first = None
    for run in map(Path, args.runs):
        bench = run / "results" / "benchmarks"
        robust = sorted((bench / "robust").glob("*.tsv"))
        if not robust:
            print(f"{run}: no ranking benchmark files under {bench / 'robust'}: run the workflow there first")
            continue
        ranking = sum(cpu_s(p) for p in robust)
        truck = bench / "truck" / "calibration.tsv"
        line = f"{run}: ranking {ranking:.1f} s CPU over {len(robust)} jobs"
        if truck.is_file():
            cal = cpu_s(truck)
            line += f"; calibration {cal:.1f} s CPU, {cal / ranking:.2f} x the ranking's (target <= 1)"
        else:
            line += "; no truck calibration in this run"
        if first is None:
            first = ranking
        else:
            line += f"; ranking {ranking / first:.2f} x the first run's"
        print(line)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
