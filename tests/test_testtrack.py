"""The test-track truth (forkride.truck.testtrack) against independent results: the 1-DOF seat's
base-excited transmissibility in closed form, the statics of the truck with its seat, the 4-DOF solve_ivp
reference of the ranking's checks (forkride.ride.law.reference), the first-order high-pass's corner and
the sensor chain's tones; and the truck folder read back by the drop readers."""

from pathlib import Path

import numpy as np
import pytest
import scipy.signal
import yaml

from forkride.exports import readers
from forkride.ride import halfcar, track
from forkride.ride.law import reference as law_reference
from forkride.tirelaw import TireLaw, cubic_stiffening, linear
from forkride.truck import testtrack as tt
from forkride.truck.testtrack.ride import _Floor

CFG = yaml.safe_load((Path(__file__).resolve().parents[1] / "config.yaml").read_text())
TIRES = CFG["reference_tires"]
RADII = (TIRES["front"]["diameter_m"] / 2, TIRES["rear"]["diameter_m"] / 2)
MOUNT = {"k_front_n_per_m": 2.0e7, "c_front_n_s_per_m": 2.0e4, "k_rear_n_per_m": 5.0e6, "c_rear_n_s_per_m": 5.0e3}
SEAT = tt.SeatTruth(natural_frequency_hz=1.9, damping_ratio=0.3, mass_kg=75.0)


def truck(case):
    vehicle = {**CFG["vehicle"], "mount": MOUNT, "seat_behind_front_axle_m": 0.95}
    return halfcar.params_from_config(vehicle, case, TIRES["front"], TIRES["rear"])


def linear_laws(p):
    return linear(p.k_wf, p.c_wf), linear(p.k_wr, p.c_wr)


def spec(**kw):
    base = dict(bars=2, first_bar_m=1.0, spacing_m=0.8, height_m=0.0045, width_m=0.025)
    return track.TrackSpec(**{**base, **kw})


def test_seat_pad_over_seat_base_is_the_base_excited_transmissibility():
    """Pad over base by H1 (csd / welch) from a long ride over a random floor (linear, well-damped tires in
    contact throughout, bars of 0.2 mm) against the closed form
    |H| = sqrt((1 + (2 z r)^2) / ((1 - r^2)^2 + (2 z r)^2)) where the floor excites and coherence is high."""
    p = truck("unloaded")
    fs, v = 100.0, 2.5
    laws = (linear(p.k_wf, 3.0e4), linear(p.k_wr, 3.0e4))  # damped body modes: a base spectrum without spikes
    floor = tt.smooth_floor(-55.0, 20.0, 64e-6, np.random.default_rng(7))
    out = tt.simulate_test_ride(p, laws, spec(height_m=0.0002), v, RADII, seat=SEAT, fs_hz=fs, pre_roll_s=20.0,
                                run_out_s=1.0, floor=floor, rtol=1e-5, atol=1e-8)  # loose: a spectral check
    assert not out["lift_off"] and out["switches"] == 0
    x, y = out["seat_base"], out["seat_pad"]
    f, pxy = scipy.signal.csd(x, y, fs=fs, nperseg=1024)
    _, pxx = scipy.signal.welch(x, fs=fs, nperseg=1024)
    _, coh = scipy.signal.coherence(x, y, fs=fs, nperseg=1024)
    r = f / SEAT.natural_frequency_hz
    z = SEAT.damping_ratio
    closed = np.sqrt((1 + (2 * z * r) ** 2) / ((1 - r**2) ** 2 + (2 * z * r) ** 2))
    # the floor excites up to 2.83 cycle/m (ISO 8608's band) x v
    use = (coh > 0.99) & (f > 0.5) & (f < 0.8 * track.ISO8608_BAND[1] * v)
    # the resonance, the crossover (|H| = 1 at r = sqrt 2) and the isolation above it are all held
    assert np.any(use & (abs(r - 1) < 0.1)) and np.any(use & (r > 2.5)) and np.count_nonzero(use) >= 40
    err = np.abs(np.abs(pxy / pxx)[use] / closed[use] - 1)
    # the estimate's own bias (leakage over 0.1 Hz bins of a 25 s transient) stays below 8 % in any bin
    assert np.median(err) < 0.02 and err.max() < 0.08


def test_seat_pad_is_the_seat_filter_of_the_seat_base_in_time():
    """Over the bars (loaded, 4.5 mm): the pad equals (2 z w s + w^2) / (s^2 + 2 z w s + w^2), the 1-DOF
    base-excited seat, driven from rest by the simulated seat base (scipy.signal.lsim)."""
    p = truck("loaded")
    out = tt.simulate_test_ride(p, linear_laws(p), spec(), 0.9, RADII, seat=SEAT, fs_hz=2000.0, pre_roll_s=0.5,
                                run_out_s=1.0)
    w, z = 2 * np.pi * SEAT.natural_frequency_hz, SEAT.damping_ratio
    _, pad, _ = scipy.signal.lsim(([2 * z * w, w * w], [1.0, 2 * z * w, w * w]), out["seat_base"], out["t"])
    np.testing.assert_allclose(out["seat_pad"], pad, atol=2e-3 * np.abs(pad).max())
    assert np.abs(out["seat_pad"]).max() < 0.8 * np.abs(out["seat_base"]).max()


@pytest.mark.parametrize("case", ["unloaded", "loaded"])
def test_static_equilibrium_at_rest_and_the_seat_weight_on_the_axles(case):
    """The truck with its seat at rest on the level floor: nothing moves until the front tire touches the
    first bar at pre_roll_s (progressive tires unloaded, off-family ones loaded), and the static tire loads
    balance the weights of the model's masses (seat included) in force and in moment."""
    p = truck(case)
    P = np.array(halfcar.static_tire_loads_n(p))
    if case == "unloaded":
        laws = (TireLaw(K=P[0] / 0.012**1.5, n=1.5, C=P[0] / 0.012**1.5 * 0.6, p=1.5),
                TireLaw(K=P[1] / 0.01**1.3, n=1.3, C=2.0e4, p=0.5))
    else:
        laws = (cubic_stiffening(TIRES["front"]["k_n_per_m"], 2500.0), linear(p.k_wr, p.c_wr))
    # atol 1e-15: the integrator's own error at rest stays far below the 1e-9 checked
    out = tt.simulate_test_ride(p, laws, spec(bars=1), 1.2, RADII, seat=SEAT, fs_hz=1000.0, pre_roll_s=1.5,
                                run_out_s=0.05, atol=1e-15)
    rest = out["t"] <= 1.5
    for key in ("seat_base", "seat_pad", "com"):
        assert np.abs(out[key][rest]).max() < 1e-9
    hit = (out["t"] > 1.5) & (out["t"] < 1.52)
    assert np.abs(out["seat_base"][hit]).max() > 1e-3  # and the bar is met then, not later
    # statics, from the model's own mass matrix: gravity on a rigid lift and a rigid pitch of the whole
    mdl = tt.coupled_model(p, SEAT)
    g = halfcar.G
    e = p.seat_offset_m
    lift = np.array([0.0, 1.0, 1.0, 1.0, 1.0])
    pitch = np.array([1.0, 0.0, -p.l_f, p.l_r, e])
    for mode in (lift, pitch):
        assert np.allclose(mdl.K0 @ mode, 0.0, atol=1e-6 * np.abs(mdl.K0).max())  # rigid: no spring stretched
        np.testing.assert_allclose(mode @ mdl.W.T @ mdl.static_load, g * mode @ mdl.M @ lift, rtol=1e-12,
                                   atol=1e-9 * mdl.static_load.sum())
    total = p.body_mass_kg + p.front_wheel_mass_kg + p.rear_wheel_mass_kg
    np.testing.assert_allclose(mdl.static_load.sum(), g * total, rtol=1e-12)
    assert mdl.M[4, 4] == SEAT.mass_kg and np.isclose(mdl.M[1, 1], p.body_mass_kg - SEAT.mass_kg)


# the state space's transfer function has a numerator coefficient of rounding size, which scipy trims
@pytest.mark.filterwarnings("ignore::scipy.signal.BadCoefficients")
def test_two_stage_seat_is_the_base_excited_2dof_in_the_coupled_model():
    """A driver (45 kg) on a 5 Hz cushion on a 1.9 Hz suspension (30 kg seat top): the seat block of the coupled
    model (its matrices as solve_ivp rides them, scipy.signal.freqresp of the state space in coordinates
    relative to the base, base acceleration in, the driver's out) and the class's transmissibility, against
    the 2-DOF's dynamic stiffness solved directly, [Z1 + Z2 - w^2 m1, -Z2; -Z2, Z2 - w^2 m2] x = [Z1 y, 0]."""
    seat = tt.TwoStageSeatTruth(natural_frequency_hz=1.9, damping_ratio=0.3, frame_mass_kg=30.0,
                                driver_mass_kg=45.0, cushion_frequency_hz=5.0, cushion_damping_ratio=0.15)
    m1, m2, m = 30.0, 45.0, 75.0
    w1, w2 = 2 * np.pi * 1.9, 2 * np.pi * 5.0
    k1, c1, k2, c2 = m * w1**2, 2 * 0.3 * m * w1, m2 * w2**2, 2 * 0.15 * m2 * w2
    f = np.linspace(0.2, 20.0, 200)
    w = 2 * np.pi * f
    z1, z2 = k1 + 1j * w * c1, k2 + 1j * w * c2
    D = np.array([[z1 + z2 - w**2 * m1, -z2], [-z2, z2 - w**2 * m2]]).transpose(2, 0, 1)
    closed = np.linalg.solve(D, np.stack([z1, np.zeros_like(z1)], axis=-1)[..., None])[:, 1, 0]
    mdl = tt.coupled_model(truck("loaded"), seat)
    Ms, Cs, Ks = (a[4:, 4:] for a in (mdl.M, mdl.C0, mdl.K0))
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-np.linalg.solve(Ms, Ks), -np.linalg.solve(Ms, Cs)]])
    B = np.array([[0.0], [0.0], [-1.0], [-1.0]])  # M z'' + C z' + K z = -M 1 y''
    _, H = scipy.signal.freqresp(scipy.signal.StateSpace(A, B, A[3:4], [[0.0]]), w)  # x2'' = z2'' + y''
    np.testing.assert_allclose(H, closed, rtol=1e-9)
    assert np.array_equal(mdl.Y[2], np.eye(6)[5])  # the seat pad records the driver
    np.testing.assert_allclose(seat.transmissibility(f), closed, rtol=1e-9)
    # a second mode: above the suspension's resonance the pad departs from one suspension (SeatTruth's closed form)
    one = tt.SeatTruth(natural_frequency_hz=1.9, damping_ratio=0.3, mass_kg=m).transmissibility(f)
    assert np.max(abs(closed / one)[(f > 3) & (f < 10)]) > 1.4
    # the seat rides on the body at the seat point: a rigid lift stretches nothing, the body lost the seat's mass
    p = truck("loaded")
    assert np.allclose(mdl.K0 @ [0.0, 1, 1, 1, 1, 1], 0.0, atol=1e-9 * np.abs(mdl.K0).max())
    assert np.allclose(mdl.C0 @ [1.0, 0, -p.l_f, p.l_r, p.seat_offset_m, p.seat_offset_m], 0.0,
                       atol=1e-9 * np.abs(mdl.C0).max())
    assert np.isclose(mdl.M[1, 1], p.body_mass_kg - m) and np.allclose(np.diag(mdl.M)[4:], [m1, m2])


def test_without_seat_mass_the_seat_base_is_the_4dof_reference():
    """Point bars (the same first-order hold as the law reference's input): no seat, and a seat of 1 g, give
    the reference_run's seat and centre-of-mass accelerations, the loaded truck's bounces too."""
    p = truck("loaded")
    laws = linear_laws(p)
    fs, v = 1000.0, 0.9
    sp = spec(geometry="point", run_out_s=1.0)
    runs = track.build_runs(sp, [v], fs, p.wheelbase_m, RADII)
    ref = law_reference.reference_run(p, laws, runs.r[runs.road[0]], fs)
    tiny = tt.SeatTruth(natural_frequency_hz=1.9, damping_ratio=0.3, mass_kg=1e-3)
    peak = np.abs(ref["acc"][0]).max()
    for seat, tol in ((None, 1e-6), (tiny, 1e-5)):
        out = tt.simulate_test_ride(p, laws, sp, v, RADII, seat=seat, fs_hz=fs, pre_roll_s=sp.first_bar_m / v,
                                    run_out_s=1.0)
        n = min(out["t"].size, ref["acc"].shape[1]) - 2
        np.testing.assert_allclose(out["seat_base"][:n], ref["acc"][0, :n], atol=tol * peak)
        np.testing.assert_allclose(out["com"][:n], ref["acc"][1, :n], atol=tol * peak)
        assert out["switches"] == ref["switches"]
        assert (seat is None) == (out["seat_pad"] is None)
    assert ref["switches"] > 0


def _amplitude(x, fs, f):
    """Amplitude and phase of the tone at f in x by least squares."""
    t = np.arange(x.size) / fs
    A = np.column_stack([np.sin(2 * np.pi * f * t), np.cos(2 * np.pi * f * t)])
    (s, c), *_ = np.linalg.lstsq(A, x, rcond=None)
    return np.hypot(s, c), np.arctan2(c, s)


def test_sensor_chain_ac_corner_and_engine_tones():
    fs, fc = 500.0, 0.5
    rng = np.random.default_rng(3)
    t = np.arange(int(60 * fs)) / fs
    quiet = dict(noise_rms_m_s2=0.0, engine_amp_m_s2=0.0, ac_corner_hz=fc)
    for f, expect in ((fc, 1 / np.sqrt(2)), (10 * fc, 10 / np.sqrt(101))):  # |H| = r / sqrt(1 + r^2)
        y = tt.sensor_chain(np.sin(2 * np.pi * f * t), fs, rng, **quiet)
        amp, ph = _amplitude(y[t.size // 2:], fs, f)
        assert abs(amp / expect - 1) < 2e-3
        assert abs(np.angle(np.exp(1j * (ph - _amplitude(np.sin(2 * np.pi * f * t[t.size // 2:]), fs, f)[1])))
                   - np.arctan(fc / f)) < 5e-3  # a first-order high-pass leads by atan(fc / f)
    y = tt.sensor_chain(np.zeros(t.size), fs, rng, engine_hz=27.0, engine_amp_m_s2=0.3, engine_harmonics=(1.0, 0.4),
                        noise_rms_m_s2=0.02, ac_corner_hz=fc)
    f, pxx = scipy.signal.periodogram(y, fs=fs, window="hann")
    top = f[np.argsort(pxx)[::-1]]
    assert abs(top[0] - 27.0) <= f[1] and any(abs(ft - 54.0) <= f[1] for ft in top[:4])
    a1, a2 = _amplitude(y, fs, 27.0)[0], _amplitude(y, fs, 54.0)[0]
    assert abs(a1 / 0.3 - 1) < 0.02 and abs(a2 / 0.12 - 1) < 0.05
    rest = y.copy()  # the noise: what the two tones leave
    for fk in (27.0, 54.0):
        amp, ph = _amplitude(rest, fs, fk)
        rest = rest - amp * np.sin(2 * np.pi * fk * t + ph)
    assert abs(rest.std() / 0.02 - 1) < 0.05
    with pytest.raises(ValueError, match="Nyquist"):
        tt.sensor_chain(np.zeros(100), 100.0, rng, engine_hz=27.0)


@pytest.mark.parametrize("fmt", ["csv", "csv-eu", "tsv-rate", "pulse", "uff58"])
def test_truck_folder_read_back_by_channel_name_and_number(tmp_path, fmt):
    rng = np.random.default_rng(11)
    base, pad = rng.normal(0.0, 1.0, 1500), rng.normal(0.0, 0.5, 1500)
    rides = [{"file": f"a.{tt.FORMATS[fmt]}", "load_case": "unloaded", "speed_m_per_s": 0.8, "fs_hz": 500.0,
              "seat_base": base, "seat_pad": pad},
             {"file": f"b.{tt.FORMATS[fmt]}", "load_case": "loaded", "speed_m_per_s": 1.1, "fs_hz": 500.0,
              "seat_base": base, "seat_pad": pad, "pad_first": True, "by_number": True},
             {"file": f"c.{tt.FORMATS[fmt]}", "load_case": "loaded", "speed_m_per_s": 0.95, "fs_hz": 500.0,
              "seat_base": base}]
    man = tt.write_truck_folder(tmp_path, rides, truck_name="Test truck", tires="cushionline",
                                seat_behind_front_axle_m=0.95, seat_text="A seat", fmt=fmt)
    assert yaml.safe_load((tmp_path / "truck.yaml").read_text()) == man
    assert man["rides"][1]["channels"] == {"seat_base": 2, "seat_pad": 1}
    assert man["rides"][2]["channels"] == {"seat_base": "floor Z"}
    for entry in man["rides"]:
        for key, want in (("seat_base", base), ("seat_pad", pad)):
            if key not in entry["channels"]:
                continue
            rec = readers.read(tmp_path / entry["file"], channel=entry["channels"][key])
            assert rec.fs == 500.0 and rec.channel.startswith(tt.CHANNEL_NAMES[key])
            np.testing.assert_allclose(rec.a, want, rtol=6e-6, atol=1e-6 * np.abs(want).max())
    two = readers.open_export(tmp_path / man["rides"][0]["file"])
    assert len(two.names) == 2
    with pytest.raises(readers.ChannelChoiceError):
        two.record(None)
    np.testing.assert_allclose(readers.read(tmp_path / man["rides"][0]["file"], channel=2).a, pad, rtol=6e-6,
                               atol=1e-6)


def test_rolling_bars_in_closed_form_are_the_ranking_tracks_wheel_centre_path():
    """The simulator's own floor input (closed form, piece by piece) against forkride.ride.track.bar_height
    and its slope against finite differences, under both wheels, and the first touch at pre_roll_s."""
    sp = spec(bars=3)
    edges = track.bar_edges(sp)
    v, L, pre = 0.9, 1.354, 1.2
    fl = _Floor(sp, edges, v, RADII, L, pre, 1000.0, None, t_end=6.0)
    t = np.linspace(0.0, 6.0, 60001)
    cuts = np.concatenate([[0.0], fl.breaks, [6.0]])
    r, rd = np.empty((2, t.size)), np.empty((2, t.size))
    for ta, tb in zip(cuts[:-1], cuts[1:]):
        k = (t >= ta) & (t < tb) if tb < 6.0 else (t >= ta)
        r[:, k], rd[:, k] = fl.at(t[k], fl.branch(0.5 * (ta + tb)))
    x0 = edges[0] - np.sqrt(2 * RADII[0] * sp.height_m - sp.height_m**2) - v * pre
    for w, off in enumerate((0.0, L)):
        want = track.bar_height(x0 + v * t - off, edges, sp, RADII[w])
        np.testing.assert_allclose(r[w], want, atol=1e-15)
        smooth = np.abs(np.gradient(want, t) - rd[w])[2:-2]
        assert np.median(smooth) < 1e-9 and np.count_nonzero(smooth > 1e-4) <= 4 * 4 * sp.bars  # kinks only
    assert np.all(r[0][t < pre] == 0) and r[0][np.searchsorted(t, pre) + 5] > 0
