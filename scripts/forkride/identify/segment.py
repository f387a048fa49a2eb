"""Impact segmentation of a drop-test record, robust to the AC-coupled baseline.

An AC-coupled accelerometer reads about -1 g at release and its baseline steps at every impact
(domain notes, section 2). Impacts are found against a running-median baseline; each impact's
touchdown and lift-off are change points located to a sample: at touchdown the signal leaves a
flat flight level with a jump ``c v0 / m`` and a ramp; at lift-off a tire that can only push runs
down into the flight level with a kink, and a tire that pulls (the paper's Eq. 2-3 to ``x = 0``)
jumps back from the tensile ``-c v1 / m``.
"""

from __future__ import annotations

import numpy as np

from forkride.contracts import STANDARD_GRAVITY
from forkride.errors import InputError

#: Block length of the baseline estimate, s, and the running median over blocks: 310 ms, so
#: that contacts (10-25 ms for these wheels, up to about 100 ms for a 5 Hz tire) stay a minority
#: of every window and the median follows the flight level.
BASELINE_BLOCK_S = 0.010
BASELINE_BLOCKS = 31
#: An impact's positive lobe must exceed this fraction of the largest one and this many noise sigmas.
PEAK_FRACTION = 0.03
PEAK_SIGMAS = 8.0
#: A tensile dip after a lobe (a tire that pulls) must go this many noise sigmas and this fraction of
#: the largest lobe below the flight level; otherwise the lift-off is a push-only kink.
DIP_SIGMAS = 5.0
DIP_FRACTION = 0.02
#: Shortest positive lobe taken for an impact, s: a 200 Hz tire's contact lasts 2.5 ms, its
#: positive lobe about 2 ms; shorter excursions are noise or baseline wiggles.
MIN_LOBE_S = 1.0e-3
#: Samples equal to an impact's maximum (to this relative tolerance) in a row that mark clipping.
CLIP_RUN = 3
CLIP_REL_TOL = 1e-9
#: After a release the reading stays 1 g down: its mean over this time (s) after the step is checked
#: (20 ms: a period of 50 Hz hum, more than one of 60 Hz).
RELEASE_HOLD_S = 0.02
#: Edge windows of the change-point fits, s.
EDGE_FLAT_S = 1.0e-3
EDGE_RAMP_S = 1.0e-3


def baseline(a, fs_hz):
    """Slowly varying baseline of the record: running median of block medians, interpolated."""
    n = len(a)
    lb = max(1, int(round(BASELINE_BLOCK_S * fs_hz)))
    nb = n // lb
    if nb < 3:
        return np.full(n, np.median(a))
    blocks = np.median(a[: nb * lb].reshape(nb, lb), axis=1)
    half = min(BASELINE_BLOCKS, nb | 1) // 2  # running median of an odd window, edges held (numpy)
    smooth = np.median(np.lib.stride_tricks.sliding_window_view(np.pad(blocks, half, mode="edge"), 2 * half + 1),
                       axis=-1)
    centres = (np.arange(nb) + 0.5) * lb
    return np.interp(np.arange(n), centres, smooth)


def noise_sigma(d):
    """Robust white-noise r.m.s. from the median absolute first difference."""
    dd = np.diff(d)
    return float(1.4826 * np.median(np.abs(dd - np.median(dd))) / np.sqrt(2.0))


def _change_point(y, lo, hi, cand, flat_after):
    """Index ``j`` in ``cand`` splitting ``y[lo:hi]`` into a constant and a quadratic part.

    ``flat_after=False``: constant on ``[lo, j)``, quadratic on ``[j, hi)`` (touchdown just before
    sample ``j``); ``flat_after=True``: quadratic on ``[lo, j)``, constant on ``[j, hi)``
    (lift-off). The window is fixed, so the squared errors of all splits compare like with like.
    """
    lo, hi = max(0, lo), min(len(y), hi)
    best, best_j = np.inf, None
    for j in cand:
        if not lo + 2 <= j <= hi - 2:
            continue
        q, f = (y[lo:j], y[j:hi]) if flat_after else (y[j:hi], y[lo:j])
        if len(q) < 4:
            continue
        v = np.vander(np.arange(len(q), dtype=float), 3)
        coef = np.linalg.lstsq(v, q, rcond=None)[0]
        sse = float(np.sum((q - v @ coef) ** 2) + np.sum((f - f.mean()) ** 2))
        if sse < best:
            best, best_j = sse, j
    return best_j


def _lobes(record):
    """The record above its baseline, its noise sigma, its largest lobe and its positive lobes.

    Returns ``(d, sigma, top, lobes)``: ``lobes`` are ``[rise, fall)`` sample ranges above the impact
    threshold (at least :data:`MIN_LOBE_S` long), in time order.

    Raises
    ------
    InputError
        Downward (inverted) pulses.
    """
    a = np.asarray(record.a, dtype=float)
    fs = float(record.fs)
    d = a - baseline(a, fs)
    sigma = noise_sigma(d)
    top = float(np.max(d))
    if -float(np.min(d)) > 2.0 * top:
        raise InputError(record.source, "polarity", "the impacts point downwards: sensor mounted upside down or "
                         "sign inverted in the export (contact pulses must be positive)")
    thr = max(PEAK_FRACTION * top, PEAK_SIGMAS * sigma)
    above = d > thr
    if not np.any(above):
        return d, sigma, top, []
    edges = np.diff(above.astype(np.int8))
    rises = list(np.nonzero(edges == 1)[0] + 1)
    falls = list(np.nonzero(edges == -1)[0] + 1)
    if above[0]:
        rises = [0] + rises
    if above[-1]:
        falls = falls + [len(a)]
    # merge lobes split by noise near the threshold (gaps far shorter than any flight)
    gap = max(2, int(0.5e-3 * fs))
    lobes = []
    for r, f in zip(rises, falls):
        if lobes and r - lobes[-1][1] <= gap:
            lobes[-1][1] = f
        else:
            lobes.append([r, f])
    return d, sigma, top, [lb for lb in lobes if lb[1] - lb[0] >= MIN_LOBE_S * fs]


def leading_lobe(record):
    """``(end_s, peak)`` of a contact lobe the record starts in (time from the record's start to its
    end, s; its height above the flight level, m/s^2), or None if the record starts outside a contact.

    A lobe that begins at the first sample has no touchdown in the record: the trigger came inside
    the contact. Such a lobe is not among :func:`find_impacts`' impacts (no touchdown to locate).
    """
    d, _, _, lobes = _lobes(record)
    if not lobes or lobes[0][0] != 0:
        return None
    r, f = lobes[0]
    t = np.asarray(record.t, dtype=float)
    return float(t[min(f, len(t) - 1)] - t[0]), float(np.max(d[r:f]))


def find_impacts(record):
    """Segment the impacts of a drop record.

    Parameters
    ----------
    record : AccelerationRecord
        The measured record (m/s^2, as measured).

    Returns
    -------
    list of dict
        One per impact, in time order: ``start_s``, ``end_s`` (touchdown and lift-off, s, at the
        boundary between samples), ``contact_time_s``, ``flight_time_s`` (to the next touchdown;
        None for the last), ``rebound_speed_m_per_s`` (``g t_f / 2``; None for the last),
        ``peak_m_per_s2`` (above baseline), and ``i0``/``i1`` sample indices of the contact.

    Raises
    ------
    InputError
        Clipped (flat-topped) impacts; fewer than two impacts.
    """
    a = np.asarray(record.a, dtype=float)
    fs = float(record.fs)
    t = np.asarray(record.t, dtype=float)
    src = record.source
    d, sigma, top, lobes = _lobes(record)
    if not lobes:
        raise InputError(src, "impacts", "no impact found in the record")
    flat_len = max(4, int(EDGE_FLAT_S * fs))
    impacts = []
    for k, (r, f) in enumerate(lobes):
        seg = a[r:f]
        peak_i = r + int(np.argmax(seg))
        amax = a[peak_i]
        run = np.abs(seg - amax) <= CLIP_REL_TOL * max(abs(amax), 1.0)
        if _longest_run(run) >= CLIP_RUN:
            raise InputError(src, "impacts", f"impact at {t[peak_i]:.4f} s is clipped (flat top at "
                             f"{amax:.6g} m/s^2): the input range was exceeded")
        lobe_len = f - r
        ramp_len = max(5, min(int(EDGE_RAMP_S * fs), lobe_len // 4))
        prev_end = impacts[-1]["i1"] if impacts else 0
        lo = max(prev_end + 2, r - ramp_len - flat_len)
        i0 = _change_point(d, lo, r + ramp_len, range(max(lo + 2, r - ramp_len), r + 1), flat_after=False)
        # lift-off: after the lobe the signal goes negative (tension, decreasing) and jumps back to
        # the flight level, so the jump follows the minimum of the lightly smoothed signal
        nxt = lobes[k + 1][0] if k + 1 < len(lobes) else len(a)
        hi_end = min(nxt - 2, f + max(lobe_len // 2, 8))
        if hi_end - f < 4:  # the record ends (or the next lobe starts) before this lift-off
            continue
        w = max(1, int(1e-4 * fs))
        sm = np.convolve(d[f:hi_end + w], np.ones(w) / w, mode="same") if hi_end > f else d[f:f + 1]
        jmin = f + int(np.argmin(sm[: max(1, hi_end - f)]))
        level = float(np.median(d[f + max(2, lobe_len // 8):hi_end])) if hi_end - f > max(2, lobe_len // 8) + 2 \
            else float(np.median(d[f:hi_end]))
        if level - float(np.min(sm[: max(1, hi_end - f)])) > max(DIP_SIGMAS * sigma, DIP_FRACTION * top):
            # a tensile dip before the jump back to the flight level (a tire that pulls, or the
            # paper's end-of-contact rule)
            half = max(3, ramp_len // 2)
            i1 = _change_point(d, jmin - ramp_len, min(nxt - 1, jmin + flat_len),
                               range(jmin - half, jmin + half + 1), flat_after=True)
        else:
            # a tire that can only push: the force runs down into the flight level with a kink
            i1 = _flank_end(d, peak_i, hi_end, level, float(d[peak_i]), sigma)
            if i1 is not None and not f - ramp_len <= i1 <= hi_end:
                i1 = None
        if i0 is None or i1 is None:
            continue
        # integral of the pulse above the flight level before it: v_in + v_out + g dT (Eq. 2)
        level = float(np.mean(a[max(0, i0 - flat_len):i0])) if i0 > 0 else 0.0
        area = float(np.sum(a[i0:i1]) - level * (i1 - i0)) / fs
        impacts.append({"i0": int(i0), "i1": int(i1), "peak_m_per_s2": float(d[peak_i]), "area": area})
    if len(impacts) < 2:
        raise InputError(src, "impacts", f"{len(impacts)} impact(s) found; at least two are needed "
                         "(is this a drop-test record?)")
    dt = 1.0 / fs
    out = []
    for k, imp in enumerate(impacts):
        # boundaries lie between samples: the change occurs half a sample before index i
        start = t[imp["i0"]] - 0.5 * dt
        end = t[imp["i1"]] - 0.5 * dt
        row = {"start_s": float(start), "end_s": float(end), "contact_time_s": float(end - start),
               "peak_m_per_s2": imp["peak_m_per_s2"], "i0": imp["i0"], "i1": imp["i1"],
               "area": imp["area"],
               "flight_time_s": None, "rebound_speed_m_per_s": None}
        if k + 1 < len(impacts):
            tf = float(t[impacts[k + 1]["i0"]] - 0.5 * dt - end)
            row["flight_time_s"] = tf
            row["rebound_speed_m_per_s"] = 0.5 * STANDARD_GRAVITY * tf
        out.append(row)
    return out


def _flank_end(d, peak_i, hi, level, peak, sigma):
    """Sample just after the falling flank of a push-only pulse meets the flight level ``level``.

    A quadratic through the flank between 50 % of the peak (above the level) and 4 % of it or three
    noise sigmas, extrapolated to the level: the force of a tire that can only push falls to zero
    with a finite slope (a kink, no jump), which the noise hides at the last samples. None if the
    flank has too few samples.
    """
    seg = d[peak_i:hi] - level
    low = max(0.04 * peak, 3.0 * sigma)
    below = np.nonzero(seg < low)[0]
    if not len(below):
        return None
    top = np.nonzero(seg[:below[0]] > 0.50 * peak)[0]
    k = np.arange(top[-1] + 1 if len(top) else 0, below[0])
    if len(k) < 4:
        return None
    coef = np.polyfit(k.astype(float), seg[k], 2)
    roots = np.roots(coef)
    roots = roots[np.isreal(roots)].real
    roots = roots[roots >= k[-1] - 1]
    if not len(roots):
        return None
    return int(peak_i + np.floor(roots.min() + 0.5)) + 1


def _longest_run(mask):
    if not np.any(mask):
        return 0
    m = np.concatenate([[0], mask.astype(np.int8), [0]])
    d = np.diff(m)
    return int(np.max(np.nonzero(d == -1)[0] - np.nonzero(d == 1)[0]))


def release_time(record, touchdown_s):
    """Time of release if the record shows it, else None.

    At release the reading drops by 1 g (the specific force goes from +g to 0), whether the
    sensor is DC- or AC-coupled. The record must hold at least 10 ms before the drop.
    """
    g = STANDARD_GRAVITY
    fs = float(record.fs)
    t = np.asarray(record.t, dtype=float)
    a = np.asarray(record.a, dtype=float)
    n_lead = int(0.01 * fs)
    i_end = int(np.searchsorted(t, touchdown_s - 2e-3))
    if i_end <= 2 * n_lead:
        return None
    w = max(1, int(2e-4 * fs))
    sm = np.convolve(a[:i_end], np.ones(w) / w, mode="same")
    level = float(np.median(a[:n_lead]))
    # a release is a step that stays down: the mean of the next RELEASE_HOLD_S is below the threshold
    # and half a g below the mean of the RELEASE_HOLD_S before (a trough of hum or vibration on the
    # rest reading is not a release)
    hold = max(1, int(RELEASE_HOLD_S * fs))
    c = np.concatenate([[0.0], np.cumsum(a[:i_end])])
    j = np.arange(i_end)
    ahead = (c[np.minimum(j + hold, i_end)] - c[j]) / np.maximum(np.minimum(j + hold, i_end) - j, 1)
    behind = (c[j] - c[np.maximum(j - hold, 0)]) / np.maximum(j - np.maximum(j - hold, 0), 1)
    thr = level - 0.5 * g
    step = (sm < thr) & (ahead < thr) & (ahead < behind - 0.5 * g)
    below = np.nonzero(step[n_lead:])[0]
    if len(below) == 0:
        return None
    j = n_lead + int(below[0])
    return float(t[j])


_UNSET = object()


def free_fall_highpass_hz(record, touchdown_s, drop_height_m, *, release_s=_UNSET):
    """High-pass corner from the reading during the first free fall, Hz (0: DC-coupled).

    An AC-coupled sensor released at ``t_r`` reads ``-g exp(-2 pi f_c (t - t_r))`` until the first
    touchdown (first-order coupling, settled before release); a DC-coupled one reads 0. The
    release is taken from the record (:func:`release_time`) or, if the record starts later,
    from the touchdown and the drop height, ``t_r = t_1 - sqrt(2 h / g)``. Returns NaN if the
    free fall in the record is too short. ``release_s``: :func:`release_time`'s result when the caller
    has it already (None: not in the record).
    """
    g = STANDARD_GRAVITY
    t = np.asarray(record.t, dtype=float)
    t_r = release_time(record, touchdown_s) if release_s is _UNSET else release_s
    if t_r is None:
        t_r = touchdown_s - np.sqrt(2.0 * drop_height_m / g)
    sel = (t > t_r + 2e-3) & (t < touchdown_s - 2e-3)
    if np.count_nonzero(sel) < 16:
        return float("nan")
    tau, y = t[sel] - t_r, np.asarray(record.a, dtype=float)[sel]
    from scipy.optimize import minimize_scalar

    w_max = 2.0 * np.pi * 50.0
    sol = minimize_scalar(lambda w: float(np.sum((y + g * np.exp(-w * tau)) ** 2)),
                          bounds=(0.0, w_max), method="bounded", options={"xatol": 1e-6})
    # a DC-coupled sensor reads 0 in flight: the decay runs to the bound of the search
    if sol.x > 0.98 * w_max or abs(np.mean(y)) < 0.05 * g and np.std(y) < 0.1 * g:
        return 0.0
    return float(sol.x / (2.0 * np.pi))
