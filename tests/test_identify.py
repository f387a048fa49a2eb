"""Identification against the synthesiser's known truth, the paper's Table 1 and analytic values."""

import dataclasses

import numpy as np
import pytest

from forkride import exports, identify
from forkride.identify import bounce
from forkride.exports import readers
from forkride.errors import InputError
from forkride.identify.methods import eq5_damping, eq6_stiffness, eq7_restitution, paper_method
from forkride.identify.segment import find_impacts

G = bounce.STANDARD_GRAVITY
K_TOL, C_TOL = 0.02, 0.08  # issue 2 acceptance: recommended k within 2 %, c within 8 %

# Paper Table 1: (position, mass kg, k N/m, c N s/m), drop height 0.25 m
TABLE1 = [("front", 58.1, 2.053e6, 2497.0), ("rear", 30.0, 1.570e6, 1661.0)]

# The acceptance grid (issue 2): k 1-3 MN/m, c 0.9-3.5 kN s/m, m 30 / 58.1 kg, h 0.2-0.3 m,
# fs 12.8-51.2 kHz, noise 0-2 m/s^2 r.m.s., high-pass 0.3-1 Hz, exported in g or m/s^2 and read
# back through the delimited, PULSE and UFF 58b readers in turn. The first six rows are the
# corners of the (k, c) box and the two Table 1 tires; the rest were drawn once with
# numpy.random.default_rng(20260513) and written out. Noise seed = row number.
#   k N/m,    c N s/m, m kg,  h m,   fs Hz, noise, HP Hz, unit
GRID = [
    (1.000e6, 3500.0, 30.0, 0.209, 12800, 2.00, 0.30, "g"),
    (3.000e6, 900.0, 58.1, 0.266, 25600, 1.28, 1.00, "m/s^2"),
    (1.000e6, 900.0, 58.1, 0.288, 51200, 1.06, 0.58, "g"),
    (3.000e6, 3500.0, 30.0, 0.209, 12800, 0.34, 0.60, "m/s^2"),
    (2.053e6, 2497.0, 58.1, 0.286, 25600, 0.00, 0.77, "g"),
    (1.570e6, 1661.0, 30.0, 0.232, 51200, 1.36, 0.31, "m/s^2"),
    (2.056e6, 2396.0, 30.0, 0.282, 12800, 0.47, 0.83, "g"),
    (1.603e6, 3498.0, 58.1, 0.233, 25600, 1.60, 0.80, "m/s^2"),
    (2.879e6, 3101.0, 30.0, 0.294, 51200, 2.00, 0.58, "g"),
    (1.632e6, 1058.0, 58.1, 0.201, 12800, 0.61, 0.62, "m/s^2"),
    (2.039e6, 3420.0, 30.0, 0.272, 25600, 1.62, 0.48, "g"),
    (1.604e6, 3172.0, 58.1, 0.220, 51200, 1.84, 0.74, "m/s^2"),
    (2.644e6, 3138.0, 30.0, 0.219, 12800, 0.00, 0.43, "g"),
    (2.029e6, 1365.0, 58.1, 0.213, 25600, 1.89, 0.35, "g"),
    (1.589e6, 3457.0, 30.0, 0.271, 51200, 1.12, 0.99, "m/s^2"),
    (2.072e6, 1673.0, 58.1, 0.291, 12800, 0.83, 0.89, "m/s^2"),
    (1.344e6, 1862.0, 30.0, 0.255, 25600, 2.00, 0.33, "g"),
    (1.642e6, 1849.0, 58.1, 0.246, 51200, 0.65, 0.66, "g"),
    (2.716e6, 1604.0, 30.0, 0.293, 12800, 0.16, 0.57, "m/s^2"),
    (2.411e6, 1977.0, 58.1, 0.236, 25600, 1.84, 0.67, "m/s^2"),
    (2.058e6, 2447.0, 30.0, 0.225, 51200, 0.00, 0.38, "g"),
    (1.418e6, 3280.0, 58.1, 0.241, 12800, 1.53, 0.98, "g"),
    (1.515e6, 1551.0, 30.0, 0.290, 25600, 0.50, 0.55, "m/s^2"),
    (2.942e6, 3156.0, 58.1, 0.249, 51200, 0.15, 0.40, "m/s^2"),
]


def grid_record(i, directory):
    """Grid row ``i`` synthesised, exported in its unit and read back (format by row)."""
    k, c, m, h, fs, noise, hp, unit = GRID[i]
    rec = bounce.synthesise(k, c, m, h, fs_hz=fs, noise_rms=noise, highpass_hz=hp, units=unit, seed=i)
    path = directory / f"grid_{i:02d}"
    [lambda: exports.write_delimited(path, rec, delimiter=";", decimal=",", units=unit),
     lambda: exports.write_pulse(path, rec, units=unit),
     lambda: exports.write_uff(path, rec, binary=True, units=unit)][i % 3]()
    return readers.read(path)


def _rel(x, truth):
    return abs(x / truth - 1.0)


@pytest.mark.parametrize("i", range(len(GRID)))
def test_acceptance_grid_recommended_within_tolerance(tmp_path, i):
    k, c, m, h, fs, noise, hp, unit = GRID[i]
    rec = grid_record(i, tmp_path)
    assert rec.unit_in_file == unit
    res = identify.identify_record(rec, m, h)
    r = res["recommended"]
    assert _rel(r["k"], k) < K_TOL, (r, k)
    assert _rel(r["c"], c) < C_TOL, (r, c)
    assert r["method"] == "waveform"
    wf = res["methods"]["waveform"]
    assert wf["k_ci95"][1] - wf["k_ci95"][0] < 0.02 * k and wf["c_ci95"][1] - wf["c_ci95"][0] < 0.1 * c
    assert 0 <= wf["nrmse"] < 0.02
    assert wf["residual_rms_m_per_s2"] == pytest.approx(noise, rel=0.1, abs=0.01)  # residual = noise
    # the AC-coupling corner read from the first free fall (-g exp(-2 pi f_c t))
    assert res["highpass_hz_free_fall"] == pytest.approx(hp, rel=0.05)
    assert wf["highpass_hz_modelled"] == res["highpass_hz_free_fall"]
    # the flight-time method, independent of the pulse shape, within 8 % / 15 %: it rests on the
    # push-only lift-off, a kink into the flight level that the noise blurs at the weak impacts
    assert _rel(res["methods"]["impacts"]["k"], k) < 0.08 and _rel(res["methods"]["impacts"]["c"], c) < 0.15


@pytest.mark.parametrize("fmt", ["delimited", "pulse", "uff58", "uff58b"])
@pytest.mark.parametrize("pos,m,k,c", TABLE1)
def test_table1_through_every_format(tmp_path, fmt, pos, m, k, c):
    rec = bounce.synthesise(k, c, m, 0.25, fs_hz=25600, noise_rms=1.0, highpass_hz=0.7, units="g", seed=7)
    p = tmp_path / f"{pos}.{fmt}"
    {"delimited": lambda: exports.write_delimited(p, rec, delimiter="\t", decimal=",", units="g"),
     "pulse": lambda: exports.write_pulse(p, rec, units="g"),
     "uff58": lambda: exports.write_uff(p, rec, units="g"),
     "uff58b": lambda: exports.write_uff(p, rec, binary=True, units="g")}[fmt]()
    got = readers.read(p)
    assert got.fmt == fmt
    res = identify.identify_record(got, m, 0.25)
    assert _rel(res["recommended"]["k"], k) < K_TOL
    assert _rel(res["recommended"]["c"], c) < C_TOL
    assert res["natural_frequency_hz"] == pytest.approx(np.sqrt(k / m) / (2 * np.pi), rel=0.01)


def test_segmentation_matches_kinematics():
    m, k, c = 30.0, 1.570e6, 1661.0
    for fs in (12800, 51200):
        rec = bounce.synthesise(k, c, m, 0.25, fs_hz=fs, noise_rms=2.0, highpass_hz=1.0, pre_trigger_s=0.05)
        kin = bounce.simulate_kinematics(k, c, m, 0.25, t_release_s=0.05)
        imps = find_impacts(rec)
        assert len(imps) >= 6
        for i in range(5):
            assert imps[i]["start_s"] == pytest.approx(kin.t_touch[i], abs=1.0 / fs)
            # a push-only lift-off is a kink into the flight level, not a jump: located by extrapolating
            # the flank, to a few samples on the strong impacts and 0.25 ms on the weak ones
            tol = 2.5 / fs if i < 3 else 2.5e-4
            assert imps[i]["contact_time_s"] == pytest.approx(kin.contact_time_s[i], abs=tol)
            # g t_f / 2: the mean of the lift-off and the next touchdown speed
            v_mean = 0.5 * (kin.v_rebound[i] + kin.v_touch[i + 1])
            assert imps[i]["rebound_speed_m_per_s"] == pytest.approx(v_mean, rel=0.01)
    # a tire that pulls (the paper's rule): the jump back from the tensile dip, to a sample or two
    rec = bounce.synthesise(k, c, m, 0.25, fs_hz=25600, noise_rms=2.0, highpass_hz=1.0, rule="paper")
    kin = bounce.simulate_kinematics(k, c, m, 0.25, t_release_s=0.05, rule="paper")
    imps = find_impacts(rec)
    for i in range(5):
        assert imps[i]["contact_time_s"] == pytest.approx(kin.contact_time_s[i], abs=1.5 / 25600)


def test_eq5_eq6_invert_the_gravity_free_contact():
    # Eq. 5-6 are exact for a contact without gravity: dT = pi / omega_d, eps = exp(-c dT / 2m)
    for _, m, k, c in TABLE1:
        dt = np.pi / np.sqrt(k / m - (c / (2 * m)) ** 2)
        eps = np.exp(-c * dt / (2 * m))
        assert eq6_stiffness(eps, dt, m) == pytest.approx(k, rel=1e-12)
        assert eq5_damping(eps, dt, m) == pytest.approx(c, rel=1e-12)


def test_eq7_and_paper_method_as_published():
    h0, n, eps = 0.25, 8, 0.7
    dt = eps**n * np.sqrt(h0 / G * (np.pi**2 + np.log(eps) ** 2))  # Eq. 7 forward
    assert eq7_restitution(dt, n, h0) == pytest.approx(eps, rel=1e-10)
    impacts = [{"contact_time_s": dt}] + [{"contact_time_s": 2 * dt}] * (n - 1)
    out = paper_method(impacts, 58.1, h0)
    assert out["n_bounces"] == n and out["eps"] == pytest.approx(eps, rel=1e-10)
    assert out["k"] == pytest.approx(58.1 * (np.pi / dt) ** 2 * (1 + (np.log(eps) / np.pi) ** 2), rel=1e-10)
    assert out["c"] == pytest.approx(-2 * 58.1 * np.log(eps) / dt, rel=1e-10)
    with pytest.raises(ValueError, match="no solution"):
        eq7_restitution(1.0, 3, h0)  # a 1 s contact from 0.25 m is impossible


@pytest.fixture(scope="module")
def front():
    m, k, c = 58.1, 2.053e6, 2497.0
    return m, k, c, bounce.synthesise(k, c, m, 0.25, fs_hz=25600, noise_rms=1.0, seed=1, source="front.csv")


def test_result_is_json_able_and_complete(front):
    from forkride.pipeline.jsonio import dumps

    m, k, c, rec = front
    res = identify.identify_record(rec, m, 0.25)
    assert set(res["methods"]) == {"paper", "impacts", "waveform"}
    for meth in res["methods"].values():
        assert {"k", "c", "eps", "contact_time_s", "n_bounces"} <= set(meth)
    assert {"k", "c", "method", "reason"} <= set(res["recommended"])
    assert {"start_s", "end_s", "contact_time_s", "flight_time_s", "rebound_speed_m_per_s"} <= set(res["impacts"][0])
    assert res["n_bounces"] == len(res["impacts"]) >= 5
    assert res["source"] == "front.csv"
    assert '"recommended"' in dumps(res)
    text = identify.format_text(res)
    assert "waveform" in text and "recommended" in text and "MN/m" in text


def test_clipped_impacts_refused(front):
    m, k, c, rec = front
    clipped = dataclasses.replace(rec, a=np.minimum(rec.a, 0.8 * rec.a.max()))
    with pytest.raises(InputError, match="clipped") as exc:
        identify.identify_record(clipped, m, 0.25)
    assert exc.value.source == "front.csv"


def test_fewer_than_two_impacts_refused(front):
    m, k, c, rec = front
    n = int(0.4 * rec.fs)  # release at 0.05 s, touchdown at 0.276 s, next one after 0.6 s
    with pytest.raises(InputError, match="at least two"):
        identify.identify_record(dataclasses.replace(rec, t=rec.t[:n], a=rec.a[:n]), m, 0.25)
    with pytest.raises(InputError, match="no impact"):
        identify.identify_record(dataclasses.replace(rec, a=np.random.default_rng(0).normal(0, 1, len(rec.a))),
                                 m, 0.25)


@pytest.mark.parametrize("k,c,m", [(2.0e8, 3000.0, 58.1), (4.0e4, 300.0, 58.1)])
def test_natural_frequency_outside_band_refused(k, c, m):
    fn = np.sqrt(k / m) / (2 * np.pi)
    assert not 5 <= fn <= 200
    rec = bounce.synthesise(k, c, m, 0.25, fs_hz=51200 if fn > 100 else 12800, noise_rms=1.0,
                            duration_s=6.0 if fn < 5 else 2.5)
    with pytest.raises(InputError) as exc:
        identify.identify_record(rec, m, 0.25)
    assert exc.value.field == "natural frequency"
    reported = float(str(exc.value).split("natural frequency: ")[1].split(" Hz")[0])
    assert reported == pytest.approx(fn, rel=0.15)  # refused on the fallback fit when the waveform fails


@pytest.mark.parametrize("factor", [1 / G, G, 1000.0])
def test_wrong_acceleration_scale_refused(front, factor):
    # g read as m/s^2, m/s^2 read as g, mm/s^2 read as m/s^2: the pulse shape alone gives the same
    # k and c, so the check against the flight times must catch it
    m, k, c, rec = front
    with pytest.raises(InputError) as exc:
        identify.identify_record(dataclasses.replace(rec, a=rec.a * factor), m, 0.25)
    assert exc.value.field == "acceleration scale"


def test_bad_mass_or_height(front):
    m, k, c, rec = front
    for mass, h in [(0.0, 0.25), (58.1, -1.0), (float("nan"), 0.25)]:
        with pytest.raises(InputError):
            identify.identify_record(rec, mass, h)


def test_combine_repeat_drops():
    m, k, c = 30.0, 1.570e6, 1661.0
    results = [identify.identify_record(
        bounce.synthesise(k, c, m, h, fs_hz=12800, noise_rms=2.0, highpass_hz=0.7, seed=s, source=f"d{s}"), m, h)
        for s, h in [(1, 0.24), (2, 0.25), (3, 0.26)]]
    out = identify.combine_drops(results)
    assert out["n_drops"] == 3 and out["sources"] == ["d1", "d2", "d3"]
    rec = out["recommended"]
    assert rec["method"] == "waveform" and rec["count"] == 3
    assert _rel(rec["k"], k) < K_TOL and _rel(rec["c"], c) < C_TOL
    ks = [r["methods"]["waveform"]["k"] for r in results]
    assert rec["k"] == pytest.approx(np.mean(ks)) and rec["k_std"] == pytest.approx(np.std(ks, ddof=1))
    assert 0 < rec["k_spread_rel"] < 0.01 and "3 of 3" in rec["reason"]
    assert set(out["methods"]) == {"paper", "impacts", "waveform"}
    assert out["methods"]["paper"]["count"] == 3
    with pytest.raises(ValueError):
        identify.combine_drops([])


def test_combined_tire_leaves_out_a_fit_its_own_drop_refused():
    """A drop whose waveform fit failed its own check (here: no convergence, its k 10 % off) votes for
    the flight-time method; the tire's waveform k and c are the mean of the other drops' fits only."""
    m, k, c = 30.0, 1.570e6, 1661.0
    results = [identify.identify_record(
        bounce.synthesise(k, c, m, h, fs_hz=12800, noise_rms=2.0, highpass_hz=0.7, seed=s, source=f"d{s}"), m, h)
        for s, h in [(1, 0.24), (2, 0.25), (3, 0.26)]]
    bad = results[2]
    bad["methods"]["waveform"].update(k=1.1 * bad["methods"]["waveform"]["k"], converged=False)
    bad["recommended"] = {**bad["methods"]["impacts"], "method": "impacts", "reason": "waveform fit not trusted"}
    rec = identify.combine_drops(results)["recommended"]
    good = [r["methods"]["waveform"] for r in results[:2]]
    assert rec["method"] == "waveform" and rec["count"] == 2 and "2 of 3" in rec["reason"]
    assert rec["k"] == pytest.approx(np.mean([q["k"] for q in good]), rel=1e-12)
    assert rec["c"] == pytest.approx(np.mean([q["c"] for q in good]), rel=1e-12)
    assert rec["k_std"] == pytest.approx(np.std([q["k"] for q in good], ddof=1), rel=1e-9)
    assert _rel(rec["k"], k) < K_TOL


def test_validation_trace_figs_4_5(front):
    m, k, c, rec = front
    good = identify.validation_trace(rec, m, 0.25, k, c)
    assert len(good["t"]) == len(good["measured"]) == len(good["simulated"]) == len(rec.a)
    assert good["nrmse"] < 0.01
    # aligned: the peaks of measured and simulated fall within two samples of each other
    assert abs(int(np.argmax(good["measured"])) - int(np.argmax(good["simulated"]))) <= 2
    assert good["highpass_hz"] == pytest.approx(0.7, rel=0.02)
    # a tire 30 % stiffer does not reproduce the record
    bad = identify.validation_trace(rec, m, 0.25, 1.3 * k, c)
    assert bad["nrmse"] > 5 * good["nrmse"]


def test_validation_trace_reuses_the_drops_analysis(front, monkeypatch):
    """One segmentation per drop: given identify_record's result, the trace does not segment again."""
    m, k, c, rec = front
    analysis = identify.identify_record(rec, m, 0.25)
    again = identify.validation_trace(rec, m, 0.25, k, c)
    from forkride.identify import fit

    def no_second_pass(*a, **kw):
        raise AssertionError("segmented again")

    monkeypatch.setattr(fit, "find_impacts", no_second_pass)
    monkeypatch.setattr(fit, "free_fall_highpass_hz", no_second_pass)
    reused = identify.validation_trace(rec, m, 0.25, k, c, analysis=analysis)
    np.testing.assert_array_equal(reused["simulated"], again["simulated"])
    assert reused["highpass_hz"] == again["highpass_hz"]


@pytest.mark.parametrize("case", ["dc_coupled", "hp_7hz", "starts_after_release", "stated_height_wrong"])
def test_sensor_chain_variants(case):
    m, k, c = 58.1, 2.053e6, 2497.0
    hp = {"dc_coupled": None, "hp_7hz": 7.0}.get(case, 0.7)
    rec = bounce.synthesise(k, c, m, 0.25, fs_hz=25600, noise_rms=1.0, highpass_hz=hp, seed=11)
    h_stated = 0.30 if case == "stated_height_wrong" else 0.25
    if case == "starts_after_release":
        n0 = int(0.15 * rec.fs)  # released at 0.05 s: the record misses the release step
        rec = dataclasses.replace(rec, t=rec.t[n0:], a=rec.a[n0:])
    res = identify.identify_record(rec, m, h_stated)
    r = res["recommended"]
    assert _rel(r["k"], k) < K_TOL and _rel(r["c"], c) < C_TOL
    assert res["highpass_hz_free_fall"] == pytest.approx(hp or 0.0, rel=0.05, abs=1e-3)
    if case == "starts_after_release":
        assert res["drop_height_from_record_m"] is None
    else:
        assert res["drop_height_from_record_m"] == pytest.approx(0.25, rel=0.02)


def test_inverted_sensor_refused(front):
    m, k, c, rec = front
    with pytest.raises(InputError) as exc:
        identify.identify_record(dataclasses.replace(rec, a=-rec.a), m, 0.25)
    assert exc.value.field == "polarity"


def test_record_ending_mid_contact_is_still_fitted(front):
    m, k, c, rec = front
    kin = bounce.simulate_kinematics(k, c, m, 0.25, t_release_s=0.05)
    n = int((kin.t_touch[4] + 0.3 * kin.contact_time_s[4]) * rec.fs)  # cut inside the 5th contact
    res = identify.identify_record(dataclasses.replace(rec, t=rec.t[:n], a=rec.a[:n]), m, 0.25)
    assert _rel(res["recommended"]["k"], k) < K_TOL and _rel(res["recommended"]["c"], c) < C_TOL
    assert res["n_bounces"] == 4


def test_paper_method_reports_its_sensitivity_to_n():
    h0, eps, m = 0.25, 0.7, 58.1
    dt = eps**8 * np.sqrt(h0 / G * (np.pi**2 + np.log(eps) ** 2))
    out = paper_method([{"contact_time_s": dt}] * 8, m, h0)
    e7 = eq7_restitution(dt, 7, h0)
    e9 = eq7_restitution(dt, 9, h0)
    assert e7 < eps < e9  # fewer bounces counted -> lower restitution -> more damping
    assert out["c_n_minus_1"] == pytest.approx(eq5_damping(e7, dt, m)) and out["c_n_minus_1"] > out["c"] > out["c_n_plus_1"]
    assert out["k_n_plus_1"] == pytest.approx(eq6_stiffness(e9, dt, m))


def test_a_drop_is_segmented_and_its_release_found_once(front, monkeypatch):
    from forkride.identify import fit

    m, k, c, rec = front
    calls = {"find_impacts": 0, "release_time": 0}
    for name in calls:
        orig = getattr(fit, name)

        def counted(*a, _orig=orig, _name=name, **kw):
            calls[_name] += 1
            return _orig(*a, **kw)

        monkeypatch.setattr(fit, name, counted)
    monkeypatch.setattr("forkride.identify.segment.release_time", fit.release_time)
    identify.identify_record(rec, m, 0.25)
    assert calls == {"find_impacts": 1, "release_time": 1}
