"""The seat: its closed-form transmissibility, the time-domain seat, the H1 estimate and the seat fit."""

import math

import numpy as np
import pytest
import scipy.signal

from forkride.ride import seat


def test_transmissibility_is_the_base_excited_single_degree_of_freedom():
    s = seat.SeatModel(1.9, 0.3)
    f = np.array([0.0, 1.9, 1.9 * math.sqrt(2), 10.0])
    r = f / 1.9
    closed = np.sqrt((1 + (2 * 0.3 * r) ** 2) / ((1 - r**2) ** 2 + (2 * 0.3 * r) ** 2))
    np.testing.assert_allclose(np.abs(seat.transmissibility(s, f)), closed, rtol=1e-12)
    # the textbook landmarks: 1 at rest and at sqrt(2) f_n (isolation above), sqrt(1 + 4 zeta^2)/(2 zeta) at f_n
    assert abs(seat.transmissibility(s, 0.0)) == pytest.approx(1.0)
    assert abs(seat.transmissibility(s, 1.9 * math.sqrt(2))) == pytest.approx(1.0)
    assert abs(seat.transmissibility(s, 1.9)) == pytest.approx(math.sqrt(1 + 0.36) / 0.6)


@pytest.mark.parametrize("f_in", [1.0, 1.9, 4.5, 12.0])
def test_pad_acceleration_in_steady_state_is_the_transmissibility(f_in):
    s, fs = seat.SeatModel(2.1, 0.25), 1000.0
    t = np.arange(int(40 * fs)) / fs
    base = np.sin(2 * np.pi * f_in * t)
    pad = seat.pad_acceleration(s, base, fs)
    tail = t > 30.0  # the start from rest has died out (decay time 1 / (zeta w_n) = 0.3 s)
    # least-squares phasor of the steady state against the closed form
    X = np.column_stack([np.sin(2 * np.pi * f_in * t[tail]), np.cos(2 * np.pi * f_in * t[tail])])
    a, b = np.linalg.lstsq(X, pad[tail], rcond=None)[0]
    H = seat.transmissibility(s, f_in)
    # a sine is not linear between samples: the first-order hold's error is (w h)^2 / 12 of the amplitude
    hold = (2 * np.pi * f_in / fs) ** 2 / 12
    assert abs(complex(a, b) - H) < 1.2 * hold * abs(H) + 1e-9


def test_pad_acceleration_matches_an_ode_solution_of_the_mass_on_its_suspension():
    """The seat driven from rest by a transient (a bar's body response) against solve_ivp of
    m z'' = -k (z - x_b) - c (z' - x_b'), the pad's acceleration z''."""
    import scipy.integrate

    s, fs = seat.SeatModel(1.8, 0.35), 1000.0
    t = np.arange(int(6 * fs)) / fs
    base = np.exp(-((t - 1.0) / 0.08) ** 2) * np.sin(2 * np.pi * 4.5 * (t - 1.0)) * 3.0
    w, z = 2 * np.pi * 1.8, 0.35

    def rhs(tt, y):
        ab = np.interp(tt, t, base)
        # relative coordinates: u = z - x_b, u'' = -w^2 u - 2 z w u' - a_b
        return [y[1], -w * w * y[0] - 2 * z * w * y[1] - ab]

    sol = scipy.integrate.solve_ivp(rhs, (0, t[-1]), [0.0, 0.0], t_eval=t, rtol=1e-10, atol=1e-12, max_step=1e-3)
    pad_ref = -w * w * sol.y[0] - 2 * z * w * sol.y[1]  # z'' = u'' + a_b
    pad = seat.pad_acceleration(s, base, fs)
    assert np.max(np.abs(pad - pad_ref)) < 1e-3 * np.max(np.abs(pad_ref))


def test_h1_estimate_of_a_known_linear_filter():
    rng = np.random.default_rng(3)
    fs = 200.0
    x = rng.standard_normal(int(600 * fs))
    b, a = scipy.signal.butter(2, 5.0, fs=fs)
    y = scipy.signal.lfilter(b, a, x) + 0.05 * rng.standard_normal(x.size)  # noise on the output
    # two rides of different lengths pooled
    est = seat.h1_estimate([x[:40000], x[40000:]], [y[:40000], y[40000:]], fs)
    _, Href = scipy.signal.freqz(b, a, worN=est["f_hz"], fs=fs)
    band = (est["f_hz"] > 0.5) & (est["f_hz"] < 8.0)
    assert np.all(est["coherence"][band] > 0.9)
    np.testing.assert_allclose(est["H"][band], Href[band], atol=0.03)


def _seat_rides(fn, zeta, seconds, rng, fs=200.0, noise=0.01):
    """Seat-base accelerations (band-limited random, as a truck over a rough floor) and the pad's."""
    s = seat.SeatModel(fn, zeta)
    b, a = scipy.signal.butter(2, [0.5, 15.0], "bandpass", fs=fs)
    rides = []
    for n in seconds:
        base = scipy.signal.lfilter(b, a, rng.standard_normal(int(n * fs)))
        pad = seat.pad_acceleration(s, base, fs)
        rides.append((base + noise * rng.standard_normal(base.size), pad + noise * rng.standard_normal(base.size)))
    return rides, fs


def test_fit_seat_recovers_a_known_seat_and_its_uncertainty_covers_it():
    rng = np.random.default_rng(11)
    errs = []
    for trial in range(4):
        rides, fs = _seat_rides(1.9, 0.3, [12.0, 14.0, 16.0], rng)
        est = seat.h1_estimate([r[0] for r in rides], [r[1] for r in rides], fs)
        fit = seat.fit_seat(est)
        assert fit.model.natural_frequency_hz == pytest.approx(1.9, rel=0.05)
        assert fit.model.damping_ratio == pytest.approx(0.3, rel=0.15)
        errs.append(((fit.model.natural_frequency_hz - 1.9) / fit.std[0], (fit.model.damping_ratio - 0.3) / fit.std[1]))
        assert fit.chi2_reduced < seat.MAX_SEAT_CHI2
    assert np.max(np.abs(errs)) < 4.0  # the stated uncertainty is not an understatement


def test_fit_seat_refuses_a_pad_that_does_not_follow_the_base():
    rng = np.random.default_rng(5)
    fs = 200.0
    base = rng.standard_normal(int(30 * fs))
    pad = rng.standard_normal(base.size)
    with pytest.raises(ValueError, match="coherence"):
        seat.fit_seat(seat.h1_estimate([base], [pad], fs))
