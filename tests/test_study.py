"""The typed study: one object from the validated config, the same keys as the schema, errors by path."""

import copy
import dataclasses
import subprocess
import sys
import typing
from pathlib import Path

import pytest
import yaml

from forkride import study as st
from forkride.sections import Section
from forkride.study import Study

REPO = Path(__file__).resolve().parents[1]
SCHEMA = yaml.safe_load((REPO / "workflow" / "schemas" / "config.schema.yaml").read_text(encoding="utf-8"))
CONFIG = yaml.safe_load((REPO / "config.yaml").read_text(encoding="utf-8"))


def _schema_keys(node, path=""):
    """Every leaf key path the schema allows, with $ref and per-entry (load case) objects followed."""
    if "$ref" in node:
        node = SCHEMA["$defs"][node["$ref"].rsplit("/", 1)[1]]
    if node.get("type") == "object" and "properties" in node:
        out = set()
        for key, sub in node["properties"].items():
            out |= _schema_keys(sub, f"{path}.{key}" if path else key)
        return out
    if isinstance(node.get("additionalProperties"), dict):  # a mapping of named entries: load cases
        return _schema_keys(node["additionalProperties"], f"{path}.*")
    return {path}


def _section_keys(cls, path=""):
    hints = typing.get_type_hints(cls)
    out = set()
    for f in dataclasses.fields(cls):
        p = f"{path}.{f.name}" if path else f.name
        tp = hints[f.name]
        if isinstance(tp, type) and issubclass(tp, Section):
            out |= _section_keys(tp, p)
        elif typing.get_origin(tp) is dict:
            out |= _section_keys(typing.get_args(tp)[1], f"{p}.*")
        else:
            out.add(p)
    return out


def test_the_study_has_exactly_the_schema_keys():
    schema, typed = _schema_keys(SCHEMA), _section_keys(Study)
    assert schema == typed, f"schema only: {sorted(schema - typed)}; study only: {sorted(typed - schema)}"


def test_config_yaml_as_a_study_is_typed_and_round_trips():
    s = Study.from_config(CONFIG)
    assert isinstance(s.vehicle.load_cases["loaded"], st.LoadCase)
    assert s.vehicle.load_cases["loaded"].body_mass_kg == 4850.0  # paper Table 3
    assert s.reference_tires.at("front").k_n_per_m == 2052917.617  # paper Table 1
    assert s.ranking.speeds_m_per_s == tuple(CONFIG["ranking"]["speeds_m_per_s"])
    assert isinstance(s.max_file_mb, float) and s.max_file_bytes == 64 * 2**20
    assert s.as_dict() == CONFIG
    assert Study.coerce(s) is s and st.Vehicle.coerce(s.vehicle) is s.vehicle
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.road.speed_m_per_s = 1.0


def test_load_cases_in_report_order_whatever_the_key_order():
    vehicle = copy.deepcopy(CONFIG["vehicle"])
    vehicle["load_cases"] = dict(sorted(vehicle["load_cases"].items()))
    assert list(vehicle["load_cases"]) == ["loaded", "unloaded"]
    v = st.Vehicle.coerce(vehicle)
    assert v.report_order == ["unloaded", "loaded"] and v.case_ids == ["loaded", "unloaded"]


@pytest.mark.parametrize("edit, message", [
    (lambda c: c["ranking"]["track"].pop("bars"), "'ranking.track.bars' is missing"),
    (lambda c: c["ranking"]["track"].update(bars=2.5), "'ranking.track.bars' must be an integer"),
    (lambda c: c["vehicle"]["load_cases"]["loaded"].update(body_mass_kg="heavy"),
     "'vehicle.load_cases.loaded.body_mass_kg' must be a number"),
    (lambda c: c["analysis"].update(rigid_mount=1), "'analysis.rigid_mount' must be true or false"),
    (lambda c: c["road"].update(speed_m_per_s=float("nan")), "'road.speed_m_per_s' must be finite"),
    (lambda c: c["protocol"].update(sanity_band_hz=[60.0, 15.0]), "'protocol.sanity_band_hz' must be [low, high]"),
    (lambda c: c["analysis"].update(comfort_band_hz=5.0), "'analysis.comfort_band_hz' must be a list"),
    (lambda c: c["report"].update(author="x"), "'report.author' is not a setting"),
])
def test_a_bad_value_is_named_by_its_full_path(edit, message):
    config = copy.deepcopy(CONFIG)
    edit(config)
    with pytest.raises(ValueError, match=message.replace("[", r"\[")):
        Study.from_config(config)


def test_library_defaults_are_the_schema_defaults():
    """identify_record keeps defaults for callers without a study: they must be config.yaml's."""
    from forkride.identify import fit

    proto = SCHEMA["properties"]["protocol"]["properties"]
    assert list(fit.NATURAL_FREQUENCY_BAND_HZ) == proto["natural_frequency_band_hz"]["default"]
    assert fit.MAX_NRMSE == proto["max_nrmse"]["default"]
    assert fit.MAX_CI_REL == proto["max_ci_rel"]["default"]


def test_workflow_refuses_a_study_the_schema_cannot_check():
    """An inverted band passes the schema (two numbers) but not the study: the run stops, naming it."""
    exe = Path(sys.executable).parent / "snakemake"
    res = subprocess.run([str(exe), "--dry-run", "--quiet", "--config", "analysis={comfort_band_hz: [5.5, 2.5]}"],
                         cwd=REPO, capture_output=True, text=True, timeout=300)
    out = res.stdout + res.stderr
    assert res.returncode != 0 and "analysis.comfort_band_hz' must be [low, high]" in out, out[-2000:]


@pytest.mark.parametrize("key", ["stiffness_factors", "damping_factors"])
def test_schema_and_study_both_refuse_a_zero_sweep_factor(key):
    from forkride.pipeline.configcheck import config_problem

    config = copy.deepcopy(CONFIG)
    config["parametric"][key] = [0.0, 1.0]
    problem = config_problem(config, REPO / "workflow" / "schemas" / "config.schema.yaml")
    assert problem is not None and f"parametric.{key}" in problem, problem
    with pytest.raises(ValueError, match=f"parametric.{key}"):
        Study.from_config(config)


def test_the_seat_is_none_by_default_and_a_stated_seat_round_trips():
    """vehicle.seat: null in config.yaml (the paper's rigid seat point); a stated seat is typed and
    survives as_dict/coerce; its keys are the schema's; out-of-range values are named by path."""
    s = Study.from_config(CONFIG)
    assert s.vehicle.seat is None and s.truck_data == "truck"
    seat_schema = SCHEMA["properties"]["vehicle"]["properties"]["seat"]
    assert set(seat_schema["properties"]) == {f.name for f in dataclasses.fields(st.SeatSpec)}
    vehicle = copy.deepcopy(CONFIG["vehicle"])
    vehicle["seat"] = {"natural_frequency_hz": 1.9, "damping_ratio": 0.3, "source": "EN 13490 data sheet"}
    v = st.Vehicle.coerce(vehicle)
    assert isinstance(v.seat, st.SeatSpec) and v.seat.natural_frequency_hz == 1.9
    assert v.as_dict() == vehicle and st.Vehicle.coerce(v.as_dict()) == v
    vehicle["seat"] = {"natural_frequency_hz": 1.9, "damping_ratio": 0.3}  # source is optional
    assert st.Vehicle.coerce(vehicle).seat.source == ""
    vehicle["seat"]["damping_ratio"] = 3.0
    with pytest.raises(ValueError, match=r"'vehicle.seat.damping_ratio' must lie in \[0.02, 2\]"):
        st.Vehicle.coerce(vehicle)
    vehicle["seat"] = {"damping_ratio": 0.3}
    with pytest.raises(ValueError, match="'vehicle.seat.natural_frequency_hz' is missing"):
        st.Vehicle.coerce(vehicle)


def test_truck_data_resolves_as_raw_data_does():
    s = Study.from_config(CONFIG)
    assert s.truck_folder() == Path("truck") and s.truck_folder("my-study") == Path("my-study/truck")
    assert st.resolve_data_folder("/data/truck", "my-study") == Path("/data/truck")
