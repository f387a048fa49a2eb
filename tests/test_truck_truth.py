"""The truth of benchmarks/truck_truth.py against independent computations, in a tiny case.

One supplier's true tires (duraroll: linear, a wheel leaves the floor), one load case, one speed, a
three-bar track. With the demo's true truck and seat, the truth's seat-pad a_w is checked against the same
ride by another integrator (solve_ivp with contact events, :func:`forkride.truck.testtrack.simulate_test_ride`,
whose seat-coupled matrices are built on their own) weighted by ISO 2631-1 Wk
(:func:`forkride.evaluate.iso2631.apply_weighting`) over the ranking's window. With the seat set to none
and the configured truck, it must give the rigid-point score that the robust module's Monte Carlo gives
its nominal tires (no draws).
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import yaml

from forkride.compare import robust
from forkride.evaluate import iso2631
from forkride.ride import halfcar, track
from forkride.tirelaw import linear
from forkride.truck import testtrack

ROOT = Path(__file__).resolve().parents[1]


def _load(name, path):
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_truth_against_solve_ivp_and_the_rigid_point_score():
    tt = _load("truck_truth", ROOT / "benchmarks" / "truck_truth.py")
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text(encoding="utf-8"))
    demo = tt.demo_module()
    case, v = "unloaded", 1.0
    vehicle, seat, seat_mass = tt.true_truck(cfg, demo)
    vehicle = {**vehicle, "load_cases": {case: vehicle["load_cases"][case]}}
    ranking = {**cfg["ranking"], "speeds_m_per_s": [v], "track": {**cfg["ranking"]["track"], "bars": 3}}
    tires = tt.true_tires(cfg, demo)["duraroll"]
    ref = cfg["reference_tires"]
    assert tires["front"]["k_n_per_m"] == ref["front"]["k_n_per_m"] * 1.35  # DEMO's duraroll factors
    got = tt.truth_score(tires["front"], tires["rear"], vehicle=vehicle, ranking=ranking, seat=seat,
                         seat_mass_kg=seat_mass)
    assert got["evaluation_point"] == "seat_pad"

    # the same ride by solve_ivp, started so that its time is the ranking model's (front wheel at x = v t)
    spec = track.from_config(ranking["track"])
    fs = float(ranking["fs_hz"])
    p = halfcar.params_from_config(vehicle, case, tires["front"], tires["rear"])
    assert (p.k_bf, p.c_br, p.seat_behind_front_axle_m) == (2.0e7, 5.0e3, 0.95)  # the stated truck
    radii = (tires["front"]["diameter_m"] / 2, tires["rear"]["diameter_m"] / 2)
    edges = track.bar_edges(spec)
    touch = math.sqrt(2 * radii[0] * spec.height_m - spec.height_m**2)
    ride = testtrack.simulate_test_ride(
        p, tuple(linear(tires[q]["k_n_per_m"], tires[q]["c_n_s_per_m"]) for q in ("front", "rear")), spec, v,
        radii, seat=testtrack.SeatTruth(seat.natural_frequency_hz, seat.damping_ratio, seat_mass), fs_hz=fs,
        pre_roll_s=(edges[0] - touch) / v, run_out_s=spec.run_out_s + 1.0, rtol=1e-8, atol=1e-11)
    assert ride["lift_off"]  # the contact's push-only side is exercised
    nt = int(np.ceil(track.duration_s(spec, v, p.wheelbase_m, radii) * fs)) + 1
    aw = iso2631.apply_weighting(ride["seat_pad"][:nt], fs, "Wk")
    reach = max(track.lift_half_length_m(spec, r) for r in radii)
    lo = int(math.floor((edges[0] - reach) / v * fs))
    hi = int(math.ceil(((edges[-1] + spec.width_m / 2 + reach + p.wheelbase_m) / v + spec.run_out_s) * fs)) + 1
    expected = float(np.sqrt(np.mean(aw[lo:min(hi, nt)] ** 2)))
    assert got["score_m_s2"] == got["a_w_seat_m_s2"][case][0]
    assert abs(got["score_m_s2"] / expected - 1) < 1e-3, (got["score_m_s2"], expected)
    # the seat matters here: the body's seat point is not the pad
    base = float(np.sqrt(np.mean(iso2631.apply_weighting(ride["seat_base"][:nt], fs, "Wk")[lo:min(hi, nt)] ** 2)))
    assert abs(base / expected - 1) > 0.2

    # seat none, configured truck: the robust module's rigid-point score of the nominal tires, no draws
    conf = {**cfg["vehicle"], "load_cases": {case: cfg["vehicle"]["load_cases"][case]}}
    rigid = tt.truth_score(tires["front"], tires["rear"], vehicle=conf, ranking=ranking)
    zero = {pos: {"sigma_k_rel": 0.0, "sigma_c_rel": 0.0} for pos in ("front", "rear")}
    mc = robust.evaluate_supplier("duraroll", tires["front"], tires["rear"], zero, vehicle=conf,
                                  ranking={**ranking, "draws": 1})
    assert rigid["evaluation_point"] == mc["evaluation_point"] == "seat_base"
    assert math.isclose(rigid["score_m_s2"], mc["cases"][case]["nominal"]["a_w_seat_m_s2"][0], rel_tol=1e-12)
    assert math.isclose(rigid["score_m_s2"], mc["score"]["median_m_s2"], rel_tol=1e-12)
