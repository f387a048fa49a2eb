"""Jobs that draw nothing import no plotting stack and no scipy.stats; no job but the comparison imports
pandas; the report no matplotlib.

Every ``script:`` job starts a fresh interpreter, so what a job imports is paid once per job (see
benchmarks/bench_startup.py). Each job kind is checked by importing, in a subprocess, exactly what its
rule script imports, plus the modules its stage function imports when it runs.
"""

from __future__ import annotations

import ast
import graphlib
import json
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
RULES = REPO / "scripts" / "rules"
RIDE = REPO / "scripts" / "forkride" / "ride"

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
    "truck": ["forkride.truck.calibrate", "forkride.truck.folder", "forkride.ride.runs", "forkride.compare.robust"],
}
FORBIDDEN = ("matplotlib", "scipy.stats")
#: Drawing job kind -> the modules its figure functions import inside the function (lazily).
DRAWING = {"supplier_figures": [], "figures": ["matplotlib.lines"], "robust_figures": ["matplotlib.lines"],
           "truck_figures": ["forkride.ride.seat"]}
#: What the report job imports when it renders, besides its script's imports.
REPORT = ["forkride.study", "weasyprint", "weasyprint.urls"]


def script_imports(script: Path) -> list[str]:
    """The rule script's top-level import statements, as source lines."""
    text = script.read_text(encoding="utf-8")
    return [ast.get_source_segment(text, node) for node in ast.parse(text).body
            if isinstance(node, (ast.Import, ast.ImportFrom))]


def heavy_modules(code: str, forbidden=FORBIDDEN, cwd=REPO) -> list[str]:
    """Run ``code`` in a fresh interpreter; the modules under ``forbidden`` it loaded."""
    code += "\nimport json, sys\nprint(json.dumps(sorted(sys.modules)))\n"
    res = subprocess.run([sys.executable, "-c", code], cwd=cwd, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr[-2000:]
    modules = json.loads(res.stdout.splitlines()[-1])
    return sorted(m for m in modules if any(m == f or m.startswith(f + ".") for f in forbidden))


def test_every_rule_script_is_classified():
    assert {p.stem for p in RULES.glob("*.py")} == set(NON_DRAWING) | set(DRAWING) | {"render_report"}


@pytest.mark.parametrize("kind", sorted(NON_DRAWING))
def test_non_drawing_job_imports_no_plotting_and_no_scipy_stats(kind):
    statements = script_imports(RULES / f"{kind}.py") + [f"import {m}" for m in NON_DRAWING[kind]]
    heavy = heavy_modules("\n".join(statements), (*FORBIDDEN, "pandas"))
    assert not heavy, f"{kind} job imports {heavy[:5]}"


@pytest.mark.parametrize("kind", sorted(DRAWING))
def test_drawing_job_imports_no_pandas(kind):
    statements = script_imports(RULES / f"{kind}.py") + [f"import {m}" for m in DRAWING[kind]]
    heavy = heavy_modules("\n".join(statements), ("pandas",))
    assert not heavy, f"{kind} job imports {heavy[:5]}"


def test_report_job_imports_no_pandas_and_no_plotting():
    statements = script_imports(RULES / "render_report.py") + [f"import {m}" for m in REPORT]
    heavy = heavy_modules("\n".join(statements), ("pandas", "matplotlib"))
    assert not heavy, f"the report job imports {heavy[:5]}"


def test_figures_drawn_from_result_files_load_no_pandas(tmp_path):
    """The supplier and comparison figures drawn, in a subprocess, from result files read as the figure
    jobs read them (the synthetic results of tests/test_report.py), and what that loaded."""
    from test_report import write_results

    config = write_results(tmp_path, figures=False)
    case = next(iter(config["vehicle"]["load_cases"]))
    code = f"""
from pathlib import Path
from forkride.pipeline.jsonio import read_json, read_table
from forkride.report import figures, supplier_figures
root = Path({str(tmp_path)!r})
ride = root / "ride" / "acme-tyres"
supplier_figures.bounce_overlay(read_table(root / "fits" / "acme-tyres" / "front_bounce.csv"), root / "b.svg",
                                title="front", nrmse=0.05)
supplier_figures.bounce_overlay(read_table(root / "fits" / "hostile-co" / "rear_bounce.csv"), root / "e.svg",
                                title="rear")
supplier_figures.ride_time_history(read_table(ride / "{case}_timeseries.csv"), root / "t.svg", title="ride")
supplier_figures.ride_spectrum(read_table(ride / "{case}_spectrum.csv"), root / "s.svg", title="spectrum")
spectra = {{p.parent.name: read_table(p) for p in root.glob("ride/*/{case}_spectrum.csv")}}
figures.comparison_figures(
    comparison=read_table(root / "comparison.csv"), parametric=read_json(root / "parametric" / "parametric.json"),
    stiffness=read_table(root / "parametric" / "stiffness_sweep.csv"), damping={{}}, spectra={{"{case}": spectra}},
    outputs={{"spectra_{case}": root / "o.svg", "aw_by_supplier": root / "aw.svg", "kc_map": root / "kc.svg",
             "parametric_stiffness": root / "p.svg"}})
"""
    heavy = heavy_modules(code, ("pandas",))
    assert not heavy, f"drawing the figures imports {heavy[:5]}"
    assert all((tmp_path / f).stat().st_size > 0 for f in ("b.svg", "e.svg", "t.svg", "s.svg", "o.svg", "aw.svg",
                                                             "kc.svg", "p.svg"))


@pytest.mark.parametrize("export", ["front_1.csv", "front_1.txt"])
def test_a_tire_fit_runs_without_pandas_scipy_signal_or_the_plotting_stack(tmp_path, export):
    """Run a fit stage on an AC-coupled drop (the high-pass in the model), read from a delimited or a
    PULSE export, and look at what it loaded."""
    import yaml

    from forkride import exports
    from forkride.identify import bounce

    rec = bounce.synthesise(2.05e6, 2500.0, 58.1, 0.25, fs_hz=12800, highpass_hz=0.7, noise_rms=0.3, seed=3)
    d = tmp_path / "raw_data" / "acme"
    d.mkdir(parents=True)
    if export.endswith(".csv"):
        exports.write_delimited(d / export, rec, time_column=False)
    else:
        exports.write_pulse(d / export, rec, units="g", decimal=",")
    (d / "supplier.yaml").write_text(yaml.safe_dump({"manufacturer": "Acme", "positions": {"front": {
        "model": "A", "size": "7.00-12", "mass_kg": 58.1, "drop_height_m": 0.25, "files": [export]}}}),
        encoding="utf-8")
    code = f"""
import yaml
from forkride.pipeline.manifest import manifest_record
from forkride.pipeline.stages import fit_position
cfg = yaml.safe_load(open({str(REPO / "config.yaml")!r}))
m = manifest_record("raw_data/acme", {str(REPO / "workflow" / "schemas" / "supplier.schema.yaml")!r}, max_file_bytes=2**26)
rec, _ = fit_position(m, "front", reference_tires=cfg["reference_tires"], protocol=cfg["protocol"], max_file_bytes=2**26)
assert rec["tire"] is not None, (rec["status"], rec.get("reason"))
"""
    heavy = heavy_modules(code, (*FORBIDDEN, "scipy.signal", "pandas"), cwd=tmp_path)
    assert not heavy, f"the fit imports {heavy[:5]}"


def test_a_ranking_job_runs_without_pandas_scipy_signal_or_the_plotting_stack():
    """The ranking Monte Carlo of one supplier (a short one) in a subprocess, and what it loaded."""
    code = f"""
import sys, yaml
sys.path.insert(0, {str(REPO / "tests")!r})
from workflow_utils import TEST_RANKING
from forkride.pipeline.stages import robust_supplier
cfg = yaml.safe_load(open({str(REPO / "config.yaml")!r}))
tires = cfg["reference_tires"]
fits = {{p: {{"status": "reference", "reason": "", "tire": {{**tires[p], "source": "reference"}}}} for p in ("front", "rear")}}
ranking = {{**cfg["ranking"], **TEST_RANKING}}
rec = robust_supplier(fits, "aa", vehicle=cfg["vehicle"], ranking=ranking)
assert rec["score"]["median_m_s2"] > 0
"""
    heavy = heavy_modules(code, (*FORBIDDEN, "scipy.signal", "pandas"))
    assert not heavy, f"the ranking job imports {heavy[:5]}"


def test_a_rule_script_run_by_the_job_runner_sees_its_job_and_no_snakemake(tmp_path):
    """forkride.pipeline.run gives a rule script the parts of Snakemake's object rule scripts use, by
    position, by name, by attribute and with get(), and imports no Snakemake (its script preamble is
    what the runner saves)."""
    script = tmp_path / "probe.py"
    script.write_text(
        "import json, sys\n"
        "s = snakemake\n"
        "seen = {'a': s.input.a, 'first': s.input[0], 'list': list(s.input.b), 'second': s.input[1],\n"
        "        'missing': s.input.get('c', []), 'out': s.output['o'], 'out0': s.output[0], 'x': s.params.x,\n"
        "        'nested': s.params['cfg']['k'], 'wc': s.wildcards.supplier, 'log': s.log[0],\n"
        "        'names': sorted(s.input.keys()), 'argv0': sys.argv[0], 'main': __name__,\n"
        "        'snakemake': sorted(m for m in sys.modules if m.split('.')[0] == 'snakemake')}\n"
        "open(s.output.o, 'w').write(json.dumps(seen))\n", encoding="utf-8")
    out = tmp_path / "seen.json"
    job = {"input": {"files": ["a.csv", "b1.csv", "b2.csv"], "names": {"a": "a.csv", "b": ["b1.csv", "b2.csv"]}},
           "output": {"files": [str(out)], "names": {"o": str(out)}},
           "params": {"x": 1.5, "cfg": {"k": [1, 2]}}, "wildcards": {"supplier": "acme"}}
    res = subprocess.run([sys.executable, "-m", "forkride.pipeline.run", str(script), "logs/x.log", json.dumps(job)],
                         cwd=REPO, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr[-2000:]
    seen = json.loads(out.read_text())
    assert seen == {"a": "a.csv", "first": "a.csv", "list": ["b1.csv", "b2.csv"], "second": "b1.csv",
                    "missing": [], "out": str(out), "out0": str(out), "x": 1.5, "nested": [1, 2], "wc": "acme",
                    "log": "logs/x.log", "names": ["a", "b"], "argv0": str(script), "main": "__main__",
                    "snakemake": []}
    # a wrong call names what it expects
    res = subprocess.run([sys.executable, "-m", "forkride.pipeline.run", str(script)], cwd=REPO,
                         capture_output=True, text=True)
    assert res.returncode != 0 and "usage: python -m forkride.pipeline.run SCRIPT LOG JOB" in res.stderr


def test_the_parametric_job_runs_without_pandas_scipy_signal_or_the_plotting_stack():
    """The parametric study as its job calls it (a short record, a small map), and what it loaded."""
    code = f"""
import yaml
from forkride.compare.parametric import parametric_study
cfg = yaml.safe_load(open({str(REPO / "config.yaml")!r}))
tires = cfg["reference_tires"]
res = parametric_study(cfg["vehicle"], tires["front"], tires["rear"], cfg["road"],
                       {{**cfg["analysis"], "duration_s": 2.0}}, {{**cfg["parametric"], "map_points": 4}}, tables="dict")
assert len(res["stiffness_sweep"]["t_s"]) == 2.0 * cfg["analysis"]["fs_hz"]
assert list(res["stiffness_summary"]) == ["factor", "k_front_n_per_m", "k_rear_n_per_m", "c_front_n_s_per_m",
                                          "c_rear_n_s_per_m", "com_a_w_m_s2", "seat_a_w_m_s2", "com_peak_abs_m_s2"]
"""
    heavy = heavy_modules(code, (*FORBIDDEN, "scipy.signal", "pandas"))
    assert not heavy, f"the parametric job imports {heavy[:5]}"


def package_modules(root: Path) -> dict:
    """Every module of the package in folder ``root`` (``scripts/forkride/ride``): dotted name -> source file."""
    out = {}
    for path in sorted(root.rglob("*.py")):
        parts = path.relative_to(root.parents[1]).with_suffix("").parts
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def import_graph(root: Path) -> dict:
    """Module -> the modules of the same package that its source imports anywhere: at module level or inside
    a function (a lazy import closes a circle as well). An import names the longest module it reaches
    (``from forkride.ride.contact.solver import simulate`` -> ``forkride.ride.contact.solver``,
    ``from forkride.ride import contact`` -> the package ``forkride.ride.contact``, its ``__init__``)."""
    modules = package_modules(root)
    graph = {}
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        targets = []
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), filename=str(path))):
            if isinstance(node, ast.Import):
                targets += [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    up = package.split(".")[:len(package.split(".")) - node.level + 1]
                    base = ".".join(up + ([node.module] if node.module else []))
                targets += [f"{base}.{alias.name}" for alias in node.names]
        graph[name] = set()
        for target in targets:
            while target and target not in modules:
                target = target.rpartition(".")[0]
            if target and target != name:
                graph[name].add(target)
    return graph


def test_no_module_of_the_ride_model_imports_one_that_imports_it_back():
    """The import graph of ``forkride.ride`` (every import statement of its sources, lazy ones included) has
    no circle, and it holds every module that a fresh interpreter finds and imports."""
    graph = import_graph(RIDE)
    try:
        order = list(graphlib.TopologicalSorter(graph).static_order())
    except graphlib.CycleError as err:
        pytest.fail(f"import circle in forkride.ride: {' -> '.join(err.args[1])}")
    assert set(order) == set(graph)
    code = ("import importlib, json, pkgutil, sys\nimport forkride.ride as ride\n"
            "names = ['forkride.ride'] + [m.name for m in pkgutil.walk_packages(ride.__path__, 'forkride.ride.')]\n"
            "for name in names:\n    importlib.import_module(name)\n"
            "print(json.dumps([names, sorted(m for m in sys.modules if m.split('.')[:2] == ['forkride', 'ride'])]))\n")
    res = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr[-2000:]
    found, loaded = json.loads(res.stdout.splitlines()[-1])
    assert set(found) == set(loaded) == set(graph)


def test_the_import_graph_sees_a_lazy_circle(tmp_path):
    """The graph above on a package whose modules import each other, one of them inside a function."""
    pkg = tmp_path / "forkride" / "ride"
    (pkg / "law").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "law" / "__init__.py").write_text("from .integrator import simulate\n")
    (pkg / "law" / "integrator.py").write_text("from forkride.ride.runs import TrackResponse\ndef simulate(): pass\n")
    (pkg / "runs.py").write_text("import numpy\nclass TrackResponse: pass\n"
                                 "def simulate_runs():\n    from forkride.ride import law\n")
    graph = import_graph(pkg)
    assert graph == {"forkride.ride": set(), "forkride.ride.law": {"forkride.ride.law.integrator"},
                     "forkride.ride.law.integrator": {"forkride.ride.runs"},
                     "forkride.ride.runs": {"forkride.ride.law"}}
    with pytest.raises(graphlib.CycleError):
        list(graphlib.TopologicalSorter(graph).static_order())
