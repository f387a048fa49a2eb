"""Nested --config overrides typed as YAML; config errors naming the key by its full path."""

import copy
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from forkride.pipeline.configcheck import config_problem, type_overrides

REPO = Path(__file__).resolve().parents[1]
SCHEMA = REPO / "workflow" / "schemas" / "config.schema.yaml"
CONFIG = yaml.safe_load((REPO / "config.yaml").read_text(encoding="utf-8"))


def _overridden(overrides):
    """config.yaml updated with ``overrides`` the way Snakemake does (nested values as strings)."""
    from snakemake.utils import update_config

    config = copy.deepcopy(CONFIG)
    update_config(config, overrides)
    type_overrides(config, overrides)
    return config


def test_nested_override_read_as_yaml():
    config = _overridden({"analysis": {"duration_s": "10"}, "protocol": {"sanity_band_hz": "[10, 70]"}})
    assert config["analysis"]["duration_s"] == 10 and config["protocol"]["sanity_band_hz"] == [10, 70]
    assert config_problem(config, SCHEMA) is None
    # values from config.yaml itself are left alone, and so are top-level command-line strings
    assert config["report"] == CONFIG["report"]
    top = _overridden({"raw_data": "2024"})
    assert top["raw_data"] == "2024"


def test_refused_override_names_the_full_key():
    config = _overridden({"analysis": {"duration_s": "zero"}})
    assert config_problem(config, SCHEMA) == "config analysis.duration_s: 'zero' is not of type 'number'"
    config = _overridden({"protocol": {"max_nrmse": "-1"}})
    assert config_problem(config, SCHEMA).startswith("config protocol.max_nrmse: -1 is less than")


@pytest.mark.parametrize("args, expect", [
    (["--config", "raw_data=raw_dta"], "raw_dta: raw_data: the supplier data folder does not exist"),
    (["--config", "analysis={duration_s: zero}"], "config analysis.duration_s: 'zero' is not of type 'number'"),
])
def test_workflow_refuses_bad_config_naming_it(args, expect):
    exe = Path(sys.executable).parent / "snakemake"
    res = subprocess.run([str(exe), "--dry-run", "--quiet", *args], cwd=REPO, capture_output=True, text=True,
                         timeout=300)
    assert res.returncode != 0 and expect in res.stdout + res.stderr, (res.stdout + res.stderr)[-2000:]


def test_workflow_accepts_a_valid_nested_override():
    exe = Path(sys.executable).parent / "snakemake"
    res = subprocess.run([str(exe), "--dry-run", "--quiet", "--config", "analysis={duration_s: 10}"], cwd=REPO,
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, (res.stdout + res.stderr)[-2000:]
