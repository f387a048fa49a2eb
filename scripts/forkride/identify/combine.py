"""Repeat drops of one tire combined: the mean and spread of each method's k and c over the drops.

:func:`combine_drops` takes the :func:`forkride.identify.fit.identify_record` results of the drops of one
tire and recommends the method most drops recommend, with the mean, sample std and k-c correlation of
its fits. Results are plain JSON-able dicts in SI units.
"""

from __future__ import annotations

import numpy as np

from forkride.contracts import METHODS


#: Fewest fits whose sample correlation of k and c is reported (two points are always on a line).
MIN_FITS_CORRELATION = 3


def _k_c_stats(fits: list[dict]) -> dict:
    """Mean and sample std (ddof=1; 0 for one fit) of the fits' k and c, their count and the sample
    correlation of k and c (``kc_correlation``; None below :data:`MIN_FITS_CORRELATION` fits or
    without spread)."""
    out = {"count": len(fits)}
    v = {}
    for p in ("k", "c"):
        v[p] = np.array([q[p] for q in fits], dtype=float)
        out[f"{p}_mean"] = float(v[p].mean())
        out[f"{p}_std"] = float(v[p].std(ddof=1)) if len(v[p]) > 1 else 0.0
    spread = out["k_std"] > 0 and out["c_std"] > 0
    out["kc_correlation"] = (float(np.corrcoef(v["k"], v["c"])[0, 1])
                             if len(fits) >= MIN_FITS_CORRELATION and spread else None)
    return out


def combine_drops(results: list[dict]) -> dict:
    """Combine repeat drops of one tire.

    Parameters
    ----------
    results : list of dict
        Outputs of :func:`forkride.identify.fit.identify_record` for the same tire.

    Returns
    -------
    dict
        ``n_drops``, ``sources``; ``methods``: per method ``k_mean``, ``k_std``, ``c_mean``,
        ``c_std``, ``count`` (std with ddof=1, 0 for one drop), ``eps_mean``,
        ``contact_time_s_mean``; ``recommended``: k, c (means of
        the chosen method), k_std, c_std, ``kc_correlation`` (of the drops' k and c, three drops or
        more), count, ``k_spread_rel``/``c_spread_rel`` (std / mean),
        ``method`` and ``reason``. The method is the one recommended for most drops (ties go
        to waveform, then impacts, then paper); its k and c are the means over the drops that
        recommend it, not over a drop whose own check refused that method's fit (a waveform fit
        with too high an NRMSE, too wide a CI or no convergence).
    """
    if not results:
        raise ValueError("The parameter 'results' must hold at least one drop.")
    per = {}
    for m in METHODS:
        ok = [r["methods"][m] for r in results if "k" in r["methods"].get(m, {})]
        if ok:
            per[m] = {**_k_c_stats(ok), "eps_mean": float(np.nanmean([q["eps"] for q in ok])),
                      "contact_time_s_mean": float(np.nanmean([q["contact_time_s"] for q in ok]))}
    votes = [r["recommended"]["method"] for r in results]
    method = max(METHODS, key=lambda m: (votes.count(m), -METHODS.index(m)))
    if method not in per:  # pragma: no cover - a recommended method always has values
        method = next(m for m in METHODS if m in per)
    trusted = [r["methods"][method] for r, v in zip(results, votes) if v == method]
    if not trusted:  # pragma: no cover - the method with the most votes has at least one
        trusted = [r["methods"][method] for r in results if "k" in r["methods"].get(method, {})]
    s = _k_c_stats(trusted)
    rec = {"k": s["k_mean"], "c": s["c_mean"], "k_std": s["k_std"], "c_std": s["c_std"],
           "kc_correlation": s["kc_correlation"], "count": s["count"], "method": method,
           "k_spread_rel": s["k_std"] / s["k_mean"], "c_spread_rel": s["c_std"] / s["c_mean"],
           "reason": f"{votes.count(method)} of {len(results)} drops recommend {method}; "
                     f"mean of {'its fit' if len(trusted) == 1 else f'their {len(trusted)} fits'}"}
    return {"n_drops": len(results), "sources": [r.get("source", "") for r in results],
            "methods": per, "recommended": rec}
