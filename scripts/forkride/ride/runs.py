"""The ranking's batch of runs over the test track: each run's tires to the solver that rides them.

:func:`simulate_runs` sends runs on linear tires (``laws=None``) to the exact piecewise-linear contact
solver (:func:`forkride.ride.contact.simulate_runs`), and runs with a (front, rear)
:class:`forkride.tirelaw.TireLaw` per run to the law integrator
(:func:`forkride.ride.law.simulate_runs_law`, itself the exact solver where every law is linear). Both
return a :class:`forkride.ride.response.TrackResponse`. This module imports both solvers; neither
imports it.
"""

from __future__ import annotations

from forkride.ride import contact, law, track
from forkride.ride.response import TrackResponse


def simulate_runs(params: list, spec: track.TrackSpec, speeds, fs: float, radii, *, laws=None,
                  **kwargs) -> TrackResponse:
    """Runs over the track with linear tires from ``params`` (``laws=None``), or with a (front, rear)
    :class:`forkride.tirelaw.TireLaw` per run. ``kwargs``: as :func:`forkride.ride.contact.simulate_runs`."""
    if laws is None:
        return contact.simulate_runs(params, spec, speeds, fs, radii, **kwargs)
    return law.simulate_runs_law(params, laws, spec, speeds, fs, radii, **kwargs)
