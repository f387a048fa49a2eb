"""What the report shows, as plain data: :func:`build_context` reads the run's declared result files.

Only this run's suppliers are read (``comparison.json["suppliers"]``): a stale manifest of a supplier
removed from raw_data/ never reaches the report.
"""

from __future__ import annotations

import datetime as dt
import os
from pathlib import Path

from forkride import contracts
from forkride.compare.ranking import indistinguishable
from forkride.compare.table import COLUMNS, MARGINAL_P
from forkride.pipeline import jsonio
from forkride.pipeline.dates import DATE_FROM_EPOCH, report_epoch, test_dates
from forkride.evaluate.iso2631 import EU_ACTION_A8_M_S2, EU_LIMIT_A8_M_S2
from forkride.report.palette import REFERENCE_COLOR, REFERENCE_LABEL, supplier_colors
from forkride.report.filters import _is_num, basename, fmt_date

REFERENCE = contracts.REFERENCE
METHODS = tuple(reversed(contracts.METHODS))  # report order: the paper's first
METHOD_LABELS = {
    "paper": "Paper (Eq. 5-7: contact time, bounce count)",
    "impacts": "Impacts (flight-time restitution, per-impact contact)",
    "waveform": "Waveform least squares (Eq. 1-3 + sensor model)",
}
#: Per-case metrics of the comparison table, in report order: (column, label, unit, digits).
#: (a simulated test-track value is not a daily exposure: no time to the EU values is printed from it)
CASE_METRICS = (
    ("a_w_seat_m_s2", "Seat a_w (W_k)", "m/s²", 3),
    ("a_w_com_m_s2", "Body CoM a_w (W_k)", "m/s²", 3),
    ("vdv_seat_m_s1_75", "Seat VDV", "m/s^1.75", 3),
    ("mtvv_seat_m_s2", "Seat MTVV (τ = 1 s)", "m/s²", 3),
    ("crest_factor", "Seat crest factor", "–", 2),
    ("peak_com_m_s2", "Peak CoM spectral magnitude in the peak band", "m/s²", 3),
    ("peak_com_hz", "Frequency of that peak", "Hz", 2),
    ("comfort_reaction", "Comfort reaction (ISO 2631-1 Annex C)", "", None),
    ("paper_rank", "Rank in this load case (paper model)", "", 0),
)
#: Columns of comparison.csv / comparison.json rows (the results contract).
COMPARISON_COLUMNS = tuple(COLUMNS)


def _read(path: Path, default=None):
    return jsonio.read_json(path) if path.is_file() else default


def _first(d: dict, *keys, default=None):
    for k in keys:
        if isinstance(d, dict) and d.get(k) is not None:
            return d[k]
    return default


def _flatten(obj, prefix: str = "") -> list[tuple[str, str]]:
    if isinstance(obj, dict):
        out = []
        for k in sorted(obj):
            out += _flatten(obj[k], f"{prefix}.{k}" if prefix else str(k))
        return out
    if isinstance(obj, list) and all(not isinstance(v, (dict, list)) for v in obj):
        return [(prefix, ", ".join(f"{v:g}" if _is_num(v) else str(v) for v in obj))]
    if isinstance(obj, list):
        out = []
        for i, v in enumerate(obj):
            out += _flatten(v, f"{prefix}[{i}]")
        return out
    return [(prefix, f"{obj:g}" if _is_num(obj) else ("" if obj is None else str(obj)))]


def _envelope(intervals) -> list | None:
    """From the lowest lower to the highest upper bound of the given intervals."""
    ok = [ci for ci in intervals if isinstance(ci, (list, tuple)) and len(ci) == 2 and all(_is_num(v) for v in ci)]
    return [min(ci[0] for ci in ok), max(ci[1] for ci in ok)] if ok else None


def _operating_rows(fit: dict) -> list[dict]:
    """The tire's static operating points on the truck, one row per load case."""
    return [{"case": case, **op} for case, op in sorted((fit.get("operating_points") or {}).items())]


def _method_rows(fit: dict) -> list[dict]:
    """The three identification methods side by side, combined over repeat drops."""
    combined = (fit.get("combined") or {}).get("methods") or {}
    drops = [d for d in fit.get("drops") or [] if d.get("status") == "accepted" and d.get("result")]
    recommended = (fit.get("recommended") or {}).get("method")
    names = list(METHODS) + sorted(set(combined) - set(METHODS))
    rows = []
    for name in names:
        stats = combined.get(name) or {}
        per_drop = [(d["result"].get("methods") or {}).get(name) or {} for d in drops]
        per_drop = [p for p in per_drop if p]
        if not stats and not per_drop:
            continue
        k = _first(stats, "k_mean", "k")
        c = _first(stats, "c_mean", "c")
        if k is None and per_drop:
            ks = [p["k"] for p in per_drop if _is_num(p.get("k"))]
            k = sum(ks) / len(ks) if ks else None
        if c is None and per_drop:
            cs = [p["c"] for p in per_drop if _is_num(p.get("c"))]
            c = sum(cs) / len(cs) if cs else None
        k_std, c_std = stats.get("k_std"), stats.get("c_std")
        k_ci = _first(stats, "k_ci95")
        c_ci = _first(stats, "c_ci95")
        if k_ci is None:
            k_ci = _envelope([p.get("k_ci95") for p in per_drop])
        if c_ci is None:
            c_ci = _envelope([p.get("c_ci95") for p in per_drop])
        nrmse = [p["nrmse"] for p in per_drop if _is_num(p.get("nrmse"))]
        eps = _first(stats, "eps_mean", "eps")
        if eps is None:
            e = [_first(p, "eps", "epsilon") for p in per_drop]
            e = [v for v in e if _is_num(v)]
            eps = sum(e) / len(e) if e else None
        dts = [_first(p, "contact_time_s", "dT_s") for p in per_drop]
        dts = [v for v in dts if _is_num(v)]
        rows.append({
            "name": name, "label": METHOD_LABELS.get(name, name), "recommended": name == recommended,
            "k": k, "c": c, "eps": eps, "contact_s": sum(dts) / len(dts) if dts else None,
            "k_spread": k_std / abs(k) if _is_num(k_std) and _is_num(k) and k else None,
            "c_spread": c_std / abs(c) if _is_num(c_std) and _is_num(c) and c else None,
            "count": _first(stats, "count", default=len(per_drop)),
            "k_ci": k_ci, "c_ci": c_ci,
            "nrmse": max(nrmse) if nrmse else stats.get("nrmse"),
        })
    return rows


def _drop_rows(fit: dict) -> list[dict]:
    method = (fit.get("recommended") or {}).get("method")
    rows = []
    for d in fit.get("drops") or []:
        methods = (d.get("result") or {}).get("methods") or {}
        rec = methods.get(method) or {}
        wf = methods.get("waveform") or {}
        paper = methods.get("paper") or {}
        rows.append({
            "file": basename(d.get("path")), "status": d.get("status", ""), "reason": d.get("reason") or "",
            "fmt": d.get("fmt") or "", "fs_hz": d.get("fs_hz"), "unit": d.get("unit_in_file") or "",
            "channel": d.get("channel") or "",
            "k": rec.get("k"), "c": rec.get("c"), "k_ci": wf.get("k_ci95"), "c_ci": wf.get("c_ci95"),
            "nrmse": wf.get("nrmse"),
            "contact_s": _first(paper, "contact_time_s", "dT_s", "dt_s", "contact_s", "dT"),
            "n": _first(paper, "n", "n_bounces", "bounces"),
        })
    return rows


def _figure(path: Path, base: Path) -> str | None:
    """Relative URL of a non-empty figure file, or None."""
    if not path.is_file() or path.stat().st_size == 0:
        return None
    try:
        return path.resolve().relative_to(base.resolve()).as_posix()
    except ValueError:
        return path.resolve().as_uri()


def _quality_by_supplier(items) -> list[dict]:
    """Per supplier: how many of its input items were accepted, rejected, flagged (model notes are no
    input items: a supplier with notes only has no row)."""
    out: dict[str, dict] = {}
    for i in items:
        if i.get("status") == "note":
            continue
        row = out.setdefault(str(i.get("supplier")), {"supplier": str(i.get("supplier")), "accepted": 0,
                                                     "rejected": 0, "flagged": 0, "skipped": 0})
        if i.get("status") in row:
            row[i["status"]] += 1
    return [out[k] for k in sorted(out)]


def build_context(results_dir, config, *, figures_dir=None, source_date_epoch=None) -> dict:
    """Everything the template shows, as plain data, from the result files of one run.

    ``config``: the :class:`forkride.study.Study` of the run (or the validated config.yaml mapping).
    """
    from forkride.study import Study

    study = Study.coerce(config)
    config = study.as_dict()
    results = Path(results_dir)
    figures = Path(figures_dir) if figures_dir is not None else results / "figures"
    if not (results / "comparison.json").is_file():
        raise FileNotFoundError(f"{results / 'comparison.json'}: no comparison table, nothing to report "
                                "(run the pipeline first)")
    comparison = _read(results / "comparison.json", {}) or {}
    quality = _read(results / "quality.json", {"items": []}) or {"items": []}
    provenance = _read(results / "provenance.json", {}) or {}
    # the run's date, unless SOURCE_DATE_EPOCH (given, exported, or recorded by the run) fixes it
    if source_date_epoch is None and not os.environ.get("SOURCE_DATE_EPOCH"):
        source_date_epoch = provenance.get("source_date_epoch")
    epoch, date_source = report_epoch(source_date_epoch)

    cases = study.vehicle.report_order
    case_labels = {c: study.vehicle.load_cases[c].label for c in cases}
    rows = comparison.get("rows") or []
    ranking = [str(s) for s in comparison.get("ranking") or []]
    verdicts = comparison.get("verdicts") or {}
    by_key = {(r["supplier"], r["case"]): r for r in rows}

    # Only this run's suppliers: a stale manifest of a supplier removed from raw_data/ is never read.
    manifests = {}
    for sid in comparison.get("suppliers") or []:
        m = _read(results / "manifests" / f"{sid}.json")
        if m is not None:
            manifests[str(m.get("supplier", sid))] = m
    groups = comparison.get("tie_group") or {}
    letters = comparison["tie_letters"]
    # whom each supplier cannot be told apart from: the pairwise results, not the neighbours in the ranking
    peers_of = indistinguishable(comparison["pairwise_p_better"], ranking, comparison["tie_probability"])
    rank_probs = comparison.get("rank_probabilities") or {}
    scores = comparison.get("scores") or {}
    ids = sorted({r["supplier"] for r in rows} | set(manifests) | set(ranking))
    palette = supplier_colors(ids)
    ordinary = [s for s in ranking if s != REFERENCE] + sorted(
        s for s in ids if s not in ranking and s != REFERENCE)

    ref_cfg = config["reference_tires"]
    items = quality.get("items") or []
    warnings, notes = {}, {}
    for item in items:
        if item.get("status") in ("flagged", "rejected"):
            warnings.setdefault(str(item.get("supplier")), []).append(item)
        elif item.get("status") == "note":
            notes.setdefault(str(item.get("supplier")), []).append(item)
    suppliers = []
    for sid in ordinary + [REFERENCE]:
        manifest = manifests.get(sid, {})
        case_rows = {c: {col: by_key.get((sid, c), {}).get(col) for col in COMPARISON_COLUMNS}
                     for c in cases}
        any_row = next((r for r in case_rows.values() if r["supplier"] is not None), {})
        if sid == REFERENCE and not any_row:
            continue
        robust = _read(results / "robust" / f"{sid}.json", {}) or {}
        positions, fits = [], []
        for pos in ("front", "rear"):
            fit = _read(results / "fits" / sid / f"{pos}.json", {}) or {}
            fits.append(fit)
            spec = (manifest.get("positions") or {}).get(pos) or {}
            tire = fit.get("tire") or {}
            if sid == REFERENCE:
                tire = tire or ref_cfg.get(pos, {})
            positions.append({
                "position": pos, "fit": fit, "spec": spec, "tire": tire,
                "status": fit.get("status") or ("reference" if sid == REFERENCE else "missing"),
                "reason": fit.get("reason") or "",
                "model": tire.get("model") or any_row.get(f"{pos}_model") or spec.get("model") or "",
                "methods": _method_rows(fit), "drops": _drop_rows(fit),
                "flags": fit.get("flags") or [], "recommended": fit.get("recommended") or {},
                "nrmse": (fit.get("validation") or {}).get("nrmse"),
                "bounce_figure": _figure(results / "fits" / sid / f"{pos}_bounce.svg", results),
                "law_figure": _figure(results / "fits" / sid / f"{pos}_law.svg", results),
                "law": fit.get("law") or {}, "operating_points": _operating_rows(fit),
            })
        ride = {}
        for c in cases:
            rec = _read(results / "ride" / sid / f"{c}.json", {}) or {}
            ride[c] = {
                "status": rec.get("status") or case_rows[c].get("status") or "",
                "reason": rec.get("reason") or case_rows[c].get("reason") or "",
                "time_figure": _figure(results / "ride" / sid / f"{c}_time.svg", results),
                "spectrum_figure": _figure(results / "ride" / sid / f"{c}_spectrum.svg", results),
            }
        ranked = sid in ranking
        score = scores.get(sid) or {}
        peers = peers_of.get(sid, [])
        suppliers.append({
            "id": sid, "anchor": "s-" + sid.strip("_"),
            "is_reference": sid == REFERENCE,
            "name": (study.reference_tires.manufacturer or REFERENCE_LABEL) if sid == REFERENCE
            else (manifest.get("manufacturer") or any_row.get("manufacturer") or sid),
            "notes": manifest.get("notes") or "",
            "manifest_status": manifest.get("status", ""), "manifest_reason": manifest.get("reason", ""),
            "color": palette.get(sid, (REFERENCE_COLOR, "-"))[0],
            "rank": ranking.index(sid) + 1 if ranked else None,
            "status": any_row.get("status", "") or manifest.get("status", ""),
            "reason": any_row.get("reason", "") or manifest.get("reason", ""),
            "verdict": verdicts.get(sid, ""),
            "rows": case_rows, "positions": positions, "ride": ride,
            "warnings": sorted(warnings.get(sid, []), key=lambda i: (i.get("status") != "rejected",
                                                                     str(i.get("item")))),
            "model_notes": sorted(notes.get(sid, []), key=lambda i: str(i.get("item"))),
            "test_dates": [{**d, "file": basename(d["item"])} for d in test_dates(manifest, fits)]
            if sid != REFERENCE else [],
            "evaluated_cases": [c for c in cases if ride[c]["status"] == "evaluated"
                                or (not ride[c]["status"] and ride[c]["spectrum_figure"])],
            "mean_aw": score.get("median_m_s2"),
            "score": score, "tie_group": groups.get(sid), "tie_letters": letters.get(sid), "peers": peers,
            "peers_outside_group": [p for p in peers if groups.get(p) != groups.get(sid)],
            "rank_probability": (rank_probs.get(sid) or [None] * len(ranking))[ranking.index(sid)]
            if ranked else None,
            "uncertainty": robust.get("uncertainty") or {},
            "lift_off": {c: (robust.get("cases") or {}).get(c, {}).get("lift_off_fraction") for c in cases},
            "used_reference": [p["position"] for p in positions
                               if sid != REFERENCE and (p["status"] == "reference"
                                                        or p["tire"].get("source") == "reference")],
        })

    name_of = {s["id"]: s["name"] for s in suppliers}
    for s in suppliers:
        s["peer_names"] = [name_of.get(p, p) for p in s["peers"]]
        s["peer_outside_names"] = [name_of.get(p, p) for p in s["peers_outside_group"]]

    fig = {}
    for c in cases:
        fig[f"spectra_{c}"] = _figure(figures / f"spectra_overlay_{c}.svg", results)
    for name in ("aw_by_supplier", "kc_map", "parametric_stiffness", "parametric_damping", "pairwise_p_better",
                 "rank_probabilities", "aw_vs_speed", "robust_kc_map"):
        fig[name] = _figure(figures / f"{name}.svg", results)

    # Ranks are the comparison's (the reference row is ranked with the suppliers when the
    # comparison ranks it); a reference row the comparison left unranked sits where its mean a_w
    # puts it, without a number.
    summary = sorted((s for s in suppliers if s["rank"] is not None), key=lambda s: s["rank"])
    ranked = [s for s in summary if not s["is_reference"]]
    reference = next((s for s in suppliers if s["is_reference"]), None)
    if reference is not None and reference["rank"] is None:
        at = next((i for i, s in enumerate(summary) if _is_num(reference["mean_aw"]) and _is_num(s["mean_aw"])
                   and s["mean_aw"] > reference["mean_aw"]), len(summary))
        summary.insert(at, reference)
    unranked = [s for s in suppliers if s["rank"] is None and not s["is_reference"]]
    best_group = [s for s in ranked if s["tie_group"] == 1]

    return {
        "title": study.report.title,
        "organisation": study.report.organisation,
        "prepared_by": study.report.prepared_by,
        "date": fmt_date(epoch),
        "source_date_epoch": epoch,
        "date_fixed": date_source == DATE_FROM_EPOCH,
        "date_source": date_source,
        "created_iso": dt.datetime.fromtimestamp(epoch, dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "max_test_age_years": study.max_test_age_years,
        "config": config, "config_flat": _flatten(config),
        "cases": cases, "case_labels": case_labels, "case_metrics": CASE_METRICS,
        "suppliers": suppliers,
        "ranked": ranked, "summary": summary + unranked, "best_group": best_group, "unranked": unranked, "reference": reference,
        "n_suppliers": len([s for s in suppliers if not s["is_reference"]]),
        "n_ranked": len(ranking),
        "figures": fig,
        "quality_items": sorted((i for i in items if i.get("status") != "note"),
                                key=lambda i: (str(i.get("supplier")), i.get("status") != "rejected",
                                               i.get("status") != "flagged", str(i.get("item")))),
        "quality_by_supplier": _quality_by_supplier(items),
        "model_notes": sorted((i for i in items if i.get("status") == "note"),
                              key=lambda i: (str(i.get("supplier")), str(i.get("item")))),
        "rejected_count": sum(i.get("status") == "rejected" for i in items),
        "flagged_count": sum(i.get("status") == "flagged" for i in items),
        "note_count": sum(i.get("status") == "note" for i in items),
        "provenance": provenance,
        "commit": str(provenance.get("commit") or "unknown"),
        "eu_action": EU_ACTION_A8_M_S2, "eu_limit": EU_LIMIT_A8_M_S2, "marginal_p": MARGINAL_P,
        "ranking_cfg": config["ranking"],
        "tie_probability": comparison.get("tie_probability"),
        "n_groups": len(set(groups.values())),
        "truck": _truck_context(results, figures, comparison, name_of),
        "overlapping_groups": any(len(v) > 1 for v in letters.values()),
    }


#: The truck section's order of the calibration's parameters (the record lists them sorted): the mounts,
#: the seat's mass, the seat's dynamics; any other after them.
TRUCK_PARAMETER_ORDER = ("mount_k_front_n_per_m", "mount_k_rear_n_per_m", "mount_c_front_n_s_per_m",
                         "mount_c_rear_n_s_per_m", "seat_suspended_mass_kg", "seat_natural_frequency_hz",
                         "seat_damping_ratio", "seat_cushion_frequency_hz", "seat_cushion_damping_ratio",
                         "seat_driver_mass_fraction")


def _truck_order(parameters: dict) -> list:
    rank = {n: i for i, n in enumerate(TRUCK_PARAMETER_ORDER)}
    return sorted(parameters.items(), key=lambda kv: (rank.get(kv[0], len(rank)), kv[0]))


def _truck_context(results: Path, figures: Path, comparison: dict, name_of: dict) -> dict:
    """The truck section: the calibration (or why there is none), its figures and the side-by-side
    ranking on the configured and on the used truck."""
    cal = _read(results / "truck" / "calibration.json", None)
    side = comparison.get("truck_comparison")
    out = {"present": cal is not None, "evaluation_point": comparison.get("evaluation_point", "seat_base"),
           "status": comparison.get("truck", "configured"), "calibration": cal or {}, "side": side,
           "figures": {k: _figure(figures / f"truck_{k}.svg", results) for k in ("rides", "spectra", "transmissibility")}}
    def g3(v):
        return "–" if not isinstance(v, (int, float)) or isinstance(v, bool) else f"{v:.3g}"

    out["parameter_rows"] = [{"name": n, "unit": v.get("unit", ""), "configured": g3(v.get("configured")),
                              "value": g3(v.get("value")), "std": g3(v.get("std")),
                              "std_tires": g3(v.get("std_tires")) if v.get("std_tires") else "",
                              "identified": bool(v.get("identified")), "note": v.get("note", "")}
                             for n, v in _truck_order((cal or {}).get("parameters") or {})]
    if side:
        out["side_rows"] = [{"supplier": s, "name": name_of.get(s, s), "configured": side["configured"][s],
                             "used": side["used"][s], "configured_rank": side["configured_order"].index(s) + 1,
                             "used_rank": side["used_order"].index(s) + 1} for s in side["used_order"]]
        out["changed_pairs"] = [[name_of.get(a, a), name_of.get(b, b)] for a, b in side["changed_pairs"]]
    return out
