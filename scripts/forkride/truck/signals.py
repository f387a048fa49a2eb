"""The signals the truck calibration compares: resampling, the band-pass, band energies and a_w.

What the ride model holds is compared in :data:`BAND_HZ` (:func:`bandpass`, zero-phase, on the model's and
the record's accelerations alike); the mount fit compares band energies (:func:`band_energies`) in the
1/:data:`BANDS_PER_OCTAVE`-octave bands of :data:`FIT_BAND_HZ` (:func:`band_edges_hz`); a ride's a_w is
ISO 2631-1's, W_k weighted, after the band-pass (:func:`weighted_aw`).
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

#: The band the ride model represents, Hz: a_w of model and record are compared after this band-pass.
BAND_HZ = (0.7, 20.0)
#: The band of the mount fit's band energies, Hz (the body's modes and their bar-passing lines).
FIT_BAND_HZ = (2.0, 20.0)
BANDS_PER_OCTAVE = 6


def resample(x, fs_in: float, fs_out: float) -> np.ndarray:
    """``x`` at ``fs_out`` (scipy.signal.resample_poly, its anti-aliasing filter)."""
    import scipy.signal

    if abs(fs_in - fs_out) < 1e-9 * fs_out:
        return np.asarray(x, dtype=float)
    q = Fraction(fs_out / fs_in).limit_denominator(1000)
    return scipy.signal.resample_poly(np.asarray(x, dtype=float), q.numerator, q.denominator, axis=-1)


def bandpass(x, fs: float, band=BAND_HZ) -> np.ndarray:
    """Zero-phase 4th-order Butterworth band-pass along the last axis."""
    import scipy.signal

    sos = scipy.signal.butter(4, band, "bandpass", fs=fs, output="sos")
    return scipy.signal.sosfiltfilt(sos, np.asarray(x, dtype=float), axis=-1)


def band_edges_hz(band=FIT_BAND_HZ, per_octave: int = BANDS_PER_OCTAVE) -> np.ndarray:
    n = int(round(per_octave * math.log2(band[1] / band[0])))
    return band[0] * 2.0 ** (np.arange(n + 1) / per_octave)


def band_energies(x, fs: float, window, edges) -> np.ndarray:
    """Energy of ``x`` (B, nt) over each record's window in the bands between ``edges``, (m/s^2)^2 s."""
    x = np.atleast_2d(x)
    out = np.empty((x.shape[0], len(edges) - 1))
    for b, (lo, hi) in enumerate(np.asarray(window).reshape(-1, 2).tolist()):
        seg = x[b, lo:hi] - x[b, lo:hi].mean()
        nfft = 1 << int(math.ceil(math.log2(max(seg.size, 2) * 4)))
        spec = np.abs(np.fft.rfft(seg, nfft)) ** 2 / fs
        f = np.fft.rfftfreq(nfft, 1.0 / fs)
        idx = np.searchsorted(f, edges)
        csum = np.concatenate([[0.0], np.cumsum(spec)])
        out[b] = (csum[idx[1:]] - csum[idx[:-1]]) * (f[1] - f[0])
    return out


def weighted_aw(x, fs: float, window) -> np.ndarray:
    """ISO 2631-1 a_w (Wk) of band-passed records over their windows."""
    from forkride.evaluate.batch import apply_weighting_batch, windowed_metrics

    return windowed_metrics(apply_weighting_batch(bandpass(x, fs), fs, "Wk"), fs, window)["a_w_m_s2"]
