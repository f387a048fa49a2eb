"""Exact LTI solvers against the ODE itself and independent high-accuracy integration (solve_ivp)."""

from pathlib import Path

import numpy as np
import pytest
import scipy.integrate
import scipy.signal
import yaml

from forkride.ride import halfcar, modal
from forkride.ride import road
from forkride.ride import solvers

CFG = yaml.safe_load((Path(__file__).resolve().parents[1] / "config.yaml").read_text())
TIRES = CFG["reference_tires"]


def model(case="unloaded", k_mount=None):
    vehicle = dict(CFG["vehicle"])
    if k_mount is not None:
        vehicle["mount"] = {**vehicle["mount"], "k_front_n_per_m": k_mount, "k_rear_n_per_m": k_mount}
    return halfcar.four_dof(halfcar.params_from_config(vehicle, case, TIRES["front"], TIRES["rear"]))


def physical_rhs(m, r_fun, rd_fun):
    """``M q'' + C q' + K q = b [r'; r]`` as a first-order ODE, written from the matrices only."""
    n = m.n
    Minv = np.linalg.inv(m.M)

    def f(t, s):
        u = np.concatenate([rd_fun(t), r_fun(t)])
        return np.concatenate([s[n:], Minv @ (m.b @ u - m.C @ s[n:] - m.K @ s[:n])])

    return f


def single_harmonic_road(f_hz=4.6, amp=1e-3, phase_rear=1.0):
    w = 2 * np.pi * f_hz
    return road.HarmonicRoad(w, np.zeros(2), np.array([[amp], [amp * np.exp(1j * phase_rear)]]), 0.0, "test")


@pytest.mark.parametrize("case", ["unloaded", "loaded"])
def test_single_harmonic_steady_state_matches_integration(case):
    """Started on the frequency-domain solution, an independent integration stays on it (1e-9 rel)."""
    m = model(case)
    rd = single_harmonic_road()
    t = np.linspace(0.0, 0.3, 121)  # > 1 period; a wrong start would excite the free modes
    ss = solvers.steady_state(m, rd, t)
    r_fun = lambda tt: rd.evaluate(np.atleast_1d(tt))[0][:, 0]
    rd_fun = lambda tt: rd.evaluate(np.atleast_1d(tt))[1][:, 0]
    s0 = np.concatenate([ss["x"][:, 0], ss["xd"][:, 0]])
    sol = scipy.integrate.solve_ivp(physical_rhs(m, r_fun, rd_fun), (0, 0.3), s0, method="DOP853",
                                    t_eval=t, rtol=1e-13, atol=1e-18)
    ref = sol.y[:4]
    err = np.abs(ss["x"] - ref).max(axis=1) / np.abs(ref).max(axis=1)
    assert err.max() < 1e-9


def test_steady_state_satisfies_the_ode_exactly():
    m = model()
    rd = road.eq16(30)
    t = np.linspace(0, 2, 999)
    ss = solvers.steady_state(m, rd, t)
    u = np.vstack([ss["rd"], ss["r"]])
    res = m.M @ ss["xdd"] + m.C @ ss["xd"] + m.K @ ss["x"] - m.b @ u
    assert np.abs(res).max() < 1e-9 * np.abs(m.b @ u).max()


def test_from_rest_harmonic_matches_integration_with_rear_switch_on():
    """Front from t = 0, rear from its delay with the damper impulse c dr: solve_ivp piecewise."""
    m = model(k_mount=1e7)  # softer mount: cheaper reference integration, same code path
    rd = road.eq16(6)
    t = np.linspace(0, 2.5, 1251)
    got = solvers.from_rest_harmonic(m, rd, t)
    n = m.n
    Minv = np.linalg.inv(m.M)
    w = rd.omegas

    def r_of(tt, on_rear):
        r = np.array([rd.mean_m[0] + (rd.coeffs[0] @ np.exp(1j * w * tt)).real,
                      rd.mean_m[1] + (rd.coeffs[1] @ np.exp(1j * w * (tt - rd.delay_s))).real if on_rear else 0])
        rdot = np.array([(1j * w * rd.coeffs[0] @ np.exp(1j * w * tt)).real,
                         (1j * w * rd.coeffs[1] @ np.exp(1j * w * (tt - rd.delay_s))).real if on_rear else 0])
        return r, rdot

    def rhs(on_rear):
        def f(tt, s):
            r, rdot = r_of(tt, on_rear)
            return np.concatenate([s[n:], Minv @ (m.b @ np.concatenate([rdot, r]) - m.C @ s[n:] - m.K @ s[:n])])
        return f

    # The front switch-on at t = 0 passes the impulse c_wf r(0+) to the wheel, as every edge does.
    r0, _ = r_of(0.0, False)
    s0 = np.concatenate([np.zeros(n), Minv @ m.b[:, :2] @ r0])
    t1 = t[t < rd.delay_s]
    a = scipy.integrate.solve_ivp(rhs(False), (0, rd.delay_s), s0, method="DOP853", dense_output=True,
                                  rtol=1e-12, atol=1e-16)
    s1 = a.y[:, -1].copy()
    r1, _ = r_of(rd.delay_s, True)
    s1[n:] += Minv @ m.b[:, :2] @ (r1 - r_of(rd.delay_s, False)[0])
    t2 = t[t >= rd.delay_s]
    b = scipy.integrate.solve_ivp(rhs(True), (rd.delay_s, t[-1]), s1, method="DOP853", t_eval=t2,
                                  rtol=1e-12, atol=1e-16)
    ref = np.hstack([a.sol(t1), b.y])
    err = np.abs(got["x"] - ref[:4]).max(axis=1) / np.abs(ref[:4]).max(axis=1)
    assert err.max() < 1e-7
    errv = np.abs(got["xd"] - ref[4:]).max(axis=1) / np.abs(ref[4:]).max(axis=1)
    assert errv.max() < 1e-7


@pytest.mark.parametrize("hold", ["foh", "zoh"])
def test_from_rest_sampled_is_exact_for_held_input(hold):
    """FOH: exact for the piecewise-linear input; ZOH: exact for the staircase (damper impulses at
    each step). Reference: solve_ivp of the physical ODE on each sample interval, with the impulse
    c_w dr applied at every input step for ZOH."""
    m = model("loaded", k_mount=5e6)
    fs = 200.0
    nt = 61
    rng = np.random.default_rng(3)
    r = np.cumsum(rng.normal(scale=2e-4, size=(2, nt)), axis=1)
    got = solvers.from_rest_sampled(m, r, fs, hold=hold)
    n = m.n
    Minv = np.linalg.inv(m.M)
    G = Minv @ m.b[:, :2]
    h = 1 / fs
    s = np.concatenate([np.zeros(n), G @ r[:, 0]])  # the switch-on step r(0+) - 0 through the damper
    ref = [s[:n].copy()]
    for k in range(nt - 1):
        if hold == "foh":
            slope = (r[:, k + 1] - r[:, k]) / h
            rf = lambda tt, k=k, slope=slope: r[:, k] + slope * (tt - k * h)
            rdf = lambda tt, slope=slope: slope
        else:
            rf = lambda tt, k=k: r[:, k]
            rdf = lambda tt: np.zeros(2)
        sol = scipy.integrate.solve_ivp(physical_rhs(m, rf, rdf), (k * h, (k + 1) * h), s, method="DOP853",
                                        rtol=1e-12, atol=1e-16)
        s = sol.y[:, -1].copy()
        if hold == "zoh":
            s[n:] += G @ (r[:, k + 1] - r[:, k])
        ref.append(s[:n].copy())
    ref = np.array(ref).T
    err = np.abs(got["x"] - ref).max() / np.abs(ref).max()
    assert err < 1e-8


def test_discretise_zoh_matches_scipy_cont2discrete():
    A, B = modal.state_matrices(model())
    Ad, B0, B1 = solvers.discretise(A, B, 1e-3, "zoh")
    ref = scipy.signal.cont2discrete((A, B, np.eye(8), np.zeros((8, 4))), 1e-3, method="zoh")
    np.testing.assert_allclose(Ad, ref[0], atol=1e-12)
    np.testing.assert_allclose(B0, ref[1], atol=1e-12 * np.abs(ref[1]).max())
    assert not B1.any()


@pytest.mark.parametrize("delay,rear_on_at_delay", [(10.0, True), (1.472, False)])
def test_sampled_and_harmonic_from_rest_agree_for_a_smooth_input(delay, rear_on_at_delay):
    """Two different exact methods on one input: a few low harmonics sampled finely (FOH error ~h^2).

    No switch-on inside the window except at t = 0: a held input cannot represent a step.
    """
    m = model()
    rd = road.eq16(5, delay_s=delay)
    fs = 4000.0
    t = np.arange(int(3 * fs)) / fs
    a = solvers.from_rest_harmonic(m, rd, t, rear_on_at_delay=rear_on_at_delay)
    if not rear_on_at_delay:
        np.testing.assert_allclose(a["r"], rd.evaluate(t)[0], atol=1e-15)
    b = solvers.from_rest_sampled(m, a["r"], fs, rd=a["rd"])
    err = np.abs(a["xdd"][1] - b["xdd"][1]).max() / np.abs(a["xdd"][1]).max()
    assert err < 1e-5


def test_batched_solve_equals_one_by_one():
    m1, m2 = model("unloaded"), model("loaded")
    w = 2 * np.pi * np.array([1.0, 4.6, 30.0])
    R = np.ones((3, 2), dtype=complex) * 1e-3
    Mb = np.stack([m1.M, m2.M])
    Cb = np.stack([m1.C, m2.C])
    Kb = np.stack([m1.K, m2.K])
    bb = np.stack([m1.b, m2.b])
    Q = solvers.harmonic_solve(Mb, Cb, Kb, bb, w, R)
    for i, mm in enumerate((m1, m2)):
        for j in range(3):
            Z = mm.K - w[j] ** 2 * mm.M + 1j * w[j] * mm.C
            q = np.linalg.solve(Z, mm.b @ np.concatenate([1j * w[j] * R[j], R[j]]))
            np.testing.assert_allclose(Q[i, j], q, rtol=1e-12)


def test_exp_basis_recurrence_is_accurate():
    w = 7.23 * np.arange(1, 301)
    t = np.linspace(0, 20, 4001)
    np.testing.assert_allclose(solvers.exp_basis(w, t), np.exp(1j * np.outer(w, t)), atol=1e-12)


@pytest.mark.parametrize("harmonic", [True, False])
def test_harmonic_series_blocks_equal_the_direct_sum(harmonic):
    # Re sum_n c_kn exp(j w_n t), term by term with numpy's exp, against the blocked evaluation with a
    # block that does not divide the record (a short last block)
    rng = np.random.default_rng(3)
    w = 7.23 * np.arange(1, 41) if harmonic else np.sort(rng.uniform(1.0, 300.0, 40))
    t = np.arange(1001) / 2000.0
    c = rng.normal(size=(5, w.size)) + 1j * rng.normal(size=(5, w.size))
    direct = np.zeros((5, t.size))
    for n in range(w.size):
        direct += (c[:, n:n + 1] * np.exp(1j * w[n] * t)[None, :]).real
    np.testing.assert_allclose(solvers.harmonic_series(c, w, t, block=64), direct, rtol=0, atol=1e-12)


def test_bad_inputs():
    m = model()
    with pytest.raises(ValueError, match="'fs' must be"):
        solvers.from_rest_sampled(m, np.zeros((2, 10)), 0.0)
    with pytest.raises(ValueError, match="'r' must have shape"):
        solvers.from_rest_sampled(m, np.zeros((3, 10)), 100.0)
    with pytest.raises(ValueError, match="'hold' must be"):
        solvers.discretise(np.eye(2), np.ones((2, 1)), 0.1, "cubic")
