"""ISO 2631-1 metrics of many acceleration records at once, each over its own evaluation window.

The weighting is applied exactly in the frequency domain as in :func:`forkride.evaluate.iso2631.apply_weighting`
(zero-padded so the circular convolution is the causal linear one), batched over the leading axis.
"""

from __future__ import annotations

import math

import numpy as np

from forkride.evaluate.iso2631 import PAD_S, next_fast_len, weighting_response


#: Records transformed together: keeps each transform's buffers small enough to be reused by the
#: allocator instead of being mapped afresh (which costs more than the transform on some machines).
BLOCK_RECORDS = 64


def apply_weighting_batch(a, fs: float, weighting: str = "Wk", out=None) -> np.ndarray:
    """Frequency-weighted accelerations of records ``a`` (B, nt), exact analog response.

    Each record's mean is removed first, as in :func:`forkride.evaluate.iso2631.apply_weighting`,
    with which a single record agrees to rounding. ``out``: optional (B, nt) array for the result.
    """
    a = np.atleast_2d(np.asarray(a, dtype=float))
    n = a.shape[-1]
    nfft = next_fast_len(n + int(math.ceil(PAD_S * fs)))
    H = weighting_response(np.fft.rfftfreq(nfft, 1.0 / fs), weighting)
    if nfft % 2 == 0:
        H[-1] = H[-1].real  # a real signal's Nyquist bin is real
    out = np.empty(a.shape) if out is None else out
    for lo in range(0, a.shape[0], BLOCK_RECORDS):
        blk = a[lo:lo + BLOCK_RECORDS]
        X = np.fft.rfft(blk - blk.mean(axis=-1, keepdims=True), nfft, axis=-1)
        X *= H
        out[lo:lo + BLOCK_RECORDS] = np.fft.irfft(X, nfft, axis=-1)[..., :n]
    return out


def windowed_metrics(aw, fs: float, window) -> dict:
    """a_w, VDV and the largest |a_w(t)| of weighted records over per-record windows.

    Parameters
    ----------
    aw : ndarray, shape (B, nt)
        Weighted accelerations, m/s^2.
    window : ndarray, shape (B, 2)
        Start and end sample (end exclusive) of each record's window.

    Returns
    -------
    dict of ndarray, shape (B,)
        ``a_w_m_s2`` (r.m.s. over the window, ISO 2631-1 Eq. 1), ``vdv_m_s175`` (Eq. 3, over the window),
        ``max_abs_m_s2``.
    """
    aw = np.atleast_2d(aw)
    win = np.asarray(window, dtype=np.int64).reshape(aw.shape[0], 2)
    out = {k: np.empty(aw.shape[0]) for k in ("a_w_m_s2", "vdv_m_s175", "max_abs_m_s2")}
    for b, (lo, hi) in enumerate(win.tolist()):  # over each window only: one dot product per sum
        seg = aw[b, lo:hi]
        sq = seg * seg
        out["a_w_m_s2"][b] = np.sqrt(np.sum(sq) / seg.size)
        out["vdv_m_s175"][b] = (np.dot(sq, sq) / fs) ** 0.25
        out["max_abs_m_s2"][b] = np.sqrt(sq.max())
    return out
