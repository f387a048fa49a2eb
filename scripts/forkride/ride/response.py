"""The response of a batch of runs over the ranking's test track, whichever solver gave it.

:class:`TrackResponse` is what the piecewise-linear contact solver
(:func:`forkride.ride.contact.simulate_runs`) and the law integrator
(:func:`forkride.ride.law.simulate_runs_law`) both return, and what :func:`forkride.ride.runs.simulate_runs`
hands to the ranking.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class TrackResponse:
    """Response of a batch of runs over the track.

    Attributes
    ----------
    seat_acc, com_acc : ndarray, shape (B, nt)
        Vertical acceleration of the seat point and of the body's centre of mass, m/s^2.
    force_max : ndarray, shape (B, 2)
        Largest front and rear tire force over each run's window, N.
    lift_off : ndarray, shape (B,)
        Share of each run's window during which any wheel is off the floor.
    window : ndarray, shape (B, 2)
        Evaluation window per run, samples.
    fs : float
    speeds : ndarray, shape (B,)
    """

    seat_acc: np.ndarray
    com_acc: np.ndarray
    force_max: np.ndarray
    lift_off: np.ndarray
    window: np.ndarray
    fs: float
    speeds: np.ndarray

    def lift_off_fraction(self) -> np.ndarray:
        """Share of each run's evaluation window during which any wheel is off the floor."""
        return self.lift_off
