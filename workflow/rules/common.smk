# Supplier discovery, wildcard constraints and input functions. Manifests are read here, at
# DAG-build time, so each job's inputs are exactly the files it reads: touching one supplier's
# export re-runs only that supplier's jobs and the aggregates.
import atexit
import json
import os
import re
import shlex
import socket
import subprocess
import sys
import time
from pathlib import Path

from forkride.pipeline.manifest import (
    MANIFEST_NAME,
    POSITIONS,
    SUPPLIER_ID_PATTERN,
    try_load_manifest,
)
from forkride.pipeline.suppliers import discover_suppliers, strict_problems
from forkride import contracts
from forkride.errors import InputError
from forkride.textsafe import console_safe

# This file's folder among the workflow's sources: not workflow.basedir, which is the folder of the
# *main* Snakefile (the deploying workflow's when forkride is used as a module).
RULES_DIR = workflow.current_basedir.get_path_or_uri(False)


def workflow_file(rel):
    """A file of the workflow's sources, ``rel`` to workflow/rules/. Local sources give a path
    relative to the working directory, which stays the same between runs (a source cache's does
    not); remote ones (a module from a git host) come through the source cache."""
    path = os.path.join(RULES_DIR, rel)
    if os.path.exists(path):
        return os.path.relpath(path)
    return workflow.source_path(rel)


# The rules whose inputs are bounded (one supplier, one tire position or load case, the parametric study)
# run their script through forkride.pipeline.run, not `script:`. Snakemake's script preamble
# imports Snakemake in every job, about 0.7 x `import numpy` of CPU. The job reaches the script as JSON
# on the command line (`params.job`; the rule's own params stay params, for Snakemake to compare);
# the aggregation rules, whose inputs grow with the number of suppliers, keep `script:`. Jobs run with
# this interpreter, or with the environment's own `python` under conda, a container or env modules.
JOB_PYTHON = (
    "python" if workflow.deployment_settings.deployment_method else sys.executable
)


def _job_files(files):
    return {
        "files": [str(f) for f in files],
        "names": {
            name: [str(f) for f in value] if isinstance(value, list) else str(value)
            for name, value in files.items()
        },
    }


def forkride_job(**params):
    """The params for the command of :func:`run_script`. ``params`` themselves (a callable one called with
    the wildcards), which Snakemake compares between runs to find the jobs a config change re-runs, and
    ``job``, the job's inputs, outputs, wildcards and params as one JSON text for the script (a value
    derived from the files, which Snakemake does not compare)."""

    def job(wildcards, input, output):
        values = {k: v(wildcards) if callable(v) else v for k, v in params.items()}
        return json.dumps(
            {
                "input": _job_files(input),
                "output": _job_files(output),
                "wildcards": dict(wildcards.items()),
                "params": values,
            },
            sort_keys=True,
        )

    return {**params, "job": job}


def run_script(rel):
    """The shell command running the rule script ``rel`` (to workflow/rules/) with ``params.job``."""
    python, script = (
        shlex.quote(x).replace("{", "{{").replace("}", "}}")
        for x in (JOB_PYTHON, workflow_file(rel))
    )
    return f"{python} -m forkride.pipeline.run {script} {{log:q}} {{params.job:q}}"


RAW = Path(STUDY.raw_data)
SUPPLIER_SCHEMA = workflow_file("../schemas/supplier.schema.yaml")
MAX_FILE_BYTES = STUDY.max_file_bytes
STRICT = STUDY.strict
CASES = STUDY.vehicle.case_ids
CASE_LABELS = {c: lc.label for c, lc in STUDY.vehicle.load_cases.items()}
REFERENCE = contracts.REFERENCE  # the paper's Table 1 tires as a pseudo-supplier
SUPPLIER_ID = SUPPLIER_ID_PATTERN

try:
    SUPPLIERS, REFUSED_FOLDERS = discover_suppliers(RAW)
except InputError as _exc:
    raise WorkflowError(f"config {_exc}")
if not SUPPLIERS:
    print(
        f"forkride: {console_safe(RAW.as_posix())} holds no supplier folder: "
        "the report shows the reference tires only",
        file=sys.stderr,
    )
# never raises: a failure of any kind becomes that supplier's rejection
MANIFESTS = {
    _s: try_load_manifest(RAW / _s, SUPPLIER_SCHEMA, max_file_bytes=MAX_FILE_BYTES)
    for _s in SUPPLIERS
}
if STRICT:
    _problems = strict_problems(REFUSED_FOLDERS, MANIFESTS)
    if _problems:
        raise WorkflowError(
            "strict: true and bad supplier input:\n  " + "\n  ".join(_problems)
        )


wildcard_constraints:
    supplier=f"{REFERENCE}|{SUPPLIER_ID}",
    position="front|rear",
    case="|".join(CASES),


def readable_manifest(supplier):
    """The supplier's manifest path, or None if missing or a symlink leading out of its folder
    (such a manifest is never read, not even to check its modification time)."""
    folder = RAW / supplier
    path = folder / MANIFEST_NAME
    if not path.is_file() or not path.resolve().is_relative_to(folder.resolve()):
        return None
    return str(path)


def manifest_input(wildcards):
    path = readable_manifest(wildcards.supplier)
    return [path] if path else []


def position_exports(wildcards):
    """The accepted export files of one supplier's tire position."""
    m = MANIFESTS.get(wildcards.supplier)
    if m is None or isinstance(m, InputError) or wildcards.position not in m.positions:
        return []
    return [f.path for f in m.positions[wildcards.position].accepted]


def all_inputs():
    """Every supplier file the run reads (for provenance)."""
    files = []
    for s in SUPPLIERS:
        files += [readable_manifest(s)] if readable_manifest(s) else []
        m = MANIFESTS[s]
        if not isinstance(m, InputError):
            files += [f.path for spec in m.positions.values() for f in spec.accepted]
    return files


# ---- first contact: the check before the first job, the run's last lines, the lock of a killed run

REPORT_PDF = "reports/forkride-report.pdf"
_UNSAFE = re.compile(
    "[\x00-\x1f\x7f-\x9f\u061c\u200b-\u200f\u2028-\u202e\u2066-\u2069\ufeff]"
)


def printable(text):
    """``text`` safe for a terminal: control characters (C0, DEL, C1 and so ANSI escapes) and
    invisible or direction-changing characters shown as \\xNN / \\uNNNN escapes. Supplier file names
    and manifests reach the run's output through the rejection reasons."""

    def escape(m):
        c = ord(m.group())
        return f"\\x{c:02x}" if c < 0x100 else f"\\u{c:04x}"

    return _UNSAFE.sub(escape, str(text))


PDF_RENDERER_FIX = (
    "Debian/Ubuntu: sudo apt-get install libpango-1.0-0 libpangoft2-1.0-0 fonts-dejavu-core; "
    "Fedora: sudo dnf install pango dejavu-sans-fonts; macOS: brew install pango; "
    "or run with --software-deployment-method conda (the workflow's environment brings them)"
)


# Run apart: with Pango present but no font at all, Pango aborts the process instead of raising.
_RENDER_PROBE = (
    "import re, weasyprint\n"
    "pdf = weasyprint.HTML(string='<p style=\"font-family: DejaVu Sans\">forkride</p>')"
    ".write_pdf(uncompressed_pdf=True)\n"
    "print(' '.join(sorted({m.decode() for m in re.findall(rb'BaseFont\\s*/[A-Z]{6}\\+([^\\s/<>\\[\\]]+)', pdf)})))\n"
)


def check_pdf_renderer():
    """Fail before the first job, not in the last one, if WeasyPrint cannot draw the report here:
    the Pango library missing, or the report's font (DejaVu Sans) absent, which would change the
    PDF. Jobs in a conda environment or a container bring both, and jobs on a cluster run on other
    machines, so nothing is checked then.
    """
    methods = {str(m).lower() for m in workflow.deployment_settings.deployment_method}
    if methods & {"conda", "apptainer"} or workflow.non_local_exec:
        return
    if not any(job.rule.name == "report" for job in workflow.dag.needrun_jobs()):
        return
    probe = subprocess.run(
        [sys.executable, "-c", _RENDER_PROBE], capture_output=True, text=True
    )
    if probe.returncode != 0:
        last = (probe.stderr.strip().splitlines() or ["no message"])[-1]
        if probe.returncode < 0:
            last = f"the renderer crashed with signal {-probe.returncode}, as Pango does without fonts"
        raise WorkflowError(
            f"WeasyPrint cannot render the PDF report on this machine ({printable(last)}); it "
            f"needs the Pango library and the report's font, DejaVu Sans.\n{PDF_RENDERER_FIX}"
        )
    if not re.search(r"(^| )DejaVu-?Sans( |$)", probe.stdout.strip()):
        raise WorkflowError(
            "The font of the report, DejaVu Sans, is not installed, so the PDF would be drawn "
            f"with another one.\n{PDF_RENDERER_FIX}"
        )


RUN_STARTED = time.time()


def print_rejection_summary(pdf=None, current_only=False):
    """The run's last lines: where the PDF is, every rejected and flagged input item with its reason,
    then the model notes apart (they concern the model, not a supplier's data).

    ``current_only`` (a failed run): a quality list the run did not write is an earlier run's and
    is not printed as this one's."""
    out = []
    if pdf and os.path.isfile(pdf):
        out.append(f"forkride: report written to {printable(os.path.abspath(pdf))}")
    path = Path("results/quality.json")
    if path.is_file() and current_only and path.stat().st_mtime < RUN_STARTED:
        out.append(
            f"forkride: {path} is from an earlier run (this one did not get that far)"
        )
    elif path.is_file():
        items = json.loads(path.read_text(encoding="utf-8"))["items"]
        rejected = [i for i in items if i["status"] == "rejected"]
        flagged = [i for i in items if i["status"] == "flagged"]
        notes = [i for i in items if i["status"] == "note"]
        out.append(
            f"forkride: {len(rejected)} item(s) rejected, {len(flagged)} input flag(s) "
            f"(all items: {path})"
        )
        for item in rejected + flagged:
            out.append(
                f"  {item['status']} {printable(item['item'])}: {printable(item['reason'])}"
            )
        if notes:
            out.append(
                f"forkride: {len(notes)} model note(s), not about the suppliers' data:"
            )
            for item in notes:
                out.append(
                    f"  note {printable(item['item'])}: {printable(item['reason'])}"
                )
    if out:
        sys.stdout.flush()
        sys.stderr.flush()
        print("\n".join(out), flush=True)


def finish_run(success):
    """onsuccess / onerror: release the run's claim on the lock; print the summary after
    Snakemake's own closing lines (log file, elapsed time), so that it is what the user reads last.
    """
    release_run_lock()
    if not success:
        print(
            "forkride: the run failed; the error is above, each job's log in logs/. "
            "Start it again with the same command to resume.",
            file=sys.stderr,
        )
    atexit.register(
        print_rejection_summary, REPORT_PDF if success else None, not success
    )


# Snakemake's lock (.snakemake/locks) keeps two runs from writing the same files. A run killed with
# SIGKILL cannot remove it; it records who holds it (host, pid, process start), so that the next run
# clears a lock whose owner is gone and refuses one whose owner still runs.
LOCK_DIR = Path(".snakemake", "locks")
LOCK_OWNER = Path(".snakemake", "forkride-lock-owner.json")


# Linux: a process's start time tells it from a later one that reuses its pid
PROC = os.path.join(os.sep, "proc")


def _process_start(pid):
    """The process's start time (clock ticks since boot, Linux), "" if unknown; None if no such process."""
    try:
        stat = Path(PROC, str(pid), "stat").read_text()
        return stat.rsplit(")", 1)[1].split()[19]
    except FileNotFoundError:
        if Path(PROC, "self", "stat").exists():
            return None
    except (OSError, IndexError):
        pass
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return None
    except PermissionError:
        pass
    return ""


def claim_run_lock():
    LOCK_OWNER.write_text(
        json.dumps(
            {
                "host": socket.gethostname(),
                "pid": os.getpid(),
                "start": _process_start(os.getpid()),
            }
        ),
        encoding="utf-8",
    )


def release_run_lock():
    LOCK_OWNER.unlink(missing_ok=True)


def clear_stale_lock():
    """Remove the lock left by a killed run of this host; say how to unlock otherwise."""
    locks = sorted(LOCK_DIR.glob("*.lock")) if LOCK_DIR.is_dir() else []
    if not locks or not workflow.is_main_process:
        return
    try:
        owner = json.loads(LOCK_OWNER.read_text(encoding="utf-8"))
        host, pid, start = owner["host"], int(owner["pid"]), owner["start"]
    except (OSError, ValueError, KeyError, TypeError):
        print(
            "forkride: this folder is locked by another Snakemake run (or one that was killed). "
            "If none is running here, clear the lock with `snakemake --unlock`.",
            file=sys.stderr,
        )
        return
    now = _process_start(pid) if host == socket.gethostname() else ""
    if now is None or (now and start and now != start):
        for lock in locks:
            lock.unlink(missing_ok=True)
        release_run_lock()
        print(
            f"forkride: cleared the lock of an interrupted run (pid {pid}, no longer running)",
            file=sys.stderr,
        )
    else:
        print(
            f"forkride: run {pid} on {printable(host)} holds a lock in this folder; if this run "
            "needs the same files, wait for it to finish, or if it is gone, clear the lock with "
            "`snakemake --unlock`.",
            file=sys.stderr,
        )


clear_stale_lock()


# ---- the truck folder (truck_data): its calibration's inputs, for the truck, ranking and report rules

import yaml as _yaml

from forkride.truck.folder import truck_inputs

TRUCK_DIR = Path(STUDY.truck_data)
HAS_TRUCK = (TRUCK_DIR / "truck.yaml").is_file()
TRUCK_CALIBRATION = "results/truck/calibration.json"


def truck_tires():
    """The supplier id named by truck.yaml's ``tires`` (None where truck.yaml cannot say)."""
    try:
        return str(
            _yaml.safe_load((TRUCK_DIR / "truck.yaml").read_text(encoding="utf-8")).get(
                "tires"
            )
        )
    except Exception:
        return None


def truck_tires_problem():
    """Why the rides' tires cannot be used: their supplier is absent from raw_data or rejected."""
    s = truck_tires()
    if s is None:
        return ""  # the job reads truck.yaml and says what is wrong with it
    if s not in SUPPLIERS:
        return (
            f"{(TRUCK_DIR / 'truck.yaml').as_posix()}: tires: '{s}' names no supplier folder of "
            f"{RAW.as_posix()}: the rides' tires are unknown"
        )
    if isinstance(MANIFESTS.get(s), InputError):
        return f"{(TRUCK_DIR / 'truck.yaml').as_posix()}: tires: supplier '{s}' was rejected ({MANIFESTS[s]})"
    return ""


def truck_tire_fits():
    s = truck_tires()
    if s is None or truck_tires_problem():
        return []
    return expand(
        "results/fits/{supplier}/{position}.json", supplier=s, position=POSITIONS
    )


def truck_calibration_input(wildcards=None):
    """The calibration, for the jobs that use it (none without a truck folder)."""
    return [TRUCK_CALIBRATION] if HAS_TRUCK else []


def truck_report_inputs():
    """What the report reads of the truck (none without a truck folder)."""
    if not HAS_TRUCK:
        return []
    return [TRUCK_CALIBRATION] + [
        f"results/figures/truck_{k}.svg"
        for k in ("rides", "spectra", "transmissibility")
    ]
