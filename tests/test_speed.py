"""The ride's speed and first touch from the seat base (forkride.truck.speed) against the rides' truths:
the demo truck's rides (true speeds and pre-rolls stated in scripts/make_demo_data.py), a short ride of
another truck (rigid mounts, no seat) simulated by forkride.truck.testtrack, the events' geometry against
the simulator's touch times, and records that show no bar train."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest
import yaml

from forkride.ride import halfcar, track
from forkride.tirelaw import linear
from forkride.truck import speed as sp
from forkride.truck import testtrack as tt
from forkride.truck.folder import read_truck_folder

REPO = Path(__file__).resolve().parents[1]
CFG = yaml.safe_load((REPO / "config.yaml").read_text())
TIRES = CFG["reference_tires"]
RADII = (TIRES["front"]["diameter_m"] / 2, TIRES["rear"]["diameter_m"] / 2)
L = CFG["vehicle"]["wheelbase_m"]
SPEC = track.from_config(CFG["ranking"]["track"])


def _demo_truths():
    mod_spec = importlib.util.spec_from_file_location("make_demo_data_truths", REPO / "scripts" / "make_demo_data.py")
    mod = importlib.util.module_from_spec(mod_spec)
    mod_spec.loader.exec_module(mod)
    return {r[0]: (r[2] * r[3], r[4]) for r in mod.TRUCK_RIDES}  # file -> (true speed, pre-roll)


@pytest.fixture(scope="module")
def demo():
    return read_truck_folder(REPO / "truck", load_cases=list(CFG["vehicle"]["load_cases"])), _demo_truths()


def _estimate(x, fs, nominal):
    return sp.estimate_speed(x, fs, spec=SPEC, wheelbase_m=L, radii=RADII, speed_nominal_m_per_s=nominal)


def test_demo_rides_speed_within_0p1_percent_and_first_touch_within_5_ms(demo):
    """Every demo ride, the loaded ones whose wheels lift off included (the simulator's pre_roll_s is the
    time the front tire touches the bar's corner, when a rigid wheel's centre starts to rise)."""
    folder, truths = demo
    assert len(folder.rides) == len(truths) == 6
    for ride in folder.rides:
        v, pre = truths[ride.file]
        out = _estimate(ride.seat_base, ride.fs_hz, ride.speed_m_per_s)
        assert abs(out["speed_m_per_s"] / v - 1) < 1e-3, (ride.file, out["speed_m_per_s"], v)
        assert abs(out["first_touch_s"] - pre) < 5e-3, (ride.file, out["first_touch_s"], pre)
        assert sp.MIN_QUALITY < out["quality"] <= 1.0
        dist, kind, _ = sp.event_distances_m(SPEC, L, RADII)
        np.testing.assert_allclose(out["hits_s"], out["first_touch_s"] + dist / out["speed_m_per_s"])


@pytest.fixture(scope="module")
def rigid_ride():
    """A short ride of a truck on rigid mounts without a seat, at 1.02 x 0.92 m/s after 1.3 s."""
    vehicle = {**CFG["vehicle"], "mount": {"k_front_n_per_m": 1e8, "c_front_n_s_per_m": 1e4,
                                           "k_rear_n_per_m": 1e8, "c_rear_n_s_per_m": 1e4},
               "seat_behind_front_axle_m": 0.95}
    p = halfcar.params_from_config(vehicle, "loaded", TIRES["front"], TIRES["rear"])
    v, pre = 0.92 * 1.02, 1.3
    truth = tt.simulate_test_ride(p, (linear(p.k_wf, p.c_wf), linear(p.k_wr, p.c_wr)), SPEC, v, RADII, seat=None,
                                  fs_hz=400.0, pre_roll_s=pre, run_out_s=0.5, rtol=1e-7, atol=1e-10)
    rng = np.random.default_rng(7)
    x = tt.sensor_chain(truth["seat_base"], 400.0, rng, engine_hz=29.5, engine_amp_m_s2=0.4)
    return x, v, pre, truth


def test_event_geometry_is_the_simulators_touch_times(rigid_ride):
    """The front and rear touches of the module's geometry are the simulator's bar_touch_s."""
    _, v, pre, truth = rigid_ride
    dist, kind, bar = sp.event_distances_m(SPEC, L, RADII)
    np.testing.assert_allclose(pre + dist[kind == 0] / v, truth["bar_touch_s"][0], atol=1e-9)
    np.testing.assert_allclose(pre + dist[kind == 2] / v, truth["bar_touch_s"][1], atol=1e-9)


def test_another_truck_speed_and_first_touch(rigid_ride):
    x, v, pre, _ = rigid_ride
    out = _estimate(x, 400.0, 0.92)
    assert abs(out["speed_m_per_s"] / v - 1) < 2e-3
    assert abs(out["first_touch_s"] - pre) < 0.01
    assert abs(out["engine_hz"] - 29.5) < 0.05


def test_a_record_without_the_bars_is_refused(demo, rigid_ride):
    folder, _ = demo
    ride = folder.rides[0]
    with pytest.raises(ValueError, match="cannot cover the bars"):
        _estimate(ride.seat_base[: int(4 * ride.fs_hz)], ride.fs_hz, ride.speed_m_per_s)
    rng = np.random.default_rng(3)
    t = np.arange(int(12 * 500)) / 500.0
    quiet = 0.02 * rng.standard_normal(t.size) + 0.3 * np.sin(2 * np.pi * 27 * t)
    with pytest.raises(ValueError, match="no clear bar train"):
        _estimate(quiet, 500.0, 0.8)


def test_bad_arguments_raise_one_line():
    with pytest.raises(ValueError, match="'fs_hz'"):
        _estimate(np.zeros(1000), -1.0, 0.8)
    with pytest.raises(ValueError, match="'seat_base'"):
        _estimate(np.full(1000, np.nan), 500.0, 0.8)


def test_a_bouncing_ride_keeps_its_true_train_over_one_a_few_percent_off():
    """A loaded ride at 0.776 m/s of a truck on stiffer mounts, its wheels off the floor a fifth of the time:
    its true train holds the most events but few clear corners, while a train 2 % fast holds the first
    bars' clear ones only (and scored the higher quality). The train that holds the most events is kept."""
    import importlib.util

    mod_spec = importlib.util.spec_from_file_location("make_demo_data_bounce", REPO / "scripts" / "make_demo_data.py")
    demo = importlib.util.module_from_spec(mod_spec)
    mod_spec.loader.exec_module(demo)
    vehicle = {**CFG["vehicle"], "seat_behind_front_axle_m": 0.85,
               "mount": {"k_front_n_per_m": 3.5e7, "k_rear_n_per_m": 8.0e6, "c_front_n_s_per_m": 1.2e4,
                         "c_rear_n_s_per_m": 9.0e3}}
    tires = {}
    for pos, (kf, cf) in demo.DEMO[demo.TRUCK_TIRES][2].items():
        tires[pos] = {**TIRES[pos], "k_n_per_m": TIRES[pos]["k_n_per_m"] * kf, "c_n_s_per_m": TIRES[pos]["c_n_s_per_m"] * cf}
    laws = tuple(linear(tires[p]["k_n_per_m"], tires[p]["c_n_s_per_m"]) for p in ("front", "rear"))
    radii = (tires["front"]["diameter_m"] / 2, tires["rear"]["diameter_m"] / 2)
    p = halfcar.params_from_config(vehicle, "loaded", TIRES["front"], TIRES["rear"])
    seed, v, pre, fs = 20261213, 0.8 * 0.97, 2.8, 500.0
    floor = tt.smooth_floor(*demo.TRUCK_FLOOR_SPAN_M, demo.TRUCK_FLOOR_GD_N0_M3, np.random.default_rng(seed))
    seat = tt.SeatTruth(natural_frequency_hz=1.6, damping_ratio=0.40, mass_kg=90.0)
    truth = tt.simulate_test_ride(p, laws, SPEC, v, radii, seat=seat, fs_hz=fs, pre_roll_s=pre,
                                  run_out_s=demo.TRUCK_RUN_OUT_S, floor=floor, rtol=1e-8, atol=1e-11)
    sensor = dict(demo.TRUCK_SENSOR)
    harm = np.asarray(sensor.pop("engine_harmonics"))
    rng = np.random.default_rng([seed, 3])
    x = tt.sensor_chain(truth["seat_base"], fs, rng, engine_harmonics=harm,
                        engine_phase_rad=rng.uniform(0.0, 2 * np.pi, harm.size), **sensor)
    out = sp.estimate_speed(x, fs, spec=SPEC, wheelbase_m=L, radii=radii, speed_nominal_m_per_s=0.8)
    assert abs(out["speed_m_per_s"] / v - 1) < 1e-3, out["speed_m_per_s"]
    assert abs(out["first_touch_s"] - pre) < 5e-3
