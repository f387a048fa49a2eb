"""Parametric study: the paper's qualitative findings (section 4), map against direct evaluation."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from forkride.ride import halfcar, modal
from forkride.evaluate import iso2631
from forkride.compare import parametric
from forkride.ride import road
from forkride.ride import solvers

CFG = yaml.safe_load((Path(__file__).resolve().parents[1] / "config.yaml").read_text())
TIRES = CFG["reference_tires"]
SHORT = {**CFG["analysis"], "duration_s": 3.0, "fs_hz": 500.0}
SMALL = {**CFG["parametric"], "map_points": 6}


@pytest.fixture(scope="module")
def study():
    return parametric.parametric_study(CFG["vehicle"], TIRES["front"], TIRES["rear"], CFG["road"], SHORT, SMALL)


def test_sweep_tables(study):
    ks, cs = study["stiffness_sweep"], study["damping_sweep"]
    assert list(ks.columns) == ["t_s", "com_acc_kx0.5_m_s2", "com_acc_kx1_m_s2", "com_acc_kx1.5_m_s2"]
    assert list(cs.columns) == ["t_s", "com_acc_cx0.5_m_s2", "com_acc_cx1_m_s2", "com_acc_cx1.5_m_s2"]
    assert len(ks) == 1500
    s = study["stiffness_summary"]
    np.testing.assert_allclose(s["k_rear_n_per_m"], np.array([0.5, 1, 1.5]) * TIRES["rear"]["k_n_per_m"])
    np.testing.assert_allclose(s["c_front_n_s_per_m"], TIRES["front"]["c_n_s_per_m"])


def test_paper_findings_stiffer_worse_more_damping_better(study):
    # Paper section 4: higher tire stiffness increases vibration significantly; more damping reduces it.
    k = study["stiffness_summary"]["seat_a_w_m_s2"].to_numpy()
    c = study["damping_summary"]["seat_a_w_m_s2"].to_numpy()
    assert k[0] < k[1] < k[2]
    assert c[0] > c[1] > c[2]


def test_harmonic_a_w_is_parseval_of_the_weighted_lines():
    w = 2 * math.pi * np.array([4.0, 10.0])
    A = np.array([1.0, 0.5j])
    W = np.abs(iso2631.weighting_response(w / (2 * math.pi), "Wk"))
    expect = math.sqrt((W[0] ** 2 * 1.0 + W[1] ** 2 * 0.25) / 2)
    assert iso2631.harmonic_a_w(A, w) == pytest.approx(expect, rel=1e-12)


def test_map_point_equals_weighted_time_series():
    """Map value at the reference tires vs Wk applied to a long steady-state seat record."""
    p = halfcar.params_from_config(CFG["vehicle"], "unloaded", TIRES["front"], TIRES["rear"])
    rd = road.eq16(60)
    kc = parametric.kc_map(p, rd, [p.k_wf], [p.c_wf])
    fs = 1000.0
    t = np.arange(int(60 * fs)) / fs
    m = halfcar.four_dof(p)
    ss = solvers.steady_state(m, rd, t)
    seat = modal.outputs(p, ss["x"], ss["xd"], ss["xdd"], ss["r"], ss["rd"])["seat_acc"]
    aw = iso2631.apply_weighting(seat, fs, "Wk")
    mid = (t > 15) & (t < 45)
    assert kc["a_w_m_s2"][0, 0] == pytest.approx(np.sqrt(np.mean(aw[mid] ** 2)), rel=5e-3)


def test_map_equals_models_built_point_by_point(study):
    kc = study["kc_map"]
    p = halfcar.params_from_config(CFG["vehicle"], "unloaded", TIRES["front"], TIRES["rear"])
    rd = road.from_config(CFG["road"], p.wheelbase_m)
    rk = p.k_wr / p.k_wf
    rc = p.c_wr / p.c_wf
    for i, j in [(0, 0), (2, 5), (5, 3)]:
        q = p.with_tires(k_wf=kc["k_n_per_m"][i], k_wr=kc["k_n_per_m"][i] * rk,
                         c_wf=kc["c_n_s_per_m"][j], c_wr=kc["c_n_s_per_m"][j] * rc)
        m = halfcar.four_dof(q)
        Q = solvers.harmonic_solve(m.M, m.C, m.K, m.b, rd.omegas, rd.phasors())
        X = Q.T
        seat = -(rd.omegas**2) * (X[1] + q.seat_offset_m * X[0])
        assert kc["a_w_m_s2"][i, j] == pytest.approx(iso2631.harmonic_a_w(seat, rd.omegas), rel=1e-10)
    assert kc["a_w_m_s2"].shape == (6, 6)
    np.testing.assert_allclose(kc["k_n_per_m"][[0, -1]], CFG["parametric"]["map_k_range_n_per_m"])


def test_rigid_map_runs_and_differs():
    p = halfcar.params_from_config(CFG["vehicle"], "unloaded", TIRES["front"], TIRES["rear"])
    rd = road.eq16(40)
    a = parametric.kc_map(p, rd, [1e6, 2e6], [1e3, 2e3], rigid=True)["a_w_m_s2"]
    b = parametric.kc_map(p, rd, [1e6, 2e6], [1e3, 2e3])["a_w_m_s2"]
    assert a.shape == b.shape == (2, 2) and np.all(np.isfinite(a)) and not np.allclose(a, b)


@pytest.mark.parametrize("key,value,match", [
    ("stiffness_factors", [1.0, -0.5], "parametric.stiffness_factors"),
    ("damping_factors", [], "parametric.damping_factors"),
    ("map_points", 1, "parametric.map_points"),
    ("map_k_range_n_per_m", [4e6, 1e6], "parametric.map_k_range_n_per_m"),
])
def test_bad_parametric_config(key, value, match):
    with pytest.raises(ValueError, match=match):
        parametric.parametric_study(CFG["vehicle"], TIRES["front"], TIRES["rear"], CFG["road"], SHORT,
                              {**SMALL, key: value})


@pytest.mark.parametrize("rigid", [False, True])
def test_condensed_map_equals_batched_full_solve(rigid):
    p = halfcar.params_from_config(CFG["vehicle"], "loaded", TIRES["front"], TIRES["rear"])
    rd = road.eq16(80)
    k, c = np.linspace(0.5e6, 4e6, 7), np.linspace(0.0, 4e3, 5)
    a = parametric.kc_map(p, rd, k, c, rigid=rigid, method="condensed")
    b = parametric.kc_map(p, rd, k, c, rigid=rigid, method="solve", chunk_points=8)
    np.testing.assert_allclose(a["a_w_m_s2"], b["a_w_m_s2"], rtol=1e-9)
    np.testing.assert_allclose(a["com_a_w_m_s2"], b["com_a_w_m_s2"], rtol=1e-9)


def test_dict_tables_hold_the_dataframes_columns_and_values(study):
    plain = parametric.parametric_study(CFG["vehicle"], TIRES["front"], TIRES["rear"], CFG["road"], SHORT, SMALL,
                                        tables="dict")
    for key in ("stiffness_sweep", "damping_sweep", "stiffness_summary", "damping_summary"):
        assert list(plain[key]) == list(study[key].columns), key
        for col, values in plain[key].items():
            np.testing.assert_array_equal(np.asarray(values, dtype=float), study[key][col].to_numpy(dtype=float))
    with pytest.raises(ValueError, match="'tables' must be 'pandas' or 'dict'"):
        parametric.parametric_study(CFG["vehicle"], TIRES["front"], TIRES["rear"], CFG["road"], SHORT, SMALL,
                                    tables="polars")
