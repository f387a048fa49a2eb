"""Physical plausibility of identified tires: flags, never silent passes.

A flag does not remove a result; it puts a visible warning next to it in the report and in
``results/quality.json``. Thresholds come from the ``protocol`` section of config.yaml.
"""

from __future__ import annotations

import math


def _flag(code: str, message: str) -> dict:
    return {"code": code, "message": message}


def fit_flags(*, tire: dict, spec: dict, combined: dict, drops: list[dict], protocol: dict,
              reference_mass_kg: float) -> list[dict]:
    """Plausibility flags for one supplier's tire position.

    Parameters
    ----------
    tire : dict
        The tire used downstream: ``k_n_per_m``, ``c_n_s_per_m``, ``mass_kg``.
    spec : dict
        The manifest's position entry (``mass_kg``, ``drop_height_m``).
    combined : dict
        :func:`forkride.identify.combine_drops` output.
    drops : list of dict
        Accepted drops, each with ``result`` from :func:`forkride.identify.identify_record`.
    protocol : dict
        config.yaml ``protocol``.
    reference_mass_kg : float
        The reference wheel mass of this position (paper Table 1), for the mass check.
    """
    flags = []
    fn = math.sqrt(tire["k_n_per_m"] / tire["mass_kg"]) / (2 * math.pi)
    lo, hi = protocol["sanity_band_hz"]
    if not lo <= fn <= hi:
        flags.append(_flag("natural_frequency",
                           f"natural frequency sqrt(k/m)/2pi = {fn:.1f} Hz outside the sanity band "
                           f"{lo:g}-{hi:g} Hz: check units, sensitivity and filtering"))
    h, h0, dh = spec["drop_height_m"], protocol["drop_height_m"], protocol["drop_height_tolerance_m"]
    if abs(h - h0) > dh:
        flags.append(_flag("drop_height", f"drop height {h:.3f} m departs from the protocol {h0:.3f} m "
                                          f"by more than {dh:.3f} m"))
    m, tol = spec["mass_kg"], protocol["mass_tolerance_rel"]
    if abs(m - reference_mass_kg) > tol * reference_mass_kg:
        flags.append(_flag("mass", f"tested mass {m:.1f} kg departs from the reference wheel "
                                   f"{reference_mass_kg:.1f} kg by more than {tol:.0%}"))
    max_ci = protocol["max_ci_rel"]
    max_nrmse = protocol["max_nrmse"]
    for drop in drops:
        wf = drop["result"]["methods"].get("waveform") or {}
        name = drop["path"]
        for key, label in (("k", "stiffness"), ("c", "damping")):
            ci = wf.get(f"{key}_ci95")
            val = wf.get(key)
            if ci and val and all(x is not None for x in ci):
                half = 0.5 * (ci[1] - ci[0]) / abs(val)
                if half > max_ci:
                    flags.append(_flag("wide_ci", f"{name}: 95 % confidence interval of {label} is "
                                                  f"+/-{half:.1%}, above {max_ci:.0%}"))
        nrmse = wf.get("nrmse")
        if nrmse is not None and nrmse > max_nrmse:
            flags.append(_flag("poor_fit", f"{name}: waveform fit NRMSE {nrmse:.3f} above {max_nrmse:g}"))
    spread_max = protocol["max_repeat_spread_rel"]
    rec = combined.get("recommended", {})
    if rec.get("count", 0) >= 2:
        for key, label in (("k", "stiffness"), ("c", "damping")):
            spread = rec.get(f"{key}_spread_rel")
            if spread is not None and spread > spread_max:
                flags.append(_flag("repeat_spread", f"repeat drops disagree: {label} spread "
                                                    f"{spread:.1%} above {spread_max:.0%}"))
    return flags
