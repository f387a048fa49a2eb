"""Clipping and overload of a record: the flat tops an overloaded accelerometer channel leaves.

An accelerometer driven past its range, or an amplifier or converter past full scale, holds the
largest value it can give while the true acceleration goes on: the record shows flat tops at its
extreme. A ride with one is flagged, not refused: its other channel and its other bars may still serve,
but the calibration leaves it out (:mod:`forkride.truck.folder`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["flat_tops", "CLIP_BAND_REL", "CLIP_MIN_RUN", "CLIP_STEP_BANDS", "CLIP_STEP_SPREAD", "CLIP_FLAT_REL"]

#: A flat top: a run of at least CLIP_MIN_RUN samples within CLIP_BAND_REL x max |a| of the record's extreme ...
CLIP_BAND_REL = 1e-3
CLIP_MIN_RUN = 3
#: ... that the record enters and leaves by a step of at least CLIP_STEP_BANDS bands and CLIP_STEP_SPREAD
#: times the run's own spread: a rail, not the rounded top of a smooth peak.
CLIP_STEP_BANDS = 2.0
CLIP_STEP_SPREAD = 5.0
#: ... and that holds its value: its spread at most CLIP_FLAT_REL x max |a| (a converter's full-scale code, or
#: a rail with its converter's noise, far below 0.01 %; a sharp crest caught by three samples, as a record
#: resampled by its exporter shows one, creeps over a few 0.01 %).
CLIP_FLAT_REL = 1e-4


def flat_tops(a, *, band_rel: float = CLIP_BAND_REL, min_run: int = CLIP_MIN_RUN) -> list[tuple[int, int, float]]:
    """Where a record holds its extreme value as an overloaded channel does: the flat tops of clipping.

    A flat top is a run of at least ``min_run`` consecutive samples within ``band_rel`` x max |a| of the
    record's largest (or smallest) value that the record enters and leaves by a step of at least
    :data:`CLIP_STEP_BANDS` bands and :data:`CLIP_STEP_SPREAD` times the run's own spread, and whose spread
    is at most :data:`CLIP_FLAT_REL` x max |a|. The steps tell a
    rail from the rounded top of a smooth peak: a sine of frequency f sampled at fs stays within 0.1 % of
    its crest for about 0.014 fs / f samples (7 samples of a 2 Hz seat motion at 1 kHz) but creeps in and
    out of that band by steps of the order of the band itself, while a clipped hit arrives at the rail
    from far below it and stays there.

    Parameters
    ----------
    a : array_like
        The record, any unit.
    band_rel : float
        Width of the band below the extreme, relative to max |a|.
    min_run : int
        Fewest samples held at the extreme that make a flat top.

    Returns
    -------
    list of (start, stop, value)
        Sample ranges ``a[start:stop]`` of the flat tops and the extreme they hold, in record order.
    """
    a = np.asarray(a, dtype=float)
    peak = float(np.max(np.abs(a))) if a.size else 0.0
    if not peak > 0:
        return []
    band = band_rel * peak
    tops = []
    for sign in (1.0, -1.0):
        x = sign * a
        near = x >= x.max() - band
        edges = np.diff(np.concatenate(([0], near.astype(np.int8), [0])))
        for start, stop in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)):
            if stop - start < min_run:
                continue
            run = x[start:stop]
            if float(np.ptp(run)) > CLIP_FLAT_REL * peak:
                continue   # the run creeps: a crest, not a rail
            steps = ([abs(x[start] - x[start - 1])] if start > 0 else []) + \
                ([abs(x[stop - 1] - x[stop])] if stop < len(x) else [])
            if not steps or min(steps) >= max(CLIP_STEP_BANDS * band, CLIP_STEP_SPREAD * float(np.ptp(run))):
                tops.append((int(start), int(stop), float(sign * x.max())))
    return sorted(tops)
