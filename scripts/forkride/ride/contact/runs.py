"""Runs of the half-car on linear push-only tires over the ranking's finite test track.

:func:`simulate_runs` takes one half-car per run (the truck and a draw of its tires) and the run's
speed, builds the floor inputs (:mod:`forkride.ride.track`), solves the unilateral contact exactly
(:func:`forkride.ride.contact.solver.simulate`) and returns the seat and body accelerations, and the
largest tire forces and the lift-off share over each run's evaluation window: a
:class:`forkride.ride.response.TrackResponse`.
A batch may mix half-cars of different sizes (with and without a seat): each consecutive block of one
size is solved by itself.
"""

from __future__ import annotations

import numpy as np

from forkride.ride import halfcar, track
from forkride.ride.contact.solver import from_halfcar, simulate
from forkride.ride.response import TrackResponse


def simulate_runs(params: list, spec: track.TrackSpec, speeds, fs: float, radii, *, rigid: bool = False,
                  edges=None, floors=None, nt: int | None = None, out=None, rows=("seat", "com")) -> TrackResponse:
    """Simulate runs over the track, one half-car and one speed per run.

    Parameters
    ----------
    params : list of HalfCarParams
        One per run (a load case and a draw of the tires).
    spec : TrackSpec
    speeds : array_like, shape (B,)
    fs : float
        Sample rate, Hz.
    radii : (float, float)
        Front and rear wheel radii, m.
    rigid : bool
        Rigid-mount limit model.
    edges, floors, nt
        As :func:`forkride.ride.track.build_runs`.
    out : ndarray, shape (B, 2, nt), optional
        Buffer for the seat and body accelerations (reused over batches).
    rows : (str, str)
        The two accelerations returned as ``seat_acc`` and ``com_acc``
        (:func:`forkride.ride.halfcar.output_rows`): by default the evaluation point (the seat pad where
        the half-car has a seat, else the seat point of the body) and the centre of mass.
    """
    if len(params) != len(speeds):
        raise ValueError("The parameters 'params' and 'speeds' must have one entry per run.")
    models = [halfcar.build(p, rigid) for p in params]
    sizes = [m.n for m in models]
    if len(set(sizes)) > 1:  # half-cars with and without a seat: each consecutive block of one size by itself
        return _by_size(sizes, params, spec, speeds, fs, radii, rigid=rigid, edges=edges, floors=floors, nt=nt,
                        out=out, rows=rows)
    p0 = params[0]
    runs = track.build_runs(spec, speeds, fs, p0.wheelbase_m, radii, edges=edges, floors=floors, nt=nt)
    cm = from_halfcar(models)
    if len({(p.seat_offset_m, p.has_seat) for p in params}) > 1:
        Y = np.stack([halfcar.output_rows(m, rows) for m in models])  # (B, 2, n)
    else:
        Y = halfcar.output_rows(models[0], rows)[None]  # (1, 2, n)
    res = simulate(cm, runs.r, fs, road=runs.road, outputs=Y, window=runs.window, histories=False, out=out)
    return TrackResponse(seat_acc=res.acc[:, 0], com_acc=res.acc[:, 1], force_max=res.force_max,
                         lift_off=res.off_fraction, window=runs.window, fs=float(fs), speeds=runs.speeds)


def _by_size(sizes, params, spec, speeds, fs, radii, *, nt, out, edges, floors, **kwargs) -> TrackResponse:
    """:func:`simulate_runs` of a batch whose half-cars differ in their number of coordinates (with and
    without a seat): each consecutive block of runs of one size simulated by itself, into one response."""
    speeds = np.asarray(speeds, dtype=float).ravel()
    if nt is None:
        nt = track.samples(spec, speeds, fs, params[0].wheelbase_m, radii)
    out = np.empty((len(params), 2, nt)) if out is None else out
    cuts = [0] + [b for b in range(1, len(sizes)) if sizes[b] != sizes[b - 1]] + [len(sizes)]
    parts = []
    for lo, hi in zip(cuts[:-1], cuts[1:]):
        parts.append(simulate_runs(params[lo:hi], spec, speeds[lo:hi], fs, radii, nt=nt, out=out[lo:hi],
                                   edges=None if edges is None else edges[lo:hi],
                                   floors=None if floors is None else floors[lo:hi], **kwargs))
    return TrackResponse(seat_acc=out[:, 0], com_acc=out[:, 1],
                         force_max=np.concatenate([r.force_max for r in parts]),
                         lift_off=np.concatenate([r.lift_off for r in parts]),
                         window=np.concatenate([r.window for r in parts]), fs=float(fs),
                         speeds=np.concatenate([r.speeds for r in parts]))
