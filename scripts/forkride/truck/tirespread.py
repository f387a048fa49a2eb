"""The tires' identification uncertainty carried into the truck's calibration.

The rides are driven on one supplier's tires, and the mount fit (:mod:`forkride.truck.mountfit`) rides them
on those tires' identified laws. The mounts are in series with the tires, and the axles sit between the two:
what the rides identify is the truck and its tires together. A tire identified a few % stiff makes the fit
find the mounts softer, by more than that share, since a mount is several times stiffer than a tire. The
rides' own uncertainty does not hold that.

So the truck's covariance gains the tires' part (:func:`tire_covariance`): ``G S G^T``, with ``S`` the tires'
covariance as the ranking draws them (log scale: each position's ``sigma_k_rel`` and ``sigma_c_rel`` and
their correlation, :func:`forkride.compare.uncertainty.tire_uncertainty`; the positions independent), and
``G = -(J^T W J)^-1 J^T W B`` the fit's linear response to the tires: ``J`` the Jacobian of the mount fit's
local regression in its weights, ``B`` the rides' log band-energy response to the tires' log factors. ``B`` is
a regression too, as the mount fit's own designs are (a bouncing wheel makes a single run chaotic in its
parameters): :data:`TIRE_DESIGN_POINTS` runs of every ride on the fitted truck, the tires scaled as the
ranking's draws scale them (:func:`forkride.compare.robust.law_draw`), over a Latin hypercube of
:data:`TIRE_DESIGN_SIGMAS` standard uncertainties about the identified tires.

This is the linear propagation of the GUM (JCGM 100, 5.1.2) with sensitivities taken over the tires'
uncertainty range, not at a point.
"""

from __future__ import annotations

import numpy as np

from forkride.truck.localfit import design_residuals, weighted

#: Runs per ride of the tires' design (a Latin hypercube, its centre added).
TIRE_DESIGN_POINTS = 24
#: The design's half-width, in the tires' standard uncertainties.
TIRE_DESIGN_SIGMAS = 2.0
TIRE_DESIGN_SEED = 2632
#: The tires' factors, in the order of :func:`tire_log_covariance`.
FACTORS = ("front_k", "front_c", "rear_k", "rear_c")


def tire_log_covariance(sigmas: dict) -> np.ndarray:
    """The tires' log-scale covariance (4 x 4, the order of :data:`FACTORS`) from their uncertainty
    (``{"front": {"sigma_k_rel", "sigma_c_rel", "correlation"}, "rear": {...}}``, as the ranking draws
    them: :func:`forkride.compare.uncertainty.draw_factors`)."""
    S = np.zeros((4, 4))
    for j, pos in enumerate(("front", "rear")):
        s = sigmas.get(pos) or {}
        sk, sc = float(s.get("sigma_k_rel") or 0.0), float(s.get("sigma_c_rel") or 0.0)
        rho = float(s.get("correlation") or 0.0)
        S[2 * j:2 * j + 2, 2 * j:2 * j + 2] = [[sk * sk, rho * sk * sc], [rho * sk * sc, sc * sc]]
    return S


def sensitivity(obj, fit, sigmas: dict, *, points: int = TIRE_DESIGN_POINTS,
                seed: int = TIRE_DESIGN_SEED) -> tuple[np.ndarray, np.ndarray]:
    """``(G, S)``: the fit's free parameters' (log) linear response to the tires' log factors (free x 4,
    the order of :data:`FACTORS`) and the tires' log covariance (:func:`tire_log_covariance`).

    ``obj`` is the mount fit's objective (:class:`forkride.truck.mountfit.Objective`) on the fit's free and
    fixed parameters, ``fit`` the result of :func:`forkride.truck.mountfit.fit_mounts`."""
    from scipy.stats import qmc
    import scipy.linalg

    S = tire_log_covariance(sigmas)
    free = list(fit["free"])
    G = np.zeros((len(free), len(FACTORS)))
    sd = np.sqrt(np.diag(S))
    on = np.flatnonzero(sd > 0)
    if not free or fit.get("local") is None or on.size == 0:
        return G, S
    u = qmc.LatinHypercube(d=on.size, seed=seed).random(points - 1)
    phi = np.zeros((points, len(FACTORS)))
    phi[1:, on] = TIRE_DESIGN_SIGMAS * sd[on] * (2.0 * u - 1.0)
    factors = [dict(zip(FACTORS, np.exp(row).tolist())) for row in phi]
    R = design_residuals(obj, [dict(fit["values"])] * points, factors)          # (points, rides, bands)
    n, nr, nb = R.shape
    A = np.hstack([np.ones((n, 1)), phi[:, on]])
    coef, *_ = scipy.linalg.lstsq(A, R.reshape(n, -1))
    B = np.zeros((nr, nb, len(FACTORS)))
    B[..., on] = coef[1:].T.reshape(nr, nb, on.size)
    sw, _, J = weighted(fit["local"], np.asarray(fit["x"]), np.arange(nr), fit.get("ride_scale"))
    Bw = (sw[..., None] * B).reshape(-1, len(FACTORS))
    G = -np.linalg.pinv(J.T @ J) @ J.T @ Bw
    return G, S


def tire_covariance(obj, fit, sigmas: dict, **kwargs) -> np.ndarray:
    """The tires' part of the fit's free parameters' covariance (log scale, free x free): ``G S G^T``
    (:func:`sensitivity`)."""
    G, S = sensitivity(obj, fit, sigmas, **kwargs)
    return G @ S @ G.T
