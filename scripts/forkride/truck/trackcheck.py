"""Whether a ride's seat-base record shows the bar train of the configured track, and no other.

:func:`forkride.truck.speed.estimate_speed` fits the configured track's train of bar hits to the record,
and finds the best such train even where the truck was driven over another track: over 8 bars, a 3-bar
track's train locks onto three of them; at another pitch it holds the first bar and corners scattered
over the others. This module looks for the train the record shows, whatever the track, and compares.

Method
------
1. Clear hits: the peaks of :func:`forkride.truck.corners.corner_detector` (smoothed as the estimator's
   corner search smooths it) of at least :data:`forkride.truck.speed.STRONG`, the highest within
   :data:`NMS_S` (the detector's side lobes about a corner are left out).
2. A train: bars ``i`` whose four events (front touch and landing, rear touch and landing,
   :func:`forkride.truck.speed.event_distances_m`) fall at ``a + i beta + o_k alpha`` (``alpha = 1 / v``,
   ``beta = pitch / v``, ``o_k`` the events' distances past the bar's front touch). An event is held where
   a clear hit lies within :data:`REACH_S`; a bar is seen where it holds at least :data:`SEEN` of its four
   events. Trains are compared by ``G = max_m sum_{i < m} (held_i - LAMBDA (4 - held_i))`` over their bars
   from the first: a missed event costs :data:`LAMBDA` of a held one (a train of half the pitch holds the
   true bars' hits too, and misses between them).
3. The configured train: the estimator's, or the same refined on the clear hits with its pitch kept (a grid
   of :data:`REFINE_REL` in speed, then least squares on the hits it holds), whichever has the greater ``G``
   over the configured bars. More bars at its pitch: its bars before the first and after the last, as far
   as the record covers them, seen by events of their own (not within :data:`EXPLAIN_S` of the configured
   bars' events: where the wheelbase is near a multiple of the pitch, the rear wheel's events of one bar
   fall on the front wheel's of another). :data:`OTHER_BARS` of them refuse the ride.
4. Another train: from the record's first bar, the earliest clear hit of which :data:`FIRST_SEEN` events
   are held at a speed within the estimator's span; at that bar's speed (the middle of those that hold the
   most of its events) and a pitch, within :data:`PITCH_RANGE_REL` of the configured one, that puts any
   event of the next bar or the one after on a clear hit. The :data:`KEEP` candidates holding the most
   events over their first three bars are refined (speed and pitch) as in step 3. Where the best holds
   ``G`` greater by :data:`MARGIN` than the configured train over the record, and :data:`OTHER_BARS` of its
   seen bars are seen by hits the configured bars do not hold (within :data:`EXPLAIN_S`), the ride is
   refused: the record shows a pitch of its own, or the configured train fitted onto a later part of it.

A wheel that bounces lands again after a bar, at a time of its own: its corners hold an event of a train
now and then, but not two of one bar over a train of bars; nor do they come before the first bar, where
the truck rolls on the quiet run-in. Limits: a ride whose wheels bounce all along holds few clear events
of its true train, and its other bars may go unseen: the loaded truck of the speed estimator's bouncing
test case (stiffer mounts) over 8 bars at 1.08 m/s against 3, or the demo truck, loaded, over a 0.70 m
pitch at 0.98 m/s against 0.7995 m, are not refused.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import scipy.ndimage
import scipy.signal

from forkride.ride import track
from forkride.truck import corners, speed

__all__ = ["record_train", "other_track"]

#: An event is held where a clear hit lies this close, s (the estimator's OUTLIER_S and a sample).
REACH_S = 0.007
#: Of the peaks closer than this, only the highest is a clear hit, s (the detector's lobes about a corner).
NMS_S = 0.045
#: A bar is seen where it holds this many of its four events.
SEEN = 2
#: The record's first bar holds this many of its four events.
FIRST_SEEN = 3
#: The record's pitch is searched within these multiples of the configured one.
PITCH_RANGE_REL = (0.5, 2.0)
#: Of the candidate trains, this many (those holding the most events over their first bars) are refined.
KEEP = 8
#: Half-width and step of the refining grid of speed and pitch, relative.
REFINE_REL, REFINE_STEP_REL = 0.01, 5e-4
#: What a missed event costs, in held ones, when trains are compared.
LAMBDA = 0.5
#: A held hit this close to an event of the configured train is explained by it, s.
EXPLAIN_S = 0.010
#: Another train holds G greater than the configured train's by at least this much (step 4).
MARGIN = 3.0
#: This many bars of the record's train that the configured train does not explain refuse the ride.
OTHER_BARS = 2
#: Pitches closer than this (relative) are taken as the same in the finding's text.
SAME_PITCH_REL = 0.02


def _clear_hits(seat_base, fs: float) -> np.ndarray:
    """Times of the clear hits (method, step 1), s."""
    d, _ = corners.corner_detector(seat_base, fs)
    dsn = scipy.ndimage.gaussian_filter1d(d, 0.5 * speed.CENTROID_S * fs)
    peaks, _ = scipy.signal.find_peaks(dsn, height=speed.STRONG, distance=max(1, int(round(NMS_S * fs))))
    return peaks / fs


def _nearest(hits: np.ndarray, q, reach: float) -> np.ndarray:
    """The clear hit nearest each query time where within ``reach`` (else nan)."""
    q = np.asarray(q, dtype=float)
    if hits.size == 0:
        return np.full(q.shape, np.nan)
    i = np.searchsorted(hits, q)
    lo, hi = hits[np.clip(i - 1, 0, hits.size - 1)], hits[np.clip(i, 0, hits.size - 1)]
    t = np.where(np.abs(q - lo) <= np.abs(q - hi), lo, hi)
    return np.where(np.abs(q - t) <= reach, t, np.nan)


def _events(a, alpha, beta, offsets: np.ndarray, bars) -> np.ndarray:
    """Event times ``(..., len(bars), 4)`` of trains ``(a, alpha, beta)`` (broadcast) at bar indices ``bars``."""
    a, alpha, beta = (np.asarray(z, dtype=float)[..., None, None] for z in (a, alpha, beta))
    return a + np.asarray(bars, dtype=float)[:, None] * beta + offsets * alpha


def _reach(a, beta, t_end) -> np.ndarray:
    """Bar indices ``0, 1, ...`` of a train whose front touches come before ``t_end``."""
    return np.arange(max(1, int(math.ceil((t_end - a) / beta))))


def _held(hits, q, t_end, reach=REACH_S) -> np.ndarray:
    """Events held per bar, ``-1`` for a bar the record does not cover."""
    c = np.isfinite(_nearest(hits, q, reach)).sum(axis=-1)
    return np.where((q.max(axis=-1) < t_end) & (q.min(axis=-1) > corners.EDGE_S), c, -1)


def _gain(c: np.ndarray) -> float:
    """``G`` of the method (step 3) of a train's events held per bar (``-1``: not covered)."""
    c = c[c >= 0]
    return float(np.max(np.cumsum(c - LAMBDA * (4 - c)))) if c.size else -math.inf


def _extent(hits, q: np.ndarray, covered: np.ndarray) -> int:
    """Bars from the first to the last of a train's bars (``q``: their events, in order) seen by hits that no
    earlier bar holds: where the wheelbase is near a multiple of the pitch, the rear wheel's events of one bar
    fall on the front's of a later one, which then is no bar of its own."""
    t = _nearest(hits, q, REACH_S)
    claimed, seen = set(), []
    for i in range(q.shape[0]):
        own = [x for x in t[i] if np.isfinite(x) and x not in claimed]
        claimed.update(own)
        if covered[i] and len(own) >= SEEN:
            seen.append(i)
    return seen[-1] - seen[0] + 1 if seen else 0


def _refine(hits, a, alpha, beta, offsets, t_end, pitch_m=None):
    """The grid of :data:`REFINE_REL` about one train, then least squares on the hits it holds; with
    ``pitch_m`` the pitch is kept (``beta = pitch_m alpha``)."""
    g = 1.0 + REFINE_STEP_REL * np.arange(-round(REFINE_REL / REFINE_STEP_REL), round(REFINE_REL / REFINE_STEP_REL) + 1)
    al = alpha * g[:, None]
    be = al * pitch_m if pitch_m is not None else beta * g[None, :]
    score = np.where((c := _held(hits, _events(a, al, be, offsets, _reach(a, be.min(), t_end)), t_end)) > 0, c, 0)
    j = np.unravel_index(np.argmax(score.sum(axis=-1)), np.broadcast_shapes(al.shape, be.shape))
    alpha = float(np.broadcast_to(al, score.shape[:2])[j])
    beta = float(np.broadcast_to(be, score.shape[:2])[j])
    for _ in range(2):
        q = _events(a, alpha, beta, offsets, _reach(a, beta, t_end))
        t = _nearest(hits, q, REACH_S)
        ok = np.isfinite(t) & (q < t_end)
        i, k = np.nonzero(ok)
        if i.size < 4 or np.unique(i).size < 2 or np.unique(k).size < 2:
            break
        if pitch_m is None:
            A = np.column_stack([np.ones(i.size), i, offsets[k]])
            a_, beta_, alpha_ = np.linalg.lstsq(A, t[ok], rcond=None)[0]
        else:
            A = np.column_stack([np.ones(i.size), i * pitch_m + offsets[k]])
            a_, alpha_ = np.linalg.lstsq(A, t[ok], rcond=None)[0]
            beta_ = alpha_ * pitch_m
        if not (alpha_ > 0 and beta_ > 0):
            break
        a, alpha, beta = float(a_), float(alpha_), float(beta_)
    return a, alpha, beta


def _from_first_bar(hits, offsets, alphas, p_lo, p_hi, t_end) -> list:
    """Candidate trains from the record's first bar (method, step 3), refined."""
    if hits.size == 0:
        return []
    # events held by a bar whose front touch is each hit, at each speed: (hits, speeds)
    first = np.isfinite(_nearest(hits, hits[:, None, None] + offsets * alphas[:, None], REACH_S)).sum(axis=-1)
    starts = np.flatnonzero(first.max(axis=1) >= FIRST_SEEN)
    if starts.size == 0:
        return []
    j = starts[0]
    a = float(hits[j])
    alpha = float(np.median(alphas[first[j] == first[j].max()]))
    later = hits[(hits > a + p_lo * alpha) & (hits < a + (2 * p_hi + offsets[-1]) * alpha)]
    betas = np.concatenate([((later[:, None] - a - offsets * alpha) / i).ravel() for i in (1, 2)])
    betas = betas[(betas >= p_lo * alpha) & (betas <= p_hi * alpha)]
    if betas.size == 0:
        return []
    c = _held(hits, _events(a, alpha, betas, offsets, range(3)), t_end, 2 * REACH_S)
    order = np.argsort(-np.where(c > 0, c, 0).sum(axis=-1), kind="stable")[:KEEP]
    return [_refine(hits, a, alpha, float(betas[k]), offsets, t_end) for k in order]


def record_train(seat_base, fs_hz: float, estimate: dict, *, spec: track.TrackSpec, wheelbase_m: float, radii,
                 speed_nominal_m_per_s: float, span_rel: float = 0.08) -> dict:
    """The bar train the record shows against the configured track's (module docstring).

    Parameters
    ----------
    seat_base : array_like, shape (nt,)
        The seat base's vertical acceleration as recorded, m/s^2.
    fs_hz : float
    estimate : dict
        :func:`forkride.truck.speed.estimate_speed`'s result for this record and track.
    spec, wheelbase_m, radii, speed_nominal_m_per_s, span_rel
        As given to :func:`forkride.truck.speed.estimate_speed`.

    Returns
    -------
    dict
        ``finding``: "" where the record shows the configured track's train and no other, else what it
        shows instead (:func:`other_track`); ``bars``: the bars of the record's train, its first to its last
        seen one; ``pitch_m``, ``speed_m_per_s``: its pitch and speed; ``held``: its events held per bar;
        ``other_bars``: its seen bars the configured track does not explain.
    """
    x = np.asarray(seat_base, dtype=float)
    fs = float(fs_hz)
    hits = _clear_hits(x, fs)
    t_end = x.size / fs - corners.EDGE_S
    offsets = speed.event_distances_m(dataclasses.replace(spec, bars=1), wheelbase_m, radii)[0]
    n, pitch = spec.bars, spec.spacing_m

    # the configured train as estimated, and refined on the clear hits (its pitch kept)
    est = (float(estimate["first_touch_s"]), 1.0 / float(estimate["speed_m_per_s"]))
    est = (*est, pitch * est[1])
    trains = [est, _refine(hits, *est, offsets, t_end, pitch_m=pitch)]
    a, alpha, beta = max(trains, key=lambda tr: _gain(_held(hits, _events(*tr, offsets, range(n)), t_end)))
    # more bars at its pitch: before its first and after its last, as far as the record covers (step 3)
    before = int(math.ceil((a - corners.EDGE_S) / beta))
    idx = np.arange(-before, n + len(_reach(a + n * beta, beta, t_end)))
    q = _events(a, alpha, beta, offsets, idx)
    held = _held(hits, q, t_end)
    conf_gain = _gain(held[idx >= 0])
    # an extra bar is seen by events of its own, not by those it shares with the configured bars (where the
    # wheelbase is near a multiple of the pitch, the rear wheel's events of one fall on the front's of another)
    own = np.abs(q[..., None] - q[(idx >= 0) & (idx < n)].reshape(-1)).min(axis=-1) > EXPLAIN_S
    extra = (np.isfinite(_nearest(hits, q, REACH_S)) & own).sum(axis=-1) >= SEEN
    extra &= (held >= 0) & ((idx < 0) | (idx >= n))
    rec = {"bars": _extent(hits, q, held >= 0), "pitch_m": pitch, "speed_m_per_s": 1.0 / alpha,
           "held": held[held >= 0], "other_bars": int(np.count_nonzero(extra)), "finding": ""}
    if rec["other_bars"] >= OTHER_BARS:
        rec["finding"] = _finding(rec, spec)
        return rec

    # another train from the record's first bar, holding clearly more (step 4)
    nv = int(round(span_rel / speed.GRID_STEP_REL))
    alphas = 1.0 / (float(speed_nominal_m_per_s) * (1 + speed.GRID_STEP_REL * np.arange(-nv, nv + 1)))
    lo, hi = (r * pitch for r in PITCH_RANGE_REL)
    best, best_gain = None, -math.inf
    for tr in _from_first_bar(hits, offsets, alphas, lo, hi, t_end):
        c = _held(hits, _events(*tr, offsets, _reach(tr[0], tr[2], t_end)), t_end)
        if _gain(c) > best_gain:
            best, best_gain = (tr, c), _gain(c)
    if best is None or best_gain < conf_gain + MARGIN:
        return rec
    (a2, alpha2, beta2), c = best
    q2 = _events(a2, alpha2, beta2, offsets, range(c.size))
    t = _nearest(hits, q2, REACH_S)
    explained = _nearest(hits, _events(a, alpha, beta, offsets, range(n)).reshape(-1), EXPLAIN_S)
    unexplained = (np.isfinite(t) & ~np.isin(t, explained[np.isfinite(explained)])).sum(axis=-1)
    seen = c >= SEEN
    other = {"bars": _extent(hits, q2, c >= 0), "pitch_m": beta2 / alpha2,
             "speed_m_per_s": 1.0 / alpha2, "held": c[c >= 0],
             "other_bars": int(np.count_nonzero(seen & (unexplained >= SEEN))), "finding": ""}
    if other["other_bars"] >= OTHER_BARS:
        other["finding"] = _finding(other, spec)
        return other
    return rec


def _finding(rec: dict, spec: track.TrackSpec) -> str:
    has = f"{spec.bars}"
    if abs(rec["pitch_m"] / spec.spacing_m - 1) > SAME_PITCH_REL:
        has += f" at {spec.spacing_m:.2f} m pitch"
    return (f"the record shows {rec['bars']} bar hits at {rec['pitch_m']:.2f} m pitch where ranking.track has "
            f"{has}: the ride was driven over another track")


def other_track(seat_base, fs_hz: float, estimate: dict, *, spec: track.TrackSpec, wheelbase_m: float, radii,
                speed_nominal_m_per_s: float, span_rel: float = 0.08) -> str:
    """What shows the ride was driven over another track than ``spec``, in one line ("" where nothing does).

    Parameters as :func:`record_train`'s. The line reads, for example, "the record shows 8 bar hits at
    0.80 m pitch where ranking.track has 3: the ride was driven over another track".
    """
    return record_train(seat_base, fs_hz, estimate, spec=spec, wheelbase_m=wheelbase_m, radii=radii,
                        speed_nominal_m_per_s=speed_nominal_m_per_s, span_rel=span_rel)["finding"]
