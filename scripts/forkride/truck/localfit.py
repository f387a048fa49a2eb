"""The mount fit's local regression: runs in a box about an estimate, regressed on the truck's parameters.

A bouncing wheel makes a single run's band energies chaotic in the truck's parameters: no derivative of one
run means anything. So the mount fit (:mod:`forkride.truck.mountfit`) steps on a local regression
(:func:`local_model`): :data:`DESIGN_POINTS` runs in a box about the estimate (a Latin hypercube, the
half-widths of :data:`DESIGN_HALF_WIDTHS`, one stage each) are regressed on the parameters
(scipy.linalg.lstsq); the regression's plane is the response the rides follow, its scatter each band's chaos.
The step is the weighted least-squares minimum of that plane within the bounds and twice the design's box
(scipy.optimize.lsq_linear, :func:`local_step`), each band weighted by its chaos and a floor of
:data:`LOG_ENERGY_FLOOR` in log energy (noise, floor, AC coupling), each ride's weights scaled by its own
excess scatter (:func:`ride_scale`: a ride whose floor set off a bouncing wheel's landing, which the model
cannot follow, weighs in by that scatter, not by the others').

:func:`local_fits` carries fits from several starts through the stages, :func:`end_costs` compares their
ends and :func:`rejected` a fit with a parameter held against the fit with it free.

The objective ``obj`` these take is the mount fit's: it has ``rides``, ``model`` (whose ``run`` simulates
runs), ``free`` (the free parameters' names), ``fixed`` (the others' values), ``nt``, ``window``, ``edges``,
``meas_e`` (the measured log band energies, rides x bands) and an ``evaluations`` count.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from forkride.truck.signals import band_energies

#: Runs simulated together (memory: two accelerations of each run's samples).
CHUNK = 600


def mounts_from(x, free, fixed) -> dict:
    """The parameter values of the log-scale point ``x`` of the ``free`` parameters, the ``fixed`` ones added."""
    vals = dict(fixed)
    for name, v in zip(free, np.exp(x)):
        vals[name] = float(v)
    return vals


#: The local fit's designs: half-widths (log scale) of the boxes about the current estimate, one stage each.
#: A bouncing wheel makes a single run's band energies chaotic in the truck's parameters, so no derivative
#: of one run means anything; a regression of the residuals over a box of runs gives the response the
#: rides' statistics follow, and its scatter the chaos.
DESIGN_HALF_WIDTHS = {"k": (0.15, 0.08), "c": (0.15, 0.08), "m": (0.15, 0.08)}
#: Designs of one stage at most, each about the last one's minimum, until that lies inside the design.
DESIGN_REPEATS = 2
#: Runs per design (a Latin hypercube, its centre added).
DESIGN_POINTS = 40
DESIGN_SEED = 2631
#: What a band's log energy holds besides the chaos: the record's noise, its floor, the AC coupling.
LOG_ENERGY_FLOOR = 0.05
#: Starts that go on after the first stage of designs (:func:`local_fits`): every one of the mount fit's six.
#: On the demo's rides, the start that ends nearest the true truck is not among the three best after the first
#: stage's check designs: with three kept, the fit ended in another basin.
STARTS_KEPT = 6
#: The check designs' seeds (:func:`check_model`), apart from the fits' (:data:`DESIGN_SEED`).
CHECK_SEED = 4991


@dataclass
class _Run:
    """A local fit under way: its estimate, last local model, rides' scales and designs so far."""

    x: np.ndarray
    local: "LocalModel | None" = None
    scale: np.ndarray | None = None
    designs: int = 0
    #: a design of its own about ``x`` (:func:`check_model`), by which the ends are compared
    check: "LocalModel | None" = None


def _stage(obj, run: _Run, stage: int, lo, hi, check: bool = True) -> _Run:
    """One stage of the local designs (:data:`DESIGN_HALF_WIDTHS`) from ``run``'s estimate: designs about the
    last one's minimum until it lies inside the design, :data:`DESIGN_REPEATS` at most; with ``check``, the
    check design about its end (:func:`check_model`)."""
    every = np.arange(len(obj.rides))
    x, scale, designs = run.x, (np.ones(len(obj.rides)) if run.scale is None else run.scale), run.designs
    half = np.array([DESIGN_HALF_WIDTHS[_kind(n)][stage] for n in obj.free])
    for _ in range(DESIGN_REPEATS):
        local = local_model(obj, x, half, lo, hi, seed=DESIGN_SEED + designs)
        designs += 1
        for _ in range(RIDE_SCALE_ITERATIONS):
            x = local_step(local, every, lo, hi, scale)
            scale = ride_scale(local, x, every)
        if np.all(np.abs(x - local.centre) <= half):
            break   # the minimum lies inside the design: its regression holds there
    return _Run(x, local, scale, designs, check_model(obj, x, half, lo, hi, designs) if check else None)


def check_model(obj, x, half, lo, hi, designs: int = 0) -> "LocalModel":
    """A design of its own about the end ``x`` (half-width ``half``, seed :data:`CHECK_SEED` on), by which the
    ends of several starts are compared (:func:`end_costs`).

    An end is the minimum of its last design's regression plane, and that minimum lies where the plane's own
    errors (the chaos of its few runs) happen to be low: the plane's cost there is optimistic, by more than
    the costs of two ends differ (on a bouncing ride, by three times a chi-square's scatter). The regression
    of runs drawn afresh about the end, at its centre, is the rides' mean response there, with none of that
    selection in it."""
    return local_model(obj, np.asarray(x), half, lo, hi, seed=CHECK_SEED + designs)


def local_fits(obj, starts, lo, hi) -> list[_Run]:
    """The local fits from ``starts`` (log), every stage of :data:`DESIGN_HALF_WIDTHS`; of more than
    :data:`STARTS_KEPT` starts, the :data:`STARTS_KEPT` of least :func:`end_costs` (on their check designs,
    :func:`check_model`) after the first stage go on (the first stage's wide designs settle a start in its
    basin; the later ones refine it). Each run ends with its check design about its end."""
    stages = len(DESIGN_HALF_WIDTHS["k"])
    choose = len(starts) > STARTS_KEPT          # a check design after the first stage only to choose by
    runs = [_stage(obj, _Run(np.clip(x, lo + 1e-6, hi - 1e-6)), 0, lo, hi, check=choose or stages == 1)
            for x in starts]
    if choose:
        costs, _ = end_costs([r.check for r in runs], [r.x for r in runs])
        runs = [runs[j] for j in sorted(np.argsort(costs, kind="stable")[:STARTS_KEPT])]
    for stage in range(1, stages):
        runs = [_stage(obj, r, stage, lo, hi, check=stage == stages - 1) for r in runs]
    return runs


def end_costs(locals_, xs) -> tuple[np.ndarray, float]:
    """The ends' costs and the scatter within which two costs do not differ: each end's chi-square of its
    local model's plane at the end (the response the rides' statistics follow, not one chaotic run), in
    the ends' pooled variances (an end's own chaos does not excuse its misfit), summed over the rides but
    the worst one (a truck is chosen by its typical rides, not by the one ride no truck meets, such as a
    wheel bouncing off the floor). The scatter is a chi-square's, sqrt(2 dof), over the rides summed."""
    var = np.mean([lm.var for lm in locals_], axis=0) + LOG_ENERGY_FLOOR ** 2      # (rides, bands)
    rides, bands = var.shape
    kept = rides - 1 if rides >= 3 else rides
    costs = []
    for lm, x in zip(locals_, xs):
        plane = lm.r0 + lm.jac @ (np.asarray(x) - lm.centre)
        per_ride = np.sort(np.sum(plane ** 2 / var, axis=1))
        costs.append(float(per_ride[:kept].sum()))
    return np.array(costs), math.sqrt(2.0 * kept * bands)


def rejected(free_local, free_x, held_local, held_x) -> tuple[float, float] | None:
    """Whether the rides reject the fit of a parameter held at its configured value against the fit with it
    free (:func:`end_costs` of the two, each on its check design, :func:`check_model`): ``(chi-square
    increase, its scatter)`` where the increase exceeds the scatter, else None."""
    (c_free, c_held), tol = end_costs([free_local, held_local], [free_x, held_x])
    return (c_held - c_free, tol) if c_held > c_free + tol else None


def _kind(name: str) -> str:
    return "m" if name == "seat_mass_kg" else name[0]


@dataclass(frozen=True)
class LocalModel:
    """The rides' log band-energy residuals about ``centre``: ``r(x) = r0 + jac (x - centre)``, with each
    residual's scatter about that plane (its variance ``var``, the chaos), per ride (rows) and band."""

    centre: np.ndarray    # (p,)
    r0: np.ndarray        # (rides, bands)
    jac: np.ndarray       # (rides, bands, p)
    var: np.ndarray       # (rides, bands)
    half: np.ndarray      # (p,) the design's half-widths
    #: (rides, bands, bands): the scatter's covariance across each ride's bands (its diagonal ``var``); a
    #: bouncing wheel's chaos moves a ride's bands together. None where not estimated.
    chaos_cov: np.ndarray | None = None


def local_model(obj, centre, half, lo, hi, *, seed) -> LocalModel:
    """The residuals of :data:`DESIGN_POINTS` runs in a box of half-width ``half`` about ``centre`` (log
    scale, within the bounds), regressed on the parameters (ordinary least squares, scipy.linalg.lstsq)."""
    import scipy.linalg
    from scipy.stats import qmc

    p = centre.size
    u = qmc.LatinHypercube(d=p, seed=seed).random(DESIGN_POINTS - 1)
    X = np.vstack([centre, np.clip(centre + half * (2.0 * u - 1.0), lo, hi)])
    R = design_residuals(obj, [mounts_from(x, obj.free, obj.fixed) for x in X])   # (n, rides, bands)
    n, nr, nb = R.shape
    A = np.hstack([np.ones((n, 1)), X - centre])
    coef, *_ = scipy.linalg.lstsq(A, R.reshape(n, -1))
    scatter = (R.reshape(n, -1) - A @ coef).reshape(n, nr, nb)
    dof = max(n - p - 1, 1)
    chaos_cov = np.einsum("nia,nib->iab", scatter, scatter) / dof
    return LocalModel(centre=centre, r0=coef[0].reshape(nr, nb), jac=coef[1:].T.reshape(nr, nb, p),
                      var=np.einsum("iaa->ia", chaos_cov).copy(), half=half, chaos_cov=chaos_cov)


def weighted(local: LocalModel, x, rows, scale=None):
    """Weights' square roots, weighted residuals and weighted Jacobian of the rides ``rows`` at ``x``; a ride's
    variances times its ``scale`` (:func:`ride_scale`)."""
    rows = np.asarray(rows)
    var = local.var[rows] + LOG_ENERGY_FLOOR ** 2
    if scale is not None:
        var = var * np.asarray(scale)[rows, None]
    sw = 1.0 / np.sqrt(var)                                                             # (r, b)
    r = local.r0[rows] + local.jac[rows] @ (x - local.centre)
    return sw, (sw * r).ravel(), (sw[..., None] * local.jac[rows]).reshape(-1, local.centre.size)


#: Passes of the fit and the rides' variance scales on one local model.
RIDE_SCALE_ITERATIONS = 4


def ride_scale(local: LocalModel, x, rows) -> np.ndarray:
    """Each ride's variance scale: its mean squared weighted residual at ``x`` (at least 1). A ride that the
    model misses by more than its chaos and the floor say (a floor that set off a bouncing wheel's landing,
    what the model does not hold) weighs in by its own scatter, not by the others'."""
    out = np.ones(local.r0.shape[0])
    _, r, _ = weighted(local, x, rows)
    ms = (r.reshape(len(rows), -1) ** 2).mean(axis=1)
    out[np.asarray(rows)] = np.maximum(ms, 1.0)
    return out


def local_step(local: LocalModel, rows, lo, hi, scale=None, moving=None) -> np.ndarray:
    """The weighted least-squares minimum of the local model over the rides ``rows`` within the bounds and
    twice the design's box (scipy.optimize.lsq_linear); ``moving`` the indices of the parameters that step
    (every one by default; the others stay at the centre)."""
    import scipy.optimize

    c = local.centre
    m = np.arange(c.size) if moving is None else np.asarray(moving)
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    _, r, J = weighted(local, c, rows, scale)
    lo_s = np.maximum(lo[m], c[m] - 2 * local.half[m]) - c[m]
    hi_s = np.minimum(hi[m], c[m] + 2 * local.half[m]) - c[m]
    out = np.array(c, dtype=float)
    out[m] += scipy.optimize.lsq_linear(J[:, m], -r, bounds=(lo_s, hi_s)).x
    return out


def design_residuals(obj, points, tire_factors=None) -> np.ndarray:
    """Every point's (a dict of parameter values) log band-energy residuals (points, rides, bands), its
    rides simulated in large batches; each point's tires scaled by its ``tire_factors`` where given (a list
    of :meth:`forkride.truck.rides.RideModel.params`'s factors, one per point)."""
    rides, n = obj.rides, len(obj.rides)
    runs = [(g, i) for g in range(len(points)) for i in range(n)]
    out = np.zeros((len(points), n, len(obj.edges) - 1))
    for lo in range(0, len(runs), CHUNK):
        chunk = runs[lo:lo + CHUNK]
        res = obj.model.run([rides[i].load_case for _, i in chunk], [rides[i].speed for _, i in chunk],
                            [points[g] for g, _ in chunk], obj.nt,
                            None if tire_factors is None else [tire_factors[g] for g, _ in chunk])
        obj.evaluations += len(chunk) / n
        e = np.log(np.maximum(band_energies(res.base, obj.model.fs, obj.window[[i for _, i in chunk]], obj.edges),
                              1e-300))
        out[[g for g, _ in chunk], [i for _, i in chunk]] = e - obj.meas_e[[i for _, i in chunk]]
    return out
