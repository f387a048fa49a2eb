"""A run killed mid-way (SIGKILL of the whole process group) and started again completes with
results byte-identical to an uninterrupted run, and leaves no partial file behind. The run starts from
the clean run's results without two suppliers' and without the truck's calibration and the rankings
(:data:`REDO`), so that it is killed while those jobs run."""

from __future__ import annotations

import importlib.util
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow

TESTS = Path(__file__).resolve().parent


def _load(name: str):
    spec = importlib.util.spec_from_file_location(f"forkride_tests_{name}", TESTS / "bad_inputs" / f"{name}.py")
    if spec.name in sys.modules:
        return sys.modules[spec.name]
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


corpus_runs = _load("corpus_runs")

#: Kill once this many new per-supplier result files exist (the PDF must not exist yet).
KILL_AFTER_RESULTS = 4
#: The suppliers whose results the run makes again, and the results folders it makes again for all: the
#: truck's calibration and the rankings (each waits for the calibration), then everything after them.
REDO = ("duraroll", "tablone")
REDO_FOLDERS = ("truck", "robust")


def _partial_results(work: Path) -> list[Path]:
    return [p for p in (work / "results").rglob("*.json") if {"fits", "ride"} & set(p.parts)]


def _seed(work: Path, clean: Path) -> set:
    """The clean run's results and Snakemake's records of them in ``work``, without :data:`REDO`'s; returns
    the per-supplier result files left."""
    shutil.copytree(clean / "results", work / "results")
    shutil.copytree(clean / ".snakemake" / "metadata", work / ".snakemake" / "metadata")
    for p in [p for p in (work / "results").rglob("*") if p.is_file()]:
        parts = p.relative_to(work / "results").parts
        if parts[0] in REDO_FOLDERS or any(x in REDO or x.split(".")[0] in REDO for x in parts):
            p.unlink()
    return set(_partial_results(work))


def _kill_mid_way(work: Path, scratch: Path, seeded: set, timeout: float = 600) -> tuple[int, float]:
    """Start the workflow, SIGKILL its process group once some new results exist; returns how many
    new result files existed and when (s)."""
    proc = subprocess.Popen([sys.executable, "-m", "snakemake", "--cores", "2"], cwd=work,
                            env=corpus_runs.run_env(scratch), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    t0 = time.monotonic()
    try:
        while time.monotonic() - t0 < timeout:
            if proc.poll() is not None:
                pytest.fail("the run finished before it could be interrupted")
            n = len(set(_partial_results(work)) - seeded)
            if n >= KILL_AFTER_RESULTS:
                assert not (work / "reports" / "forkride-report.pdf").exists()
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait(timeout=30)
                return n, time.monotonic() - t0
            time.sleep(0.05)
        pytest.fail("no result file appeared in time")
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=30)
    raise AssertionError("unreachable")


def test_killed_run_resumes_to_identical_results(tmp_path_factory):
    clean = corpus_runs.clean_run(tmp_path_factory)
    assert clean.returncode == 0, clean.stderr[-4000:]
    root = tmp_path_factory.mktemp("interrupted")
    work = corpus_runs.make_copy(root / "forkride", truck=True)  # as the clean run it is compared with
    seeded = _seed(work, clean.work)
    assert seeded and not (work / "results" / "truck" / "calibration.json").exists()
    t0 = time.monotonic()
    n, killed_at = _kill_mid_way(work, root / "scratch", seeded)
    # make sure the kill really happened mid-way: something is missing
    assert not (work / "reports" / "forkride-report.pdf").exists()
    problems = []
    res = corpus_runs.snakemake(work, "--cores", "2", scratch=root / "scratch")
    if res.returncode != 0 and "LockException" in res.output:
        # plain re-start refused by the lock the killed run left; check the rest after an unlock
        problems.append("starting again after SIGKILL fails: the killed run's lock in .snakemake/locks is not "
                        "cleared (a plain `snakemake` must resume)")
        corpus_runs.snakemake(work, "--unlock", scratch=root / "scratch")
        res = corpus_runs.snakemake(work, "--cores", "2", scratch=root / "scratch")
    total = time.monotonic() - t0
    assert res.returncode == 0, res.stderr[-4000:]
    print(f"\nkilled after {killed_at:.1f} s with {n} result files; resumed, {total:.0f} s in all")

    expected = corpus_runs.result_files(clean.work)
    got = corpus_runs.result_files(work)
    extra = sorted(set(map(str, got)) - set(map(str, expected)))
    assert extra == [], f"files left behind by the interrupted run: {extra}"
    assert got == expected
    differ = [str(f) for f in expected if (clean.work / f).read_bytes() != (work / f).read_bytes()]
    assert differ == []
    # no temporary or partial file anywhere under results/ (benchmarks included)
    leftovers = [str(p.relative_to(work)) for p in (work / "results").rglob("*")
                 if p.is_file() and (p.name.startswith(".") or p.suffix in (".tmp", ".part", ".partial")
                                     or p.name.endswith("~") or ".tmp" in p.name)]
    assert leftovers == []
    # and nothing is left for Snakemake to do
    dry = corpus_runs.snakemake(work, "--dry-run", "--cores", "1", scratch=root / "scratch")
    assert dry.returncode == 0 and "Nothing to be done" in dry.output, dry.output[-2000:]
    assert problems == []
