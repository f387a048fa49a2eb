"""The seat: its closed-form transmissibility, the time-domain seat, the H1 estimate and the seat fit."""

import math

import numpy as np
import pytest
import scipy.signal

from forkride.ride import seat

REPO = __import__("pathlib").Path(__file__).resolve().parents[1]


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


# ---- the seat coupled to the half-car: the ranking model against the test-track truth (solve_ivp)


def _truck(seat=True):
    from dataclasses import replace

    from forkride.ride import halfcar
    from forkride.study import Study
    import yaml

    study = Study.from_config(yaml.safe_load((REPO / "config.yaml").read_text()))
    ref = study.reference_tires.as_dict()
    p = halfcar.params_from_config(study.vehicle, "unloaded", ref["front"], ref["rear"])
    p = replace(p, k_bf=2e7, k_br=5e6, c_bf=2e4, c_br=5e3, seat_behind_front_axle_m=0.95)
    if seat:
        p = replace(p, seat_natural_frequency_hz=1.9, seat_damping_ratio=0.3, seat_mass_kg=75.0)
    return study, p


def test_a_stiff_light_seat_gives_back_the_truck_without_a_seat():
    from dataclasses import replace

    from forkride.ride import halfcar, modal

    _, p = _truck(seat=False)
    bare = modal.modes(halfcar.build(p))
    stiff = modal.modes(halfcar.build(replace(p, seat_natural_frequency_hz=400.0, seat_damping_ratio=0.05,
                                              seat_mass_kg=1e-3)))
    body = [m.natural_frequency_hz for m in bare][:2]
    np.testing.assert_allclose([m.natural_frequency_hz for m in stiff][:2], body, rtol=1e-5)
    # the seat's mass is taken out of the body: the static axle loads are the configured lever rule's
    seated = halfcar.build(replace(p, seat_natural_frequency_hz=1.9, seat_damping_ratio=0.3, seat_mass_kg=75.0))
    ones = np.zeros(seated.n)
    ones[1] = 1.0  # a unit heave of the body with the seat following (the seat's coordinate is absolute)
    ones[-1] = 1.0
    if not seated.rigid:
        ones[2] = ones[3] = 1.0
    assert ones @ seated.M @ ones == pytest.approx(p.body_mass_kg + p.front_wheel_mass_kg + p.rear_wheel_mass_kg)


def _assert_matches_the_coupled_truth(p, spec, seat_truth, progressive):
    """The ranking's half-car ``p`` (exact contact solver for linear tires; law integrator for progressive
    ones) against the test-track truth of the same truck carrying ``seat_truth``, an independent solve_ivp of
    the coupled truck, over the bars: seat-base and seat-pad r.m.s. within 1 %, correlation above 0.995."""
    from forkride.ride import runs
    from forkride.tirelaw import TireLaw, linear
    from forkride.truck import testtrack

    laws = ((TireLaw(K=3e7, n=1.4, C=2500.0, p=0.0), TireLaw(K=2e7, n=1.4, C=1700.0, p=0.0)) if progressive
            else (linear(p.k_wf, p.c_wf), linear(p.k_wr, p.c_wr)))
    v, fs, radii = 0.9, 1000.0, (0.32, 0.255)
    res = runs.simulate_runs([p], spec, [v], fs, radii, laws=[laws], rows=("base", "pad"))
    truth = testtrack.simulate_test_ride(p, laws, spec, v, radii, seat=seat_truth, fs_hz=fs, pre_roll_s=1.0,
                                         run_out_s=spec.run_out_s)
    lo, hi = res.window[0]
    # the truth starts its clock at the first touch of the bar's corner: align on the first motion
    first = lambda x: int(np.argmax(np.abs(x) > 1e-6 * np.abs(x).max()))  # noqa: E731
    shift = first(truth["seat_base"]) - first(res.seat_acc[0])
    n = min(hi, truth["seat_base"].size - shift)
    for model, ref in ((res.seat_acc[0], truth["seat_base"]), (res.com_acc[0], truth["seat_pad"])):
        a, b = model[lo:n], ref[lo + shift:n + shift]
        assert np.sqrt(np.mean(a * a)) == pytest.approx(np.sqrt(np.mean(b * b)), rel=0.01)
        assert np.corrcoef(a, b)[0, 1] > 0.995


@pytest.mark.parametrize("progressive", [False, True])
def test_the_ranking_model_with_the_seat_matches_the_coupled_truth(progressive):
    """The seat as a coordinate of the ranking's half-car against the coupled test-track truth."""
    from forkride.ride import track
    from forkride.truck import testtrack

    study, p = _truck()
    _assert_matches_the_coupled_truth(p, track.from_config(study.ranking.track),
                                      testtrack.SeatTruth(1.9, 0.3, 75.0), progressive)


@pytest.mark.parametrize("progressive", [False, True])
def test_the_ranking_model_with_two_stages_matches_the_coupled_truth(progressive):
    """A seat of two stages (a 45 kg driver on a 5 Hz cushion on the 1.9 Hz suspension's 30 kg seat top) as
    two coordinates of the ranking's half-car against the coupled test-track truth, over three bars."""
    from dataclasses import replace

    from forkride.ride import halfcar, track
    from forkride.truck import testtrack

    study, p = _truck()
    p = replace(p, seat_cushion_frequency_hz=5.0, seat_cushion_damping_ratio=0.15, seat_driver_mass_fraction=0.6)
    assert p.has_cushion and halfcar.build(p).n == 6
    truth = testtrack.TwoStageSeatTruth(natural_frequency_hz=1.9, damping_ratio=0.30, frame_mass_kg=30.0,
                                        driver_mass_kg=45.0, cushion_frequency_hz=5.0, cushion_damping_ratio=0.15)
    spec = replace(track.from_config(study.ranking.track), bars=3, run_out_s=1.5)
    _assert_matches_the_coupled_truth(p, spec, truth, progressive)


def test_fit_seat_on_bar_hits_is_free_of_the_welch_bandwidth_shift():
    """Bar hits put the base's energy in the body's mode (here 4.5 Hz), above the seat's 1.9 Hz resonance: the
    base spectrum is steep there, and the 4 s Welch estimate weighs each bin towards its richer side. The fit
    against the model as the estimator sees it gives the stated seat back within its uncertainty, where a fit
    of the closed form to the same estimate is pulled below it."""
    rng = np.random.default_rng(8)
    fs, true = 200.0, seat.SeatModel(1.9, 0.3)
    b, a = scipy.signal.iirpeak(4.5, 3.0, fs=fs)   # the body's bounce, lightly damped
    bases, pads = [], []
    for n in (16.0, 18.0, 20.0, 22.0):
        hits = np.zeros(int(n * fs))
        hits[(np.arange(1.0, n - 6.0, 0.9) * fs).astype(int)] = 40.0   # bars every 0.9 s, then a run-out
        base = scipy.signal.lfilter(b, a, hits)
        pad = seat.pad_acceleration(true, base, fs)
        bases.append(base + 0.01 * rng.standard_normal(base.size))
        pads.append(pad + 0.01 * rng.standard_normal(base.size))
    est = seat.h1_estimate(bases, pads, fs)
    fit = seat.fit_seat(est)
    assert abs(fit.model.natural_frequency_hz - 1.9) < 3.0 * fit.std[0]
    assert abs(fit.model.damping_ratio - 0.3) < 3.0 * fit.std[1]
    assert fit.model.natural_frequency_hz == pytest.approx(1.9, rel=0.005)
    closed = seat.fit_seat({k: v for k, v in est.items() if k != "bases"})
    assert abs(closed.model.natural_frequency_hz - 1.9) > abs(fit.model.natural_frequency_hz - 1.9)


@pytest.mark.parametrize("progressive", [False, True])
def test_a_batch_of_half_cars_with_and_without_a_seat_rides_each_as_a_batch_of_its_own(progressive):
    """The ranking rides the configured truck (no seat, 4 coordinates) in the same batch as the seated one
    (5): the contact solver takes each size by itself, the law integrator pads the smaller half-car with
    states that stay zero. Every run's response must be that of its own batch."""
    from dataclasses import replace

    from forkride.ride import runs, track
    from forkride.tirelaw import TireLaw, linear

    study, seated = _truck()
    bare = replace(seated, seat_natural_frequency_hz=0.0, seat_damping_ratio=0.0, seat_mass_kg=0.0)
    spec = replace(track.from_config(study.ranking.track), bars=2, run_out_s=0.5)  # a short record
    laws = ((TireLaw(K=3e7, n=1.4, C=2500.0, p=0.0), TireLaw(K=2e7, n=1.4, C=1700.0, p=0.0)) if progressive
            else (linear(seated.k_wf, seated.c_wf), linear(seated.k_wr, seated.c_wr)))
    fs, radii, speeds = 1000.0, (0.32, 0.255), [0.9, 1.1, 1.0]
    nt = track.samples(spec, speeds, fs, seated.wheelbase_m, radii)
    mixed = runs.simulate_runs([seated, seated, bare], spec, speeds, fs, radii, laws=[laws] * 3, nt=nt)
    alone = [runs.simulate_runs([seated, seated], spec, speeds[:2], fs, radii, laws=[laws] * 2, nt=nt),
             runs.simulate_runs([bare], spec, speeds[2:], fs, radii, laws=[laws], nt=nt)]
    assert np.abs(mixed.seat_acc[2]).max() > 0.1  # the bare truck's seat point moves over the bars
    for name in ("seat_acc", "com_acc", "force_max", "lift_off", "window"):
        got, want = getattr(mixed, name), np.concatenate([getattr(r, name) for r in alone])
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.abs(want).max(), err_msg=name)
