"""What a signed report must be traceable to: inputs, configuration, software, commit."""

from __future__ import annotations

import os
import subprocess
from importlib import metadata
from pathlib import Path

from forkride.pipeline.manifest import sha256_file

PACKAGES = ("forkride", "numpy", "scipy", "pandas", "matplotlib", "jinja2", "weasyprint", "pyuff",
            "snakemake", "pyyaml", "jsonschema")


def git_commit(cwd: str | Path = ".") -> str:
    """The repository commit (with ``-dirty`` if the work tree differs), or ``unknown``."""
    try:
        head = subprocess.run(["git", "rev-parse", "HEAD"], cwd=cwd, capture_output=True, text=True,
                              timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=cwd,
                               capture_output=True, text=True, timeout=10, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return head + ("-dirty" if dirty else "")


def provenance_record(inputs: list[str], config_path: str) -> dict:
    files = sorted(set(map(str, inputs)))
    versions = {}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return {
        "inputs": [{"path": Path(f).as_posix(), "sha256": sha256_file(f), "bytes": os.path.getsize(f)}
                   for f in files],
        "config_path": Path(config_path).name,
        "config_sha256": sha256_file(config_path),
        "packages": versions,
        "commit": git_commit(Path(config_path).parent),
        "source_date_epoch": os.environ.get("SOURCE_DATE_EPOCH", ""),
    }
