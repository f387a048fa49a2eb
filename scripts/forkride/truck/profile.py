"""The rides' profile about the mount fit's end: values of each parameter a factor of two away that fit the
rides as well (:func:`profile_rivals`), the others fitted again.

The mount fit (:mod:`forkride.truck.mountfit`) runs from a few starts, and the ends of a few starts sample a
rugged cost's basins sparsely; the local regression's uncertainty (:mod:`forkride.truck.localfit`) describes
the basin a fit ends in, not the others. A point of the profile that fits the rides as well as the end is a
rival, as another start's end is: its distance adds to the parameters' uncertainty.
"""

from __future__ import annotations

import math

import numpy as np

from forkride.truck.localfit import DESIGN_HALF_WIDTHS, _kind, check_model, end_costs, local_step

#: The profile's step (log scale, :func:`profile_rivals`): a factor of two on one parameter.
PROFILE_STEP = math.log(2.0)


def profile_rivals(obj, x, check, scale, lo, hi) -> list:
    """The points of the rides' profile that fit them as well as the end ``x`` (its check design ``check``).

    The ends of a few starts sample a rugged cost's basins sparsely, and the local regression's uncertainty
    describes the basin a fit ends in, not the others: a mount damping that only a bouncing ride responds to
    can fit the rides as well at twice or half its value, where no start ended. So each free parameter is
    moved by :data:`PROFILE_STEP` either way (within its bounds), the others are fitted again on a check
    design about that point (:func:`forkride.truck.localfit.check_model`, the weighted least-squares minimum
    of its plane) and the rides' mean response is costed on a check design about the refitted point
    (:func:`forkride.truck.localfit.end_costs`, with the end's). A point within a chi-square's scatter of the
    end is a rival: its distance adds to the uncertainty, and where both sides of a parameter fit as well,
    its uncertainty exceeds its value (:func:`forkride.truck.mountfit._unidentified`)."""
    free = obj.free
    if not free:
        return []
    half = np.array([DESIGN_HALF_WIDTHS[_kind(n)][-1] for n in free])   # the last stage's design
    every = np.arange(len(obj.rides))
    points, models = [], []
    for j in range(len(free)):
        for sign in (-1.0, 1.0):
            p = np.array(x, dtype=float)
            p[j] += sign * PROFILE_STEP
            if not lo[j] < p[j] < hi[j]:
                continue
            k = len(points)
            there = check_model(obj, p, half, lo, hi, 100 + 2 * k)
            others = [i for i in range(len(free)) if i != j]
            if others:   # the others fitted again on the plane there, as a local fit's step
                p = local_step(there, every, lo, hi, scale, moving=others)
                there = check_model(obj, p, half, lo, hi, 101 + 2 * k)
            points.append(p)
            models.append(there)
    if not points:
        return []
    costs, tol = end_costs([check] + models, [np.asarray(x)] + points)
    return [p for p, c in zip(points, costs[1:]) if c <= costs[0] + tol]
