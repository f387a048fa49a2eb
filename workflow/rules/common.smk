# Supplier discovery, wildcard constraints and input functions. Manifests are read here, at
# DAG-build time, so each job's inputs are exactly the files it reads: touching one supplier's
# export re-runs only that supplier's jobs and the aggregates.
import json
import os
import sys
from pathlib import Path

from forkride.pipeline.manifest import (
    MANIFEST_NAME,
    POSITIONS,
    discover_suppliers,
    try_load_manifest,
)
from forkride.errors import InputError
from forkride.textsafe import console_safe

RAW = Path(config.get("raw_data", "raw_data"))
# relative to the working directory: a path that stays the same between runs (the source cache's does not)
SUPPLIER_SCHEMA = os.path.relpath(
    os.path.join(workflow.basedir, "workflow", "schemas", "supplier.schema.yaml")
)
MAX_FILE_BYTES = int(config.get("max_file_mb", 64) * 2**20)
STRICT = bool(config.get("strict", False))
CASES = sorted(config["vehicle"]["load_cases"])
REFERENCE = "_reference"  # the paper's Table 1 tires as a pseudo-supplier
SUPPLIER_ID = "[a-z0-9][a-z0-9_-]*"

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
    _problems = [
        f"{f['item']}: {f['reason']}"
        for f in REFUSED_FOLDERS
        if f.get("status", "rejected") == "rejected"
    ] + [str(m) for m in MANIFESTS.values() if isinstance(m, InputError)]
    _problems += [
        f"{f.path or f.name}: {f.reason}"
        for m in MANIFESTS.values()
        if not isinstance(m, InputError)
        for spec in m.positions.values()
        for f in spec.files
        if f.status == "rejected"
    ]
    if _problems:
        raise WorkflowError(
            "strict: true and bad supplier input:\n  " + "\n  ".join(_problems)
        )


wildcard_constraints:
    supplier="_reference|[a-z0-9][a-z0-9_-]*",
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


def fit_inputs(wildcards):
    if wildcards.supplier == REFERENCE:
        return []
    return expand(
        "results/fits/{supplier}/{position}.json",
        supplier=wildcards.supplier,
        position=POSITIONS,
    )


def print_rejection_summary():
    path = Path("results/quality.json")
    if not path.is_file():
        return
    q = json.loads(path.read_text(encoding="utf-8"))
    rejected = [i for i in q["items"] if i["status"] == "rejected"]
    flagged = [i for i in q["items"] if i["status"] == "flagged"]
    print(
        f"forkride: {len(rejected)} item(s) rejected, {len(flagged)} flagged (see results/quality.json)"
    )
    for item in rejected:
        print(
            f"  rejected {console_safe(item['item'])}: {console_safe(item['reason'])}"
        )
