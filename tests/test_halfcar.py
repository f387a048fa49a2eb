"""Half-car model (paper Eq. 8-15, Table 3): matrices against the printed equations of motion, modes
against the eigenvalues of the paper's matrices, rigid-mount limit, parameter validation."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
import yaml

from forkride.ride import halfcar, modal
from forkride.ride import solvers

CFG = yaml.safe_load((Path(__file__).resolve().parents[1] / "config.yaml").read_text())
TIRES = CFG["reference_tires"]


def params(case="unloaded", **mount):
    vehicle = dict(CFG["vehicle"])
    vehicle["mount"] = {**vehicle["mount"], **mount}
    return halfcar.params_from_config(vehicle, case, TIRES["front"], TIRES["rear"])


def test_table3_values_reach_the_model():
    p = params("loaded")
    assert (p.body_mass_kg, p.cog_behind_front_axle_m, p.pitch_inertia_kg_m2) == (4850.0, 0.18, 2266.324)
    assert (p.k_wf, p.c_wf, p.k_wr, p.c_wr) == (2052917.617, 2497.282, 1570032.172, 1661.452)
    assert (p.front_wheel_mass_kg, p.rear_wheel_mass_kg) == (58.1, 30.0)


@pytest.mark.parametrize("case", ["unloaded", "loaded"])
def test_matrices_reproduce_equations_8_to_11(case):
    """Residuals of Eq. 8-11 written out term by term equal the rows of M x'' + C x' + K x - b u."""
    p = params(case, c_front_n_s_per_m=3.0e4, c_rear_n_s_per_m=1.0e4, k_front_n_per_m=2e7)
    M, C, K, b = halfcar.paper_matrices(p)
    rng = np.random.default_rng(1)
    th, xb, xwf, xwr, thd, xbd, xwfd, xwrd, thdd, xbdd, xwfdd, xwrdd = rng.normal(size=12)
    xrfd, xrrd, xrf, xrr = rng.normal(size=4)
    lf, lr = p.l_f, p.l_r
    xbf, xbr, xbfd, xbrd = xb - lf * th, xb + lr * th, xbd - lf * thd, xbd + lr * thd
    eq8 = (p.k_bf * (xbf - xwf) + p.c_bf * (xbfd - xwfd) + p.k_br * (xbr - xwr) + p.c_br * (xbrd - xwrd)
           + p.body_mass_kg * xbdd)
    eq9 = (p.k_bf * (xb - lf * th) * lf - p.k_bf * xwf * lf + p.c_bf * (xbd - lf * thd) * lf
           - p.c_bf * xwfd * lf - p.k_br * (xb + lr * th) * lr + p.k_br * xwr * lr
           - p.c_br * (xbd + lr * thd) * lr + p.c_br * xwrd * lr - p.pitch_inertia_kg_m2 * thdd)
    eq10 = (p.k_bf * (xbf - xwf) + p.c_bf * (xbfd - xwfd) - p.k_wf * (xwf - xrf) - p.c_wf * (xwfd - xrfd)
            - p.front_wheel_mass_kg * xwfdd)
    eq11 = (p.k_br * (xbr - xwr) + p.c_br * (xbrd - xwrd) - p.k_wr * (xwr - xrr) - p.c_wr * (xwrd - xrrd)
            - p.rear_wheel_mass_kg * xwrdd)
    x = np.array([th, xb, xwf, xwr])
    xd = np.array([thd, xbd, xwfd, xwrd])
    xdd = np.array([thdd, xbdd, xwfdd, xwrdd])
    u = np.array([xrfd, xrrd, xrf, xrr])
    res = M @ xdd + C @ xd + K @ x - b @ u
    scale = np.abs(K).max()
    np.testing.assert_allclose(res, [-eq9, eq8, -eq10, -eq11], atol=1e-9 * scale)


def test_state_space_eq14_is_the_second_order_system():
    p = params()
    M, C, K, b = halfcar.paper_matrices(p)
    _, _, A, B = halfcar.paper_state_space(p)
    Minv = np.linalg.inv(M)
    # Eq. 14 inverts A_bar, whose entries span 1e0-1e8: compare to round-off of the largest entry.
    tol = 1e-12 * np.abs(A).max()
    np.testing.assert_allclose(A[:4], np.hstack([np.zeros((4, 4)), np.eye(4)]), atol=tol)
    np.testing.assert_allclose(A[4:], np.hstack([-Minv @ K, -Minv @ C]), atol=tol)
    np.testing.assert_allclose(B[:4], 0.0, atol=1e-12 * np.abs(B).max())
    np.testing.assert_allclose(B[4:], Minv @ b, atol=1e-12 * np.abs(B).max())


@pytest.mark.parametrize("case", ["unloaded", "loaded"])
def test_modes_are_eigenvalues_of_the_paper_pencil(case):
    """Natural frequencies and shapes vs the generalised eigenproblem A_bar Y' + B_bar Y = 0 (Eq. 13)."""
    p = params(case)
    A_bar, B_bar, _, _ = halfcar.paper_state_space(p)
    lam = scipy.linalg.eig(-B_bar, A_bar, right=False)
    lam = lam[lam.imag > 0]
    ref = np.sort(np.abs(lam)) / (2 * np.pi)
    modes = modal.modes(halfcar.four_dof(p))
    got = np.array([m.natural_frequency_hz for m in modes])
    np.testing.assert_allclose(got, ref, rtol=1e-9)
    M, C, K, _ = halfcar.paper_matrices(p)
    for m in modes:
        lam_i = -m.damping_ratio * 2 * np.pi * m.natural_frequency_hz + 2j * np.pi * m.damped_frequency_hz
        phi = np.array(m.shape)
        resid = (lam_i**2 * M + lam_i * C + K) @ phi
        assert np.linalg.norm(resid) < 1e-8 * np.linalg.norm(K) * np.linalg.norm(phi)


def test_undamped_frequencies_are_the_generalised_eigenvalues_of_K_and_M():
    p = params(c_front_n_s_per_m=0.0, c_rear_n_s_per_m=0.0)
    p = p.with_tires(c_wf=0.0, c_wr=0.0)
    M, _, K, _ = halfcar.paper_matrices(p)
    w2 = scipy.linalg.eigh(K, M, eigvals_only=True)
    got = [m.natural_frequency_hz for m in modal.modes(halfcar.four_dof(p))]
    np.testing.assert_allclose(got, np.sqrt(w2) / (2 * np.pi), rtol=1e-9)
    assert all(abs(m.damping_ratio) < 1e-9 for m in modal.modes(halfcar.four_dof(p)))


def test_body_modes_are_lightly_damped_near_5_hz():
    # Domain notes section 4: damping of the body modes about 2 %; the paper's peak is in 4-5 Hz.
    body = modal.modes(halfcar.four_dof(params()))[:2]
    assert all(3.0 < m.natural_frequency_hz < 6.0 and 0.005 < m.damping_ratio < 0.04 for m in body)


def test_rigid_mount_static_lift_and_weight():
    # Both roads raised 1 mm: the rigid truck rises 1 mm without pitching.
    m = halfcar.rigid_mount(params())
    q = np.linalg.solve(m.K, m.b[:, 2:] @ np.array([1e-3, 1e-3]))
    np.testing.assert_allclose(m.T @ q, [0.0, 1e-3, 1e-3, 1e-3], atol=1e-15)
    p = params()
    total = sum(halfcar.static_tire_loads_n(p))
    assert total == pytest.approx((p.body_mass_kg + p.front_wheel_mass_kg + p.rear_wheel_mass_kg) * halfcar.G)


def test_four_dof_converges_to_rigid_limit():
    """Steady-state body response at 2-8 Hz: the error vs the rigid model falls as 1/k_mount.

    The body modes are lightly damped, so near resonance the mount compliance (a 1 % frequency shift
    at 1e8 N/m) still changes the response a lot; the asymptotic 1/k rate sets in beyond ~1e9 N/m.
    """
    w = 2 * np.pi * np.array([2.3, 3.45, 4.6, 5.75, 8.0])
    R = np.column_stack([np.ones(w.size), np.exp(-1j * w * 1.472)]) * 1e-3
    rigid = halfcar.rigid_mount(params())
    Qr = rigid.T @ solvers.harmonic_solve(rigid.M, rigid.C, rigid.K, rigid.b, w, R).T
    errs = []
    for k in (1e7, 1e8, 1e9, 1e10, 1e11):
        m = halfcar.four_dof(params(k_front_n_per_m=k, k_rear_n_per_m=k))
        Q = solvers.harmonic_solve(m.M, m.C, m.K, m.b, w, R).T
        errs.append(np.abs(Q[:2] - Qr[:2]).max() / np.abs(Qr[:2]).max())
    assert all(e2 < e1 for e1, e2 in zip(errs, errs[1:]))
    assert 8.0 < errs[-2] / errs[-1] < 12.0  # first order in 1/k
    assert errs[-1] < 1e-3
    f4 = [m.natural_frequency_hz for m in modal.modes(halfcar.four_dof(params(k_front_n_per_m=1e10,
                                                                               k_rear_n_per_m=1e10)))[:2]]
    fr = [m.natural_frequency_hz for m in modal.modes(rigid)]
    np.testing.assert_allclose(f4, fr, rtol=1e-3)


def test_seat_output_includes_pitch():
    p = params()
    x = np.zeros(4)
    xdd = np.array([1.0, 0.0, 0.0, 0.0])  # pure pitch acceleration, 1 rad/s^2
    out = modal.outputs(p, x, x, xdd, np.zeros(2), np.zeros(2))
    assert out["body_com_acc"] == 0.0
    assert out["seat_acc"] == pytest.approx(p.seat_behind_front_axle_m - p.cog_behind_front_axle_m)


@pytest.mark.parametrize("field,value,match", [
    ("body_mass_kg", 0.0, r"'body_mass_kg' must be > 0"),
    ("pitch_inertia_kg_m2", -1.0, r"'pitch_inertia_kg_m2' must be > 0"),
    ("front_wheel_mass_kg", 0.0, r"'front_wheel_mass_kg' must be > 0"),
    ("k_wf", -5.0, r"'k_wf' must be > 0"),
    ("k_bf", 0.0, r"'k_bf' must be > 0"),
    ("c_wr", -1.0, r"'c_wr' must be >= 0"),
    ("wheelbase_m", 0.0, r"'wheelbase_m' must be > 0"),
    ("cog_behind_front_axle_m", 1.5, r"'cog_behind_front_axle_m' must lie inside the wheelbase, 0 < value < 1.354"),
    ("cog_behind_front_axle_m", -0.1, r"'cog_behind_front_axle_m' must lie inside the wheelbase"),
    ("seat_behind_front_axle_m", 2.0, r"'seat_behind_front_axle_m' must lie on the wheelbase"),
    ("body_mass_kg", float("nan"), r"'body_mass_kg' must be a finite number"),
])
def test_bad_parameters_raise_value_error_naming_them(field, value, match):
    with pytest.raises(ValueError, match=match):
        replace(params(), **{field: value})


def test_unknown_load_case_names_the_choices():
    with pytest.raises(ValueError, match=r"'load_case' must be one of \['loaded', 'unloaded'\]"):
        halfcar.params_from_config(CFG["vehicle"], "empty", TIRES["front"], TIRES["rear"])
