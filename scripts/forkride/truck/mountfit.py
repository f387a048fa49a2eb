"""The truck calibration's mount fit: the half-car's mount values that match the rides' band energies.

The free parameters are the front and rear mount stiffness and damping and, with a seat on the truck, the
seat's suspended mass, fitted on a log scale within :data:`K_BOUNDS`, :data:`C_BOUNDS` and the seat mass's
bounds (:func:`fit_mounts`). They minimise the log band-energy differences between the model's and the
measured seat-base acceleration over every ride's window (1/6-octave bands of
:data:`forkride.truck.signals.FIT_BAND_HZ`, :func:`forkride.truck.signals.band_energies`).

Band energies do not depend on the phase of a wheel's chaotic bouncing, only on its statistics, but a single
run's band energies are chaotic in the truck's parameters where a wheel lifts off: no derivative of one run
means anything. So the fit steps on a local regression of runs in a box about the estimate
(:mod:`forkride.truck.localfit`).

Starts (:func:`_grid_start`): the best points of a grid of the two stiffnesses (:data:`GRID_K`), then of the
dampings (:data:`GRID_C_FACTORS`) jointly with the stiffnesses about the best, simulated in large batches and
ranked by a robust (soft L1, :data:`ROBUST_SCALE`) cost; the local fit runs from the
:data:`START_CANDIDATES` best points of distinct dampings, of which the :data:`STARTS_KEPT` of least cost
after the first stage of designs go on (:func:`forkride.truck.localfit.local_fits`). Of their ends, the one
of least cost is taken (:func:`forkride.truck.localfit.end_costs`: the chi-square of the rides' mean
response at each end, in the ends' pooled variances, over every ride but the worst, so that a truck is
chosen by its typical rides and not bent towards the one ride no truck meets). The mean response at an end
is the regression of a design of its own about it (:func:`forkride.truck.localfit.check_model`), not the
plane the end minimised: that plane's cost is optimistic there, by more than two ends' costs differ. An end
of another start within a chi-square's scatter of it adds its distance to the uncertainty, and a parameter
on which it differs by more than its value (:data:`MAX_LOG_STD`) is not identified (:func:`_rival_ends`).
So does a point of the rides' profile, each parameter a factor of two either way and the others fitted
again, that fits as well (:func:`forkride.truck.profile.profile_rivals`): a few starts sample a rugged
cost's basins sparsely. A parameter whose uncertainty exceeds its value, that is correlated beyond
:data:`MAX_CORRELATION` with another, or that runs to its bound is not identified either
(:func:`_unidentified`): it is kept at its configured value and the others are fitted again (from the grid;
a fit from a given start goes on from where it ended). The ranking draws it over the range the rides allow
(:func:`_allowed_range`), the fitted parameters following it along the rides' valley
(:func:`forkride.truck.profile.valley_slopes`: the final fit with it at each end of that range). Where, held
at its configured value, the rides fit worse than before by more than a chi-square's scatter, they reject that
value: the parameter stays fitted, with its large uncertainty and a note saying so (the fit's ``weak``), and
is not held at a value the rides exclude (which would bend the others); the other parameters are then judged
again by the same rules, the weak one exempt (its correlations are drawn with it), so that a weak parameter
does not shelter another the rides do not identify.

The parameters' uncertainty from the fit: :mod:`forkride.truck.mountcov`.
"""

from __future__ import annotations

import math

import numpy as np

from forkride.truck.localfit import (design_residuals, end_costs, local_fits, local_step, mounts_from, rejected,
                                     weighted)
from forkride.truck.parameters import FIELD_NAMES, SEAT_MASS_BOUNDS
from forkride.truck.profile import PROFILE_STEP, profile_rivals, valley_slopes
from forkride.truck.signals import band_edges_hz, band_energies

#: Correlation beyond which two parameters are not identified apart: the less certain one is not identified.
MAX_CORRELATION = 0.95
#: log-scale standard uncertainty above which a parameter is not identified: a log-normal whose standard
#: deviation exceeds its mean (sqrt(exp(s^2) - 1) > 1)
MAX_LOG_STD = math.sqrt(math.log(2.0))
#: The start's grid: the residual (log band energy) beyond which its cost grows linearly, not quadratically
#: (soft L1): a band of a chaotic ride (a bouncing wheel) does not choose the start.
ROBUST_SCALE = 0.5
#: Bounds of the mount values (log fit), SI.
K_BOUNDS = (2.0e5, 1.0e9)
C_BOUNDS = (1.0e2, 1.0e6)


class Objective:
    """Log band-energy residuals of the rides for the free mount values (log scale)."""

    def __init__(self, rides, model, free, fixed):
        self.rides, self.model, self.free, self.fixed = rides, model, list(free), fixed
        self.edges = band_edges_hz()
        self.nt = max(r.nt for r in rides)
        win = np.array([r.window for r in rides])
        meas = np.stack([np.pad(r.aligned(r.base), (0, self.nt - r.nt)) for r in rides])
        self.window = win
        self.meas_e = np.log(band_energies(meas, model.fs, win, self.edges))
        self.evaluations = 0

    def __call__(self, x):
        res = self.model.run([r.load_case for r in self.rides], [r.speed for r in self.rides],
                             [mounts_from(x, self.free, self.fixed)] * len(self.rides), self.nt)
        self.evaluations += 1
        e = np.log(np.maximum(band_energies(res.base, self.model.fs, self.window, self.edges), 1e-300))
        return (e - self.meas_e).ravel()


def bounds(free) -> tuple[np.ndarray, np.ndarray]:
    """The log-scale lower and upper bounds of the ``free`` parameters: :data:`K_BOUNDS` for a stiffness,
    :data:`C_BOUNDS` for a damping, :data:`forkride.truck.parameters.SEAT_MASS_BOUNDS` for ``seat_mass_kg``."""
    b = [SEAT_MASS_BOUNDS if n == "seat_mass_kg" else K_BOUNDS if n.startswith("k") else C_BOUNDS for n in free]
    return np.log([x[0] for x in b]), np.log([x[1] for x in b])


def fit_mounts(rides, model, configured: dict, *, start: dict | None = None) -> dict:
    """The mount values that match the rides' seat-base band energies (module docstring).

    ``rides`` are located :class:`forkride.truck.rides.Ride` objects, ``model`` the
    :class:`forkride.truck.rides.RideModel` that runs them; ``configured`` holds the free parameters'
    configured values (their fields: ``k_bf``, ``k_br``, ``c_bf``, ``c_br``, and ``seat_mass_kg`` with a
    seat), kept where the rides do not identify them; ``start`` a start instead of the grid's.

    Returns ``{"values", "free", "log_cov" (free x free), "rss", "residuals" (weighted), "jac" (weighted),
    "x", "fixed", "local" (the last local model, :func:`forkride.truck.localfit.local_model`), "ride_scale",
    "rival_cov" (the rival ends' spread, log scale, part of ``log_cov``), "evaluations",
    "not_identified": {name: reason} (held at the configured value), "ranges": {name: (low, high)} (each
    one's range that the rides allow, :func:`_allowed_range`), "slopes": {name: {fitted: [below, above]}}
    (the log response of the fitted parameters to each held one along the rides' valley, from its configured
    value to each end of its range, :func:`forkride.truck.profile.valley_slopes`: the ranking draws them
    with it), "weak": {name: reason} (parameters the rules above would hold, fitted because the rides reject
    their configured values)}``.
    """
    free = [n for n in configured]
    not_identified, weak, ranges = {}, {}, {}
    weak_before = {}     # each weak parameter: the parameters held when it was judged
    held = None          # the fit before the last drop, and what its profile needs (:func:`_profiled`)
    evaluations = 0
    x_start = dict(start or {})
    while True:
        fixed = {n: configured[n] for n in configured if n not in free}
        obj = Objective(rides, model, free, fixed)
        if not free:
            r = obj(np.array([]))
            evaluations += obj.evaluations
            return {"values": dict(fixed), "free": [], "log_cov": np.zeros((0, 0)), "rss": float(r @ r),
                    "residuals": r, "jac": np.zeros((r.size, 0)), "x": np.zeros(0), "fixed": dict(fixed),
                    "local": None, "evaluations": evaluations, "not_identified": not_identified,
                    "ranges": ranges, "slopes": {n: {} for n in not_identified}, "weak": {}}
        lo, hi = bounds(free)
        if x_start:
            starts = [np.array([math.log(x_start.get(n, configured[n])) for n in free])]
        else:
            starts = _grid_start(obj, free, configured)
        ends = local_fits(obj, starts, lo, hi)
        costs, tol = end_costs([e.check for e in ends], [e.x for e in ends])
        best = int(np.argmin(costs))
        evaluations += obj.evaluations
        # ends that fit the rides as well, within a chi-square's own scatter: the rides cannot choose between
        # them, so their spread is part of the uncertainty
        ctx = _context(obj, ends[best], [e.x for j, e in enumerate(ends) if j != best and costs[j] <= costs[best] + tol],
                       len(rides), lo, hi)
        ctx.update(free=list(free), fixed=fixed, not_identified=dict(not_identified), ranges=dict(ranges))
        if held is not None:
            # the fit before the last drop against this one, the dropped parameter at its configured value:
            # where the rides fit worse there by more than a chi-square's scatter, they reject that value,
            # and the parameter stays free with its (large) uncertainty; the fit before the drop is judged
            # again, that parameter exempt from the rules
            worse = rejected(held["check"], held["x"], ctx["check"], ctx["x"])
            if worse:
                name, reason = held["dropped"]
                weak_before[name] = set(held["not_identified"])
                weak[name] = (f"{reason}, but held at its configured value the rides fit worse (chi-square "
                              f"+{worse[0]:.0f}, beyond {worse[1]:.0f}): it stays fitted with its uncertainty")
                ctx = held
                free, not_identified, ranges = list(ctx["free"]), dict(ctx["not_identified"]), dict(ctx["ranges"])
        spread = _spread(ctx)
        drop = _dropped(ctx, spread, weak)
        if not drop:
            # the profile (two designs a point, so only for a fit that no other rule drops): a factor of two
            # along each parameter, the others fitted again, that fits as well is a rival too
            n0 = ctx["obj"].evaluations
            spread = _profiled(ctx)
            evaluations += ctx["obj"].evaluations - n0
            drop = _dropped(ctx, spread, weak)
        if not drop:
            for w in weak:   # a weak parameter's reason is of the fit before the later holds
                later = [FIELD_NAMES[n] for n in not_identified if n not in weak_before[w]]
                if later:
                    weak[w] = f"{weak[w]} (judged with {', '.join(later)} free, since held)"
            slopes = {}
            for h in not_identified:   # the fitted parameters along each held one's valley
                names = list(free) + [h]
                obj_h = Objective(rides, model, names, {n: v for n, v in ctx["fixed"].items() if n != h})
                slopes[h] = valley_slopes(obj_h, ctx["x"], math.log(configured[h]), np.log(ranges[h]),
                                          ctx["scale"], *bounds(names))
                evaluations += obj_h.evaluations
            return {"values": mounts_from(ctx["x"], free, ctx["fixed"]), "free": list(free), **spread,
                    "rss": float(ctx["r"] @ ctx["r"]), "residuals": ctx["r"], "jac": ctx["J"], "x": ctx["x"],
                    "fixed": ctx["fixed"], "local": ctx["local"], "ride_scale": ctx["scale"], "check": ctx["check"],
                    "evaluations": evaluations, "not_identified": dict(not_identified), "ranges": dict(ranges),
                    "slopes": slopes, "weak": dict(weak)}
        name, reason = drop
        not_identified[name] = reason
        ranges[name] = _allowed_range(ctx, name, configured[name])
        held = {**ctx, "dropped": drop}
        ended = {n: float(v) for n, v in zip(free, np.exp(ctx["x"]))}
        free.remove(name)
        if start:   # a refit from a given start goes on from where it ended; else from the grid again
            x_start = ended


#: The local fit's starts: the grid's best points of distinct dampings. Of their ends the one of least
#: :func:`end_costs` is taken (the rides' chaos makes the cost of a single run rugged: the grid's few best
#: points can all lie outside the basin of the truck, and a grid's best point can be one that bends the
#: truck towards the one ride no truck meets).
START_CANDIDATES = 6
#: The start's grid of mount stiffnesses, N/m (per axle; 15 points, a factor 1.32 apart): the band energies
#: of lightly damped modes make the cost rugged, its basin about 25 % wide in a mount's stiffness.
GRID_K = tuple(float(x) for x in np.geomspace(2.0e6, 1.0e8, 15))
#: The dampings' grid, factors on the configured values.
GRID_C_FACTORS = (0.1, 0.3, 1.0, 3.0)


def _grid_costs(obj, points) -> np.ndarray:
    """The robust (soft L1) cost of every point of a grid."""
    r = design_residuals(obj, points)
    return np.sum(2 * (np.sqrt(1 + (r / ROBUST_SCALE) ** 2) - 1), axis=(1, 2))


def _grid_start(obj, free, configured) -> list:
    """The fit's starts (log), best first, by grids in two stages (the cost of lightly damped modes' band
    energies is rugged, its basin about 25 % wide in a mount's stiffness, so a local fit needs a start inside
    it): the two mount stiffnesses over :data:`GRID_K`, the others at their configured values; then the two
    dampings over :data:`GRID_C_FACTORS` of their configured values jointly with the stiffnesses 13 % about
    the best (a damping moves the modes' best stiffness): its :data:`START_CANDIDATES` best points of
    distinct dampings."""
    best = dict(configured)

    def stage(axes):
        nonlocal best
        names = [k for k in axes if k in free]
        if not names:
            return [best]
        grids = np.meshgrid(*[axes[k] for k in names], indexing="ij")
        points = [{**best, **{k: float(g.flat[j]) for k, g in zip(names, grids)}} for j in range(grids[0].size)]
        order = np.argsort(_grid_costs(obj, points), kind="stable")
        best = points[int(order[0])]
        return [points[int(j)] for j in order]

    stage({"k_bf": GRID_K, "k_br": GRID_K})
    k = dict(best)
    ranked = stage({**{c: [configured[c] * f for f in GRID_C_FACTORS] for c in ("c_bf", "c_br")},
                    **{n: [k[n] * f for f in (0.87, 1.0, 1.15)] for n in ("k_bf", "k_br")}})
    starts, seen = [], set()
    for p in ranked:
        key = tuple(round(p[c], 6) for c in ("c_bf", "c_br") if c in free)
        if key not in seen:
            seen.add(key)
            starts.append(np.array([math.log(p[n]) for n in free]))
        if len(starts) == START_CANDIDATES:
            break
    return starts


def _context(obj, end, rivals, n_rides: int, lo, hi) -> dict:
    """What the judgment of a fit's end (:func:`_dropped`) and its profile need: the end, the local
    regression's weighted residuals and Jacobian there, its Gauss-Newton covariance (scaled by the residual
    variance where that exceeds one) and the rival ends (log)."""
    _, r, J = weighted(end.local, end.x, np.arange(n_rides), end.scale)
    s2 = max(float(r @ r) / max(r.size - end.x.size, 1), 1.0)
    return {"obj": obj, "x": end.x, "local": end.local, "scale": end.scale, "check": end.check, "lo": lo,
            "hi": hi, "r": r, "J": J, "gn": np.linalg.pinv(J.T @ J) * s2, "rivals": rivals, "profiled": False}


def _allowed_range(ctx, name: str, configured: float) -> tuple[float, float]:
    """The range of a parameter that the rides do not identify, as the ranking draws it (log-uniform): the
    hull of the end and its local regression's standard uncertainty either way, every rival end or profile
    point that fits the rides as well, and at least a factor of two (the profile's step, the finest it
    resolves) either way of the configured value; within the parameter's bounds."""
    i = ctx["free"].index(name)
    x, s = float(ctx["x"][i]), math.sqrt(max(float(ctx["gn"][i, i]), 0.0))
    c = math.log(configured)
    points = [c - PROFILE_STEP, c + PROFILE_STEP, x - s, x + s] + [float(e[i]) for e in ctx["rivals"]]
    return (math.exp(max(min(points), float(ctx["lo"][i]))), math.exp(min(max(points), float(ctx["hi"][i]))))


def _spread(ctx) -> dict:
    """The Gauss-Newton covariance with the rivals' spread added (``log_cov``) and that spread (``rival_cov``)."""
    x = ctx["x"]
    rival_cov = sum((np.outer(e - x, e - x) for e in ctx["rivals"]), np.zeros(ctx["gn"].shape))
    return {"log_cov": ctx["gn"] + rival_cov, "rival_cov": rival_cov}


def _profiled(ctx) -> dict:
    """:func:`_spread` with the profile's rivals (:func:`forkride.truck.profile.profile_rivals`) added to
    ``ctx``'s, once."""
    if not ctx["profiled"]:
        ctx["rivals"] = ctx["rivals"] + profile_rivals(ctx["obj"], ctx["x"], ctx["check"], ctx["scale"],
                                                        ctx["lo"], ctx["hi"])
        ctx["profiled"] = True
    return _spread(ctx)


def _dropped(ctx, spread, exempt=()):
    """The first free parameter, of those not in ``exempt`` (the weak ones: the rides reject their configured
    values), that a rival end (:func:`_rival_ends`) or the uncertainty ``spread["log_cov"]``
    (:func:`_unidentified`) says the rides do not identify, with its reason (or None)."""
    cov = spread["log_cov"]
    std = np.sqrt(np.maximum(np.diag(cov), 0.0))
    free, x = ctx["free"], ctx["x"]
    return (_rival_ends(free, x, ctx["rivals"], exempt)
            or _unidentified(free, x, std, cov, ctx["lo"], ctx["hi"], exempt))


def _rival_ends(free, x, rivals, exempt=()):
    """The first free parameter not in ``exempt`` on which an end of another start, fitting the rides as
    well, differs by more than :data:`MAX_LOG_STD` (log scale), with its reason (or None)."""
    judged = np.array([n not in exempt for n in free])
    for e in rivals:
        d = np.where(judged, np.abs(np.asarray(e) - x), 0.0)
        worst = int(np.argmax(d))
        if d[worst] > MAX_LOG_STD:
            a, b = sorted((math.exp(x[worst]), math.exp(e[worst])))
            return free[worst], (f"fits from two starts match the rides as well with {a:.3g} and {b:.3g}: "
                                 f"the rides do not identify it")
    return None


def _unidentified(free, x, std, cov, lo, hi, exempt=()):
    """The first free parameter not in ``exempt`` that the rides do not identify, with its reason (or
    None): it runs to its bound, its uncertainty exceeds its value, or it is correlated beyond
    :data:`MAX_CORRELATION` with another that is not exempt (an exempt one's correlations are drawn with it)."""
    judged = np.array([n not in exempt for n in free])
    for i, n in enumerate(free):
        if judged[i] and (x[i] <= lo[i] + 1e-3 or x[i] >= hi[i] - 1e-3):
            return n, f"runs to its bound ({math.exp(x[i]):.3g}): the rides do not bound it"
    s = np.where(judged, std, 0.0)
    worst = int(np.argmax(s))
    if s[worst] > MAX_LOG_STD:
        rel = math.sqrt(math.expm1(min(float(s[worst]), 5.0) ** 2))
        return free[worst], (f"uncertainty {'over 1e5' if s[worst] >= 5.0 else f'{100 * rel:.0f}'} % of its value: "
                             f"the rides do not identify it")
    if len(free) > 1:
        corr = cov / np.outer(std, std)
        np.fill_diagonal(corr, 0.0)
        corr = np.where(np.outer(judged, judged), corr, 0.0)
        i, j = np.unravel_index(int(np.argmax(np.abs(corr))), corr.shape)
        if abs(corr[i, j]) > MAX_CORRELATION:
            k = i if std[i] >= std[j] else j
            other = free[j if k == i else i]
            return free[k], (f"correlation {corr[i, j]:+.3f} with {FIELD_NAMES[other]}: "
                             f"the rides identify only their combination")
    return None


def refit(rows, fit, lo_hi) -> np.ndarray:
    """The full fit's free parameters (log) fitted again on the rides ``rows`` (indices), on the full fit's
    local model (its regression and its scatter), from its centre; ``lo_hi`` the bounds (:func:`bounds`)."""
    if not fit["free"] or fit.get("local") is None:
        return np.asarray(fit["x"])
    return local_step(fit["local"], np.asarray(rows), *lo_hi, fit.get("ride_scale"))
