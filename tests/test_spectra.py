"""Spectra against analytic signals: amplitude scaling, Parseval, bands."""

import numpy as np
import pytest

from forkride.evaluate import spectra

FS = 500.0
T = np.arange(int(20 * FS)) / FS


@pytest.mark.parametrize("window", ["boxcar", "hann"])
def test_sinusoid_of_amplitude_A_reads_A(window):
    x = 1.45 * np.cos(2 * np.pi * 4.6 * T + 0.3) + 0.2
    f, amp = spectra.amplitude_spectrum(x, FS, window=window)
    i = np.argmin(np.abs(f - 4.6))
    assert amp[i] == pytest.approx(1.45, rel=1e-9)
    assert amp[0] == pytest.approx(0.2, rel=1e-9)


def test_nyquist_line_is_not_doubled():
    x = np.cos(np.pi * FS * T)  # alternates +-1: amplitude 1 at Nyquist
    f, amp = spectra.amplitude_spectrum(x, FS)
    assert f[-1] == FS / 2 and amp[-1] == pytest.approx(1.0)


def test_welch_psd_integrates_to_mean_square():
    x = 0.8 * np.sin(2 * np.pi * 7.0 * T) + 0.3 * np.sin(2 * np.pi * 31.0 * T)
    f, p = spectra.psd(x, FS)
    assert np.trapezoid(p, f) == pytest.approx(0.8**2 / 2 + 0.3**2 / 2, rel=1e-3)


def test_third_octave_rms_places_a_tone_in_its_band_and_keeps_parseval():
    x = 1.0 * np.sin(2 * np.pi * 5.0 * T) + 0.5 * np.sin(2 * np.pi * 40.0 * T)
    fc, rms = spectra.third_octave_rms(x, FS)
    i5 = np.argmin(np.abs(fc - 5.012))
    i40 = np.argmin(np.abs(fc - 39.81))
    assert rms[i5] == pytest.approx(1 / np.sqrt(2), rel=1e-9)
    assert rms[i40] == pytest.approx(0.5 / np.sqrt(2), rel=1e-9)
    assert np.sqrt(np.sum(rms**2)) == pytest.approx(np.sqrt(np.mean(x**2)), rel=1e-9)
    np.testing.assert_allclose(fc[:4], [10**-0.3, 10**-0.2, 10**-0.1, 1.0])


def test_band_rms_of_the_comfort_band():
    x = 1.0 * np.sin(2 * np.pi * 3.0 * T) + 2.0 * np.sin(2 * np.pi * 8.0 * T)
    assert spectra.band_rms(x, FS, (2.5, 5.5)) == pytest.approx(1 / np.sqrt(2), rel=1e-9)


def test_peak_overall_and_in_band():
    x = 1.0 * np.sin(2 * np.pi * 3.0 * T) + 2.0 * np.sin(2 * np.pi * 8.0 * T) + 5.0
    f, amp = spectra.amplitude_spectrum(x, FS)
    assert spectra.peak(f, amp) == pytest.approx((8.0, 2.0))  # DC excluded
    assert spectra.peak(f, amp, (2.5, 5.5)) == pytest.approx((3.0, 1.0))
    with pytest.raises(ValueError, match="'band_hz' selects no spectral line"):
        spectra.peak(f, amp, (300.0, 400.0))


def test_bad_inputs():
    with pytest.raises(ValueError, match="'fs' must be"):
        spectra.amplitude_spectrum(np.ones(10), 0.0)
    with pytest.raises(ValueError, match="'x' must be a 1-D record"):
        spectra.psd(np.ones((2, 5)), 10.0)
    with pytest.raises(ValueError, match="'band_hz' must satisfy"):
        spectra.band_rms(np.ones(10), 10.0, (5.0, 2.0))
