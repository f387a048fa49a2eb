"""The true speed of a test-track ride and when its front tire met the first bar, from the seat base alone.

A truck driven over the test track at a constant speed ``v`` meets the bars at times the track's
geometry fixes: with the bars' leading edges ``x_i`` (:func:`forkride.ride.track.bar_edges`), the
wheelbase ``L`` and a rigid wheel of radius ``R`` rolling over a bar of height ``h`` and width ``w``, the
wheel centre starts to rise ``u = sqrt(2 R h - h^2)`` ahead of the leading edge (the tire touches the
bar's corner) and is back on the floor ``u`` behind the trailing edge. Taking the time ``T0`` at which
the front tire touches the first bar as the origin, the front wheel centre has travelled ``s = v (t -
T0)`` past its touch point and the four events of bar ``i`` fall at::

    front touch    T0 + (x_i - x_0) / v
    front landing  T0 + (x_i - x_0 + w + 2 u_f) / v
    rear touch     T0 + (x_i - x_0 + L + u_f - u_r) / v
    rear landing   T0 + (x_i - x_0 + L + u_f + w + u_r) / v

At each of them the wheel centre's vertical velocity jumps (by ``+v u / (R - h)`` at a touch, by the
same at a landing, where its descent stops): the tire force, and with it the body's acceleration,
turns a corner there, whatever the truck. This module finds those corners and nothing else: it uses no
model of the truck (no modes, no delays, no tire law).

Method
------
1.-2. The detector (:mod:`forkride.truck.corners`): the engine's tone notched out, the size of a corner
   at every sample over its running median; smoothed by a Gaussian of :data:`SMOOTH_S` for the coarse
   search.
3. Coarse search: the template of the events above (weights falling with the bar's index, since the
   response grows chaotic after the first hits) is summed over the detector at every start sample, for
   speeds on a grid of :data:`GRID_STEP_REL` over ``speed_nominal (1 +- span_rel)``; the best pair wins.
4. Refinement, of each of the :data:`CANDIDATES` best local maxima over speed (of those whose ``quality``
   reaches :data:`MIN_QUALITY`, the one whose fitted train holds the most events, weighted as in the
   template, is kept, then the one of highest ``quality``:
   a wheel that bounces leaves few clear corners on the true train, while a train a few % off holds the
   first bars' clear ones only): each event's corner time is the detector's weighted centroid about its peak near the
   coarse prediction; the times are fitted by weighted least squares with ``1 / v`` common and one
   offset per kind of event (the detector may lag the corner differently for the front and the rear),
   iteratively dropping events more than :data:`OUTLIER_S` off.
5. The first touch: on the quiet record before it, the body is at rest; the seat-base acceleration is
   fitted, on ``[T - PRE_FIT_S, T + POST_FIT_S]``, by a line, the engine's harmonics at the refined
   frequency and a corner ``J (t - T)_+ + K (t - T)_+^2``, for ``T`` on a 0.1-sample grid about the
   detector's front-touch time; the ``T`` of least residual (a parabola through its neighbours) is the
   first touch.

``quality`` is the geometric mean of the weighted share of events found as clear corners (a detector
peak of at least :data:`STRONG`) within :data:`OUTLIER_S` of the fitted train and the plain share of
such events among the later half of the bars (a train at a wrong speed matches the first bars only).
Below :data:`MIN_QUALITY` the record is refused. Limits: a search span centred far (some 15-20 %) from
the true speed can lock onto a partial match of quality up to about 0.4; the demo rides' true trains
score 0.45-0.85. The configured train is fitted wherever it fits best, even to a record of another track
(over more bars, or at another pitch): :mod:`forkride.truck.trackcheck` looks for the train the record shows.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import scipy.ndimage
import scipy.optimize
import scipy.signal

from forkride.ride import track
from forkride.truck.corners import corner_detector

__all__ = ["estimate_speed", "event_distances_m"]

#: Gaussian smoothing (standard deviation) of the detector for the coarse search, s.
SMOOTH_S = 0.012
#: Relative step of the coarse speed grid.
GRID_STEP_REL = 5e-4
#: Events further than this from the fitted train are left out of the fit, s.
OUTLIER_S = 0.006
#: The first-touch fit's window before and after the touch, s.
PRE_FIT_S = 0.4
#: The quiet record is taken to end this long before the detector's first touch, s.
QUIET_BEFORE_S = 0.06
#: The first-touch fit runs until the first rise reaches this share of its first peak.
RISE_FRACTION = 0.4
#: Weight of bar ``i`` in the template and the fit: ``1 / (1 + i / EARLY_BARS)``.
EARLY_BARS = 2.0
#: How far from the coarse train the first corner search reaches (the second: a third of it), s.
SEARCH_S = 0.024
#: Half-width of the detector's centroid about a peak, s.
CENTROID_S = 0.006
#: Scale of the robust loss of the train's fit, s.
ROBUST_S = 0.003
#: Coarse candidates refined (the best local maxima over speed, at least CANDIDATE_SEP_REL apart).
CANDIDATES, CANDIDATE_SEP_REL = 5, 0.002
#: A detector peak at least this high (over its running median) is a clear hit.
STRONG = 4.0
#: Below this quality the record is taken to show no bar train.
MIN_QUALITY = 0.25


def event_distances_m(spec: track.TrackSpec, wheelbase_m: float, radii) -> tuple[np.ndarray, np.ndarray,
                                                                                    np.ndarray]:
    """Where the front wheel centre is, past its first touch, at each event of the module docstring.

    Parameters
    ----------
    spec : TrackSpec
        The track (nominal bar positions; its jitter is ignored: a measured track has fixed bars).
    wheelbase_m : float
    radii : (float, float)
        Front and rear wheel radii, m.

    Returns
    -------
    distance : ndarray, shape (4 bars,)
        m; the event's time is ``T0 + distance / v``.
    kind : ndarray of int
        0 front touch, 1 front landing, 2 rear touch, 3 rear landing.
    bar : ndarray of int
        The bar's index.
    """
    edges = track.bar_edges(dataclasses.replace(spec, spacing_jitter_rel=0.0))
    u = [track.lift_half_length_m(spec, r) - spec.width_m / 2 for r in radii]
    x = edges - edges[0]
    w, L = spec.width_m, float(wheelbase_m)
    offs = (0.0, w + 2 * u[0], L + u[0] - u[1], L + u[0] + w + u[1])
    dist = np.concatenate([x + o for o in offs])
    kind = np.repeat(np.arange(4), x.size)
    bar = np.tile(np.arange(x.size), 4)
    return dist, kind, bar


def _scores(ds: np.ndarray, fs: float, dist: np.ndarray, weight: np.ndarray, speeds: np.ndarray):
    """Template sums ``S[v, t0]`` over start samples (linear interpolation of the detector)."""
    n = ds.size
    out = np.full((speeds.size, n), -np.inf)
    idx = np.arange(n, dtype=float)
    for a, v in enumerate(speeds):
        lag = dist / v * fs
        m = n - int(math.ceil(lag.max())) - 1
        if m <= 0:
            continue
        s = np.zeros(m)
        for lk, wk in zip(lag, weight):
            s += wk * np.interp(idx[:m] + lk, idx, ds)
        out[a, :m] = s
    return out


def _first_touch(x: np.ndarray, fs: float, f0: float | None, guess_s: float) -> float:
    """The corner of the quiet record's first hit (module docstring, step 5), record time, s."""
    t = np.arange(x.size) / fs
    g = float(guess_s)
    q0, q1 = max(0, int((g - QUIET_BEFORE_S - PRE_FIT_S) * fs)), int((g - QUIET_BEFORE_S) * fs)
    if q1 - q0 < int(0.1 * fs):
        return g
    cols = [np.ones_like(t), t - t[q1]]
    if f0 is not None:
        for j in (1, 2):
            if j * f0 < 0.45 * fs:
                cols += [np.cos(2 * np.pi * j * f0 * t), np.sin(2 * np.pi * j * f0 * t)]
    B = np.column_stack(cols)
    c = np.linalg.lstsq(B[q0:q1], x[q0:q1], rcond=None)[0]
    e = x - B @ c  # the quiet record's line and tone taken out, extrapolated over the touch
    sigma = float(np.std(e[q0:q1]))
    # the first rise: |e| above 8 sigma after the quiet part, up to its first peak
    above = np.flatnonzero(np.abs(e[q1:]) > 8 * sigma)
    if above.size == 0:
        return g
    k = q1 + int(above[0])
    sgn = np.sign(e[k])
    es = sgn * e
    while k + 1 < x.size and es[k + 1] >= es[k]:
        k += 1
    end = q1 + int(np.flatnonzero(es[q1:k + 1] >= RISE_FRACTION * es[k])[0]) + 1
    a = max(q0, q1 - int(0.06 * fs))
    tt, yy = t[a:end], es[a:end]
    cands = np.arange(t[a] + 0.03, t[end - 1] - 1.5 / fs, 0.1 / fs)
    if cands.size < 3:
        return g
    res = np.empty(cands.size)
    for i, T in enumerate(cands):
        h = np.maximum(tt - T, 0.0)
        A = np.column_stack([np.ones_like(tt), tt - T, h, h * h])
        r = yy - A @ np.linalg.lstsq(A, yy, rcond=None)[0]
        res[i] = r @ r
    i = int(np.argmin(res))
    if 0 < i < cands.size - 1:
        y0, y1, y2 = res[i - 1:i + 2]
        den = y0 - 2 * y1 + y2
        if den > 0:
            return float(cands[i] + 0.5 * (y0 - y2) / den * (cands[1] - cands[0]))
    return float(cands[i])


def _corners(d: np.ndarray, dsn: np.ndarray, fs: float, pred: np.ndarray, reach_s: float):
    """Each event's corner: the detector's weighted centroid about its highest peak within ``reach_s``
    of the prediction (nan where none); and that peak's height."""
    found = np.full(pred.size, np.nan)
    strength = np.zeros(pred.size)
    half = max(1, int(round(CENTROID_S * fs)))
    r = max(1, int(round(reach_s * fs)))
    for k, tp in enumerate(pred):
        c = int(round(tp * fs))
        a0, b0 = max(c - r, 0), min(c + r + 1, d.size)
        if b0 - a0 < 3:
            continue
        pk = a0 + int(np.argmax(dsn[a0:b0]))
        a1, b1 = max(pk - half, 0), min(pk + half + 1, d.size)
        wgt = d[a1:b1]
        if wgt.sum() <= 0:
            continue
        found[k] = float(np.sum(wgt * np.arange(a1, b1)) / wgt.sum()) / fs
        strength[k] = dsn[pk]
    return found, strength


def _fit_train(found, strength, dist, kind, weight, inv_v, offs):
    """``found ~ offs[kind] + dist inv_v`` by weighted least squares (soft-L1 loss), then again without
    the events more than :data:`OUTLIER_S` off. Returns ``inv_v, offs, ok``."""
    ok = np.isfinite(found)
    kinds = sorted(set(kind[ok]))
    if np.count_nonzero(ok) < len(kinds) + 2:
        return inv_v, offs, ok
    offs = offs.copy()
    w = np.sqrt(weight) * np.maximum(strength, 1e-6)
    for robust in (True, False):
        A = np.column_stack([dist[ok]] + [(kind[ok] == q).astype(float) for q in kinds])
        x0 = np.concatenate([[inv_v], offs[kinds]])
        sol = scipy.optimize.least_squares(lambda p: (A @ p - found[ok]) * w[ok], x0,
                                           loss="soft_l1" if robust else "linear",
                                           f_scale=ROBUST_S * float(np.median(w[ok])), x_scale=np.abs(x0) + 1e-3)
        inv_v = float(sol.x[0])
        offs[kinds] = sol.x[1:]
        new = np.isfinite(found) & (np.abs(found - (offs[kind] + dist * inv_v)) < OUTLIER_S)
        if np.count_nonzero(new) < len(kinds) + 2 or set(kind[new]) != set(kinds):
            break
        ok = new
    return inv_v, offs, ok


def _refine(d, dsn, fs, dist, kind, bar, weight, v_c, t0_c, v0, span_rel):
    """Steps 4 and the quality of the module docstring from one coarse train ``(v_c, t0_c)``.
    Returns ``quality, v, offs, ok, found, t0_c``."""
    pred = t0_c + dist / v_c
    inv_v, offs = 1.0 / v_c, np.full(4, t0_c)
    for reach in (SEARCH_S, SEARCH_S / 3):
        found, strength = _corners(d, dsn, fs, pred, reach)
        inv_v, offs, ok = _fit_train(found, strength, dist, kind, weight, inv_v, offs)
        pred = offs[kind] + dist * inv_v
    v = 1.0 / inv_v if inv_v > 0 else v_c
    if not (abs(v / v0 - 1) <= span_rel) or not np.isfinite(v):
        v = v_c
    clear = ok & (strength >= STRONG)
    late = bar >= (bar.max() + 1) // 2
    late_share = float(np.mean(clear[late])) if late.any() else 1.0
    quality = float(np.clip(np.sqrt(np.sum(weight[clear]) / np.sum(weight) * late_share), 0.0, 1.0))
    return quality, float(v), offs, ok, found, t0_c


def estimate_speed(seat_base, fs_hz: float, *, spec: track.TrackSpec, wheelbase_m: float, radii,
                   speed_nominal_m_per_s: float, span_rel: float = 0.08) -> dict:
    """The true speed of a ride over the test track and when its front tire first touched the bars.

    Parameters
    ----------
    seat_base : array_like, shape (nt,)
        The seat base's vertical acceleration as recorded, m/s^2 (AC coupled, engine tone and noise).
    fs_hz : float
        Its sample rate, Hz.
    spec : TrackSpec
        The track (``ranking.track``).
    wheelbase_m : float
    radii : (float, float)
        Front and rear wheel radii, m.
    speed_nominal_m_per_s : float
        The speed the driver aimed at.
    span_rel : float
        The true speed is searched within ``speed_nominal (1 +- span_rel)``.

    Returns
    -------
    dict
        ``speed_m_per_s``; ``first_touch_s``: record time at which the front tire touches the first
        bar, i.e. its wheel centre starts to rise (``sqrt(2 R h - h^2)`` ahead of the bar's leading
        edge, the convention of :func:`forkride.truck.testtrack.simulate_test_ride`'s ``pre_roll_s``
        and of the lift of :func:`forkride.ride.track.bar_height`); ``quality`` in [0, 1];
        ``hits_s``: the fitted event times (module docstring), shape (4 bars,), ordered front touch,
        front landing, rear touch, rear landing, bar by bar; ``found_s``: the detected corner times (nan
        where none was found).

    Raises
    ------
    ValueError
        One line: bad arguments, or the record shows no bar train within ``span_rel`` of the nominal
        speed (too short to hold it, or no clear train).
    """
    x = np.asarray(seat_base, dtype=float)
    fs = float(fs_hz)
    v0 = float(speed_nominal_m_per_s)
    if x.ndim != 1 or x.size < 16 or not np.all(np.isfinite(x)):
        raise ValueError("The parameter 'seat_base' must be a 1-D array of at least 16 finite samples.")
    for name, val in (("fs_hz", fs), ("speed_nominal_m_per_s", v0), ("wheelbase_m", float(wheelbase_m))):
        if not (math.isfinite(val) and val > 0):
            raise ValueError(f"The parameter '{name}' must be a finite number > 0, got {val!r}.")
    if not (math.isfinite(span_rel) and 0 < span_rel < 0.5):
        raise ValueError(f"The parameter 'span_rel' must lie in (0, 0.5), got {span_rel!r}.")
    if fs < 100:
        raise ValueError(f"The parameter 'fs_hz' must be >= 100 Hz to time the bars' hits, got {fs!r}.")

    dist, kind, bar = event_distances_m(spec, wheelbase_m, radii)
    weight = 1.0 / (1.0 + bar / EARLY_BARS)
    span_s = dist.max() / (v0 * (1 - span_rel))
    if span_s + 0.1 > x.size / fs:
        raise ValueError(f"The record ({x.size / fs:.3g} s) is shorter than the bar train takes at "
                         f"{v0 * (1 - span_rel):.3g} m/s ({span_s:.3g} s): it cannot cover the bars.")

    d, f0 = corner_detector(x, fs)
    ds = scipy.ndimage.gaussian_filter1d(d, SMOOTH_S * fs)
    dsn = scipy.ndimage.gaussian_filter1d(d, 0.5 * CENTROID_S * fs)

    # coarse: grid over speed and start
    nv = int(math.ceil(span_rel / GRID_STEP_REL))
    speeds = v0 * (1 + GRID_STEP_REL * np.arange(-nv, nv + 1))
    S = _scores(ds, fs, dist, weight, speeds)
    best_per_v = S.max(axis=1)
    a = int(np.argmax(best_per_v))
    if not np.isfinite(best_per_v[a]):
        raise ValueError("The record is too short to hold the bar train at any speed within the span.")
    # the best few local maxima over speed, each refined; the clearest train wins
    peaks = scipy.signal.find_peaks(np.where(np.isfinite(best_per_v), best_per_v, -1e300),
                                    distance=max(1, int(round(CANDIDATE_SEP_REL / GRID_STEP_REL))))[0]
    peaks = peaks[np.argsort(best_per_v[peaks])[::-1][:CANDIDATES]] if peaks.size else np.array([a])
    best, best_key = None, None
    for c in peaks:
        trial = _refine(d, dsn, fs, dist, kind, bar, weight, speeds[c], float(np.argmax(S[c])) / fs, v0, span_rel)
        # a clear enough train first, then the one that holds the most events, then the clearest
        key = (trial[0] >= MIN_QUALITY, float(np.sum(weight[trial[3]])), trial[0])
        if best is None or key > best_key:
            best, best_key = trial, key
    quality, v, offs, ok, found, t0_c = best
    if quality < MIN_QUALITY or abs(v / v0 - 1) > span_rel * (1 - 0.5 * GRID_STEP_REL / span_rel) - GRID_STEP_REL:
        raise ValueError(f"The record shows no clear bar train within {100 * span_rel:.3g} % of the nominal "
                         f"speed {v0:.3g} m/s (quality {quality:.2f}, best speed {v:.4g} m/s).")

    # the first touch: the corner on the quiet record
    t_front = offs[0] if ok[(kind == 0)].any() else t0_c
    T0 = _first_touch(x, fs, f0, float(t_front))
    return {"speed_m_per_s": float(v), "first_touch_s": float(T0), "quality": quality,
            "hits_s": T0 + dist / v, "found_s": found, "engine_hz": f0}
