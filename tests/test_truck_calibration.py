"""The truck's calibration on its measured rides: its parts against independent results, its refusals, the
command line's one ride (the workflow's truck stage end to end: tests/test_workflow.py)."""

import importlib.util
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

import workflow_utils
from forkride.study import Study
from forkride.truck import calibrate, folder as truck_folder

REPO = Path(__file__).resolve().parents[1]
STUDY = Study.from_config(yaml.safe_load((REPO / "config.yaml").read_text(encoding="utf-8")))


def _demo_truth():
    """The demo truck's stated constants (scripts/make_demo_data.py), loaded as a module."""
    spec = importlib.util.spec_from_file_location("make_demo_data", REPO / "scripts" / "make_demo_data.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _folder(rides, tires="cushionline"):
    return truck_folder.TruckFolder(folder="truck", truck="test truck", test_date=None, tires=tires,
                                    seat_behind_front_axle_m=0.95, seat=None, rides=tuple(rides), problems=())


def _fits():
    tire = {"k_n_per_m": 1.85e6, "c_n_s_per_m": 2370.0, "mass_kg": 58.1, "diameter_m": 0.64}
    rear = {"k_n_per_m": 1.49e6, "c_n_s_per_m": 1660.0, "mass_kg": 30.0, "diameter_m": 0.51}
    return {"front": {"tire": tire}, "rear": {"tire": rear}}


def test_a_calibration_on_unknown_tires_is_refused_and_keeps_the_configured_truck():
    out = calibrate.calibrate(_folder([]), _fits(), vehicle=STUDY.vehicle, ranking=STUDY.ranking,
                              tires_problem="truck/truck.yaml: tires: 'acme' names no supplier folder of raw_data")
    assert out["status"] == "refused" and "acme" in out["reason"]
    conf = STUDY.vehicle.mount
    assert out["parameters"]["mount_k_front_n_per_m"]["value"] == conf.k_front_n_per_m
    assert out["parameters"]["mount_k_front_n_per_m"]["identified"] is False
    assert out["evaluation_point"] == "seat_base"  # no seat configured, none measured


def test_rides_outside_the_ranking_speeds_or_off_the_bars_are_left_out_with_their_reason():
    data = truck_folder.read_truck_folder(REPO / "truck", load_cases=STUDY.vehicle.case_ids)
    ride = data.rides[0]
    fast = truck_folder.MeasuredRide(**{**ride.__dict__, "file": "fast.csv", "speed_m_per_s": 2.5})
    n_pre = int(0.5 * ride.fs_hz)  # the record stops before the front wheel meets the first bar
    short = truck_folder.MeasuredRide(**{**ride.__dict__, "file": "short.csv", "seat_base": ride.seat_base[:n_pre],
                                         "seat_pad": ride.seat_pad[:n_pre]})
    out = calibrate.calibrate(_folder([fast, short]), _fits(), vehicle=STUDY.vehicle, ranking=STUDY.ranking)
    assert out["status"] == "refused"
    text = " ".join(out["problems"])
    assert "fast.csv: speed_m_per_s: 2.5 m/s lies outside the ranking's speeds" in text
    assert "short.csv: seat_base:" in text
    assert "at least two" in out["reason"]


def test_forkride_ride_gives_one_rides_speed_and_seat_as_stated_by_the_demo_truth():
    demo = _demo_truth()
    name, _, v_nominal, rel, *_ = demo.TRUCK_RIDES[1]
    res = subprocess.run([sys.executable, "-m", "forkride.cli", "ride", "truck", name, "--json"], cwd=REPO,
                         capture_output=True, text=True)
    assert res.returncode in (0, 3), res.stderr
    out = json.loads(res.stdout)
    assert out["speed_estimated_m_per_s"] == pytest.approx(v_nominal * rel, rel=1e-3)
    assert out["seat"]["natural_frequency_hz"] == pytest.approx(demo.TRUCK_SEAT.natural_frequency_hz, rel=0.05)
    assert out["seat"]["damping_ratio"] == pytest.approx(demo.TRUCK_SEAT.damping_ratio, rel=0.15)
    assert 0.2 < out["seat_pad_aw_m_s2"] / out["seat_base_aw_m_s2"] < 0.6  # a suspension seat isolates


def test_forkride_ride_names_a_file_that_is_not_a_ride():
    res = subprocess.run([sys.executable, "-m", "forkride.cli", "ride", "truck", "nope.csv"], cwd=REPO,
                         capture_output=True, text=True)
    assert res.returncode == 2
    assert "nope.csv: file: not a ride of truck.yaml" in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1


@pytest.mark.slow
def test_the_demo_truck_is_recovered_from_its_rides():
    """The demo truck folder was ridden by the test-track truth (solve_ivp, the seat coupled, a smooth floor, the
    sensor chain) on cushionline's true tires; calibrated on cushionline's identified tires (fitted here from
    its drops) it gives back the stated seat and mount stiffnesses, and meets every ride."""
    import tempfile

    from forkride.pipeline.stages import calibrate_truck

    demo = _demo_truth()
    with tempfile.TemporaryDirectory() as tmp:
        records = workflow_utils.fit_records(Path(tmp), [demo.TRUCK_TIRES]) / demo.TRUCK_TIRES
        fits = {pos: json.loads((records / f"{pos}.json").read_text(encoding="utf-8")) for pos in ("front", "rear")}
        cal = calibrate_truck(REPO / "truck", [str(records / "front.json"), str(records / "rear.json")],
                              vehicle=STUDY.vehicle, ranking=STUDY.ranking, max_file_bytes=STUDY.max_file_bytes)
    assert cal["status"] == "calibrated", cal["reason"]
    par = cal["parameters"]
    assert par["seat_natural_frequency_hz"]["value"] == pytest.approx(demo.TRUCK_SEAT.natural_frequency_hz, rel=0.05)
    assert par["seat_damping_ratio"]["value"] == pytest.approx(demo.TRUCK_SEAT.damping_ratio, rel=0.15)
    truth = {"mount_k_front_n_per_m": demo.TRUCK_MOUNT["k_front_n_per_m"],
             "mount_k_rear_n_per_m": demo.TRUCK_MOUNT["k_rear_n_per_m"],
             "mount_c_front_n_s_per_m": demo.TRUCK_MOUNT["c_front_n_s_per_m"],
             "mount_c_rear_n_s_per_m": demo.TRUCK_MOUNT["c_rear_n_s_per_m"],
             "seat_suspended_mass_kg": demo.TRUCK_SEAT.mass_kg,
             "seat_natural_frequency_hz": demo.TRUCK_SEAT.natural_frequency_hz,
             "seat_damping_ratio": demo.TRUCK_SEAT.damping_ratio}
    for name, true in truth.items():
        if par[name]["identified"]:
            # the stated uncertainty covers the truth (a standard uncertainty: within 3 of them)
            assert abs(par[name]["value"] - true) < 3.0 * par[name]["std"], (name, par[name], true)
        else:
            # kept at its configured value; the range the ranking draws it over holds the truth
            assert par[name]["value"] == par[name]["configured"], (name, par[name])
            assert par[name]["range"][0] <= true <= par[name]["range"][1], (name, par[name], true)
    # the seat and the mount stiffnesses are identified
    assert all(par[n]["identified"] for n in ("seat_natural_frequency_hz", "seat_damping_ratio",
                                              "mount_k_front_n_per_m", "mount_k_rear_n_per_m"))
    assert par["mount_k_front_n_per_m"]["value"] == pytest.approx(truth["mount_k_front_n_per_m"], rel=0.05)
    assert par["mount_k_rear_n_per_m"]["value"] == pytest.approx(truth["mount_k_rear_n_per_m"], rel=0.05)
    # every ride is met within 5 %, or as well as the true truck and seat meet it (a wheel that bounces is
    # chaotic: the floor under it moved the measured ride where no model without that floor follows)
    rides = {r["file"]: r for r in cal["rides"]}
    true_miss = _true_truck_misses(demo, fits, rides)
    for f, r in rides.items():
        for kind, limit in (("seat_base", 0.05), ("seat_pad", 0.05)):
            miss = abs(r[f"model_{kind}_aw_m_s2"] / r[f"measured_{kind}_aw_m_s2"] - 1)
            assert miss < max(limit, true_miss[f][kind] + 0.01), (f, kind, miss, true_miss[f])
        miss = abs(r["predicted_seat_pad_aw_m_s2"] / r["measured_seat_pad_aw_m_s2"] - 1)
        assert miss < max(0.10, true_miss[f]["seat_pad"] + 0.02), (f, "leave-one-out", miss, true_miss[f])
    assert sum(max(v.values()) > 0.05 for v in true_miss.values()) <= 1   # the exemption is an exception


def _true_truck_misses(demo, fits, rides) -> dict:
    """How far the ranking model with the true truck and seat (the demo's stated values) misses each ride's
    measured a_w, relative, at the calibration's estimated speeds."""
    from forkride.ride import seat as seat_mod, track
    from forkride.truck import folder, rides as truck_rides

    data = folder.read_truck_folder(REPO / "truck", load_cases=STUDY.vehicle.case_ids)
    front, rear = fits["front"]["tire"], fits["rear"]["tire"]
    model = truck_rides.RideModel(vehicle=STUDY.vehicle, front=front, rear=rear,
                                spec=track.from_config(STUDY.ranking.track), fs=float(STUDY.ranking.fs_hz),
                                radii=(front["diameter_m"] / 2, rear["diameter_m"] / 2),
                                seat_behind_front_axle_m=demo.TRUCK_SEAT_BEHIND_FRONT_AXLE_M,
                                seat=seat_mod.SeatModel(demo.TRUCK_SEAT.natural_frequency_hz,
                                                        demo.TRUCK_SEAT.damping_ratio),
                                seat_mass_kg=demo.TRUCK_SEAT.mass_kg)
    prepared = [truck_rides.prepare_ride(m, model.fs) for m in data.rides if m.file in rides]
    truck_rides.locate(prepared, {m.file: m for m in data.rides}, model)
    true = {"k_bf": demo.TRUCK_MOUNT["k_front_n_per_m"], "k_br": demo.TRUCK_MOUNT["k_rear_n_per_m"],
            "c_bf": demo.TRUCK_MOUNT["c_front_n_s_per_m"], "c_br": demo.TRUCK_MOUNT["c_rear_n_s_per_m"]}
    out = {}
    for r, m in zip(prepared, truck_rides.ride_metrics(prepared, model, true)):
        out[r.file] = {k: abs(m[f"model_{k}_aw_m_s2"] / m[f"measured_{k}_aw_m_s2"] - 1) for k in ("seat_base", "seat_pad")}
    return out
