"""Jobs that draw nothing import no plotting stack and no scipy.stats.

Every ``script:`` job starts a fresh interpreter, so what a job imports is paid once per job (see
benchmarks/bench_startup.py). Each non-drawing job kind is checked by importing, in a subprocess,
exactly what its rule script imports, plus the modules its stage function imports when it runs.
"""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
RULES = REPO / "scripts" / "rules"

#: Job kind -> the modules its stage call imports inside the function (lazily) besides the script's own.
NON_DRAWING = {
    "manifest": [],
    "fit_tire": ["forkride.identify", "forkride.exports.readers", "forkride.pipeline.manifest",
                 "forkride.pipeline.quality"],
    "reference_fit": [],
    "ride": ["forkride.evaluate.ride", "forkride.ride.paper"],
    "robust": ["forkride.compare.robust", "forkride.compare.uncertainty"],
    "robust_map": [],
    "parametric": [],
    "compare": [],
    "provenance": [],
}
FORBIDDEN = ("matplotlib", "scipy.stats")


def script_imports(script: Path) -> list[str]:
    """The rule script's top-level import statements, as source lines."""
    text = script.read_text(encoding="utf-8")
    return [ast.get_source_segment(text, node) for node in ast.parse(text).body
            if isinstance(node, (ast.Import, ast.ImportFrom))]


def loaded_modules(statements: list[str]) -> set[str]:
    code = "\n".join([*statements, "import json, sys", "print(json.dumps(sorted(sys.modules)))"])
    res = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, check=True)
    return set(json.loads(res.stdout.splitlines()[-1]))


def test_every_rule_script_is_classified():
    drawing = {"figures", "supplier_figures", "robust_figures", "render_report"}
    assert {p.stem for p in RULES.glob("*.py")} == set(NON_DRAWING) | drawing


@pytest.mark.parametrize("kind", sorted(NON_DRAWING))
def test_non_drawing_job_imports_no_plotting_and_no_scipy_stats(kind):
    statements = script_imports(RULES / f"{kind}.py") + [f"import {m}" for m in NON_DRAWING[kind]]
    modules = loaded_modules(statements)
    heavy = sorted(m for m in modules if any(m == f or m.startswith(f + ".") for f in FORBIDDEN))
    assert not heavy, f"{kind} job imports {heavy[:5]}"
