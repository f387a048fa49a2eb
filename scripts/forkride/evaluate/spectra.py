"""Spectra of acceleration records (paper Figs 10-11): amplitude spectrum, PSD, one-third octaves."""

from __future__ import annotations

import numpy as np

#: One-third-octave band centres used for whole-body vibration (ISO 2631-1 clause 6.4 and Table 3
#: range, 0.5-80 Hz nominal), as the exact base-10 values 10^(n/10) Hz of IEC 61260-1.
THIRD_OCTAVE_BANDS = tuple(range(-3, 20))


def _check(x, fs):
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or x.size < 2:
        raise ValueError(f"The parameter 'x' must be a 1-D record of >= 2 samples, got shape {x.shape}.")
    if not (np.isfinite(fs) and fs > 0):
        raise ValueError(f"The parameter 'fs' must be a finite number > 0 Hz, got {fs!r}.")
    return x


def _window(window: str, n: int) -> np.ndarray:
    """``scipy.signal.get_window(window, n, fftbins=True)``; boxcar and Hann evaluated by numpy."""
    if window == "boxcar":
        return np.ones(n)
    if window in ("hann", "hanning"):
        fac = np.linspace(-np.pi, np.pi, n + 1)[:n]  # periodic (DFT-even), as scipy evaluates it
        w = np.zeros(n)
        w += 0.5 * np.cos(0.0 * fac)
        w += 0.5 * np.cos(fac)
        return w
    import scipy.signal  # any other window: scipy's catalogue

    return scipy.signal.get_window(window, n, fftbins=True)


def amplitude_spectrum(x, fs: float, window: str = "boxcar") -> tuple[np.ndarray, np.ndarray]:
    """Single-sided amplitude spectrum: a sinusoid of amplitude A on a bin reads A.

    Parameters
    ----------
    x : array_like
        Record (e.g. m/s^2).
    fs : float
        Sample rate, Hz.
    window : str
        ``scipy.signal.get_window`` name; the spectrum is divided by the window's coherent gain
        (its mean) so amplitudes stay calibrated. ``"boxcar"`` (default) is the plain FFT.

    Returns
    -------
    f : ndarray
        Frequencies, Hz (``rfftfreq``).
    amp : ndarray
        ``2 |X_k| / sum(w)`` for 0 < f < fs/2, ``|X_k| / sum(w)`` at DC and at Nyquist.
    """
    x = _check(x, fs)
    n = x.size
    w = _window(window, n)
    X = np.fft.rfft(x * w)
    amp = np.abs(X) / w.sum()
    amp[1:] *= 2.0
    if n % 2 == 0:
        amp[-1] /= 2.0  # the Nyquist bin has no mirror image
    return np.fft.rfftfreq(n, 1.0 / fs), amp


def psd(x, fs: float, segment_s: float = 4.0) -> tuple[np.ndarray, np.ndarray]:
    """One-sided power spectral density by Welch's method (Hann, 50 % overlap), (unit)^2/Hz."""
    x = _check(x, fs)
    nper = int(min(x.size, max(8, round(segment_s * fs))))
    # scipy.signal.welch(x, fs, "hann", nper, nper // 2, detrend="constant", scaling="density") by numpy,
    # in scipy's order of operations (window scaled to PSD first, as its ShortTimeFFT does)
    w = _window("hann", nper)
    w = w * (1 / np.sqrt(sum(w**2) / (1 / fs)))
    segments = np.ascontiguousarray(np.lib.stride_tricks.sliding_window_view(x, nper)[:: nper - nper // 2])
    X = np.fft.rfft((segments - segments.mean(axis=-1, keepdims=True)) * w, axis=-1)
    p = X.real**2 + X.imag**2
    p[:, 1:-1 if nper % 2 == 0 else None] *= 2.0  # one-sided: the DC (and Nyquist) lines have no twin
    return np.fft.rfftfreq(nper, 1.0 / fs), p.mean(axis=0)


def _one_sided_power(x, fs: float) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies and one-sided periodogram power per line; the lines sum to the mean square."""
    n = x.size
    p = np.abs(np.fft.rfft(x)) ** 2 / n**2
    p[1:] *= 2.0
    if n % 2 == 0:
        p[-1] /= 2.0  # the Nyquist line has no negative-frequency twin
    return np.fft.rfftfreq(n, 1.0 / fs), p


def third_octave_rms(x, fs: float, bands=THIRD_OCTAVE_BANDS) -> tuple[np.ndarray, np.ndarray]:
    """R.m.s. of ``x`` in one-third-octave bands (ideal rectangular bands, from the periodogram).

    Band ``n`` has centre ``10^(n/10)`` Hz and edges ``10^((n -/+ 0.5)/10)`` Hz. By Parseval the band
    mean squares of all bands covering the spectrum sum to the record's mean square (DC excluded).

    Returns
    -------
    f_centre : ndarray
        Exact band centres, Hz.
    rms : ndarray
        Band r.m.s. (unit of x); 0 for bands above Nyquist.
    """
    x = _check(x, fs)
    f, p = _one_sided_power(x, fs)
    idx = np.asarray(bands, dtype=float)
    fc = 10.0 ** (idx / 10.0)
    lo, hi = 10.0 ** ((idx - 0.5) / 10.0), 10.0 ** ((idx + 0.5) / 10.0)
    cum = np.concatenate([[0.0], np.cumsum(p)])
    i0 = np.searchsorted(f, lo, side="left")
    i1 = np.searchsorted(f, hi, side="left")
    return fc, np.sqrt(cum[i1] - cum[i0])


def band_rms(x, fs: float, band_hz) -> float:
    """R.m.s. of ``x`` in the frequency band ``[f_lo, f_hi)`` Hz (periodogram, Parseval).

    Used for the 2.5-5.5 Hz band the paper singles out (neck and lumbar resonances, ISO 2631-1).
    """
    x = _check(x, fs)
    lo, hi = float(band_hz[0]), float(band_hz[1])
    if not 0 <= lo < hi:
        raise ValueError(f"The parameter 'band_hz' must satisfy 0 <= f_lo < f_hi, got {band_hz!r}.")
    f, p = _one_sided_power(x, fs)
    sel = (f >= lo) & (f < hi) & (f > 0)
    return float(np.sqrt(p[sel].sum()))


def peak(f, amp, band_hz=None) -> tuple[float, float]:
    """Frequency (Hz) and magnitude of the largest spectral value, optionally within ``band_hz``.

    DC is excluded (it carries no vibration).
    """
    f = np.asarray(f, dtype=float)
    amp = np.asarray(amp, dtype=float)
    sel = f > 0
    if band_hz is not None:
        sel &= (f >= band_hz[0]) & (f <= band_hz[1])
    if not sel.any():
        raise ValueError(f"The parameter 'band_hz' selects no spectral line, got {band_hz!r}.")
    i = np.flatnonzero(sel)[np.argmax(amp[sel])]
    return float(f[i]), float(amp[i])
