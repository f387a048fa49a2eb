"""The rides' profile about the mount fit's end: values of each parameter a factor of two away that fit the
rides as well (:func:`profile_rivals`), the others fitted again; and the valley along a parameter the rides
do not identify (:func:`valley_slopes`), by which the ranking draws the fitted ones with it.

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


#: The valley's passes (:func:`valley_slopes`): a design about the point and the others' step on its plane,
#: each within twice its box (the first stage's, then the last's).
VALLEY_STAGES = (0, 0, 1)


def valley_slopes(obj, x, held_at: float, ends, scale, lo, hi) -> dict:
    """The rides' valley along a parameter they do not identify: how the fitted parameters follow it.

    ``obj`` is the mount fit's objective with the held parameter free, last; ``x`` the fitted parameters'
    end (log) with it held at ``held_at`` (log); ``ends`` the two ends (log) of its range. At each end, the
    others are fitted again with it there: :data:`VALLEY_STAGES` passes of a design about the point
    (:func:`forkride.truck.localfit.check_model`) and the others' weighted least-squares step on its plane
    (:func:`forkride.truck.localfit.local_step`). Returns each fitted parameter's log slopes
    ``{name: [below, above]}``: its log move over the held one's, to the lower end and to the upper."""
    fitted = obj.free[:-1]
    every = np.arange(len(obj.rides))
    out = {n: [0.0, 0.0] for n in fitted}
    for side, end in enumerate(ends):
        dh = float(end) - held_at
        if abs(dh) < 1e-9:
            continue
        p = np.append(np.asarray(x, dtype=float), float(end))
        for k, stage in enumerate(VALLEY_STAGES):
            half = np.array([DESIGN_HALF_WIDTHS[_kind(n)][stage] for n in obj.free])
            there = check_model(obj, p, half, lo, hi, 300 + 10 * side + k)
            p = local_step(there, every, lo, hi, scale, moving=list(range(len(fitted))))
        for i, n in enumerate(fitted):
            out[n][side] = float(p[i] - x[i]) / dh
    return out
