"""The tire's contact law identified from the whole waveform of every bounce of all its drops.

Law family (:mod:`forkride.tirelaw`): ``F = max(0, K d^n + C d^p d')``, written about a reference
deflection ``d_ref`` (half the first impact's peak deflection) so that its parameters are nearly
independent: ``F = k_ref d_ref (d/d_ref)^n + c_ref (d/d_ref)^p d'``; ``k_ref`` is the secant stiffness
and ``c_ref`` the damping at ``d_ref``.

Model of each window (as :func:`forkride.identify.methods.waveform_method`): the wheel falls into
touchdown at ``t0`` with speed ``v0`` (both free per window), the contact is integrated with the law
(classical Runge-Kutta on a fixed grid of about 80 steps per contact, the force clipped at zero, so
that lift-off, flight and a slow re-contact follow from the law itself: :mod:`forkride.identify.law_integrate`), the sample averages of the
specific force pass through the sensor's high-pass, and the baseline terms are projected out. All
windows of all drops of one tire share the law; each drop's residuals are weighted by its noise.

Selection: the linear tire (``n = 1``, ``p = 0``) and the full law are both fitted; the law is chosen
when the Bayesian information criterion ``BIC = N ln(RSS / N) + q ln N`` (``N`` samples, ``q`` free
parameters, linear nuisance terms included) is lower by more than :data:`BIC_MARGIN` ("very strong"
evidence on the scale of Kass & Raftery 1995) and its exponents depart from the linear tire's by a
material amount (``|n - 1| >= 0.015`` or ``p >= 0.05``: on records of 50 kHz a law with ``n = 0.9996``
can lower the BIC by fitting the Runge-Kutta scheme's own error at lift-off); otherwise the tire stays
linear.

Lack of fit: the BIC compares two forms; it does not say that the better one describes the tire. The
residuals are in units of each record's noise, so the chosen fit's reduced chi-square is about 1 on drops
of a law of the family; above :data:`CHI2_LACK_OF_FIT` the tire is not of the family (a stiffening
that no single power follows, a damping that is no power of the deflection times its rate), and the
law is fitted again to the deeper and to the shallower half of the bounces: the difference of the two
says how much the law's tangents depend on the range they are fitted over, which the fit's covariance
(a statement about noise) does not.

References
----------
.. [1] R. E. Kass, A. E. Raftery, "Bayes factors", J. Am. Stat. Assoc. 90 (1995) 773-795.
"""

from __future__ import annotations

import copy

import numpy as np

from forkride.contracts import STANDARD_GRAVITY
from forkride.identify import sensor
from forkride.identify.law_integrate import integrate, rate_at
from forkride.identify.methods import fit_windows, project_baseline, unmodelled_highpass_bound_hz

__all__ = ["fit_law", "BIC_MARGIN"]

#: The law must lower the BIC by more than this to replace the linear tire.
BIC_MARGIN = 10.0
#: Exponents closer than this to the linear tire's keep it linear whatever the BIC (module docstring).
N_MATERIAL, P_MATERIAL = 0.015, 0.05
#: Runge-Kutta steps per contact (of the shortest contact fitted).
STEPS_PER_CONTACT = 80
#: Most evaluations of one least-squares fit (each with its Jacobian).
MAX_EVALUATIONS = 40
#: MINPACK's tolerances: relative change of the scaled parameters (about 1e-6 of the exponents, far
#: inside their standard uncertainties) and relative reduction of the RSS (a BIC change below N 1e-9).
#: At a minimum on a kink of the sampled model (a touchdown crossing a sample edge) the steps shrink
#: without the RSS settling; tighter values let the solver creep there for a third more evaluations.
XTOL, FTOL = 1e-7, 1e-9
#: Reduced chi-square (residuals in units of each record's noise) of the chosen law above which the
#: drops are taken as not described by the law family (noise estimates err by tens of per cent, not
#: by half: on drops of laws of the family it is 0.86-1.0).
CHI2_LACK_OF_FIT = 1.5
#: Damping exponent the law's fit restarts from when its first fit ends above the linear tire's RSS.
P_RESTART = 0.01
#: Bounds of the exponents (tirelaw.TireLaw's validity range).
N_BOUNDS, P_BOUNDS = (0.5, 3.0), (0.0, 3.0)
G = STANDARD_GRAVITY


class _Problem:
    """The windows of all drops of one tire and the model of their samples."""

    def __init__(self, drops, mass_kg):
        self.m = float(mass_kg)
        self.wins = []  # (t, y, edges, tc, q0, fs, hp, bw_max, weight, t0, v0)
        for d in drops:
            rec, res = d["record"], d["result"]
            idx, wins = fit_windows(rec, d["impacts"])
            wf = res["methods"].get("waveform", {})
            hp = res.get("highpass_hz_free_fall")
            hp_model = hp if hp is not None and hp >= 0.01 else None
            bw = 2 * np.pi * unmodelled_highpass_bound_hz(hp)
            sigma = max(float(d["noise_sigma"]), sensor.ADC_STEP_M_PER_S2)
            for j, (i, win) in enumerate(zip(idx, wins)):
                if "k" in wf and j < len(wf["touchdown_s"]):
                    t0, v0 = wf["touchdown_s"][j], wf["impact_speed_m_per_s"][j]
                else:
                    t0, v0 = d["impacts"][i]["start_s"], d["speeds"][i]
                self.wins.append((*win, float(rec.fs), hp_model, bw, 1.0 / sigma, float(t0), float(v0)))
        self.nw = len(self.wins)
        self.n_obs = sum(len(w[0]) for w in self.wins)
        self.t0 = np.array([w[9] for w in self.wins])
        self.v0 = np.array([w[10] for w in self.wins])
        tmax = max(w[2][-1] - w[9] for w in self.wins) + 1e-3
        self.tmax = tmax

    def subset(self, idx):
        """The problem of the windows ``idx`` only."""
        sub = copy.copy(self)
        sub.wins = [self.wins[i] for i in idx]
        sub.nw = len(sub.wins)
        sub.n_obs = sum(len(w[0]) for w in sub.wins)
        sub.t0, sub.v0 = self.t0[idx], self.v0[idx]
        sub.tmax = max(w[2][-1] - w[9] for w in sub.wins) + 1e-3
        return sub

    def grid(self, law):
        kref, n, cref, p, dref = law
        # shortest contact: about pi sqrt(m / k_t) at the stiffest point reached
        t_c = np.pi * np.sqrt(self.m / (max(n, 1.0) * kref * 3.0 ** max(n - 1.0, 0.0)))
        h = t_c / STEPS_PER_CONTACT
        return h, int(np.ceil(self.tmax / h)) + 1

    def residuals(self, laws, v_scales, t_shifts):
        """Weighted residuals per window for each of several parameter sets.

        ``laws``: list of law tuples (one per set), ``v_scales`` (sets, nw), ``t_shifts`` (sets, nw) in
        samples. Sets sharing a law and speeds share an integration (``t_shifts`` only re-sample).
        Returns a list (per set) of lists (per window) of residual arrays, and the largest compression.
        """
        keys, first = [], {}
        for law, vs in zip(laws, v_scales):  # one integration per distinct law and speeds
            key = (law, vs.tobytes())
            first.setdefault(key, len(first))
            keys.append(first[key])
        uniq = sorted(first, key=first.get)
        h, nst = self.grid(laws[0])
        cols = [np.array(k[0])[:, None] * np.ones(self.nw) for k in uniq]  # (5, nw) per set
        par = np.concatenate(cols, axis=1)  # (5, sets * nw)
        v0 = np.concatenate([self.v0 * np.frombuffer(k[1]) for k in uniq])
        D, W, A = integrate(v0, tuple(par), self.m, h, nst)
        dmax = float(D[:, :self.nw].max()) if first[uniq[0]] == keys[0] else float(D.max())
        keys = np.asarray(keys)
        t_shifts = np.asarray(t_shifts, dtype=float)
        out = [[] for _ in keys]
        for j, (t, y, edges, tc, q0, fs, hp, bw, wt, t0i, _) in enumerate(self.wins):
            # every set's samples of window j at once (one row per set)
            tau = edges[None, :] - (t0i + t_shifts[:, j:j + 1] / fs)
            u = -rate_at(tau, keys * self.nw + j, W, A, v0, h)  # wheel velocity, up positive
            s = np.diff(u, axis=1) * fs + G
            if hp:
                s = sensor.highpass(s, hp, fs)
            r, _ = project_baseline(y[None, :] - s, u[:, 1:] + G * (edges[1:] - tc), q0, bw)
            r *= wt
            for k in range(len(keys)):
                out[k].append(r[k])
        return out, dmax


def _fit(prob, law0, free, dref):
    """Least squares of the law (free entries of ``[ln k_ref, n, ln c_ref, p]``) and the windows."""
    from scipy.optimize import least_squares

    nf, nw = len(free), prob.nw
    theta0 = np.array(law0, dtype=float)
    # exponents within their bounds through a logistic map, so that Levenberg-Marquardt (MINPACK's QR,
    # far cheaper per iteration than the SVD of the bounded trust-region solver) stays unconstrained
    bounds = {1: N_BOUNDS, 3: P_BOUNDS}

    def to_theta(z):
        th = theta0.copy()
        for i, f in enumerate(free):
            if f in bounds:
                lo, hi = bounds[f]
                th[f] = lo + (hi - lo) / (1.0 + np.exp(-np.clip(z[i], -50.0, 50.0)))
            else:
                th[f] = z[i]
        return th

    def to_z(th):
        z = np.empty(nf)
        for i, f in enumerate(free):
            if f in bounds:
                lo, hi = bounds[f]
                q = np.clip((th[f] - lo) / (hi - lo), 1e-6, 1 - 1e-6)
                z[i] = np.log(q / (1 - q))
            else:
                z[i] = th[f]
        return z

    def unpack(x):
        th = to_theta(x[:nf])
        return (float(np.exp(th[0])), float(th[1]), float(np.exp(th[2])), float(th[3]), dref), \
            np.exp(x[nf + nw:]), x[nf:nf + nw]

    def fun(x):
        law, vs, ts = unpack(x)
        (res,), _ = prob.residuals([law], vs[None], ts[None])
        return np.concatenate(res)

    steps = np.concatenate([np.full(nf, 1e-5), np.full(nw, 1e-3), np.full(nw, 1e-5)])

    def jac(x):
        sets = [x] + [x + np.eye(len(x))[i] * steps[i] for i in range(nf)]
        vstep = x.copy()
        vstep[nf + nw:] += steps[nf + nw:]
        tstep = x.copy()
        tstep[nf:nf + nw] += steps[nf:nf + nw]
        sets += [vstep, tstep]
        unpacked = [unpack(q) for q in sets]
        res, _ = prob.residuals([u[0] for u in unpacked], np.array([u[1] for u in unpacked]),
                                np.array([u[2] for u in unpacked]))
        base = res[0]
        lens = [len(r) for r in base]
        offs = np.concatenate([[0], np.cumsum(lens)])
        J = np.zeros((offs[-1], len(x)))
        r0 = np.concatenate(base)
        for i in range(nf):
            J[:, i] = (np.concatenate(res[1 + i]) - r0) / steps[i]
        for j in range(nw):
            sl = slice(offs[j], offs[j + 1])
            J[sl, nf + nw + j] = (res[nf + 1][j] - base[j]) / steps[nf + nw + j]
            J[sl, nf + j] = (res[nf + 2][j] - base[j]) / steps[nf + j]
        return J

    x0 = np.concatenate([to_z(theta0), np.zeros(2 * nw)])
    sol = least_squares(fun, x0, jac=jac, method="lm", x_scale="jac", xtol=XTOL, ftol=FTOL,
                        max_nfev=MAX_EVALUATIONS)
    law, vs, ts = unpack(sol.x)
    (res,), dmax = prob.residuals([law], vs[None], ts[None])
    r = np.concatenate(res)
    J = jac(sol.x)
    # covariance in the law's own parameters [ln k_ref, n, ln c_ref, p]: the chain rule of the map
    th = to_theta(sol.x[:nf])
    dth = np.ones(nf)
    for i, f in enumerate(free):
        if f in bounds:
            lo, hi = bounds[f]
            q = (th[f] - lo) / (hi - lo)
            dth[i] = (hi - lo) * q * (1 - q)
    n_par = len(sol.x) + 4 * nw  # the projected baseline terms count too
    rss = float(r @ r)
    s2 = rss / max(1, prob.n_obs - n_par)
    try:
        cz = s2 * np.linalg.inv(J.T @ J)[:nf, :nf]
        cov = cz * np.outer(dth, dth)
    except np.linalg.LinAlgError:
        cov = np.full((nf, nf), np.inf)
    # an exponent at a bound of its range (p = 0, the viscous dashpot, is a law of the family, not a bound)
    at_bound = any(f in bounds and (bounds[f][1] - th[f] < 1e-3 or (f == 1 and th[f] - bounds[f][0] < 1e-3))
                   for f in free)
    bic = prob.n_obs * np.log(rss / prob.n_obs) + n_par * np.log(prob.n_obs)
    return {"law": law, "cov": cov, "rss": rss, "bic": float(bic), "n_par": n_par, "converged": bool(sol.success),
            "at_bound": at_bound, "speeds": (prob.v0 * vs).tolist(), "max_deflection_m": dmax,
            "n_evaluations": int(sol.nfev)}


def fit_law(drops, mass_kg, k0, c0):
    """Identify the contact law of one tire from all its drops and choose its form by evidence.

    Parameters
    ----------
    drops : list of dict
        Per accepted drop: ``record`` (AccelerationRecord), ``result`` (its
        :func:`forkride.identify.identify_record` output), ``impacts`` (the segmenter's impacts, with
        sample indices), ``speeds`` (touchdown speed per impact, m/s), ``noise_sigma`` (m/s^2).
    mass_kg : float
        Dropped mass, kg.
    k0, c0 : float
        The linear tire identified per drop (start values).

    Returns
    -------
    dict
        ``linear`` and ``law``: the two fits (parameters ``K``, ``n``, ``C``, ``p``, covariance of
        ``[ln k_ref, n, ln c_ref, p]`` at ``d_ref_m``, BIC, RSS, convergence); ``delta_bic``
        (law - linear); ``chosen`` (``"law"`` or ``"linear"``) and ``reason``; ``max_deflection_m``,
        the largest compression the fitted drops reached; ``n_windows``; ``reduced_chi_square`` of
        the chosen fit and ``lack_of_fit`` (above :data:`CHI2_LACK_OF_FIT`); ``range_split``: where a
        chosen law lacks fit, the law fitted to the deeper and the shallower half of the bounces
        (:func:`_range_split`), else None.
    """
    prob = _Problem(drops, mass_kg)
    if prob.nw < 2:
        raise ValueError(f"{prob.nw} bounce(s) strong enough to fit: the exponent cannot be told from "
                         "the stiffness")
    d_peak = float(np.max(prob.v0)) * np.sqrt(mass_kg / k0)
    dref = round(0.5 * d_peak, 4) or 1e-3
    lin = _fit(prob, [np.log(k0), 1.0, np.log(c0), 0.0], [0, 2], dref)
    kl, _, cl, _, _ = lin["law"]
    # started inside the exponents' ranges (the logistic map is flat at its ends), at the linear
    # tire's force at d_ref: n = 1, p = 0.5 with c_ref = c
    full = _fit(prob, [np.log(kl), 1.0, np.log(cl), 0.5], [0, 1, 2, 3], dref)
    if full["rss"] > lin["rss"]:
        # the family contains the linear tire: a law fit that ends above it has stopped short (p near
        # 0, where the logistic map is flat); started again next to the linear tire, the better one
        again = _fit(prob, [np.log(kl), 1.0, np.log(cl), P_RESTART], [0, 1, 2, 3], dref)
        if again["rss"] < full["rss"]:
            full = again
    delta = full["bic"] - lin["bic"]
    # a fit still creeping at its evaluation limit (an exponent near p = 0, where the logistic map is
    # flat) is used when its evidence is decisive anyway
    if not full["converged"] and full["n_evaluations"] >= MAX_EVALUATIONS and delta > -10 * BIC_MARGIN:
        chosen, reason = "linear", "the law's fit did not converge"
    elif full["at_bound"]:
        chosen, reason = "linear", "an exponent of the law's fit ran to its bound"
    elif delta < -BIC_MARGIN and not _material(full["law"]):
        chosen, reason = "linear", (f"BIC lower by {-delta:.1f}, but the exponents (n {full['law'][1]:.3f}, "
                                    f"p {full['law'][3]:.3f}) are within {N_MATERIAL:g} of 1 and "
                                    f"{P_MATERIAL:g} of 0: a linear tire")
    elif delta < -BIC_MARGIN:
        chosen, reason = "law", f"BIC lower by {-delta:.1f} (> {BIC_MARGIN:g}) than the linear tire's"
    else:
        chosen, reason = "linear", f"BIC of the law {delta:+.1f} against the linear tire's (needs < -{BIC_MARGIN:g})"

    chosen_fit = full if chosen == "law" else lin
    chi2 = chosen_fit["rss"] / max(1, prob.n_obs - chosen_fit["n_par"])
    split = _range_split(prob, full, dref) if chosen == "law" and chi2 > CHI2_LACK_OF_FIT else None

    def described(fit):
        kref, n, cref, p, _ = fit["law"]
        return {"K": kref * dref ** (1.0 - n), "n": n, "C": cref * dref ** (-p), "p": p,
                "k_ref_n_per_m": kref, "c_ref_n_s_per_m": cref, "d_ref_m": dref,
                "covariance_parameters": ["ln k_ref", "n", "ln c_ref", "p"],
                "covariance": _full_cov(fit["cov"], fit is lin).tolist(),
                "bic": fit["bic"], "rss": fit["rss"], "n_parameters": fit["n_par"],
                "reduced_chi_square": fit["rss"] / max(1, prob.n_obs - fit["n_par"]),
                "converged": fit["converged"], "n_evaluations": fit["n_evaluations"]}

    return {"linear": described(lin), "law": described(full), "delta_bic": float(delta), "chosen": chosen,
            "reason": reason, "max_deflection_m": max(lin["max_deflection_m"], full["max_deflection_m"]),
            "n_windows": prob.nw, "n_samples": prob.n_obs, "reduced_chi_square": chi2,
            "lack_of_fit": bool(chi2 > CHI2_LACK_OF_FIT), "range_split": split,
            "rule": f"law if BIC(law) < BIC(linear) - {BIC_MARGIN:g}, BIC = N ln(RSS/N) + q ln N"}


def _range_split(prob, full, dref):
    """The law fitted again to the deeper and to the shallower half of the bounces (by touchdown
    speed), where the drops are not described by the family: how much the law depends on the range of
    deflection it is fitted over. None with fewer than two bounces in a half."""
    order = np.argsort(-prob.v0, kind="stable")
    half = prob.nw // 2
    if half < 2:
        return None
    kref, n, cref, p, _ = full["law"]
    out = {}
    for name, idx in (("deep", order[:half]), ("shallow", order[half:])):
        sub = prob.subset(np.sort(idx))
        fit = _fit(sub, [np.log(kref), n, np.log(cref), max(p, 1e-3)], [0, 1, 2, 3], dref)
        k2, n2, c2, p2, _ = fit["law"]
        out[name] = {"K": k2 * dref ** (1.0 - n2), "n": n2, "C": c2 * dref ** (-p2), "p": p2,
                     "speeds_m_per_s": [float(sub.v0.min()), float(sub.v0.max())],
                     "max_deflection_m": fit["max_deflection_m"], "n_windows": sub.nw}
    return out


def _material(law) -> bool:
    """Whether a fitted law departs from the linear tire by more than the fit's own discretisation:
    ``|n - 1| >= N_MATERIAL`` (1 % in tangent stiffness over a twofold range of deflection) or
    ``p >= P_MATERIAL``."""
    return abs(law[1] - 1.0) >= N_MATERIAL or law[3] >= P_MATERIAL


def _full_cov(cov, linear):
    """4 x 4 covariance of ``[ln k_ref, n, ln c_ref, p]`` (exponents fixed: zero rows)."""
    if not linear:
        return np.asarray(cov)
    out = np.zeros((4, 4))
    out[np.ix_([0, 2], [0, 2])] = cov
    return out
