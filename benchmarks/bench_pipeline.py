"""Workflow timings: fresh end-to-end run on the demo data, 50 generated suppliers, no-op dry-run.

    python benchmarks/bench_pipeline.py [--generated 50] [--cores 2] [--skip-generated]

Targets (2 cores): demo run <= 90 s; 50 suppliers <= 8 min; no-op dry-run <= 5 s. Also prints the
per-job overhead (interpreter start and imports that every `script:` job pays) against the median
job's own time, which is what the job granularity is chosen by.
"""

from __future__ import annotations

import argparse
import csv
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from workflow_utils import REPO, copy_repo, snakemake  # noqa: E402


def timed(work: Path, *args: str) -> float:
    t0 = time.perf_counter()
    res = snakemake(work, *args, timeout=3600)
    if res.returncode != 0:
        sys.exit(f"snakemake {' '.join(args)} failed:\n{res.stderr[-3000:]}")
    return time.perf_counter() - t0


def job_times(work: Path) -> dict[str, list[float]]:
    out: dict[str, list[float]] = {}
    for tsv in (work / "results" / "benchmarks").rglob("*.tsv"):
        rule = tsv.relative_to(work / "results" / "benchmarks").parts[0].removesuffix(".tsv")
        with open(tsv) as fh:
            row = next(csv.DictReader(fh, delimiter="\t"))
        out.setdefault(rule, []).append(float(row["s"]))
    return out


def import_overhead() -> float:
    code = "import forkride.pipeline.stages, forkride.identify, forkride.ride.paper, forkride.report.figures, pandas"
    runs = []
    for _ in range(3):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True)
        runs.append(time.perf_counter() - t0)
    return min(runs)


def run(label: str, work: Path, cores: int, n_suppliers: int, target_s: float) -> None:
    wall = timed(work, "--cores", str(cores))
    n_jobs = sum(len(v) for v in job_times(work).values())
    print(f"{label}: {n_suppliers} suppliers, fresh run {wall:.1f} s on {cores} cores "
          f"(target <= {target_s:.0f} s: {'OK' if wall <= target_s else 'MISSED'})")
    for rule, times in sorted(job_times(work).items()):
        print(f"    {rule:<12} {len(times):4d} jobs, median {statistics.median(times):6.2f} s, "
              f"max {max(times):6.2f} s")
    dry = min(timed(work, "--dry-run", "--quiet") for _ in range(2))
    print(f"{label}: no-op dry-run {dry:.2f} s (target <= 5 s: {'OK' if dry <= 5 else 'MISSED'}); "
          f"{n_jobs} benchmarked jobs")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--generated", type=int, default=50)
    ap.add_argument("--skip-generated", action="store_true")
    args = ap.parse_args()
    overhead = import_overhead()
    print(f"per-job overhead: interpreter start + imports {overhead:.2f} s (paid by every script job)")
    with tempfile.TemporaryDirectory() as tmp:
        demo = copy_repo(Path(tmp) / "demo")
        n_demo = sum(1 for p in (demo / "raw_data").iterdir() if p.is_dir())
        run("demo", demo, args.cores, n_demo, 90)
        if not args.skip_generated:
            gen = copy_repo(Path(tmp) / "generated", raw_data=False)
            subprocess.run([sys.executable, str(REPO / "scripts" / "make_demo_data.py"), "--out",
                            str(gen / "raw_data"), "--generated", str(args.generated)], check=True)
            run("generated", gen, args.cores, args.generated, 480)


if __name__ == "__main__":
    main()
