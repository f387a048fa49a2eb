"""Runs of the half-car on linear push-only tires over the ranking's finite test track.

:func:`simulate_runs` takes one half-car per run (the truck and a draw of its tires) and the run's
speed, builds the floor inputs (:mod:`forkride.ride.track`), solves the unilateral contact exactly
(:func:`forkride.ride.contact.solver.simulate`) and returns the seat and body accelerations, and the
largest tire forces and the lift-off share over each run's evaluation window: a
:class:`forkride.ride.response.TrackResponse`.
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
    p0 = params[0]
    runs = track.build_runs(spec, speeds, fs, p0.wheelbase_m, radii, edges=edges, floors=floors, nt=nt)
    models = [halfcar.build(p, rigid) for p in params]
    cm = from_halfcar(models)
    if len({(p.seat_offset_m, p.has_seat) for p in params}) > 1:
        Y = np.stack([halfcar.output_rows(m, rows) for m in models])  # (B, 2, n)
    else:
        Y = halfcar.output_rows(models[0], rows)[None]  # (1, 2, n)
    res = simulate(cm, runs.r, fs, road=runs.road, outputs=Y, window=runs.window, histories=False, out=out)
    return TrackResponse(seat_acc=res.acc[:, 0], com_acc=res.acc[:, 1], force_max=res.force_max,
                         lift_off=res.off_fraction, window=runs.window, fs=float(fs), speeds=runs.speeds)
