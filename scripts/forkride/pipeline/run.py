"""Run one rule script of the workflow in a fresh interpreter, without Snakemake's script preamble.

    python -m forkride.pipeline.run SCRIPT LOG JOB

``JOB`` is the job as JSON: ``{"input": ..., "output": ..., "params": {...}, "wildcards": {...}}``,
where ``input`` and ``output`` are ``{"files": [...], "names": {name: path or [paths]}}``, as
``forkride_job`` in workflow/rules/common.smk writes it. The script runs as ``__main__`` with a global
``snakemake`` that offers what rule scripts use of Snakemake's object: ``input``, ``output``, ``log``,
``params`` and ``wildcards``, each indexable by position and by name and with attribute access.

A ``script:`` job unpickles Snakemake's job object first, which imports Snakemake (about 0.7 x
``import numpy`` of CPU in every job). The rules whose inputs are bounded (one supplier, one tire
position, one load case, the parametric study) use this runner; the aggregation rules, whose inputs grow
with the number of suppliers and would not fit on one command line, keep ``script:``. The same rule
scripts run either way.
"""

from __future__ import annotations

import json
import runpy
import sys


class Named(list):
    """A list of values, some of them named: ``x[0]``, ``x["name"]``, ``x.name``, ``x.get(name)``."""

    def __init__(self, values=(), names=None):
        super().__init__(values)
        object.__setattr__(self, "_names", dict(names or {}))

    def __getattr__(self, name):
        try:
            return object.__getattribute__(self, "_names")[name]
        except KeyError:
            raise AttributeError(name) from None

    def __getitem__(self, key):
        if isinstance(key, str):
            return self._names[key]
        return super().__getitem__(key)

    def get(self, name, default=None):
        return self._names.get(name, default)

    def keys(self):
        return self._names.keys()

    def items(self):
        return self._names.items()


class Job:
    """What a rule script reads of its job (the subset of Snakemake's ``snakemake`` object it uses)."""

    def __init__(self, spec: dict, log: str):
        files = {k: spec.get(k, {}) for k in ("input", "output")}
        self.input = Named(files["input"].get("files", ()), files["input"].get("names"))
        self.output = Named(files["output"].get("files", ()), files["output"].get("names"))
        params = spec.get("params", {})
        self.params = Named(params.values(), params)
        wildcards = spec.get("wildcards", {})
        self.wildcards = Named(wildcards.values(), wildcards)
        self.log = Named([log] if log else [])


def main(argv: list[str] | None = None) -> None:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 3:
        raise SystemExit("usage: python -m forkride.pipeline.run SCRIPT LOG JOB")
    script, log, spec = args
    job = Job(json.loads(spec), log)
    sys.argv = [script]
    runpy.run_path(script, init_globals={"snakemake": job}, run_name="__main__")


if __name__ == "__main__":
    main()
