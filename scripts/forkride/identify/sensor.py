"""What a piezoelectric accelerometer and its data logger make of a wheel's motion.

The sensor senses specific force ``x'' + g``, is AC-coupled (a first-order high-pass, CCLD/IEPE); the
logger samples with an integrating anti-alias front end, adds noise and quantises (24 bits over +-200 g).
Used by the drop synthesisers (:mod:`forkride.identify.bounce`, :mod:`forkride.identify.drop_law`) and,
for the high-pass, by the fits that model the sensor chain.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from forkride.contracts import STANDARD_GRAVITY, UNIT_SCALE, AccelerationRecord

#: Quantisation step of the synthetic logger: 24-bit converter over +-200 g, in m/s^2.
ADC_STEP_M_PER_S2 = 2 * 200 * STANDARD_GRAVITY / 2**24


def sampled_specific_force(t_s, fs_hz, velocity_fn):
    """Specific force averaged over each sample interval ``[t - 1/2fs, t + 1/2fs]``, m/s^2.

    ``velocity_fn``: the wheel-centre velocity (m/s, up positive) as a vectorised function of time. The
    average of ``x'' + g`` is ``(x'(t+) - x'(t-)) fs + g``: exact, and continuous in the touchdown time,
    as an integrating anti-alias front end would give.
    """
    t = np.asarray(t_s, dtype=float)
    half = 0.5 / fs_hz
    edges = velocity_fn(np.concatenate([t - half, t[-1:] + half]))
    return np.diff(edges) * fs_hz + STANDARD_GRAVITY


def highpass(x, highpass_hz, fs_hz):
    """First-order high-pass of an AC-coupled (CCLD/IEPE) input, from a zero state, along the last axis.

    The same filter (bilinear transform of ``s / (s + 2 pi f_c)`` with pre-warping) as
    ``scipy.signal.butter(1, ..., btype="highpass")`` run by ``lfilter``, evaluated in numpy: the
    recursion ``y_n = p y_(n-1) + b0 (x_n - x_(n-1))`` is summed in blocks short enough that ``p^-j``
    stays below 1e3 (to ~1e-13 of the signal), chained from block to block.
    """
    x = np.asarray(x, dtype=float)
    n = x.shape[-1]
    if n == 0:
        return x.copy()
    b0, p, L, up, down = _highpass_terms(float(highpass_hz), float(fs_hz), n)
    g = np.diff(x, axis=-1, prepend=0.0)
    g *= b0
    if p == 0.0:
        return g
    nb = -(-n // L)
    if nb == 1:  # one block (the fits' windows): no padding, no chaining
        return np.cumsum(g * down[:n], axis=-1) * up[:n]
    G = np.zeros(g.shape[:-1] + (nb * L,))
    G[..., :n] = g
    G = G.reshape(g.shape[:-1] + (nb, L))
    local = np.cumsum(G * down, axis=-1) * up  # each block from a zero state
    carry = np.zeros(g.shape[:-1] + (nb,))  # the output just before each block
    pL = p ** L
    for b in range(1, nb):
        carry[..., b] = local[..., b - 1, -1] + pL * carry[..., b - 1]
    y = local + carry[..., None] * (up * p)
    return y.reshape(g.shape[:-1] + (nb * L,))[..., :n]


@functools.lru_cache(maxsize=64)
def _highpass_terms(highpass_hz, fs_hz, n):
    """Coefficients of :func:`highpass`, its block length and the powers ``p^j``, ``p^-j`` (cached)."""
    K = math.tan(math.pi * highpass_hz / fs_hz)
    b0, p = 1.0 / (1.0 + K), (1.0 - K) / (1.0 + K)
    L = int(max(1, min(4096, n, math.log(1e3) / -math.log(abs(p)) if 0 < abs(p) < 1 else 4096)))
    j = np.arange(L)
    up = p ** j if p else np.zeros(L)
    down = p ** -j.astype(float) if p else np.zeros(L)
    for arr in (up, down):
        arr.flags.writeable = False
    return b0, p, L, up, down


def sensor_chain(specific_force_m_per_s2, fs_hz, highpass_hz):
    """What an AC-coupled accelerometer reports for a sampled specific force.

    The record starts with the wheel held at rest (``+g``), where a high-pass has settled to 0; so
    ``g`` is removed before filtering from a zero state. ``highpass_hz`` of None or 0: DC-coupled.
    """
    s = np.asarray(specific_force_m_per_s2, dtype=float)
    if not highpass_hz:
        return s.copy()
    return highpass(s - STANDARD_GRAVITY, highpass_hz, fs_hz)


def record_from_velocity(velocity_fn, *, fs_hz, duration_s, noise_rms, highpass_hz, units, seed, source,
                         meta) -> AccelerationRecord:
    """The sensor chain of :func:`forkride.identify.bounce.synthesise` applied to a wheel-centre velocity
    ``velocity_fn(t)`` (m/s, up positive, vectorised): sample averaging, AC coupling, noise, quantisation."""
    if units not in UNIT_SCALE:
        raise ValueError(f"Unknown unit {units!r}; use one of {sorted(UNIT_SCALE)}.")
    n = int(round(duration_s * fs_hz))
    t = np.arange(n) / fs_hz
    a = sensor_chain(sampled_specific_force(t, fs_hz, velocity_fn), fs_hz, highpass_hz)
    if noise_rms:
        a = a + np.random.default_rng(seed).normal(0.0, noise_rms, n)
    a = np.round(a / ADC_STEP_M_PER_S2) * ADC_STEP_M_PER_S2
    return AccelerationRecord(t=t, a=a, fs=float(fs_hz), source=str(source), fmt="synthetic",
                              channel="Z", unit_in_file=units, scale_to_si=UNIT_SCALE[units], meta=meta)
