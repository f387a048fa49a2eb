"""Is the record a drop of this wheel? Physics checks run before any fit.

A record that passes the signal checks may still not be a drop at all (a shaker's sine, a square
wave, noise) or not the drop it is said to be (a late trigger that misses the first impact, a record
that starts inside a contact, a fall from another height). Each check rests on a law a dropped wheel
cannot break, measured from the segmented impacts (:func:`forkride.identify.segment.find_impacts`)
without any tire model:

- **energy** (:func:`energy_gain`): a tire only dissipates, so every flight is shorter than the
  one before (``t_f,i+1 / t_f,i`` is the restitution of impact ``i+1`` with the gravity of the flight,
  below 1), and the first rebound cannot rise above the release height
  (``g t_f,1 / 2 sqrt(2 g h0) < 1``).
- **bounce decay** (:func:`bounce_decay`): bounces decay geometrically; flight times that stay
  the same from impact to impact are a periodic excitation, not bounces.
- **contact at the start** (:func:`contact_at_start`): a record that starts inside a contact has
  lost its first touchdown; its first flight is not a fall from release.
- **free fall** (:func:`free_fall`): before the first impact the wheel falls freely: a DC-coupled
  sensor reads 0, an AC-coupled one ``-g exp(-2 pi f_c t)`` from the release, never below -1 g.
- **first fall** (:func:`first_fall`): the fall from release to the first touchdown is the stated
  drop height, within ``protocol.drop_height_tolerance_m``; measured by the time from the release
  to the first touchdown where the record shows the release, else by the first pulse's area
  ``v_in + v_out + g dT`` (paper Eq. 2 integrated, ``v_out`` from the flight after it, the scale
  from the later pulses); a first fall that lasts longer than a fall from the stated height is not
  one, and a record without the release is flagged.

Each returns problems ``{"code", "field", "message", "refuse"}``: ``refuse`` means the record is
not a drop of this wheel as stated and no tire is identified from it; otherwise it is a flag (the
tire is identified, with the warning beside it).
"""

from __future__ import annotations

import numpy as np

from forkride.contracts import STANDARD_GRAVITY
from forkride.identify.segment import baseline, leading_lobe, noise_sigma

__all__ = ["bounce_decay", "contact_at_start", "energy_gain", "first_fall", "free_fall", "screen"]

#: Successive flight-time ratios above ``1 + ENERGY_MARGIN`` gain energy. The ratio of two flights
#: of 40 ms or more is known to 0.5 % (an edge to a sample at 12.8 kHz); tires of this study stay
#: below 0.95 (domain notes, section 1: eps about 0.7; a Hunt-Crossley tire's e = 1 - alpha v).
ENERGY_MARGIN = 0.02
#: Median successive flight-time ratio at or above which the impacts do not decay as bounces do.
DECAY_MAX_RATIO = 0.97
#: Fewest flight-time ratios over which a lack of decay is judged.
DECAY_MIN_RATIOS = 3
#: An AC-coupled free fall reads ``-g exp(-w t)``: a mean over its first ``FREE_FALL_START_S`` below
#: ``-(1 + FREE_FALL_MARGIN) g`` (less four noise sigmas of that mean) is not one; neither is a reading
#: whose mean departs from the free-fall model by more than ``FREE_FALL_MEAN`` (in g). Means, not
#: r.m.s.: hum or vibration on a free fall (the signal checks flag it) does not move them.
FREE_FALL_MARGIN = 0.2
FREE_FALL_START_S = 0.02
FREE_FALL_MEAN = 0.25
#: Edges of the free fall left out of the check, s (release step and touchdown).
FREE_FALL_TRIM_S = 2e-3
#: A first fall longer than a fall from the stated height plus the height tolerance, by more than this
#: time (s), is not a fall from release.
FALL_TIME_MARGIN_S = 5e-3


def _problem(code, field, message, refuse):
    return {"code": code, "field": field, "message": message, "refuse": bool(refuse)}


def _usable(impacts):
    # the impacts the flight-time fit uses (methods._usable): strong enough to time their flights
    from forkride.identify.methods import _usable as usable

    return usable(impacts)


def energy_gain(impacts, drop_height_m) -> list[dict]:
    """Refuse a record whose flights grow: a restitution of 1 or more gains energy.

    The first flight is compared with the fall from the stated height (``g t_f,1 / 2 v0``, v0 =
    ``sqrt(2 g h0)``), each later one with the flight before it.
    """
    g = STANDARD_GRAVITY
    use = _usable(impacts)
    if not use:
        return []
    tf = np.array([impacts[i]["flight_time_s"] for i in use])
    e = np.concatenate([[0.5 * g * tf[0] / np.sqrt(2.0 * g * drop_height_m)], tf[1:] / tf[:-1]])
    j = int(np.argmax(e))
    if e[j] < 1.0 + ENERGY_MARGIN:
        return []
    if j == 0:
        what = (f"the first rebound ({1e3 * tf[0]:.1f} ms of flight) rises above the stated drop height "
                f"{drop_height_m:.3g} m: restitution {e[0]:.3f}")
    else:
        what = (f"the flight after impact {use[j] + 1} ({1e3 * tf[j]:.1f} ms) is longer than the one before "
                f"({1e3 * tf[j - 1]:.1f} ms): restitution {e[j]:.3f}")
    return [_problem("energy_gain", "restitution", f"{what} >= 1, the wheel would gain energy "
                     f"({len(use)} impacts, limit {1 + ENERGY_MARGIN:g}): not a drop", True)]


def bounce_decay(impacts) -> list[dict]:
    """Refuse impacts whose flight times do not decay as bounces do (a periodic excitation)."""
    use = _usable(impacts)
    tf = np.array([impacts[i]["flight_time_s"] for i in use])
    if len(tf) < DECAY_MIN_RATIOS + 1:
        return []
    ratio = float(np.median(tf[1:] / tf[:-1]))
    if ratio < DECAY_MAX_RATIO:
        return []
    return [_problem("no_bounce_decay", "bounce decay",
                     f"{len(tf)} flights of {1e3 * tf.min():.1f}-{1e3 * tf.max():.1f} ms, each {ratio:.3f} times "
                     f"the one before (median; bounces decay, limit {DECAY_MAX_RATIO:g}): a periodic excitation "
                     "(shaker, vibration), not a drop", True)]


def contact_at_start(record) -> list[dict]:
    """Refuse a record that starts inside a contact: its first touchdown, and the fall, are lost."""
    lobe = leading_lobe(record)
    if lobe is None:
        return []
    end_s, peak = lobe
    return [_problem("starts_in_contact", "first impact",
                     f"the record starts inside a contact ({peak / STANDARD_GRAVITY:.3g} g above the flight "
                     f"level until {1e3 * end_s:.1f} ms): the first touchdown is cut, so the first flight is "
                     "not a fall from release (trigger too late)", True)]


def _free_fall_part(record, touchdown_s, release_s):
    t = np.asarray(record.t, dtype=float)
    lo = (release_s if release_s is not None else t[0]) + FREE_FALL_TRIM_S
    return (t > lo) & (t < touchdown_s - FREE_FALL_TRIM_S)


def free_fall(record, impacts, drop_height_m, *, release_s, highpass_hz) -> list[dict]:
    """Refuse a record whose reading before the first impact is not a free fall.

    ``release_s``: :func:`forkride.identify.segment.release_time` (None: not in the record);
    ``highpass_hz``: the free-fall corner of :func:`forkride.identify.segment.free_fall_highpass_hz`.
    """
    g = STANDARD_GRAVITY
    fs = float(record.fs)
    t1 = impacts[0]["start_s"]
    sel = _free_fall_part(record, t1, release_s)
    n = int(np.count_nonzero(sel))
    if n < max(16, int(0.01 * fs)):
        return []
    t = np.asarray(record.t, dtype=float)[sel]
    y = np.asarray(record.a, dtype=float)[sel]
    a_all = np.asarray(record.a, dtype=float)
    sigma = noise_sigma(a_all - baseline(a_all, fs))
    t_r = release_s if release_s is not None else t1 - np.sqrt(2.0 * drop_height_m / g)
    hp = highpass_hz if highpass_hz is not None and np.isfinite(highpass_hz) else 0.0
    model = -g * np.exp(-2.0 * np.pi * hp * (t - t_r)) if hp > 0 else np.zeros_like(t)
    # the mean of the fall's first FREE_FALL_START_S, where a free fall reads nearest -1 g (AC) and a
    # flight after an impact reads its lowest (the high-pass's answer to the pulse); 20 ms average
    # out mains hum
    w = min(n, max(1, int(FREE_FALL_START_S * fs)))
    low = float(np.mean(y[:w]))
    if low < -(1.0 + FREE_FALL_MARGIN) * g - 4.0 * sigma / np.sqrt(w):
        return [_problem("no_free_fall", "free fall",
                         f"before the first impact (at {t1:.4f} s) the sensor reads {low / g:.3g} g: below the "
                         "-1 g of a free fall (AC-coupled) or the 0 g (DC-coupled); the wheel is not falling "
                         "from release (a bounce before the record started?)", True)]
    off = float(np.mean(y - model))
    if abs(off) > FREE_FALL_MEAN * g:
        return [_problem("no_free_fall", "free fall",
                         f"before the first impact (at {t1:.4f} s) the reading departs from a free fall "
                         f"({'DC: 0 g' if hp == 0 else f'AC: -1 g decaying at {hp:.3g} Hz'}) by {off / g:+.3g} g "
                         f"on average over {1e3 * n / fs:.0f} ms (limit {FREE_FALL_MEAN:g} g): no free fall "
                         "before it", True)]
    return []


def first_fall_height_from_area(impacts, highpass_hz) -> float | None:
    """Height of the fall before the first impact, m, from its pulse area (None if not measurable).

    The pulse area over the flight level before it is ``v_in + v_out + g dT`` (paper Eq. 2
    integrated); ``v_out`` and the later impacts' speeds follow from the flight times, ``v = g t_f /
    2``. The later pulses calibrate the area's scale (the share an AC coupling takes of a pulse, the
    sensitivity): the median of their area over ``v_in + v_out + g dT``; with fewer than three impacts,
    ``1 - pi f_c dT``, the first-order high-pass's share of a pulse of length dT.
    """
    g = STANDARD_GRAVITY
    if impacts[0]["flight_time_s"] is None:
        return None
    ratios = []
    for i in range(1, min(len(impacts) - 1, 4)):
        tf0, tf1 = impacts[i - 1]["flight_time_s"], impacts[i]["flight_time_s"]
        if tf0 and tf1:
            ratios.append(impacts[i]["area"] / (0.5 * g * (tf0 + tf1) + g * impacts[i]["contact_time_s"]))
    hp = highpass_hz if highpass_hz is not None and np.isfinite(highpass_hz) else 0.0
    scale = float(np.median(ratios)) if ratios else 1.0 - np.pi * hp * impacts[0]["contact_time_s"]
    v_in = impacts[0]["area"] / scale - 0.5 * g * impacts[0]["flight_time_s"] - g * impacts[0]["contact_time_s"]
    return float(v_in**2 / (2.0 * g)) if v_in > 0 else 0.0


def first_fall(record, impacts, drop_height_m, tolerance_m, *, release_s, highpass_hz) -> list[dict]:
    """Refuse a first fall that is not a fall from the stated drop height (within ``tolerance_m``).

    The release-to-touchdown time where the record shows the release (``h = g t^2 / 2``); without
    it, the first pulse's area (:func:`first_fall_height_from_area`) and the free fall before the
    first impact, which cannot last longer than the fall from ``drop_height_m + tolerance_m``. A record without the release is flagged: its first flight
    cannot be shown to be the fall from release.
    """
    g = STANDARD_GRAVITY
    t1 = impacts[0]["start_s"]
    h0 = float(drop_height_m)
    out = []
    heights = []
    if release_s is not None:
        heights.append(("from the release to the first touchdown", 0.5 * g * (t1 - release_s) ** 2))
    else:  # the pulse area, less direct (a clipped first pulse loses area): only without the release
        h_area = first_fall_height_from_area(impacts, highpass_hz)
        if h_area is not None:
            heights.append(("from the first impact's pulse area and flight times", h_area))
    bad = [(how, h) for how, h in heights if abs(h - h0) > tolerance_m]
    if bad:
        how, h = bad[0]
        out.append(_problem("first_fall", "first fall",
                            f"the fall {how} is {h:.3f} m, not the stated drop height {h0:.3f} m within "
                            f"{tolerance_m:g} m (protocol.drop_height_tolerance_m): not a fall of this drop "
                            "from release (first impact missing, late trigger, or another height)", True))
    if release_s is None:
        t = np.asarray(record.t, dtype=float)
        fall_s = t1 - float(t[0])
        longest = np.sqrt(2.0 * (h0 + tolerance_m) / g)
        if fall_s > longest + FALL_TIME_MARGIN_S and not out:
            out.append(_problem("first_fall", "first fall",
                                f"the wheel flies {1e3 * fall_s:.0f} ms before the first impact, longer than a "
                                f"fall from {h0 + tolerance_m:.3g} m ({1e3 * longest:.0f} ms): the first impact "
                                "is missing (late trigger)", True))
        out.append(_problem("release_not_recorded", "first fall",
                            "the release is not in the record (it starts "
                            f"{1e3 * fall_s:.0f} ms before the first impact, without the 1 g step of the "
                            "release): the first flight cannot be shown to be the fall from the stated drop "
                            "height, so a missing first impact cannot be ruled out", False))
    return out


def screen(record, impacts, drop_height_m, tolerance_m, *, release_s, highpass_hz) -> list[dict]:
    """Every check of this module on one segmented record, the refusals first."""
    found = (energy_gain(impacts, drop_height_m) + bounce_decay(impacts) + contact_at_start(record)
             + free_fall(record, impacts, drop_height_m, release_s=release_s, highpass_hz=highpass_hz)
             + first_fall(record, impacts, drop_height_m, tolerance_m, release_s=release_s,
                          highpass_hz=highpass_hz))
    return [p for p in found if p["refuse"]] + [p for p in found if not p["refuse"]]
