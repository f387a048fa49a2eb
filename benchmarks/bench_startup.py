"""Where a run's CPU goes: interpreter start and imports of each job kind against the job's own work.

    python benchmarks/bench_startup.py [--baseline TREE] [--generated 50] [--repeats 5] [--full-ranking]

Runs a fresh demo run (``snakemake --cores 2``) of this tree, and of ``--baseline`` (another checkout
with its own ``.venv``) if given, with a ``sitecustomize`` hook that records, for every job (``script:``
or run by ``forkride.pipeline.run``), its CPU seconds and the modules it loaded. Start-up of a job kind is then the CPU of a fresh
interpreter that imports exactly those modules (median of ``--repeats``, runs of the two trees
interleaved); the job's own work is its CPU minus that. Prints per kind: jobs, start-up, work, their
sums over the run, the start-up share of the run's CPU (snakemake's own included), ``import numpy``
as the yardstick, and the ratios to the baseline. ``--generated N`` adds a fresh run on N generated
suppliers. Test copies use the light ranking Monte Carlo of ``tests/workflow_utils.TEST_RANKING``
unless ``--full-ranking``; totals are also given without the ranking jobs (robust, robust_map).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from workflow_utils import _IGNORE, REPO, light_ranking  # noqa: E402

KINDS = ["manifest", "fit_tire", "reference_fit", "ride", "robust", "robust_map", "parametric", "compare",
         "provenance", "figures", "supplier_figures", "robust_figures", "render_report"]
DRAWING = {"figures", "supplier_figures", "robust_figures", "render_report"}
RANKING = {"robust", "robust_map"}

# Recorded by every job of the run: its script's kind, its CPU and the modules it loaded.
HOOK = '''
import atexit, json, os, resource, sys
def _record():
    script = os.path.basename(sys.argv[0] if sys.argv else "")
    main = getattr(sys.modules.get("__main__"), "__spec__", None)
    if not script.endswith(".py"):
        return
    if main is not None and main.name == "forkride.pipeline.run":
        kind = script[:-3]  # a rule script run by forkride.pipeline.run
    elif script.startswith("tmp"):
        kind = script.split(".")[-2]  # a script: job (Snakemake's tmpXXXX.<rule script>.py)
    else:
        return
    ru = resource.getrusage(resource.RUSAGE_SELF)
    with open(os.environ["FORKRIDE_JOBLOG"], "a") as fh:
        fh.write(json.dumps({"kind": kind, "cpu_s": ru.ru_utime + ru.ru_stime,
                             "modules": [m for m in list(sys.modules) if m != "__main__"]}) + "\\n")
atexit.register(_record)
'''


def child_cpu(cmd: list[str], **kw) -> tuple[float, subprocess.CompletedProcess]:
    """CPU seconds (user + system) of a child process and all its descendants."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    res = subprocess.run(cmd, **kw)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime, res


def python_of(tree: Path) -> str:
    return str(tree / ".venv" / "bin" / "python")


def copy_tree(tree: Path, dest: Path, *, raw_data: bool, full_ranking: bool) -> Path:
    shutil.copytree(tree, dest, ignore=_IGNORE, symlinks=True)
    if not raw_data:
        shutil.rmtree(dest / "raw_data")
        (dest / "raw_data").mkdir()
    if not full_ranking and "ranking" in (dest / "config.yaml").read_text(encoding="utf-8"):
        light_ranking(dest / "config.yaml")
    return dest


def run_workflow(tree: Path, work: Path, hook: Path, cores: int) -> dict:
    """A fresh run of ``work`` with ``tree``'s interpreter: whole-run CPU and wall, the job records."""
    joblog = work / "joblog.jsonl"
    env = dict(os.environ, MPLBACKEND="Agg", SOURCE_DATE_EPOCH="1765584000", PYTHONHASHSEED="0",
               PYTHONPATH=str(hook), FORKRIDE_JOBLOG=str(joblog))
    t0 = time.perf_counter()
    cpu, res = child_cpu([python_of(tree), "-m", "snakemake", "--cores", str(cores)], cwd=work, env=env,
                         capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if res.returncode != 0:
        sys.exit(f"snakemake failed in {work}:\n{res.stderr[-3000:]}")
    jobs = [json.loads(line) for line in joblog.read_text().splitlines()]
    return {"cpu_s": cpu, "wall_s": wall, "jobs": jobs}


def dry_run(tree: Path, work: Path, repeats: int) -> float:
    env = dict(os.environ, PYTHONHASHSEED="0")
    return statistics.median(child_cpu([python_of(tree), "-m", "snakemake", "--dry-run", "--quiet", "--cores", "1"],
                                       cwd=work, env=env, capture_output=True, check=True)[0]
                             for _ in range(repeats))


def import_code(modules: list[str]) -> str:
    lines = [f"try:\n    import {m}\nexcept Exception:\n    pass" for m in modules
             if re.fullmatch(r"[A-Za-z_][\w.]*", m)]
    return "\n".join(lines)


def startup_cpu(trees: dict[str, Path], codes: dict[str, dict[str, str]], repeats: int) -> dict:
    """Median CPU of a fresh interpreter importing each code; trees interleaved within each repeat."""
    samples: dict[tuple[str, str], list[float]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeats):
            for label, tree in trees.items():
                for kind, code in codes[label].items():
                    script = Path(tmp) / f"{label}_{kind}.py"
                    script.write_text(code)
                    cpu, _ = child_cpu([python_of(tree), str(script)], cwd=tree, capture_output=True,
                                       env=dict(os.environ, MPLBACKEND="Agg"))
                    samples.setdefault((label, kind), []).append(cpu)
    return {key: statistics.median(v) for key, v in samples.items()}


def summarise(run: dict, startup: dict[str, float]) -> dict:
    per_kind: dict[str, dict] = {}
    for job in run["jobs"]:
        per_kind.setdefault(job["kind"], {"cpu": []})["cpu"].append(job["cpu_s"])
    out = {}
    for kind, d in per_kind.items():
        s = startup[kind]
        out[kind] = {"jobs": len(d["cpu"]), "startup_s": s, "median_cpu_s": statistics.median(d["cpu"]),
                     "work_s": max(statistics.median(d["cpu"]) - s, 0.0), "sum_cpu_s": sum(d["cpu"]),
                     "sum_startup_s": s * len(d["cpu"])}
    return out


def fmt_ratio(a: float | None, b: float | None) -> str:
    return f"{a / b:5.2f}" if a is not None and b else "    -"


def report(label_runs: dict[str, dict], kinds: dict[str, dict], numpy_s: dict[str, float], dry: dict) -> None:
    mine, base = "this tree", "baseline"
    print(f"\nyardstick `import numpy` CPU: " + ", ".join(f"{k} {v:.3f} s" for k, v in numpy_s.items()))
    print(f"\n{'job kind':<16}{'jobs':>5}{'start-up s':>11}{'x numpy':>8}{'work s':>9}{'median s':>9}"
          f"{'sum s':>8} | {'base jobs':>9}{'start-up':>9}{'work':>8}{'median':>8}{'sum':>8} | "
          f"{'start-up':>8}{'median':>8}")
    for kind in KINDS:
        a, b = kinds[mine].get(kind), kinds.get(base, {}).get(kind)
        if a is None and b is None:
            continue
        left = (f"{a['jobs']:5d}{a['startup_s']:11.3f}{a['startup_s'] / numpy_s[mine]:8.1f}{a['work_s']:9.3f}"
                f"{a['median_cpu_s']:9.3f}{a['sum_cpu_s']:8.1f}" if a else f"{'-':>5}{'':50}")
        right = (f"{b['jobs']:9d}{b['startup_s']:9.3f}{b['work_s']:8.3f}{b['median_cpu_s']:8.3f}{b['sum_cpu_s']:8.1f}"
                 if b else f"{'-':>9}{'':33}")
        ratios = (f"{fmt_ratio(a and a['startup_s'], b and b['startup_s']):>8}"
                  f"{fmt_ratio(a and a['median_cpu_s'], b and b['median_cpu_s']):>8}")
        print(f"{kind:<16}{left} | {right} | {ratios}")
    print("(ratios: this tree / baseline; start-up = fresh interpreter importing what the job imported)")
    for label, run in label_runs.items():
        k = kinds[label]
        jobs_cpu = sum(v["sum_cpu_s"] for v in k.values())
        start = sum(v["sum_startup_s"] for v in k.values())
        no_rank_cpu = run["cpu_s"] - sum(v["sum_cpu_s"] for kk, v in k.items() if kk in RANKING)
        no_rank_start = start - sum(v["sum_startup_s"] for kk, v in k.items() if kk in RANKING)
        print(f"{label}: {len(run['jobs'])} jobs, run CPU {run['cpu_s']:.1f} s (jobs {jobs_cpu:.1f} s, "
              f"snakemake {run['cpu_s'] - jobs_cpu:.1f} s), wall {run['wall_s']:.1f} s; start-up {start:.1f} s = "
              f"{100 * start / run['cpu_s']:.0f} % of the run's CPU; without ranking jobs: run CPU "
              f"{no_rank_cpu:.1f} s, start-up {100 * no_rank_start / no_rank_cpu:.0f} %; "
              f"no-op dry-run CPU {dry[label]:.2f} s")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", type=Path, help="another checkout with its own .venv (e.g. of e32093a)")
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--generated", type=int, default=0, help="also a fresh run on N generated suppliers")
    ap.add_argument("--generated-only", action="store_true", help="only the run on generated suppliers")
    ap.add_argument("--full-ranking", action="store_true", help="the study's ranking Monte Carlo, not the light one")
    args = ap.parse_args()
    trees = {"this tree": REPO}
    if args.baseline:
        trees["baseline"] = args.baseline.resolve()
    with tempfile.TemporaryDirectory() as tmp:
        hook = Path(tmp) / "hook"
        hook.mkdir()
        (hook / "sitecustomize.py").write_text(HOOK)
        runs, dry = {}, {}
        for label, tree in ({} if args.generated_only else trees).items():
            work = copy_tree(tree, Path(tmp) / f"demo-{len(runs)}", raw_data=True, full_ranking=args.full_ranking)
            runs[label] = run_workflow(tree, work, hook, args.cores)
            dry[label] = dry_run(tree, work, 3)
        codes = {}
        for label, run in runs.items() if runs else ():
            mods: dict[str, list[str]] = {}
            for job in run["jobs"]:
                mods.setdefault(job["kind"], job["modules"])
            codes[label] = {kind: import_code(m) for kind, m in mods.items()}
            codes[label]["import numpy"] = "import numpy"
        if runs:
            startup = startup_cpu({k: trees[k] for k in runs}, codes, args.repeats)
            kinds = {label: summarise(run, {k: startup[(label, k)] for k in codes[label]})
                     for label, run in runs.items()}
            numpy_s = {label: startup[(label, "import numpy")] for label in runs}
            report(runs, kinds, numpy_s, dry)
        if args.generated:
            print(f"\n{args.generated} generated suppliers, fresh run --cores {args.cores}:")
            gen = {}
            for label, tree in trees.items():
                work = copy_tree(tree, Path(tmp) / f"gen-{len(gen)}", raw_data=False, full_ranking=args.full_ranking)
                subprocess.run([python_of(tree), str(tree / "scripts" / "make_demo_data.py"), "--out",
                                str(work / "raw_data"), "--generated", str(args.generated)], check=True,
                               capture_output=True)
                gen[label] = run_workflow(tree, work, hook, args.cores)
                r = gen[label]
                ranking = sum(j["cpu_s"] for j in r["jobs"] if j["kind"] in RANKING)
                print(f"  {label}: {len(r['jobs'])} jobs, CPU {r['cpu_s']:.1f} s ({r['cpu_s'] - ranking:.1f} s without "
                      f"the ranking jobs), wall {r['wall_s']:.1f} s; no-op dry-run CPU {dry_run(tree, work, 3):.2f} s")
            sums = {label: {} for label in gen}
            for label, r in gen.items():
                for j in r["jobs"]:
                    n, cpu = sums[label].get(j["kind"], (0, 0.0))
                    sums[label][j["kind"]] = (n + 1, cpu + j["cpu_s"])
                sums[label]["snakemake"] = (1, r["cpu_s"] - sum(j["cpu_s"] for j in r["jobs"]))
            print(f"  {'CPU s by kind':16s}" + "".join(f" | {label:>22s}" for label in gen))
            for kind in KINDS + ["snakemake"]:
                cells = [sums[label].get(kind) for label in gen]
                print(f"  {kind:16s}" + "".join(f" | {c[0]:4d} jobs {c[1]:9.1f} s" if c else f" | {'-':>22s}"
                                                for c in cells))
            if len(gen) == 2:
                a, b = gen["this tree"], gen["baseline"]
                a_nr = a["cpu_s"] - sum(j["cpu_s"] for j in a["jobs"] if j["kind"] in RANKING)
                print(f"  baseline / this tree: CPU {b['cpu_s'] / a['cpu_s']:.2f}x (without the ranking jobs "
                      f"{b['cpu_s'] / a_nr:.2f}x), wall {b['wall_s'] / a['wall_s']:.2f}x")


if __name__ == "__main__":
    main()
