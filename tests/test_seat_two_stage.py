"""A seat of two stages (the driver on a cushion on the suspended seat top) against independent results:
its closed form against the 2-DOF's dynamic stiffness solved directly, its pad filter against the seat's own
state space applied by FFT, its fit against records made through that state space, and its place in the
calibration record and the ranking's draws. The half-car carrying it against the coupled test-track truth
(solve_ivp) is in tests/test_seat.py, beside the single suspension's."""

from dataclasses import replace

import numpy as np
import pytest
import scipy.signal

from forkride.ride import seat
from forkride.truck import testtrack

TRUTH = testtrack.TwoStageSeatTruth(natural_frequency_hz=1.9, damping_ratio=0.30, frame_mass_kg=30.0,
                                    driver_mass_kg=45.0, cushion_frequency_hz=5.0, cushion_damping_ratio=0.15)
MODEL = seat.SeatModel(1.9, 0.30, cushion_frequency_hz=5.0, cushion_damping_ratio=0.15, driver_mass_fraction=0.6)


def _relative_state_space(truth):
    """``z = x - y`` of the seat's masses, base acceleration in, the pad's (the driver's) acceleration out, from
    the truth's masses and elements (not from any transfer function)."""
    ms = np.asarray(truth.masses_kg)
    n = ms.size
    K, C = np.zeros((n + 1, n + 1)), np.zeros((n + 1, n + 1))
    for k, c, a, b in truth.elements:
        v = np.zeros(n + 1)
        v[a], v[b] = -1.0, 1.0
        K += k * np.outer(v, v)
        C += c * np.outer(v, v)
    Mi = np.diag(1.0 / ms)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Mi @ K[1:, 1:], -Mi @ C[1:, 1:]]])
    B = np.concatenate([np.zeros(n), -np.ones(n)])[:, None]  # M z'' + C z' + K z = -M 1 y''
    row = A[n + truth.pad_node - 1:n + truth.pad_node]  # x'' = z'' + y'': the B term cancels the y''
    return A, B, row


def test_closed_form_is_the_two_dof_dynamic_stiffness_and_a_stiff_cushion_gives_one_stage():
    f = np.linspace(0.2, 20.0, 300)
    w = 2 * np.pi * f
    m, m2 = 75.0, 45.0
    w1, w2 = 2 * np.pi * 1.9, 2 * np.pi * 5.0
    z1 = m * w1**2 + 1j * w * 2 * 0.30 * m * w1
    z2 = m2 * w2**2 + 1j * w * 2 * 0.15 * m2 * w2
    D = np.array([[z1 + z2 - w**2 * (m - m2), -z2], [-z2, z2 - w**2 * m2]]).transpose(2, 0, 1)
    direct = np.linalg.solve(D, np.stack([z1, np.zeros_like(z1)], axis=-1)[..., None])[:, 1, 0]
    np.testing.assert_allclose(seat.transmissibility(MODEL, f), direct, rtol=1e-10)
    num, den = MODEL.transfer_function()
    np.testing.assert_allclose(np.polyval(num, 1j * w) / np.polyval(den, 1j * w), direct, rtol=1e-9)
    stiff = replace(MODEL, cushion_frequency_hz=400.0)
    np.testing.assert_allclose(seat.transmissibility(stiff, f), seat.transmissibility(seat.SeatModel(1.9, 0.3), f),
                               rtol=2e-3)
    with pytest.raises(ValueError, match="driver_mass_fraction"):
        seat.SeatModel(1.9, 0.3, 5.0, 0.15, 1.0)


def test_pad_filter_of_two_stages_is_the_state_space_of_its_elements_in_the_frequency_domain():
    """The time-domain filter (first-order hold) against the response of the seat's own state space
    (``row (j w I - A)^-1 B``) applied by FFT to a band-limited base padded with rest on both sides."""
    fs = 1000.0
    rng = np.random.default_rng(4)
    b, a = scipy.signal.butter(2, [0.5, 15.0], "bandpass", fs=fs)
    base = scipy.signal.lfilter(b, a, rng.standard_normal(int(8 * fs)))
    base *= np.hanning(base.size) ** 0.25  # a record from rest back to rest
    padded = np.concatenate([base, np.zeros(int(20 * fs))])
    A, B, row = _relative_state_space(TRUTH)
    f = np.fft.rfftfreq(padded.size, 1 / fs)
    H = np.array([(row @ np.linalg.solve(2j * np.pi * fk * np.eye(4) - A, B))[0, 0] for fk in f])
    ref = np.fft.irfft(H * np.fft.rfft(padded), n=padded.size)[:base.size]
    pad = seat.pad_acceleration(MODEL, base, fs)
    assert np.max(np.abs(pad - ref)) < 1e-3 * np.max(np.abs(ref))


def _records(truth, rng, fs=200.0, seconds=(12.0, 14.0, 16.0), noise=0.01):
    A, B, row = _relative_state_space(truth)
    b, a = scipy.signal.butter(2, [0.5, 15.0], "bandpass", fs=fs)
    bases, pads = [], []
    for n in seconds:
        base = scipy.signal.lfilter(b, a, rng.standard_normal(int(n * fs)))
        _, pad, _ = scipy.signal.dlsim(scipy.signal.cont2discrete((A, B, row, [[0.0]]), 1 / fs, method="foh"), base)
        bases.append(base + noise * rng.standard_normal(base.size))
        pads.append(pad[:, 0] + noise * rng.standard_normal(base.size))
    return seat.h1_estimate(bases, pads, fs)


def test_fit_gives_two_stages_where_the_data_shows_them_and_its_uncertainty_covers_them():
    rng = np.random.default_rng(21)
    truth = dict(natural_frequency_hz=1.9, damping_ratio=0.30, cushion_frequency_hz=5.0, cushion_damping_ratio=0.15,
                 driver_mass_fraction=0.6)
    fit = seat.fit_seat(_records(TRUTH, rng))
    assert fit.model.two_stage and fit.one_stage_chi2 > seat.MAX_SEAT_CHI2 and not fit.lack_of_fit
    assert fit.names == seat.PARAMETERS
    assert fit.model.natural_frequency_hz == pytest.approx(1.9, rel=0.05)
    assert fit.model.damping_ratio == pytest.approx(0.30, rel=0.15)
    for name, s in zip(fit.names, fit.std):
        assert abs(getattr(fit.model, name) - truth[name]) < 3.0 * s, name
    # a seat of one suspension keeps one stage
    one = testtrack.SeatTruth(natural_frequency_hz=1.9, damping_ratio=0.3, mass_kg=75.0)
    fit = seat.fit_seat(_records(one, rng))
    assert not fit.model.two_stage and fit.one_stage_chi2 is None and len(fit.std) == 2


def test_a_seat_of_two_stages_in_the_calibration_record_and_the_rankings_truck_draws():
    """The record states the five seat parameters with the fit's uncertainties and its correlation block (the
    covariance normalised); the ranking's draws of that record ride a half-car whose seat has two stages, and
    their log-normal spread is the record's."""
    from forkride.compare.truckdraws import TruckDraws
    from forkride.ride import halfcar
    from forkride.truck import parameters, record

    fit = seat.fit_seat(_records(TRUTH, np.random.default_rng(2)))
    assert fit.model.two_stage
    values = {"k_bf": 2e7, "k_br": 5e6, "c_bf": 2e4, "c_br": 5e3, "seat_mass_kg": 75.0}
    free = list(values)
    cov = np.diag([0.02, 0.01, 0.1, 0.1, 0.05]) ** 2
    par = record.parameters(values, values, cov, free, {}, None, fit)
    names = [f"seat_{n}" for n in seat.PARAMETERS]
    assert all(n in par for n in names)
    for n, v, s in zip(names, fit.values(), fit.std):
        assert par[n]["value"] == v and par[n]["std"] == s and par[n]["unit"] == parameters.UNITS[n]
    corr = np.asarray(record.correlation(par, free, cov, fit))
    at = [list(par).index(n) for n in names]
    std = np.sqrt(np.diag(fit.covariance))
    np.testing.assert_allclose(corr[np.ix_(at, at)], fit.covariance / np.outer(std, std), atol=1e-6)
    assert np.all(np.linalg.eigvalsh(corr) > -1e-9)
    # the ranking's draws
    cal = {"parameters": par, "correlation": corr.tolist(), "seat_behind_front_axle_m": 0.95}
    draws = TruckDraws(cal, 400, 7)
    p0 = halfcar.HalfCarParams(body_mass_kg=3720.0, pitch_inertia_kg_m2=2500.0, cog_behind_front_axle_m=0.52,
                               wheelbase_m=1.354, front_wheel_mass_kg=60.0, rear_wheel_mass_kg=40.0, k_wf=1e6,
                               c_wf=2e3, k_wr=8e5, c_wr=1.5e3, k_bf=1e8, k_br=1e8, c_bf=2e4, c_br=2e4,
                               seat_behind_front_axle_m=0.5)
    p = draws.apply(p0, None)
    assert p.has_cushion and p.seat_cushion_frequency_hz == pytest.approx(fit.model.cushion_frequency_hz)
    assert halfcar.build(p).n == 6
    j = draws.names.index("seat_cushion_frequency_hz")
    rel = fit.std[2] / fit.model.cushion_frequency_hz
    assert np.std(np.log(draws.factors[:, j])) == pytest.approx(np.sqrt(np.log1p(rel**2)), rel=0.15)
    assert all(draws.apply(p0, i).seat_driver_mass_fraction < 1.0 for i in range(400))
