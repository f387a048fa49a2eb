"""Drop physics (paper Eq. 1-3) and the synthesiser against analytic values and an ODE solver."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from forkride.identify import bounce, sensor
from forkride.identify.bounce import STANDARD_GRAVITY as G

# Paper Table 1 (front, rear): mass kg, k N/m, c N s/m
FRONT = (58.1, 2.053e6, 2497.0)
REAR = (30.0, 1.570e6, 1661.0)
V_025 = np.sqrt(2 * G * 0.25)


def _ode_contact(m, k, c, v0, rule):
    """Contact of Eq. 2 integrated numerically (independent of Eq. 3) until x returns to 0 (the
    paper's rule) or the tire force ``-(k x + c x')`` falls to zero (a tire that can only push)."""

    def rhs(t, y):
        return [y[1], -(c * y[1] + k * y[0]) / m - G]

    def back(t, y):
        return y[0] if rule == "paper" else k * y[0] + c * y[1]

    back.terminal, back.direction = True, 1
    sol = solve_ivp(rhs, (1e-9, 1.0), [-v0 * 1e-9, -v0], events=back, rtol=1e-11, atol=1e-14,
                    first_step=1e-7)
    return sol.t_events[0][0], sol.y_events[0][0]


@pytest.mark.parametrize("rule", ["push", "paper"])
@pytest.mark.parametrize("m,k,c", [FRONT, REAR, (30.0, 3e6, 900.0), (58.1, 1e6, 3500.0)])
def test_contact_time_and_restitution_match_ode(m, k, c, rule):
    t_ode, (x1, v1_ode) = _ode_contact(m, k, c, V_025, rule)
    assert bounce.contact_time(V_025, k, c, m, rule) == pytest.approx(t_ode, rel=1e-7)
    assert bounce.restitution(V_025, k, c, m, rule) == pytest.approx(v1_ode / V_025, rel=1e-7)
    cyc = bounce.bounce_cycle(V_025, k, c, m, rule)
    if rule == "push":  # lifts off below touch height, where the force is zero: x_e = -c x' / k
        assert cyc["x_lift_m"] == pytest.approx(x1, rel=1e-6) and x1 == pytest.approx(-c * v1_ode / k, rel=1e-6)
        assert cyc["contact_time_s"] < bounce.contact_time(V_025, k, c, m, "paper")
    # the flight to the next touchdown at x = 0 by energy: v_next^2 = v1^2 + 2 g x_e
    assert cyc["v_next_m_per_s"] ** 2 == pytest.approx(v1_ode**2 + 2 * G * min(x1, 0.0), rel=1e-6)
    assert cyc["flight_time_s"] == pytest.approx((v1_ode + cyc["v_next_m_per_s"]) / G, rel=1e-6)


def test_eq3_satisfies_eq2_and_initial_conditions():
    m, k, c = FRONT
    tau = np.linspace(0, 0.016, 4001)
    x, v = bounce.contact_state(tau, 2.0, k, c, m)
    assert x[0] == pytest.approx(0.0, abs=1e-15)
    assert v[0] == pytest.approx(-2.0, rel=1e-12)
    acc = np.gradient(v, tau)
    resid = m * acc[1:-1] + c * v[1:-1] + k * x[1:-1] + m * G
    assert np.max(np.abs(resid)) < 1e-4 * m * np.max(np.abs(acc))


def test_table1_implied_contact_time_and_restitution():
    # domain notes: Table 1 implies about 16.8 ms / 13.8 ms and eps about 0.70 / 0.68 (Eq. 5-6)
    for (m, k, c), dt, eps in [(FRONT, 16.8e-3, 0.70), (REAR, 13.8e-3, 0.68)]:
        wd = np.sqrt(k / m - (c / (2 * m)) ** 2)
        assert np.pi / wd == pytest.approx(dt, abs=0.05e-3)
        assert bounce.restitution_no_gravity(k, c, m) == pytest.approx(eps, abs=0.006)


def test_gravity_free_limit_at_high_speed():
    # at impact speeds where m g / k << v0 / omega_d, Eq. 5's assumption holds
    m, k, c = FRONT
    wd = np.sqrt(k / m - (c / (2 * m)) ** 2)
    assert bounce.contact_time(1000.0, k, c, m, "paper") == pytest.approx(np.pi / wd, rel=2e-4)
    assert bounce.restitution(1000.0, k, c, m, "paper") == pytest.approx(
        bounce.restitution_no_gravity(k, c, m), rel=2e-4)


def test_gravity_lengthens_contact_at_low_speed():
    m, k, c = FRONT
    wd = np.sqrt(k / m - (c / (2 * m)) ** 2)
    assert bounce.contact_time(V_025, k, c, m, "paper") > 1.01 * np.pi / wd
    assert bounce.contact_time(1e-4, k, c, m, "paper") == np.inf  # too slow to leave the ground
    assert bounce.contact_time(1e-4, k, c, m) == np.inf


def test_kinematics_flight_times_and_first_touchdown():
    m, k, c = REAR
    kin = bounce.simulate_kinematics(k, c, m, 0.25, t_release_s=0.1, rule="paper")
    assert kin.t_touch[0] == pytest.approx(0.1 + np.sqrt(2 * 0.25 / G), rel=1e-12)
    assert kin.v_touch[0] == pytest.approx(V_025, rel=1e-12)
    flights = kin.t_touch[1:] - kin.t_touch[:-1] - kin.contact_time_s[:-1]
    np.testing.assert_allclose(flights, 2 * kin.v_rebound[:-1] / G, rtol=1e-10)
    np.testing.assert_allclose(kin.v_touch[1:], kin.v_rebound[:-1], rtol=1e-12)
    assert np.isinf(kin.contact_time_s[-1]) and 3 <= kin.n_bounces < 30
    # a tire that can only push: lift-off below touch height, the wheel rises x_e before touching again
    push = bounce.simulate_kinematics(k, c, m, 0.25, t_release_s=0.1)
    x_e = push.x_lift[:-1]
    assert np.all(x_e < 0)
    np.testing.assert_allclose(x_e, -c * push.v_rebound[:-1] / k, rtol=1e-6)
    np.testing.assert_allclose(push.v_touch[1:] ** 2, push.v_rebound[:-1] ** 2 + 2 * G * x_e, rtol=1e-10)
    flights = push.t_touch[1:] - push.t_touch[:-1] - push.contact_time_s[:-1]
    np.testing.assert_allclose(flights, (push.v_rebound[:-1] + push.v_touch[1:]) / G, rtol=1e-10)
    assert np.isinf(push.contact_time_s[-1]) and 3 <= push.n_bounces < 30


def test_specific_force_levels_and_contact_impulse():
    m, k, c = FRONT
    kin = bounce.simulate_kinematics(k, c, m, 0.25, t_release_s=0.05)
    assert bounce.specific_force(np.array([0.01]), kin)[0] == pytest.approx(G)  # held: +1 g
    assert bounce.specific_force(np.array([0.1]), kin)[0] == 0.0  # free flight
    t0, dt = kin.t_touch[0], kin.contact_time_s[0]
    just = bounce.specific_force(np.array([t0 + 1e-9]), kin)[0]
    assert just == pytest.approx(c * V_025 / m, rel=1e-4)  # the dashpot's jump at touchdown
    # integral of specific force over a contact = velocity change + g dT (momentum); 0 in flight
    fs = 1e6
    tt = np.arange(t0 - 1e-3, t0 + dt + 1e-3, 1 / fs)
    s = bounce.sampled_specific_force(tt, fs, kin)
    assert np.sum(s) / fs == pytest.approx(kin.v_touch[0] + kin.v_rebound[0] + G * dt, rel=1e-5)
    # the force never pulls: the specific force is never below 0 after touchdown
    t = np.linspace(t0, kin.t_touch[3], 200001)
    assert bounce.specific_force(t, kin).min() >= 0.0
    assert bounce.specific_force(t, bounce.simulate_kinematics(k, c, m, 0.25, t_release_s=0.05,
                                                               rule="paper")).min() < -0.5 * c * V_025 / m


def test_synthesise_ac_coupling_quantisation_noise_units():
    m, k, c = FRONT
    fs, hp = 25600, 0.7
    r = bounce.synthesise(k, c, m, 0.25, fs_hz=fs, highpass_hz=hp, pre_trigger_s=0.05)
    assert r.fs == fs and len(r.t) == int(2.5 * fs) and r.fmt == "synthetic"
    # before release the settled high-pass reads 0; at release -1 g decaying with the corner
    i = int(0.15 * fs)
    assert abs(r.a[int(0.02 * fs)]) < 1e-3
    assert r.a[i] == pytest.approx(-G * np.exp(-2 * np.pi * hp * (r.t[i] - 0.05)), rel=2e-3)
    q = r.a / sensor.ADC_STEP_M_PER_S2
    np.testing.assert_allclose(q, np.round(q), atol=1e-6)
    peak = r.a.max()
    assert 20 * G < peak < 70 * G  # domain notes: peaks 30-70 g (front wheel at 0.25 m ~ 37 g)
    noisy = bounce.synthesise(k, c, m, 0.25, fs_hz=fs, noise_rms=2.0, seed=3, units="g")
    assert np.std(noisy.a - r.a) == pytest.approx(2.0, rel=0.02)
    assert noisy.unit_in_file == "g" and noisy.scale_to_si == G
    dc = bounce.synthesise(k, c, m, 0.25, fs_hz=fs, highpass_hz=None)
    assert dc.a[int(0.02 * fs)] == pytest.approx(G, abs=1e-3) and abs(dc.a[i]) < 1e-3


def test_bad_parameters_raise():
    with pytest.raises(ValueError, match="overdamped"):
        bounce.contact_time(1.0, 1e6, 2 * np.sqrt(1e6 * 30) * 1.01, 30.0)
    with pytest.raises(ValueError, match="k_n_per_m"):
        bounce.simulate_kinematics(-1.0, 100.0, 30.0, 0.25)
    with pytest.raises(ValueError, match="Unknown unit"):
        bounce.synthesise(1e6, 1000.0, 30.0, 0.25, units="V")


@pytest.mark.parametrize("fc, fs, n", [(0.7, 25600.0, 64000), (0.5, 16384.0, 7), (100.0, 1000.0, 5000)])
def test_numpy_highpass_is_scipys_first_order_butterworth(fc, fs, n):
    """The fits' AC-coupling filter (numpy) against scipy.signal's butter(1) run by sosfilt."""
    from scipy import signal

    x = np.random.default_rng(7).standard_normal((2, n)) + 9.80665
    ref = signal.sosfilt(signal.butter(1, fc, btype="highpass", fs=fs, output="sos"), x, axis=-1)
    np.testing.assert_allclose(sensor.highpass(x, fc, fs), ref, rtol=0, atol=1e-12 * np.abs(ref).max())
