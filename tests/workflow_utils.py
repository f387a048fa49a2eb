"""Helpers for tests that run the workflow on a temporary copy of the repository."""

from __future__ import annotations

import atexit
import filecmp
import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
_IGNORE = shutil.ignore_patterns(".git", ".venv", "results", "logs", ".snakemake", "*.pdf", "__pycache__",
                                 ".pytest_cache", "*.egg-info", "docs")


#: The ranking model's Monte Carlo in the test copies (a short track, few draws and speeds): the full
#: study's 200 draws x 11 speeds over 8 bars cost minutes per run; the tests check the workflow's plumbing, and the ranking's numbers are tested
#: against independent references in tests/test_robust.py and tests/test_contact.py.
TEST_RANKING = {"draws": 8, "speeds_m_per_s": [0.85, 1.1], "map_points": 2,
                "track": {"bars": 3, "first_bar_m": 0.5, "spacing_m": 0.7995, "bar_height_m": 0.0045,
                          "bar_width_m": 0.025, "spacing_jitter_rel": 0.0, "run_out_s": 1.5,
                          "geometry": "rolling", "floor": "none"}}


def light_ranking(config_path: Path) -> None:
    """Shrink the ranking Monte Carlo of a test copy's config.yaml (:data:`TEST_RANKING`)."""
    import yaml

    cfg = yaml.safe_load(config_path.read_text(encoding="utf-8"))
    cfg.setdefault("ranking", {}).update(TEST_RANKING)
    config_path.write_text(yaml.safe_dump(cfg, sort_keys=False, allow_unicode=True), encoding="utf-8")


#: The test copies' truck folder: the demo truck's rides at TEST_RANKING's speeds, ridden over its track (the
#: demo truck folder crosses config.yaml's 8 bars, and a ride over another track than ranking.track is
#: refused), with a run-out of 2.5 s (the track's is 1.5 s) and looser solver tolerances than the demo's.
TEST_TRUCK = {"rides": ("unloaded_095.csv", "unloaded_110.txt", "loaded_095.uff", "loaded_110.csv"),
              "run_out_s": 2.5, "tolerances": (1e-8, 1e-11)}
_TRUCK: dict = {}


def light_truck() -> Path:
    """The truck folder of :data:`TEST_TRUCK`, written by scripts/make_demo_data.py once per process (some
    10 s) into a temporary folder removed at exit."""
    if "path" not in _TRUCK:
        import yaml

        spec = importlib.util.spec_from_file_location("make_demo_data_light", REPO / "scripts" / "make_demo_data.py")
        demo = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(demo)
        cfg = yaml.safe_load((REPO / "config.yaml").read_text(encoding="utf-8"))
        cfg.setdefault("ranking", {}).update(TEST_RANKING)
        root = Path(tempfile.mkdtemp(prefix="forkride-test-truck-"))
        atexit.register(shutil.rmtree, root, ignore_errors=True)
        rides = [r for r in demo.TRUCK_RIDES if r[0] in TEST_TRUCK["rides"]]
        demo.write_truck(root / "truck", cfg, seed=20261213,  # make_demo_data.py's default seed
                         rides=rides, run_out_s=TEST_TRUCK["run_out_s"],
                         tolerances=TEST_TRUCK["tolerances"])
        _TRUCK["path"] = root / "truck"
    return _TRUCK["path"]


def fit_records(dest: Path, suppliers=None) -> Path:
    """The fit records (``<supplier>/front.json`` and ``rear.json``, as the workflow's fit rules write them)
    of the repository's demo suppliers (or of ``suppliers``), fitted in this process into ``dest``."""
    import yaml

    from forkride.pipeline.jsonio import write_json
    from forkride.pipeline.manifest import manifest_record
    from forkride.pipeline.stages import fit_position
    from forkride.study import Study

    study = Study.from_config(yaml.safe_load((REPO / "config.yaml").read_text(encoding="utf-8")))
    schema = REPO / "workflow" / "schemas" / "supplier.schema.yaml"
    raw = REPO / "raw_data"
    for name in suppliers or sorted(p.name for p in raw.iterdir() if (p / "supplier.yaml").is_file()):
        manifest = json.loads(json.dumps(manifest_record(raw / name, schema, max_file_bytes=study.max_file_bytes),
                                         default=str))
        for pos in ("front", "rear"):
            rec = fit_position(manifest, pos, reference_tires=study.reference_tires, protocol=study.protocol,
                               max_file_bytes=study.max_file_bytes, vehicle=study.vehicle)[0]
            (dest / name).mkdir(parents=True, exist_ok=True)
            write_json(dest / name / f"{pos}.json", rec, schema="forkride.fit")
    return dest


def copy_repo(dest: Path, *, raw_data: bool = True, full_ranking: bool = False, truck: bool = False) -> Path:
    """Copy the workflow, config and (optionally) the demo data to ``dest``. A truck folder only where
    ``truck`` is set: its calibration is tested on the clean demo run, the other runs skip its cost. It is
    the demo's with ``full_ranking`` (config.yaml's track), else :func:`light_truck` (the test copies')."""
    shutil.copytree(REPO, dest, ignore=_IGNORE, symlinks=True)
    if (dest / "truck").exists() and not (truck and full_ranking):
        shutil.rmtree(dest / "truck")
    if truck and not full_ranking:
        shutil.copytree(light_truck(), dest / "truck")
    if not raw_data:
        shutil.rmtree(dest / "raw_data")
        (dest / "raw_data").mkdir()
    if not full_ranking:
        light_ranking(dest / "config.yaml")
    return dest


def snakemake(workdir: Path, *args: str, timeout: float = 900) -> subprocess.CompletedProcess:
    env = dict(os.environ, MPLBACKEND="Agg", SOURCE_DATE_EPOCH="1765584000", PYTHONHASHSEED="0")
    return subprocess.run([sys.executable, "-m", "snakemake", *args], cwd=workdir, env=env,
                          capture_output=True, text=True, timeout=timeout)


def planned_jobs(workdir: Path, *targets: str) -> list[tuple[str, str]]:
    """(rule, wildcards) of every job a dry-run would run (without the default profile, whose short
    output leaves the jobs' details out)."""
    res = snakemake(workdir, "--dry-run", "--cores", "1", "--workflow-profile", "none", *targets)
    assert res.returncode == 0, res.stderr
    jobs, rule = [], None
    for line in (res.stdout + res.stderr).splitlines():
        m = re.match(r"^(?:local)?rule (\w+):", line.strip())
        if m:
            if rule is not None:
                jobs.append((rule, ""))
            rule = m.group(1)
            continue
        m = re.match(r"^wildcards: (.*)$", line.strip())
        if m and rule is not None:
            jobs.append((rule, m.group(1)))
            rule = None
        elif line.strip().startswith("resources:") and rule is not None:
            jobs.append((rule, ""))
            rule = None
    if rule is not None:
        jobs.append((rule, ""))
    return sorted(set(jobs))


def result_files(workdir: Path) -> list[Path]:
    files = [p for p in (workdir / "results").rglob("*") if p.is_file() and "benchmarks" not in p.parts]
    files += list((workdir / "reports").glob("*.pdf"))
    return sorted(p.relative_to(workdir) for p in files)


def differing(a: Path, b: Path, files: list[Path]) -> list[str]:
    return [str(f) for f in files if not filecmp.cmp(a / f, b / f, shallow=False)]
