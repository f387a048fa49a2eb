"""A tire's contact law for the truck: identified from its drops, chosen by evidence, taken to the
truck's static wheel loads.

:func:`identify_law` fits the law family of :mod:`forkride.tirelaw` to all drops of one tire
(:mod:`forkride.identify.law_fit`), keeps the linear tire unless the evidence rule picks the law, and
falls back to the linear tire, with the reason, where the law cannot be identified (a single bounce,
clipped records, a fit that fails). :func:`operating_points` gives, for every load case, the static
load on the tire, the static deflection under the law, the tangent stiffness and damping there with
their uncertainty, and whether that deflection lies beyond the largest one the drops reached.
"""

from __future__ import annotations

import math

import numpy as np

from forkride.tirelaw import TireLaw, linear

__all__ = ["identify_law", "operating_points", "law_of"]

#: Signal flags that make a drop unfit for the law (its pulse shape is not the tire's).
UNFIT_FLAGS = ("clipped_plateau",)


def identify_law(drops: list[dict], mass_kg: float, k_n_per_m: float, c_n_s_per_m: float) -> dict:
    """The law record of one tire position (the ``law`` of its fit JSON).

    Parameters
    ----------
    drops : list of dict
        :func:`forkride.identify.fit.law_inputs` of every accepted drop.
    mass_kg : float
    k_n_per_m, c_n_s_per_m : float
        The linear tire identified drop by drop (combined): the law where the linear form is chosen.

    Returns
    -------
    dict
        ``form`` (``kelvin_voigt``, ``hunt_crossley`` or ``power``), ``parameters`` (K, n, C, p),
        ``units``, ``covariance`` of ``[ln k_ref, n, ln c_ref, p]`` at ``d_ref_m``, ``evidence``
        (BIC of both fits, their difference, the rule and the reason), ``fallback`` (None, or why the
        law could not be identified), ``max_deflection_m`` (largest compression the drops reached).
    """
    usable = [d for d in drops if not any(f["code"] in UNFIT_FLAGS for f in d["result"].get("signal_flags", []))]
    lin = linear(k_n_per_m, c_n_s_per_m)
    fallback = None
    fit = None
    if not usable:
        fallback = "every drop's peaks are clipped: the pulse shape does not show the law"
    else:
        from forkride.identify.law_fit import fit_law
        try:
            fit = fit_law(usable, mass_kg, k_n_per_m, c_n_s_per_m)
        except (ValueError, FloatingPointError, np.linalg.LinAlgError) as exc:
            fallback = f"law not identifiable: {exc}"
    if fit is None:
        return {**_describe(lin, np.zeros((4, 4)), None), "evidence": None, "fallback": fallback,
                "max_deflection_m": None}
    chosen = fit["chosen"] == "law"
    part = fit["law"] if chosen else fit["linear"]
    law = TireLaw(part["K"], part["n"], part["C"], part["p"]) if chosen else lin
    if not chosen and ("did not converge" in fit["reason"] or "bound" in fit["reason"]):
        fallback = f"linear tire kept: {fit['reason']}"
    evidence = {"lack_of_fit": fit["lack_of_fit"], "bic_linear": fit["linear"]["bic"], "bic_law": fit["law"]["bic"], "delta_bic": fit["delta_bic"],
                "rule": fit["rule"], "reason": fit["reason"], "n_windows": fit["n_windows"],
                "n_samples": fit["n_samples"],
                "reduced_chi_square": {"law": fit["law"]["reduced_chi_square"],
                                       "linear": fit["linear"]["reduced_chi_square"]},
                "law_fitted": {k: fit["law"][k] for k in ("K", "n", "C", "p")},
                "linear_fitted": {k: fit["linear"][k] for k in ("K", "C")}}
    return {**_describe(law, np.asarray(part["covariance"]), part["d_ref_m"]), "evidence": evidence,
            "fallback": fallback, "max_deflection_m": fit["max_deflection_m"],
            "range_split": fit["range_split"] if chosen else None}


def _describe(law: TireLaw, cov, d_ref):
    return {"form": law.form, "parameters": law.as_dict(), "units": law.units(), "d_ref_m": d_ref,
            "covariance_parameters": ["ln k_ref", "n", "ln c_ref", "p"], "covariance": np.asarray(cov).tolist()}


def law_of(record: dict) -> TireLaw:
    """The :class:`TireLaw` of a ``law`` record."""
    p = record["parameters"]
    return TireLaw(p["K"], p["n"], p["C"], p["p"])


def _tangents(theta, d_ref, load_n):
    """Static deflection, tangent stiffness and damping under ``load_n`` for ``[ln k_ref, n, ln c_ref, p]``."""
    kref, n, cref, p = math.exp(theta[0]), theta[1], math.exp(theta[2]), theta[3]
    d_s = d_ref * (load_n / (kref * d_ref)) ** (1.0 / n)
    return d_s, n * load_n / d_s, cref * (d_s / d_ref) ** p


def operating_points(record: dict, loads_n: dict) -> dict:
    """The law at the truck's static wheel loads.

    Parameters
    ----------
    record : dict
        The ``law`` record of :func:`identify_law`.
    loads_n : dict
        Load case -> static load on this tire, N (:func:`forkride.ride.halfcar.static_tire_load_n`).

    Returns
    -------
    dict
        Per load case ``static_load_n``, ``static_deflection_m``, ``tangent_stiffness_n_per_m``,
        ``tangent_damping_n_s_per_m``, their relative standard uncertainties from the fit's covariance
        (``tangent_stiffness_rel_sd``, ``tangent_damping_rel_sd``, by the delta method) and the
        correlation of their logarithms (``tangent_correlation``); where the law lacks fit (its
        ``range_split``), ``form_stiffness_rel_sd`` and ``form_damping_rel_sd``: ``|ln ratio|`` of the
        tangents of the laws fitted to the deeper and to the shallower bounces, taken as one standard
        uncertainty (the family does not describe the tire, so the law's tangent at a point is known no
        better than the two halves agree), else 0; ``extrapolated``
        (deflection beyond the drops' largest) and ``extrapolation_rel_sd``: for an extrapolated point,
        the tangent stiffness between the drops' largest deflection and the static one, taken as a
        rectangular distribution over that range (``|k_t(d_s) - k_t(d_max)| / k_t / sqrt(3)``; where the
        law lacks fit, that half-width itself): the law's form is tested only inside the drops' range.
    """
    law = law_of(record)
    cov = np.asarray(record["covariance"], dtype=float)
    d_ref = record["d_ref_m"]
    d_max = record["max_deflection_m"]
    split = record.get("range_split") or {}
    out = {}
    for case, w in loads_n.items():
        d_s = float(law.static_deflection_m(w))
        k_t = float(law.tangent_stiffness_n_per_m(w))
        c_t = float(law.tangent_damping_n_s_per_m(w))
        sd_k = sd_c = rho = 0.0
        if d_ref and np.all(np.isfinite(cov)) and np.any(cov):
            theta = np.array([math.log(law.K * d_ref ** (law.n - 1.0)), law.n, math.log(law.C * d_ref ** law.p)
                              if law.C > 0 else -30.0, law.p])
            grad = np.zeros((2, 4))
            base = np.log(_tangents(theta, d_ref, w)[1:])
            for i in range(4):
                e = np.zeros(4)
                e[i] = 1e-6
                grad[:, i] = (np.log(_tangents(theta + e, d_ref, w)[1:]) - base) / 1e-6
            cov_t = grad @ cov @ grad.T  # of ln k_t, ln c_t
            sd_k, sd_c = (float(math.sqrt(max(v, 0.0))) for v in np.diag(cov_t))
            if sd_k > 0 and sd_c > 0:
                rho = float(np.clip(cov_t[0, 1] / (sd_k * sd_c), -1.0, 1.0))
        form_k = form_c = 0.0
        if split.get("deep") and split.get("shallow"):
            (kd, cd), (ks, cs) = ((float(g.tangent_stiffness_n_per_m(w)), float(g.tangent_damping_n_s_per_m(w)))
                                  for g in (TireLaw(**{q: split[h][q] for q in ("K", "n", "C", "p")})
                                            for h in ("deep", "shallow")))
            form_k = abs(math.log(kd / ks))
            form_c = abs(math.log(cd / cs)) if cd > 0 and cs > 0 else 0.0
        extrap = bool(d_max is not None and d_s > d_max)
        extra = 0.0
        if extrap:
            k_edge = float(law.n * law.K * d_max ** (law.n - 1.0))
            # rectangular over that range; where the law lacks fit its form beyond the range is not
            # known either: the half-width is taken as the standard uncertainty
            extra = abs(k_t - k_edge) / k_t / (1.0 if split else math.sqrt(3.0))
        out[case] = {"static_load_n": float(w), "static_deflection_m": d_s, "tangent_stiffness_n_per_m": k_t,
                     "tangent_damping_n_s_per_m": c_t, "tangent_stiffness_rel_sd": sd_k,
                     "tangent_damping_rel_sd": sd_c, "tangent_correlation": rho,
                     "form_stiffness_rel_sd": form_k, "form_damping_rel_sd": form_c, "extrapolated": extrap,
                     "extrapolation_rel_sd": extra, "max_drop_deflection_m": d_max}
    return out


#: Columns of the measured force-deflection trace (``results/fits/<supplier>/<position>_law.csv``).
LOOP_COLUMNS = ["impact", "deflection_m", "deflection_rate_m_per_s", "force_n"]


def measured_loops(drop: dict, mass_kg: float, max_impacts: int = 3) -> dict:
    """The tire's force against its compression and compression rate as one drop measured them.

    Per impact (the first ``max_impacts``): the force ``m s`` from the specific force ``s`` read above
    the flight level just before the touchdown, and the compression from integrating ``g - s`` twice from
    the touchdown at the speed the flight before it gives (``sqrt(2 g h0)`` for the first). The AC
    coupling's drift over one contact (a few hundredths of a per cent of the pulse at the corners in use)
    is neglected.

    ``drop``: :func:`forkride.identify.fit.law_inputs` of the drop. Returns ``{column: list}``
    (:data:`LOOP_COLUMNS`).
    """
    from forkride.contracts import STANDARD_GRAVITY as g

    rec, impacts, speeds = drop["record"], drop["impacts"], drop["speeds"]
    a = np.asarray(rec.a, dtype=float)
    fs = float(rec.fs)
    flat = max(4, int(1e-3 * fs))
    out = {c: [] for c in LOOP_COLUMNS}
    for j, imp in enumerate(impacts[:max_impacts]):
        i0, i1 = imp["i0"], imp["i1"]
        level = float(np.mean(a[max(0, i0 - flat):i0])) if i0 > 0 else 0.0
        s = a[i0:i1] - level
        w = speeds[j] + np.cumsum(g - s) / fs  # closing speed at the end of each sample
        d = np.cumsum(w) / fs
        out["impact"] += [j + 1] * len(s)
        out["deflection_m"] += d.tolist()
        out["deflection_rate_m_per_s"] += w.tolist()
        out["force_n"] += (mass_kg * s).tolist()
    return out
