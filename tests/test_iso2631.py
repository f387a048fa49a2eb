"""ISO 2631-1 weightings against ISO 8041-1 Annex B, metrics against analytic signals, EU exposure."""

import math

import numpy as np
import pytest

from forkride.evaluate import iso2631
from forkride.errors import InputError
from forkride.contracts import AccelerationRecord

# ISO 8041-1:2017 Annex B (domain notes section 5), exact one-third-octave centres 10^(n/10) Hz.
WK = [(0, 0.4825), (4, 0.6335), (6, 0.9648), (7, 1.039), (8, 1.054), (10, 0.9884), (13, 0.6373),
      (16, 0.3160), (20, 0.08873)]
WD = [(0, 1.011), (3, 0.8913), (6, 0.5143), (10, 0.2017), (20, 0.01414)]


@pytest.mark.parametrize("n,value", WK)
def test_wk_annex_b(n, value):
    assert abs(iso2631.weighting_response(10 ** (n / 10), "Wk")) == pytest.approx(value, rel=1e-3)


@pytest.mark.parametrize("n,value", WD)
def test_wd_annex_b(n, value):
    assert abs(iso2631.weighting_response(10 ** (n / 10), "Wd")) == pytest.approx(value, rel=1e-3)


def test_weightings_at_100_rad_s():
    f = 100 / (2 * math.pi)
    assert abs(iso2631.weighting_response(f, "Wk")) == pytest.approx(0.7718, rel=1e-3)
    assert abs(iso2631.weighting_response(f, "Wd")) == pytest.approx(0.1261, rel=1e-3)


@pytest.mark.parametrize("fs", [256.0, 2000.0])
@pytest.mark.parametrize("n,value", WK[:8])
def test_applied_weighting_holds_annex_b_at_the_sample_rates_used(fs, n, value):
    """A tone through the realised weighting: gain within 0.1 % of Annex B and the analytic phase."""
    f = 10 ** (n / 10)
    t = np.arange(int(40 * fs)) / fs
    y = iso2631.apply_weighting(np.sin(2 * np.pi * f * t), fs, "Wk")
    H = iso2631.weighting_response(f, "Wk")
    mid = (t > 15) & (t < 35)  # past the switch-on transient of the 0.4 Hz high-pass
    expect = abs(H) * np.sin(2 * np.pi * f * t[mid] + np.angle(H))
    assert np.sqrt(np.mean(y[mid] ** 2)) * math.sqrt(2) == pytest.approx(value, rel=1e-3)
    assert np.abs(y[mid] - expect).max() < 1e-4


def test_weighting_is_causal_and_ignores_offsets():
    fs = 1000.0
    x = np.zeros(20000)
    x[10000] = 1.0
    y = iso2631.apply_weighting(x + 9.81, fs, "Wk")
    y0 = iso2631.apply_weighting(x, fs, "Wk")
    np.testing.assert_allclose(y, y0, atol=1e-12)
    # mean removal leaves a 1/N baseline before the impulse: nothing of the impulse arrives early
    assert np.abs(y0[:9990]).max() < 1e-3 * np.abs(y0).max()


def test_metrics_of_a_steady_sinusoid():
    fs, f, A, T = 1000.0, 6.31, 1.0, 60.0
    t = np.arange(int(T * fs)) / fs
    r = iso2631.evaluate(A * np.sin(2 * np.pi * f * t), fs, "Wk")
    g = abs(iso2631.weighting_response(f, "Wk")) * A
    assert r["a_w_m_s2"] == pytest.approx(g / math.sqrt(2), rel=2e-3)
    # a tone switched on abruptly overshoots a few % in the weighting's transient: crest just above sqrt 2
    assert math.sqrt(2) <= r["crest_factor"] < 1.05 * math.sqrt(2)
    assert r["vdv_m_s175"] == pytest.approx(g * (3 * T / 8) ** 0.25, rel=2e-3)
    assert r["mtvv_m_s2"] == pytest.approx(g / math.sqrt(2), rel=3e-2)  # same switch-on transient
    assert r["basic_method_adequate"]


def test_mtvv_of_a_burst_is_its_rms_and_exceeds_a_w():
    fs = 1000.0
    t = np.arange(int(30 * fs)) / fs
    x = np.where((t > 10) & (t < 13), np.sin(2 * np.pi * 10 * t), 0.0)
    aw = iso2631.apply_weighting(x, fs, "Wk")
    rr = iso2631.running_rms(aw, fs)
    g = abs(iso2631.weighting_response(10.0, "Wk"))
    assert rr.max() == pytest.approx(g / math.sqrt(2), rel=1e-2)
    r = iso2631.evaluate(x, fs)
    assert r["mtvv_to_a_w"] == pytest.approx(math.sqrt(30 / 3), rel=2e-2)
    assert not r["basic_method_adequate"]


def test_running_rms_linear_window_is_exact():
    fs = 100.0
    aw = np.zeros(500)
    aw[200:250] = 2.0  # 0.5 s of 2 m/s^2
    rr = iso2631.running_rms(aw, fs, 1.0)
    assert rr.max() == pytest.approx(math.sqrt(4 * 0.5), rel=1e-12)
    ex = iso2631.running_rms(np.full(5000, 3.0), fs, 1.0, method="exponential")
    assert ex[-1] == pytest.approx(3.0, rel=1e-9)


@pytest.mark.parametrize("a_v,expect", [
    (0.2, ["not uncomfortable"]),
    (0.4, ["a little uncomfortable"]),
    (0.55, ["a little uncomfortable", "fairly uncomfortable"]),
    (0.9, ["fairly uncomfortable", "uncomfortable"]),
    (1.3, ["uncomfortable", "very uncomfortable"]),
    (2.2, ["very uncomfortable", "extremely uncomfortable"]),
    (3.0, ["extremely uncomfortable"]),
])
def test_annex_c_comfort_reactions(a_v, expect):
    assert iso2631.comfort_reaction(a_v) == expect


def test_eu_daily_exposure():
    e = iso2631.daily_exposure(1.0, 2.0)
    assert e["a8_m_s2"] == pytest.approx(0.5)
    assert e["hours_to_action_value"] == pytest.approx(2.0)
    assert e["hours_to_limit_value"] == pytest.approx(8 * 1.15**2)
    assert iso2631.daily_exposure(1.0, 8.0, k=1.4)["a8_m_s2"] == pytest.approx(1.4)
    assert math.isinf(iso2631.daily_exposure(0.0, 8.0)["hours_to_action_value"])


def test_sample_rate_too_low_for_the_band():
    with pytest.raises(ValueError, match=r"'fs' must be >= 200 Hz for the Wk weighting band"):
        iso2631.evaluate(np.zeros(1000), 150.0)
    with pytest.raises(ValueError, match=r"'weighting' must be one of \['Wd', 'Wk'\]"):
        iso2631.weighting_response(1.0, "Wb")


def test_evaluate_record_is_json_safe_and_names_the_file():
    fs = 500.0
    t = np.arange(int(10 * fs)) / fs
    rec = AccelerationRecord(t=t, a=9.81 + 0.5 * np.sin(2 * np.pi * 4 * t), fs=fs, source="seat.csv")
    r = iso2631.evaluate_record(rec, weighting="Wk", exposure_hours=4.0)
    assert r["source"] == "seat.csv" and r["exposure_hours"] == 4.0
    assert r["a8_m_s2"] == pytest.approx(r["a_w_m_s2"] * math.sqrt(0.5))
    text = iso2631.format_text(r)
    assert "a_w" in text and "MTVV" in text and "VDV" in text and "EU limit value" in text
    low = AccelerationRecord(t=t[::5], a=t[::5] * 0, fs=100.0, source="slow.csv")
    with pytest.raises(InputError, match=r"slow.csv: acceleration: .*'fs' must be >= 200 Hz"):
        iso2631.evaluate_record(low)


@pytest.mark.parametrize("weighting", ["Wk", "Wd"])
@pytest.mark.parametrize("fs", [1000.0, 2000.0])
def test_prewarped_biquads_track_the_analytic_weighting(weighting, fs):
    import scipy.signal

    f = 10 ** (np.arange(-3, 20) / 10)  # 0.5-80 Hz one-third-octave centres
    _, h = scipy.signal.sosfreqz(iso2631.weighting_sos(weighting, fs), worN=f, fs=fs)
    dev_db = 20 * np.log10(np.abs(h) / np.abs(iso2631.weighting_response(f, weighting)))
    assert np.abs(dev_db).max() < 0.15
    # and the time-domain path agrees with the exact one on a tone
    t = np.arange(int(30 * fs)) / fs
    x = np.sin(2 * np.pi * 6.31 * t)
    mid = t > 15
    y_sos = iso2631.apply_weighting(x, fs, weighting, method="sos")[mid]
    y_fft = iso2631.apply_weighting(x, fs, weighting)[mid]
    assert np.sqrt(np.mean(y_sos**2)) == pytest.approx(np.sqrt(np.mean(y_fft**2)), rel=1e-3)


def test_biquads_refuse_low_sample_rates():
    with pytest.raises(ValueError, match=r"'fs' must be >= 1000 Hz for the biquad realisation"):
        iso2631.weighting_sos("Wk", 500.0)
