"""Whether a ride's record shows the configured track's bar train and no other (forkride.truck.trackcheck),
against the tracks the rides were driven over: the demo truck's rides (config.yaml's track, 8 bars at
0.7995 m, scripts/make_demo_data.py), the same truck ridden by make_demo_data's generator over tracks of
another pitch, and the demo rides checked against the 3-bar track of the workflow tests' copies."""

import copy
import dataclasses
import importlib.util
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from forkride.ride import track
from forkride.study import Study
from forkride.truck import calibrate, rides, speed, trackcheck
from forkride.truck.folder import TruckFolder, read_truck_folder
from workflow_utils import TEST_RANKING

REPO = Path(__file__).resolve().parents[1]

CFG = yaml.safe_load((REPO / "config.yaml").read_text(encoding="utf-8"))
TIRES = CFG["reference_tires"]
RADII = (TIRES["front"]["diameter_m"] / 2, TIRES["rear"]["diameter_m"] / 2)
L = CFG["vehicle"]["wheelbase_m"]
SPEC = track.from_config(CFG["ranking"]["track"])
FINDING = re.compile(r"^the record shows (\d+) bar hits at (\d\.\d\d) m pitch where ranking\.track has (\d+)"
                     r"(?: at (\d\.\d\d) m pitch)?: the ride was driven over another track$")


def _demo_module():
    spec = importlib.util.spec_from_file_location("make_demo_data_trackcheck", REPO / "scripts" / "make_demo_data.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _check(x, fs, nominal, spec):
    """The estimator's train for ``spec``, then the record's train against it."""
    geometry = dict(spec=spec, wheelbase_m=L, radii=RADII, speed_nominal_m_per_s=nominal)
    est = speed.estimate_speed(x, fs, **geometry)
    return trackcheck.record_train(x, fs, est, **geometry)


@pytest.fixture(scope="module")
def demo():
    return read_truck_folder(REPO / "truck", load_cases=list(CFG["vehicle"]["load_cases"]))


def _ridden_over(pitch_m, names):
    """The demo truck's rides ``names`` (make_demo_data's truth, floor and sensor chain) over 8 bars at
    ``pitch_m``, with a short run-out and looser solver tolerances than the demo's."""
    mod = _demo_module()
    cfg = copy.deepcopy(CFG)
    cfg["ranking"]["track"]["spacing_m"] = float(pitch_m)
    return mod.truck_truth(cfg, 20261213, rides=[r for r in mod.TRUCK_RIDES if r[0] in names], run_out_s=2.5,
                           tolerances=(1e-8, 1e-11))


@pytest.fixture(scope="module")
def pitch_090():
    """An unloaded ride and a loaded one whose front wheel leaves the floor, over 8 bars at 0.90 m."""
    return _ridden_over(0.90, ("unloaded_095.csv", "loaded_080.uff"))


def test_demo_rides_show_the_configured_track_and_no_other(demo):
    """Every demo ride, the loaded ones whose wheels bounce included, shows its track's 8 bars and no other."""
    assert len(demo.rides) == 6
    for ride in demo.rides:
        rec = _check(ride.seat_base, ride.fs_hz, ride.speed_m_per_s, SPEC)
        assert rec["finding"] == "", (ride.file, rec["finding"])
        assert rec["other_bars"] == 0
        assert rec["bars"] == SPEC.bars == 8, (ride.file, rec["held"])


def test_demo_rides_against_a_3_bar_track_are_refused_and_the_configured_truck_is_used(demo):
    """The workflow tests' 3-bar track: every demo ride (over 8 bars) is left out with its line, and with no
    ride left the calibration is refused."""
    cfg = copy.deepcopy(CFG)
    cfg["ranking"]["track"] = dict(TEST_RANKING["track"])
    study = Study.from_config(cfg)
    assert study.ranking.track.bars == 3
    fits = {"front": {"tire": {"k_n_per_m": 1.85e6, "c_n_s_per_m": 2370.0, "mass_kg": 58.1, "diameter_m": 0.64}},
            "rear": {"tire": {"k_n_per_m": 1.49e6, "c_n_s_per_m": 1660.0, "mass_kg": 30.0, "diameter_m": 0.51}}}
    folder = TruckFolder(folder="truck", truck="demo", test_date=None, tires="cushionline",
                         seat_behind_front_axle_m=0.95, seat=None, rides=demo.rides, problems=())
    out = calibrate.calibrate(folder, fits, vehicle=study.vehicle, ranking=study.ranking)
    assert out["status"] == "refused" and "at least two" in out["reason"]
    assert out["parameters"]["mount_k_front_n_per_m"]["identified"] is False
    lines = {line.split(": ", 1)[0]: line for line in out["problems"]}
    assert set(lines) == {r.file for r in demo.rides}
    for ride in demo.rides:
        head, field, finding = lines[ride.file].split(": ", 2)
        assert field == "seat_base"
        m = FINDING.match(finding)
        assert m, finding
        bars, pitch, configured, _ = m.groups()
        assert configured == "3" and pitch == "0.80"      # the demo track's pitch, 0.7995 m
        assert 3 < int(bars) <= 8
        if ride.load_case == "unloaded":  # (a loaded ride's bouncing wheels may hide a late bar's events)
            assert int(bars) == 8, finding


def test_a_ride_over_another_pitch_is_refused(pitch_090):
    """Rides over 0.90 m pitch against the configured 0.7995 m: refused, the record's pitch found; against
    their own track: accepted."""
    own = dataclasses.replace(SPEC, spacing_m=0.90)
    for ride in pitch_090:
        rec = _check(ride["seat_base"], ride["fs_hz"], ride["speed_m_per_s"], SPEC)
        m = FINDING.match(rec["finding"])
        assert m, (ride["file"], rec["finding"])
        assert m.groups() == ("8", "0.90", "8", "0.80"), rec["finding"]
        assert rec["pitch_m"] == pytest.approx(0.90, rel=0.01)
        assert _check(ride["seat_base"], ride["fs_hz"], ride["speed_m_per_s"], own)["finding"] == ""


def test_demo_rides_against_another_pitch_are_refused(demo):
    """The demo's 0.7995 m rides against a track of 0.90 m pitch: the matcher alone accepts them."""
    other = dataclasses.replace(SPEC, spacing_m=0.90)
    for ride in demo.rides:
        if ride.file not in ("unloaded_080.csv", "loaded_080.uff"):
            continue
        rec = _check(ride.seat_base, ride.fs_hz, ride.speed_m_per_s, other)
        m = FINDING.match(rec["finding"])
        assert m, (ride.file, rec["finding"])
        assert m.groups() == ("8", "0.80", "8", "0.90"), rec["finding"]


def test_a_wheelbase_of_two_pitches_shows_no_extra_bars():
    """Over bars at half the wheelbase, the rear wheel's events of bar i fall on the front wheel's of bar
    i + 2: the two bars after the last are no bars of their own. Against 3 of those bars, 8 are seen."""
    (ride,) = _ridden_over(L / 2, ("unloaded_095.csv",))
    own = dataclasses.replace(SPEC, spacing_m=L / 2)
    rec = _check(ride["seat_base"], ride["fs_hz"], ride["speed_m_per_s"], own)
    assert rec["finding"] == "" and rec["bars"] == 8
    rec = _check(ride["seat_base"], ride["fs_hz"], ride["speed_m_per_s"], dataclasses.replace(own, bars=3))
    assert FINDING.match(rec["finding"]).groups()[:3] == ("8", f"{L / 2:.2f}", "3"), rec["finding"]


def test_a_record_of_noise_and_the_engine_shows_no_other_track(demo):
    """A record without bars (the sensor noise and the engine's tone, nothing else) against a train the
    estimator fitted to a demo ride: no other track."""
    ride = demo.rides[0]
    est = speed.estimate_speed(ride.seat_base, ride.fs_hz, spec=SPEC, wheelbase_m=L, radii=RADII,
                               speed_nominal_m_per_s=ride.speed_m_per_s)
    rng = np.random.default_rng(3)
    t = np.arange(ride.seat_base.size) / ride.fs_hz
    quiet = 0.02 * rng.standard_normal(t.size) + 0.3 * np.sin(2 * np.pi * 27 * t)
    rec = trackcheck.record_train(quiet, ride.fs_hz, est, spec=SPEC, wheelbase_m=L, radii=RADII,
                                  speed_nominal_m_per_s=ride.speed_m_per_s)
    assert rec["finding"] == "" and rec["other_bars"] < trackcheck.OTHER_BARS


def test_forkride_ride_flags_a_ride_over_another_track(demo):
    """The command line's one-ride summary runs the same check: a demo ride (8 bars) against a 3-bar track is
    flagged with the line, and against its own track it is not."""
    vehicle = Study.from_config(CFG).vehicle
    ride = next(m for m in demo.rides if m.file == "unloaded_095.csv")
    three = {**CFG["ranking"], "track": {**CFG["ranking"]["track"], "bars": 3}}
    flagged = rides.ride_summary(ride, vehicle=vehicle, ranking=three, radii=RADII)
    lines = [f for f in flagged["flags"] if "another track" in f]
    assert len(lines) == 1 and lines[0].startswith("unloaded_095.csv: seat_base: the record shows 8 bar hits")
    own = rides.ride_summary(ride, vehicle=vehicle, ranking=CFG["ranking"], radii=RADII)
    assert not [f for f in own["flags"] if "another track" in f]
