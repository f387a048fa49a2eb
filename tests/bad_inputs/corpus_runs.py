"""Workflow runs shared by the robustness tests: one clean run of the demo suppliers per test
process, and runs under the file and network audit of ``tests/audit/sitecustomize.py``."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

TESTS = Path(__file__).resolve().parents[1]
if str(TESTS) not in sys.path:
    sys.path.insert(0, str(TESTS))

from workflow_utils import REPO, copy_repo  # noqa: E402

AUDIT_DIR = TESTS / "audit"
#: Folders of a work copy the workflow may write to.
OUTPUT_DIRS = ("results", "reports", "logs", ".snakemake")


@dataclass
class Run:
    work: Path
    returncode: int
    stdout: str
    stderr: str
    seconds: float
    audit_log: Path | None = None
    scratch: Path | None = None  # TMPDIR and caches of the run (outside the work copy)

    @property
    def output(self) -> str:
        return self.stdout + self.stderr


def demo_suppliers(work: Path) -> list[str]:
    return sorted(p.name for p in (work / "raw_data").iterdir() if (p / "supplier.yaml").is_file())


def make_copy(dest: Path, *, truck: bool = False) -> Path:
    """A work copy of the repository with the demo suppliers (generated if raw_data/ is empty)."""
    work = copy_repo(dest, truck=truck)
    if not demo_suppliers(work):
        subprocess.run([sys.executable, "scripts/make_demo_data.py", "--out", "raw_data"], cwd=work, check=True)
    return work


def run_env(scratch: Path, audit_log: Path | None = None) -> dict:
    """Environment of a workflow run: reproducible, no byte-code or caches written outside
    ``scratch``, and the audit hook when ``audit_log`` is given."""
    for sub in ("tmp", "cache", "mpl"):
        (scratch / sub).mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, MPLBACKEND="Agg", SOURCE_DATE_EPOCH="1765584000", PYTHONHASHSEED="0",
               PYTHONDONTWRITEBYTECODE="1", TMPDIR=str(scratch / "tmp"), XDG_CACHE_HOME=str(scratch / "cache"),
               MPLCONFIGDIR=str(scratch / "mpl"))
    if audit_log is not None:
        env["PYTHONPATH"] = os.pathsep.join([str(AUDIT_DIR)] + [p for p in [os.environ.get("PYTHONPATH")] if p])
        env["FORKRIDE_AUDIT_LOG"] = str(audit_log)
    return env


def snakemake(work: Path, *args: str, scratch: Path, audit_log: Path | None = None, timeout: float = 600) -> Run:
    env = run_env(scratch, audit_log)
    t0 = time.monotonic()
    res = subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=work, env=env, capture_output=True,
                         text=True, timeout=timeout)
    return Run(work, res.returncode, res.stdout, res.stderr, time.monotonic() - t0, audit_log, scratch)


_CLEAN: dict = {}


def clean_run(tmp_path_factory) -> Run:
    """The demo suppliers alone, run once per test process and shared by the test modules."""
    if "run" not in _CLEAN:
        root = tmp_path_factory.mktemp("clean")
        work = make_copy(root / "forkride", truck=True)
        _CLEAN["run"] = snakemake(work, "--cores", "2", scratch=root / "scratch")
    return _CLEAN["run"]


def result_files(work: Path) -> list[Path]:
    """Every result file and the PDF (relative), benchmarks excluded (they hold timings)."""
    files = [p for p in (work / "results").rglob("*") if p.is_file() and "benchmarks" not in p.parts]
    files += [p for p in (work / "reports").rglob("*") if p.is_file()]
    return sorted(p.relative_to(work) for p in files)
