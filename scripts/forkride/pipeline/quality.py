"""Physical plausibility of identified tires: flags, never silent passes.

A flag does not remove a result; it puts a visible warning next to it in the report and in
``results/quality.json``. Thresholds come from the ``protocol`` section of config.yaml.
"""

from __future__ import annotations

import math


#: Flags of the signal itself (clipping, interference, dropouts, methods disagreeing): they bias k and
#: c, so a strict run fails on them.
SIGNAL_FLAG_CODES = frozenset({"clipped_plateau", "spectral_line", "dropout_repaired", "dropout_samples",
                               "method_disagreement", "release_not_recorded", "paper_method_only"})


#: Fit flags that concern the model, not the supplier's data: listed as model notes.
MODEL_NOTE_CODES = frozenset({"law_extrapolated", "law_lack_of_fit"})


def _flag(code: str, message: str) -> dict:
    return {"code": code, "message": message}


def fit_flags(*, tire: dict, spec: dict, combined: dict, drops: list[dict], protocol,
              reference_mass_kg: float, law: dict | None = None, operating_points: dict | None = None) -> list[dict]:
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
        Accepted drops, each with ``path``, ``result`` from :func:`forkride.identify.identify_record` and
        ``flags``, its verdict's (:func:`forkride.identify.verdict.judge_record`).
    protocol : forkride.study.Protocol (or its config.yaml mapping)
        The study's ``protocol`` section.
    reference_mass_kg : float
        The reference wheel mass of this position (paper Table 1), for the mass check.
    law, operating_points : dict, optional
        The tire's contact-law record and its operating points on the truck
        (:mod:`forkride.identify.law`): a law that fell back to the linear tire, and an operating point
        beyond the drops' deflections, are flagged.

    Returns
    -------
    list of dict
        ``{"code", "message"}``; flags of one drop's signal (:mod:`forkride.identify.plausibility`)
        add ``item``, the drop's path.
    """
    from forkride.identify.plausibility import method_disagreement  # the fit job's; not the comparison's

    from forkride.study import Protocol

    protocol = Protocol.coerce(protocol)
    flags = []
    fn = math.sqrt(tire["k_n_per_m"] / tire["mass_kg"]) / (2 * math.pi)
    lo, hi = protocol.sanity_band_hz
    if not lo <= fn <= hi:
        flags.append(_flag("natural_frequency",
                           f"natural frequency sqrt(k/m)/2pi = {fn:.1f} Hz outside the sanity band "
                           f"{lo:g}-{hi:g} Hz: check units, sensitivity and filtering"))
    h, h0, dh = spec["drop_height_m"], protocol.drop_height_m, protocol.drop_height_tolerance_m
    if abs(h - h0) > dh:
        flags.append(_flag("drop_height", f"drop height {h:.3f} m departs from the protocol {h0:.3f} m "
                                          f"by more than {dh:.3f} m"))
    m, tol = spec["mass_kg"], protocol.mass_tolerance_rel
    if abs(m - reference_mass_kg) > tol * reference_mass_kg:
        flags.append(_flag("mass", f"tested mass {m:.1f} kg departs from the reference wheel "
                                   f"{reference_mass_kg:.1f} kg by more than {tol:.0%}"))
    progressive = bool(law and law.get("form") != "kelvin_voigt")
    for drop in drops:
        name = drop["path"]
        # a record's own flags (its verdict's) concern one file: the flag names it as its item
        flags += [{**_flag(f["code"], f"{name}: {f['message']}"), "item": name} for f in drop["flags"]]
        if not progressive:  # the linear fits of a progressive tire disagree by its law: not the data's fault
            flags += [_flag(f["code"], f"{name}: {f['message']}")
                      for f in method_disagreement(drop["result"]["methods"], protocol.max_method_disagreement_rel)]
    if law is not None and law.get("fallback"):
        flags.append(_flag("law_fallback", f"contact law: {law['fallback']}; the linear tire is used"))
    evidence = (law or {}).get("evidence") or {}
    if evidence.get("lack_of_fit"):
        chi2 = evidence["reduced_chi_square"]["law" if progressive else "linear"]
        form = max((op.get("form_stiffness_rel_sd", 0.0) for op in (operating_points or {}).values()), default=0.0)
        flags.append(_flag("law_lack_of_fit", f"the drops are not described by the contact law's family: residuals "
                                              f"{chi2:.1f} times the noise variance (limit 1.5)"
                           + (f"; the laws of the deeper and the shallower bounces differ by up to {100 * form:.0f} % "
                              "in tangent stiffness, added to its uncertainty" if progressive and form else "")))
    beyond = [(case, op) for case, op in sorted((operating_points or {}).items()) if op["extrapolated"]]
    if beyond:
        where = "; ".join(f"{case} {1e3 * op['static_deflection_m']:.1f} mm under {op['static_load_n'] / 1e3:.1f} kN"
                          + (f" (tangent stiffness +-{100 * op['extrapolation_rel_sd']:.1f} % added)"
                             if progressive else "") for case, op in beyond)
        what = "the law is extrapolated" if progressive else "the linear tire is assumed beyond the drops' range"
        flags.append(_flag("law_extrapolated", f"static deflection beyond the drops' largest "
                                               f"{1e3 * beyond[0][1]['max_drop_deflection_m']:.1f} mm: {where}: {what}"))
    spread_max = protocol.max_repeat_spread_rel
    rec = combined.get("recommended", {})
    if rec.get("count", 0) >= 2:
        for key, label in (("k", "stiffness"), ("c", "damping")):
            spread = rec.get(f"{key}_spread_rel")
            if spread is not None and spread > spread_max:
                flags.append(_flag("repeat_spread", f"repeat drops disagree: {label} spread "
                                                    f"{spread:.1%} above {spread_max:.0%}"))
    return flags


def tire_status(flags: list[dict]) -> str:
    """``flagged`` if any of a tire's :func:`fit_flags` concerns its data (not a model note), else
    ``accepted``: the verdict ``forkride fit`` prints and the report's quality list gives."""
    return "flagged" if any(f["code"] not in MODEL_NOTE_CODES for f in flags) else "accepted"


def supplier_items(manifests: dict, fits: dict) -> tuple[list[dict], dict]:
    """Quality items across suppliers: hidden characters in supplier text and duplicates.

    A supplier is a duplicate of an earlier one (by supplier id) when its manufacturer name is the
    same after :func:`forkride.textsafe.normalise_name`, or when one of its accepted exports is
    byte-for-byte an export of the earlier supplier (SHA-256 recorded by the fit stage). Folders that
    are symlinks to another supplier's are refused at discovery. The duplicate is flagged, not
    dropped: the report shows it, and ``duplicate_of`` tells downstream which supplier it repeats.

    Parameters
    ----------
    manifests : dict
        supplier -> manifest record.
    fits : dict
        (supplier, position) -> fit record.

    Returns
    -------
    items : list of dict
        Quality items (``supplier``, ``item``, ``kind``, ``status`` = ``flagged``, ``reason``, ``code``).
    duplicate_of : dict
        supplier -> the earlier supplier it duplicates.
    """
    items, duplicate_of = [], {}
    names: dict[str, str] = {}
    for supplier, man in sorted(manifests.items()):
        if man.get("status") != "accepted":
            continue
        for flag in man.get("text_flags") or []:
            items.append({"supplier": supplier, "item": man["manifest_path"], "kind": "supplier text",
                          "status": "flagged", "code": flag["code"], "reason": flag["message"]})
        key = man.get("manufacturer_key") or ""
        if key in names:
            first = names[key]
            duplicate_of.setdefault(supplier, first)
            items.append({"supplier": supplier, "item": man["manifest_path"], "kind": "duplicate",
                          "status": "flagged", "code": "duplicate_manufacturer",
                          "reason": f"manufacturer {man['manufacturer']!r} is the same name as supplier "
                                    f"{first}'s ({manifests[first]['manufacturer']!r}) once normalised: "
                                    "not an independent supplier"})
        elif key:
            names[key] = supplier
    digests: dict[str, tuple[str, str]] = {}
    for (supplier, _pos), fit in sorted(fits.items()):
        for drop in fit.get("drops") or []:
            digest = drop.get("sha256")
            if not digest:
                continue
            if digest in digests and digests[digest][0] != supplier:
                first, path = digests[digest]
                duplicate_of.setdefault(supplier, first)
                items.append({"supplier": supplier, "item": drop["path"], "kind": "duplicate",
                              "status": "flagged", "code": "duplicate_export",
                              "reason": f"byte-for-byte the same as {path} of supplier {first}: "
                                        "not independent data"})
            else:
                digests.setdefault(digest, (supplier, drop["path"]))
    return items, duplicate_of
