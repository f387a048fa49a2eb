"""Cost of a run as the field grows: CPU per supplier at 6, 12 and 30 suppliers, and the pairwise comparison's share.

    python benchmarks/bench_field_size.py --runs RUN6 RUN30          # runs made before (their results/benchmarks/)
    python benchmarks/bench_field_size.py --fresh 6 12 30 --cores 2  # make the fields and run the workflow on each

A run folder is a copy of the repository in which the workflow ran. ``--fresh N`` writes N suppliers of the
same mix, the six demo suppliers and N - 6 generated ones (``scripts/make_demo_data.py --generated``), into a
copy of the repository with the study's full ranking settings and runs Snakemake there. Measured on
2026-12-23 (x86_64, 2 shared cores): the benchmarked jobs of 6 suppliers took 181 s of CPU (166 s without the
report, 27.7 s per supplier), those of 30 suppliers 782 s (727 s without the report, 24.2 s per supplier;
the whole 30-supplier run, Snakemake and the unbenchmarked jobs included, 1,197 s of CPU and 31 min wall on
a loaded machine); the pairwise part took 0.3 ms and 4.3 ms of it, under 0.001 %.

What it prints, per run:

- CPU seconds per rule from the jobs' Snakemake benchmark files (``results/benchmarks/``: fit, ride, robust,
  robust_map, parametric, report); per supplier for the per-supplier rules, and the run's total without the
  report (whose pages grow with the field) per supplier. The small aggregation jobs (compare, figures,
  provenance) have no benchmark file; the compare stage is timed here instead, on the run's own
  ``results/robust/`` draws: the ranking statistics, the pairwise part of them (P(a better than b) for every
  pair, the separated pairs, the partition and the letters) and the verdicts.
- The pairwise part's share of the run's CPU (issue target: at most 5 %).

Without runs it times the compare stage on synthetic draws (normal scores, ``ranking.draws`` of config.yaml)
at 6, 12, 30 and 100 suppliers, which shows how the pairwise part grows (as N^2 D) against a run that grows
as N.
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from workflow_utils import REPO, copy_repo, snakemake  # noqa: E402

from forkride import compare  # noqa: E402
from forkride.compare import ranking  # noqa: E402

PER_SUPPLIER_RULES = ("fit", "ride", "robust")


def rule_cpu(run: Path) -> dict[str, list[float]]:
    """rule -> CPU seconds of each of its jobs, from the run's benchmark files."""
    out: dict[str, list[float]] = {}
    root = run / "results" / "benchmarks"
    for tsv in sorted(root.rglob("*.tsv")):
        rule = tsv.relative_to(root).parts[0].removesuffix(".tsv")
        with open(tsv) as fh:
            row = next(csv.DictReader(fh, delimiter="\t"))
        out.setdefault(rule, []).append(float(row["cpu_time"]))
    return out


def best_of(fn, repeat: int = 5) -> float:
    """Shortest CPU time of ``repeat`` calls [s]."""
    times = []
    for _ in range(repeat):
        t0 = time.process_time()
        fn()
        times.append(time.process_time() - t0)
    return min(times)


def pairwise_part(scores: dict, t: float) -> None:
    """The part of :func:`forkride.compare.ranking.rank_statistics` that the pairwise comparison adds."""
    ids = sorted(scores)
    S = np.array([scores[s] for s in ids], dtype=float)
    order = list(np.argsort(np.median(S, axis=1), kind="stable"))
    sep = ranking.separated(ranking.pairwise_p_better(S), t)
    ranking.tie_partition(sep, order)
    ranking.tie_letters(sep, order)


def compare_stage(scores: dict, t: float) -> dict:
    """CPU [s] of the ranking statistics, their pairwise part, and the verdicts on a minimal table."""
    st = ranking.rank_statistics(scores, t)
    rows = [{**dict.fromkeys(compare.COLUMNS), "supplier": s, "manufacturer": s, "case": "c", "reason": "",
             "front_source": "fitted", "rear_source": "fitted"} for s in scores]
    return {"rank_statistics": best_of(lambda: ranking.rank_statistics(scores, t)),
            "pairwise": best_of(lambda: pairwise_part(scores, t)),
            "verdicts": best_of(lambda: compare.verdicts(rows, st, {}, tie_probability=t)),
            "groups": len(set(st["tie_group"].values()))}


def report_run(run: Path, t: float) -> None:
    cpu = rule_cpu(run)
    n = len(list((run / "results" / "manifests").glob("*.json")))
    if not cpu:
        sys.exit(f"{run}: no results/benchmarks/ (run the workflow there first)")
    total = sum(sum(v) for v in cpu.values())
    without_report = total - sum(cpu.get("report", []))
    t0 = time.process_time()
    robust = {p.stem: json.loads(p.read_text(encoding="utf-8"))
              for p in sorted((run / "results" / "robust").glob("*.json"))}
    scores = compare.ranked_scores(robust)
    read_s = time.process_time() - t0
    stage = compare_stage(scores, t)
    print(f"{run}: {n} suppliers ({len(scores)} ranked, {len(next(iter(scores.values())))} draws each)")
    for rule, times in sorted(cpu.items()):
        per = f", {sum(times) / n:6.1f} s per supplier" if rule in PER_SUPPLIER_RULES else ""
        print(f"    {rule:<11} {len(times):4d} jobs, CPU {sum(times):8.1f} s{per}")
    print(f"    total CPU of the benchmarked jobs {total:.0f} s; without the report {without_report:.0f} s "
          f"= {without_report / n:.1f} s per supplier; report {sum(cpu.get('report', [0])):.0f} s")
    print(f"    compare stage: reading the robust records {read_s:.2f} s, rank_statistics "
          f"{stage['rank_statistics'] * 1e3:.1f} ms (pairwise part {stage['pairwise'] * 1e3:.1f} ms), verdicts "
          f"{stage['verdicts'] * 1e3:.1f} ms; {stage['groups']} tie groups")
    print(f"    pairwise part: {100 * stage['pairwise'] / total:.4f} % of the run's CPU (target <= 5 %)")


def fresh_run(n: int, cores: int, root: Path) -> Path:
    work = copy_repo(root / f"n{n}", raw_data=True, full_ranking=True)
    if n > 6:
        subprocess.run([sys.executable, str(REPO / "scripts" / "make_demo_data.py"), "--out", str(work / "raw_data"),
                        "--generated", str(n - 6)], check=True)
    t0 = time.perf_counter()
    res = snakemake(work, "--cores", str(cores), timeout=4 * 3600)
    if res.returncode != 0:
        sys.exit(f"snakemake on {n} suppliers failed:\n{res.stderr[-3000:]}")
    print(f"fresh run, {n} suppliers: {time.perf_counter() - t0:.0f} s wall on {cores} cores")
    return work


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", nargs="*", type=Path, default=[], help="run folders with results/benchmarks/")
    ap.add_argument("--fresh", nargs="*", type=int, default=[], help="make and run fields of these sizes")
    ap.add_argument("--cores", type=int, default=2)
    a = ap.parse_args(argv)
    cfg = yaml.safe_load((REPO / "config.yaml").read_text(encoding="utf-8"))["ranking"]
    t, draws = float(cfg["tie_probability"]), int(cfg["draws"])
    print(f"synthetic draws ({draws} per supplier, tie_probability {t}): CPU of the compare stage's ranking")
    rng = np.random.default_rng(30)
    for n in (6, 12, 30, 100):
        scores = {f"s{i:03d}": (2.0 + 0.04 * i) * np.exp(0.05 * rng.standard_normal(draws)) for i in range(n)}
        st = compare_stage(scores, t)
        print(f"    {n:4d} suppliers: rank_statistics {st['rank_statistics'] * 1e3:7.1f} ms, pairwise part "
              f"{st['pairwise'] * 1e3:7.1f} ms, verdicts {st['verdicts'] * 1e3:6.1f} ms, {st['groups']} groups")
    runs = list(a.runs)
    with tempfile.TemporaryDirectory() as tmp:
        runs += [fresh_run(n, a.cores, Path(tmp)) for n in a.fresh]
        for run in runs:
            report_run(run, t)


if __name__ == "__main__":
    main()
