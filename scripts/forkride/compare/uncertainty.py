"""How well each tire is known: the standard uncertainty of its identified stiffness and damping.

A fit's confidence interval says how well one model matches one record, not how well the tire is known.
Per tire position, the relative standard uncertainty of k (and likewise c) combines four independent parts
in quadrature:

    u^2 = u_fit^2 + u_repeat^2 + u_method^2 + u_transfer^2

- ``u_fit``: the recommended method's 95 % confidence half-width / 1.96, relative, root-mean-square over
  the drops and divided by sqrt(n) (the combined value is the mean of n drops);
- ``u_repeat``: the coefficient of variation of the repeat drops (sample standard deviation), the
  reproducibility of one drop; with a single drop it cannot be estimated and the configured
  ``single_drop_repeat_*_rel`` is used;
- ``u_method``: the disagreement of the two independent methods (waveform fit and impacts), taken as a
  rectangular distribution of half-width |x_waveform - x_impacts|: ``|difference| / sqrt(3)``, relative.
  The paper's Eq. 5-7 is reported but not used here: on the seeded acceptance grid it is biased
  (k up to 5.7 %, c up to 376 %), so its difference measures its own bias, not the tire;
- ``u_transfer``: the configured uncertainty of carrying a drop-test Kelvin-Voigt k and c to the truck
  (a 30-60 kg wheel at impact against a 1-3 t static axle load); it cannot be measured from the exports.

Tires not measured by the supplier (the paper's Table 1 values, reference row or stand-in) get the
configured ``reference_*_rel``.

k and c of one tire are not known independently: a fit trades a stiffer tire for more damping, and
repeat drops move both. Each part carries the correlation of its k and c deviations (``fit``: from the
fit's covariance, averaged over the drops or the load cases; ``repeat``: the sample correlation of three
or more drops, else 0; the method, extrapolation and transfer parts are taken as uncorrelated: nothing
measures their joint behaviour), and the tire's correlation is that of the summed covariance,

    rho = sum(rho_part u_k,part u_c,part) / (u_k u_c),

which :func:`draw_factors` gives to the Monte Carlo's k and c draws, each supplier from its own stream
(:func:`supplier_seed`).
"""

from __future__ import annotations

import math
import zlib

import numpy as np

PARAMETERS = ("k", "c")
INDEPENDENT_METHODS = ("waveform", "impacts")


def _ci_rel(method_result: dict, name: str) -> float | None:
    ci = method_result.get(f"{name}_ci95")
    value = method_result.get(name)
    if not ci or value is None or not all(isinstance(v, (int, float)) and math.isfinite(v) for v in ci):
        return None
    return (ci[1] - ci[0]) / 2 / 1.96 / abs(value)


def tire_uncertainty(fit: dict, settings) -> dict:
    """Relative standard uncertainties of one tire position's k and c, with their parts.

    Parameters
    ----------
    fit : dict
        The ``results/fits/<supplier>/<position>.json`` record.
    settings : forkride.study.Uncertainty (or its config.yaml mapping)
        The study's ``ranking.uncertainty`` section: ``transfer_k_rel``, ``transfer_c_rel``,
        ``single_drop_repeat_k_rel``, ``single_drop_repeat_c_rel``, ``reference_k_rel``,
        ``reference_c_rel``.

    Returns
    -------
    dict
        ``sigma_k_rel``, ``sigma_c_rel``, ``correlation`` (of the k and c deviations, module
        docstring) and ``parts``: per parameter ``fit``, ``repeat``, ``method``, ``transfer``
        (relative; for a progressive tire ``fit``, ``repeat``, ``extrapolation``, ``transfer``), plus
        ``correlation_parts`` (per part) and ``basis`` (how each part was obtained).
    """
    from forkride.study import Uncertainty

    settings = Uncertainty.coerce(settings)
    tire = fit.get("tire") or {}
    if tire.get("source") != "fitted":
        out = {"parts": {}, "basis": "paper Table 1 values: configured reference uncertainty"}
        for p in PARAMETERS:
            out[f"sigma_{p}_rel"] = settings.rel(f"reference_{p}")
            out["parts"][p] = {"reference": settings.rel(f"reference_{p}")}
        return _with_correlation(out, {})
    if tire.get("operating_points"):
        return _law_uncertainty(fit, settings)
    combined = fit["combined"]
    rec = combined["recommended"]
    method = rec["method"]
    drops = [d["result"] for d in fit.get("drops", []) if d.get("status") == "accepted" and "result" in d]
    n = max(int(rec.get("count") or len(drops) or 1), 1)
    methods = combined.get("methods", {})
    out = {"parts": {}, "basis": ""}
    notes = []
    for p in PARAMETERS:
        value = float(rec[p])
        cis = [_ci_rel(d["methods"].get(method, {}), p) for d in drops]
        cis = [c for c in cis if c is not None]
        u_fit = math.sqrt(sum(c * c for c in cis) / len(cis)) / math.sqrt(n) if cis else 0.0
        if n >= 2:
            u_rep = float(rec[f"{p}_std"]) / value
        else:
            u_rep = settings.rel(f"single_drop_repeat_{p}")
            if p == "k":
                notes.append("one drop: configured repeat spread")
        a, b = (methods.get(m, {}).get(f"{p}_mean") for m in INDEPENDENT_METHODS)
        u_meth = abs(a - b) / math.sqrt(3) / value if a is not None and b is not None else 0.0
        if (a is None or b is None) and p == "k":
            notes.append("one independent method only: no method disagreement")
        u_tr = settings.rel(f"transfer_{p}")
        parts = {"fit": u_fit, "repeat": u_rep, "method": u_meth, "transfer": u_tr}
        out["parts"][p] = parts
        out[f"sigma_{p}_rel"] = math.sqrt(sum(v * v for v in parts.values()))
    out["basis"] = "; ".join(notes) or f"{n} drops, {method} method"
    rhos = [d["methods"].get(method, {}).get("kc_correlation") for d in drops]
    rhos = [r for r in rhos if r is not None and math.isfinite(r)]
    return _with_correlation(out, {"fit": sum(rhos) / len(rhos) if rhos else 0.0,
                                   "repeat": rec.get("kc_correlation") if n >= 2 else None})


def _with_correlation(out: dict, rho_parts: dict) -> dict:
    """``out`` with ``correlation_parts`` (every part's correlation; 0 where none is known) and the
    ``correlation`` of the summed covariance (module docstring)."""
    parts_k, parts_c = out["parts"]["k"], out["parts"]["c"]
    rho_parts = {name: float(rho_parts.get(name) or 0.0) for name in parts_k}
    cov = sum(rho_parts[name] * parts_k[name] * parts_c.get(name, 0.0) for name in parts_k)
    sk, sc = out["sigma_k_rel"], out["sigma_c_rel"]
    out["correlation_parts"] = rho_parts
    out["correlation"] = float(min(1.0, max(-1.0, cov / (sk * sc)))) if sk > 0 and sc > 0 else 0.0
    return out


def _law_uncertainty(fit: dict, settings) -> dict:
    """A progressive tire's tangent stiffness and damping at the truck's loads: per parameter

        u^2 = u_fit^2 + u_repeat^2 + u_extrapolation^2 + u_transfer^2 (+ u_form^2)

    with ``u_fit`` the largest over the load cases of the tangent's relative standard uncertainty from
    the law fit's covariance (delta method, :func:`forkride.identify.law.operating_points`; its
    correlation the mean over the load cases of the tangents' correlation), ``u_repeat``
    the repeat drops' spread of the linear tire (as for a linear tire), ``u_extrapolation`` the largest
    extrapolation term of the operating points (stiffness only), ``u_transfer`` the configured part and,
    where the drops are not described by the law family (its lack of fit), ``u_form``: the largest
    over the load cases of the difference between the laws fitted to the deeper and the shallower
    bounces (:func:`forkride.identify.law.operating_points`).
    The disagreement of the two linear methods is not a part: it measures the linear model's misfit of a
    tire the law describes.
    """
    from forkride.study import Uncertainty

    settings = Uncertainty.coerce(settings)
    points = fit["operating_points"]
    rec = fit["combined"]["recommended"]
    n = max(int(rec.get("count") or 1), 1)
    out = {"parts": {}, "basis": f"contact law ({fit['law']['form']}) at the static wheel loads, {n} drop(s)"}
    for p, key in (("k", "stiffness"), ("c", "damping")):
        u_fit = max(op[f"tangent_{key}_rel_sd"] for op in points.values())
        u_rep = float(rec[f"{p}_std"]) / float(rec[p]) if n >= 2 else settings.rel(f"single_drop_repeat_{p}")
        u_ext = max(op["extrapolation_rel_sd"] for op in points.values()) if p == "k" else 0.0
        u_form = max(op.get(f"form_{key}_rel_sd", 0.0) for op in points.values())
        parts = {"fit": u_fit, "repeat": u_rep, "extrapolation": u_ext, "transfer": settings.rel(f"transfer_{p}")}
        if u_form > 0:
            parts["form"] = u_form
        out["parts"][p] = parts
        out[f"sigma_{p}_rel"] = math.sqrt(sum(v * v for v in parts.values()))
    rho_fit = [op.get("tangent_correlation") for op in points.values()]
    rho_fit = [r for r in rho_fit if r is not None and math.isfinite(r)]
    return _with_correlation(out, {"fit": sum(rho_fit) / len(rho_fit) if rho_fit else 0.0,
                                   "repeat": rec.get("kc_correlation") if n >= 2 else None})


def supplier_seed(seed: int, supplier: str) -> np.random.SeedSequence:
    """The supplier's own stream: adding or removing another supplier does not change its draws."""
    return np.random.SeedSequence([int(seed), zlib.crc32(supplier.encode("utf-8"))])


def draw_factors(sigmas: dict, draws: int, rng: np.random.Generator) -> dict:
    """Log-normal factors (median 1) on each tire parameter, shape (draws,) per ``{pos}_{k|c}``.

    A position's k and c deviates are correlated by its ``correlation`` (0 where absent):
    ``z_c = rho z_k + sqrt(1 - rho^2) e``, from the same normal numbers in the same order as
    independent draws, so that uncorrelated tires draw what they always drew."""
    out = {}
    for pos in ("front", "rear"):
        rho = float(sigmas[pos].get("correlation") or 0.0)
        z_k = rng.standard_normal(draws)
        z_c = rng.standard_normal(draws)
        if rho:
            z_c = rho * z_k + np.sqrt(1.0 - rho * rho) * z_c
        out[f"{pos}_k"] = np.exp(float(sigmas[pos]["sigma_k_rel"]) * z_k)
        out[f"{pos}_c"] = np.exp(float(sigmas[pos]["sigma_c_rel"]) * z_c)
    return out
