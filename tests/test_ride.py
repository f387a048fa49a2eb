"""High-level load-case simulation: contract of run_load_case and parametric_study, physics checks."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from forkride.ride import halfcar
from forkride.evaluate import iso2631
from forkride.pipeline import jsonio
from forkride.evaluate import ride as evaluate_ride
from forkride.ride import paper


def run_load_case(vehicle, case, front, rear, road, analysis):
    """simulate -> evaluate, as the ride job does."""
    return evaluate_ride.evaluate(paper.simulate(vehicle, case, front, rear, road, analysis), case)

CFG = yaml.safe_load((Path(__file__).resolve().parents[1] / "config.yaml").read_text())
TIRES = CFG["reference_tires"]
SHORT = {**CFG["analysis"], "duration_s": 6.0, "fs_hz": 1000.0}

TS_COLS = ["t_s", "road_front_m", "road_rear_m", "body_com_acc_m_s2", "seat_acc_m_s2",
           "seat_acc_weighted_m_s2", "x_wf_m", "x_wr_m", "tire_force_front_n", "tire_force_rear_n"]


@pytest.fixture(scope="module")
def unloaded():
    return run_load_case(CFG["vehicle"], "unloaded", TIRES["front"], TIRES["rear"], CFG["road"], SHORT)


def test_contract_columns_and_json(unloaded):
    assert list(unloaded["timeseries"].columns) == TS_COLS
    assert list(unloaded["spectrum"].columns) == ["f_hz", "com_amplitude_m_s2", "seat_amplitude_m_s2"]
    assert list(unloaded["third_octave"].columns) == ["f_centre_hz", "seat_rms_m_s2", "seat_weighted_rms_m_s2"]
    assert len(unloaded["timeseries"]) == 6000
    m = unloaded["metrics"]
    for key in ("com_peak_hz", "com_band_peak_m_s2", "seat_comfort_band_rms_m_s2", "a_w_m_s2", "mtvv_m_s2",
                "vdv_m_s175", "crest_factor", "comfort_reaction", "a8_m_s2", "hours_to_action_value",
                "hours_to_limit_value", "natural_frequencies_hz"):
        assert key in m
    assert m["choices"]["solver"] == "steady_state" and m["choices"]["duration_s"] == 6.0
    jsonio.dumps(m)  # raises if anything is not JSON-able


def test_unloaded_peak_in_paper_band(unloaded):
    # Paper section 3: the highest CoM acceleration occurs in 4-5 Hz.
    assert 4.0 <= unloaded["metrics"]["com_peak_hz"] <= 5.0


def test_static_tire_loads_balance_weight(unloaded):
    ts = unloaded["timeseries"]
    p = halfcar.params_from_config(CFG["vehicle"], "unloaded", TIRES["front"], TIRES["rear"])
    total = p.body_mass_kg + p.front_wheel_mass_kg + p.rear_wheel_mass_kg
    # mean dynamic force over whole periods is the road mean times tire stiffness: small vs weight
    mean_total = ts["tire_force_front_n"].mean() + ts["tire_force_rear_n"].mean()
    assert mean_total == pytest.approx(total * halfcar.G, rel=0.02)


def test_weighted_column_is_wk_of_seat(unloaded):
    ts = unloaded["timeseries"]
    expect = iso2631.apply_weighting(ts["seat_acc_m_s2"].to_numpy(), 1000.0, "Wk")
    assert np.allclose(ts["seat_acc_weighted_m_s2"], expect)


def test_a_w_of_record_matches_steady_state_parseval(unloaded):
    # Time-domain a_w over 6 s vs exact periodic a_w from the harmonic lines: equal up to edge effects.
    m = unloaded["metrics"]
    assert m["a_w_m_s2"] == pytest.approx(m["a_w_steady_state_m_s2"], rel=0.03)


def test_from_rest_solver_runs_and_starts_at_rest():
    r = run_load_case(CFG["vehicle"], "loaded", TIRES["front"], TIRES["rear"], CFG["road"],
                           {**SHORT, "solver": "from_rest"})
    ts = r["timeseries"]
    assert ts["road_rear_m"].iloc[:1000].abs().max() == 0.0  # rear starts at its 1.472 s delay
    assert abs(ts["x_wf_m"].iloc[0]) < 1e-12


@pytest.mark.parametrize("section,key,value,match", [
    ("analysis", "fs_hz", 0.0, "analysis.fs_hz"),
    ("analysis", "duration_s", -1.0, "analysis.duration_s"),
    ("analysis", "solver", "rk4", "analysis.solver"),
    ("road", "speed_m_per_s", 0.0, "road.speed_m_per_s"),
])
def test_bad_config_values(section, key, value, match):
    args = {"analysis": dict(SHORT), "road": dict(CFG["road"])}
    args[section][key] = value
    with pytest.raises(ValueError, match=match):
        run_load_case(CFG["vehicle"], "unloaded", TIRES["front"], TIRES["rear"], args["road"], args["analysis"])


def test_unknown_load_case():
    with pytest.raises(ValueError, match="load_case"):
        run_load_case(CFG["vehicle"], "overloaded", TIRES["front"], TIRES["rear"], CFG["road"], SHORT)


def test_rolling_road_is_continuous_with_bounded_slope():
    """A rigid wheel's centre path has no step: its rate stays below v x the slope at first contact,
    a / (R - h); the truncated rectangle's rate is far larger (it grows with the harmonics)."""
    rate = {}
    for model in ("pulse", "rolling"):
        r = run_load_case(CFG["vehicle"], "unloaded", TIRES["front"], TIRES["rear"],
                               {**CFG["road"], "model": model}, SHORT)
        z = r["timeseries"]["road_front_m"].to_numpy()
        rate[model] = np.abs(np.diff(z)).max() * SHORT["fs_hz"]
        assert r["metrics"]["choices"]["road_model"] == model
    h, R, v = CFG["road"]["bar_height_m"], TIRES["front"]["diameter_m"] / 2, CFG["road"]["speed_m_per_s"]
    a = np.sqrt(2 * R * h - h * h)
    assert rate["rolling"] < 1.1 * v * a / (R - h)
    assert rate["pulse"] > 10 * v * a / (R - h)


def test_rigid_mount_option_uses_the_two_dof_limit():
    """Rigid mounts: each wheel moves with the body point above it, x_wf'' = x_b'' - l_f theta''."""
    r = run_load_case(CFG["vehicle"], "unloaded", TIRES["front"], TIRES["rear"],
                           {**CFG["road"], "harmonics": 20}, {**SHORT, "rigid_mount": True})
    m = r["metrics"]
    assert m["choices"]["rigid_mount"] is True
    assert len(m["natural_frequencies_hz"]) == 2  # pitch and bounce only
    p = halfcar.params_from_config(CFG["vehicle"], "unloaded", TIRES["front"], TIRES["rear"])
    ts = r["timeseries"]
    com, seat = ts["body_com_acc_m_s2"].to_numpy(), ts["seat_acc_m_s2"].to_numpy()
    theta_dd = (seat - com) / p.seat_offset_m
    fs = SHORT["fs_hz"]
    for col, lever in (("x_wf_m", -p.l_f), ("x_wr_m", p.l_r)):
        x = ts[col].to_numpy()
        xdd = (x[2:] - 2 * x[1:-1] + x[:-2]) * fs**2  # 20 harmonics (23 Hz) at 1 kHz: error ~0.2 %
        expect = (com + lever * theta_dd)[1:-1]
        assert np.abs(xdd - expect).max() < 0.01 * np.abs(expect).max()
    assert 4.0 <= m["com_peak_hz"] <= 5.0
