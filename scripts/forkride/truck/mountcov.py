"""The mount fit's uncertainty: the covariance of the parameters fitted by :mod:`forkride.truck.mountfit`.

:func:`covariance` gives each parameter the largest variance of four estimates, with the correlations of the
largest by trace (:func:`envelope`): the Gauss-Newton one of the regression (in its weights, scaled by the
residual variance where that exceeds one, the rival ends' spread added), the same with each ride's chaos
correlated across its bands as the regression's scatter shows it (:func:`chaos_covariance`: a bouncing wheel
moves a ride's bands together), the sandwich with the rides as clusters (a ride's bands share its errors),
and the leave-one-out jackknife's of the fit again without each ride
(:func:`forkride.truck.mountfit.refit`).
"""

from __future__ import annotations

import numpy as np

from forkride.truck.localfit import weighted


def chaos_covariance(fit) -> np.ndarray | None:
    """The free parameters' covariance (log scale) with each ride's chaos correlated across its bands.

    The fit weighs every band by its own variance, as if the bands' errors were independent; but a bouncing
    wheel's chaos moves a ride's bands together (its landings set the whole spectrum's level), so its ``b``
    bands hold less than ``b`` bands' information. The sandwich of the fit's weighted least squares with the
    local regression's covariance of the scatter across each ride's bands (``chaos_cov``, the floor
    :data:`forkride.truck.localfit.LOG_ENERGY_FLOOR` on its diagonal, each ride's variance scale) as the
    meat: ``(J^T W J)^-1 (sum_i J_i^T W_i S_i W_i J_i) (J^T W J)^-1``, scaled by the residual variance
    where that exceeds one, as the Gauss-Newton one. None without the local model's covariance."""
    from forkride.truck.localfit import LOG_ENERGY_FLOOR

    local = fit.get("local")
    if not fit["free"] or local is None or getattr(local, "chaos_cov", None) is None:
        return None
    rides = np.arange(local.r0.shape[0])
    sw, r, J = weighted(local, np.asarray(fit["x"]), rides, fit.get("ride_scale"))
    nr, nb = sw.shape
    scale = np.ones(nr) if fit.get("ride_scale") is None else np.asarray(fit["ride_scale"], dtype=float)
    Jr = J.reshape(nr, nb, -1)
    bread = np.linalg.pinv(J.T @ J)
    meat = np.zeros_like(bread)
    for i in range(nr):
        S = (local.chaos_cov[i] + LOG_ENERGY_FLOOR ** 2 * np.eye(nb)) * scale[i]
        meat += Jr[i].T @ (sw[i][:, None] * S * sw[i][None, :]) @ Jr[i]   # Jr: the weighted rows, W_i^(1/2) J_i
    s2 = max(float(r @ r) / max(r.size - bread.shape[0], 1), 1.0)
    return bread @ meat @ bread * s2


def covariance(fit, jack, rides: int):
    """The free parameters' covariance (log scale), from four estimates: the Gauss-Newton one (scaled by the
    residual variance), the same with each ride's chaos correlated across its bands
    (:func:`chaos_covariance`), the rides-as-clusters sandwich (a ride's band residuals share its errors: its
    chaos, its floor, its speed), and the leave-one-out jackknife. Each parameter takes the largest variance
    that any of them gives it (:func:`envelope`): none of them holds every source of error alike (the
    Gauss-Newton one takes the bands as independent, the sandwich and the jackknife see six rides' one draw
    of their errors), and a parameter that one of them finds uncertain is so."""
    gn = fit["log_cov"]
    if not fit["free"]:
        return gn
    out = [gn]
    chaos = chaos_covariance(fit)
    if chaos is not None:
        out.append(chaos + fit.get("rival_cov", 0.0))   # the rival ends' spread added, as to the Gauss-Newton one
    J, r = np.asarray(fit["jac"]), np.asarray(fit["residuals"])
    if rides >= 3 and J.shape[0] == r.size and r.size % rides == 0:
        nb = r.size // rides
        bread = np.linalg.pinv(J.T @ J)
        meat = sum(np.outer(J[i * nb:(i + 1) * nb].T @ r[i * nb:(i + 1) * nb], J[i * nb:(i + 1) * nb].T @ r[i * nb:(i + 1) * nb])
                   for i in range(rides))
        out.append(rides / (rides - 1) * bread @ meat @ bread)
    if len(jack) >= 3:
        Jk = np.asarray(jack)
        n = Jk.shape[0]
        out.append((n - 1) / n * (Jk - Jk.mean(axis=0)).T @ (Jk - Jk.mean(axis=0)))
    return envelope(out)


def envelope(covs) -> np.ndarray:
    """Covariances combined: each parameter's variance the largest of ``covs``' (their diagonals), the
    correlations those of the largest by trace. ``D^(1/2) R D^(1/2)`` with ``R`` a correlation matrix is a
    covariance (positive semi-definite) that gives every parameter at least the variance of each estimate."""
    covs = [np.asarray(c, dtype=float) for c in covs]
    best = max(covs, key=np.trace)
    sd_best = np.sqrt(np.maximum(np.diag(best), 0.0))
    sd = np.sqrt(np.max([np.maximum(np.diag(c), 0.0) for c in covs], axis=0))
    with np.errstate(invalid="ignore", divide="ignore"):
        R = best / np.outer(sd_best, sd_best)
    R = np.where(np.isfinite(R), R, 0.0)
    np.fill_diagonal(R, 1.0)
    return R * np.outer(sd, sd)
