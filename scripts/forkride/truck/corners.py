"""The bar hits' detector of a test-track ride's seat base: where its acceleration turns a corner.

At every bar the wheel centre's vertical velocity jumps (touch and landing of the front and the rear
wheel), and the body's acceleration turns a corner there whatever the truck
(:mod:`forkride.truck.speed`, which fits the track's train of those corners). The detector:

1. The engine's tone: its fundamental is the strongest line between 15 and 45 Hz of the record's first
   second (the truck at rest, :data:`QUIET_S`), its frequency refined by least squares there; the
   record is notched (``scipy.signal.iirnotch``, zero phase) at it and at each harmonic below
   :data:`LOWPASS_HZ` + 15 Hz, then low-passed at :data:`LOWPASS_HZ` (Butterworth, zero phase).
2. The size of a corner at every sample, the least-squares ``J`` of ``a + b u + c u^2 + J u_+``
   (``u = t - t_k``) over ``|u| <=`` :data:`KINK_HALF_S` (one correlation), in absolute value (the sign
   of an event at the seat depends on the truck), divided by its running median over :data:`NORM_S` (the
   hits ring up the truck; the division keeps the later, louder hits from dominating).
"""

from __future__ import annotations

import numpy as np
import scipy.ndimage
import scipy.optimize
import scipy.signal

__all__ = ["corner_detector"]

#: Seconds at the record's start taken as quiet (the truck at rest) to find the engine's tone.
QUIET_S = 0.9

#: Low-pass corner of the detector's signal, Hz.
LOWPASS_HZ = 40.0

#: Window of the detector's running normalisation, s.
NORM_S = 1.0

#: Half-width of the corner fit of the detector, s.
KINK_HALF_S = 0.03

#: The detector's first and last seconds are left out (the filters' edges), s.
EDGE_S = 0.15


def _tone_hz(x: np.ndarray, fs: float) -> float | None:
    """The engine's fundamental on the quiet start, Hz (None: no clear line between 15 and 45 Hz)."""
    n = min(x.size, int(QUIET_S * fs))
    if n < int(0.3 * fs) or fs / 2 < 20:
        return None
    seg = scipy.signal.detrend(x[:n])
    f, p = scipy.signal.periodogram(seg, fs, window="hann", nfft=1 << 16)
    band = (f > 15) & (f < min(45.0, 0.45 * fs))
    if not band.any():
        return None
    k = np.flatnonzero(band)[np.argmax(p[band])]
    if p[k] < 25 * np.median(p[band]):
        return None
    t = np.arange(n) / fs

    def resid(fr):
        A = np.column_stack([np.ones(n), t, np.cos(2 * np.pi * fr * t), np.sin(2 * np.pi * fr * t)])
        return float(np.sum((seg - A @ np.linalg.lstsq(A, seg, rcond=None)[0]) ** 2))

    df = 2 * fs / (1 << 16) + 1.0 / (n / fs)
    res = scipy.optimize.minimize_scalar(resid, bounds=(f[k] - df, f[k] + df), method="bounded",
                                         options={"xatol": 1e-4})
    return float(res.x)


def _clean(x: np.ndarray, fs: float, f0: float | None) -> np.ndarray:
    """Notch the engine's harmonics, low-pass at :data:`LOWPASS_HZ` (both zero phase)."""
    y = x - np.mean(x)
    if f0 is not None:
        j = 1
        while j * f0 < min(LOWPASS_HZ + 15.0, 0.45 * fs):
            b, a = scipy.signal.iirnotch(j * f0, 8.0, fs)
            y = scipy.signal.filtfilt(b, a, y)
            j += 1
    fc = min(LOWPASS_HZ, 0.4 * fs)
    return scipy.signal.sosfiltfilt(scipy.signal.butter(4, fc, "lowpass", fs=fs, output="sos"), y)


def _kink_kernel(fs: float) -> np.ndarray:
    """Correlation kernel whose output at sample ``k`` is the least-squares ``J`` of ``a + b u + c u^2 +
    J u_+`` (``u = t - t_k``) fitted over ``|u| <= KINK_HALF_S``: the corner's size there."""
    m = max(3, int(round(KINK_HALF_S * fs)))
    u = np.arange(-m, m + 1) / fs
    A = np.column_stack([np.ones_like(u), u, u * u, np.maximum(u, 0.0)])
    return np.linalg.pinv(A)[-1]


def _detector(y: np.ndarray, fs: float) -> np.ndarray:
    """The corners' size over its running median absolute value (module docstring, step 2)."""
    jerk = scipy.signal.correlate(y, _kink_kernel(fs), mode="same")
    win = max(3, int(NORM_S * fs) | 1)
    scale = scipy.ndimage.median_filter(np.abs(jerk), size=win, mode="nearest")
    scale = np.maximum(scale, 1e-3 * max(float(np.median(np.abs(jerk))), 1e-12))
    out = np.abs(jerk) / scale
    edge = int(EDGE_S * fs)
    out[:edge] = 0.0
    out[out.size - edge:] = 0.0
    return out


def corner_detector(seat_base, fs_hz: float) -> tuple[np.ndarray, float | None]:
    """The detector of step 2 (module docstring) over the record, and the engine's tone it was cleaned of.

    Returns ``(d, f0)``: the corners' size over its running median at every sample (zero over the first
    and last :data:`EDGE_S`), and the engine's fundamental, Hz (None where no clear line was found).
    """
    x = np.asarray(seat_base, dtype=float)
    fs = float(fs_hz)
    f0 = _tone_hz(x, fs)
    return _detector(_clean(x, fs, f0), fs), f0
