"""One comparison table across suppliers and load cases, the ranking, verdicts and data quality."""

from __future__ import annotations

import math

from forkride.contracts import REFERENCE


COLUMNS = [
    "supplier", "manufacturer", "status", "reason", "case", "front_model", "rear_model",
    "front_source", "rear_source", "front_tire_law", "rear_tire_law", "k_front_n_per_m", "c_front_n_s_per_m", "k_rear_n_per_m",
    "c_rear_n_s_per_m", "a_w_seat_m_s2", "a_w_com_m_s2", "vdv_seat_m_s1_75", "mtvv_seat_m_s2",
    "crest_factor", "peak_com_m_s2", "peak_com_hz", "comfort_reaction", "hours_to_action",
    "hours_to_limit", "paper_rank", "a_w_seat_median_m_s2", "a_w_seat_p05_m_s2", "a_w_seat_p95_m_s2",
    "speeds_m_per_s", "lift_off_fraction", "rank", "tie_group",
]
#: Row columns that hold lists: in comparison.json only, not in the CSV (which keeps the scalars).
LIST_COLUMNS = ["speeds_m_per_s"]
#: Row columns of text; of whole numbers (ranks and groups); every other scalar column is a float.
TEXT_COLUMNS = ["supplier", "manufacturer", "status", "reason", "case", "front_model", "rear_model",
                "front_source", "rear_source", "front_tire_law", "rear_tire_law", "comfort_reaction"]
INT_COLUMNS = ["paper_rank", "rank", "tie_group"]
FLOAT_COLUMNS = [c for c in COLUMNS if c not in (*TEXT_COLUMNS, *INT_COLUMNS, *LIST_COLUMNS)]


#: A P(better than the next) this close to the tie rule's threshold is a marginal verdict: a 5 % change of
#: every tire's stiffness moved the demo's by up to 0.28 at 40 draws and 0.1 at 200
#: (tests/test_robust.py, docs/method.md).
MARGINAL_P = 0.1


def tire_law_text(tire: dict) -> str:
    """The tire's contact law in a table cell: ``kelvin_voigt``, or the form with its exponents."""
    law = tire.get("law")
    if not law:
        return "kelvin_voigt"
    return f"{tire.get('law_form', 'power')} n={law['n']:.3f} p={law['p']:.3f}"


def _metric_columns(metrics: dict) -> dict:
    """Map the ride model's metrics record (:func:`forkride.ride.run_load_case`) onto the columns."""
    return {
        "a_w_seat_m_s2": metrics["a_w_m_s2"],
        "a_w_com_m_s2": metrics["com_a_w_m_s2"],
        "vdv_seat_m_s1_75": metrics["vdv_m_s175"],
        "mtvv_seat_m_s2": metrics["mtvv_m_s2"],
        "crest_factor": metrics["crest_factor"],
        "peak_com_m_s2": metrics["com_band_peak_m_s2"],
        "peak_com_hz": metrics["com_band_peak_hz"],
        "comfort_reaction": metrics["comfort_reaction"],
        "hours_to_action": metrics["hours_to_action_value"],
        "hours_to_limit": metrics["hours_to_limit_value"],
    }


def comparison_rows(manifests: dict, fits: dict, rides: dict, reference_name: str, robust: dict | None = None,
                    stats: dict | None = None) -> list[dict]:
    """The comparison table: one row per supplier (and the reference) and load case, sorted by case and
    supplier; each row maps every name of :data:`COLUMNS` to its value, None where there is none
    (floats in :data:`FLOAT_COLUMNS`, whole numbers in :data:`INT_COLUMNS`).

    The paper's periodic model gives the per-case metrics (``a_w_seat_m_s2`` ...) and ``paper_rank``
    (rank in the load case on that model); the ranking model gives ``a_w_seat_median/p05/p95_m_s2``
    (of the per-draw median over speeds), ``speeds_m_per_s``, ``lift_off_fraction`` and the supplier's
    ``rank`` and ``tie_group`` (from ``stats``, :func:`forkride.compare.ranking.rank_statistics`).

    Parameters
    ----------
    manifests : dict
        supplier -> manifest record.
    fits : dict
        (supplier, position) -> fit record.
    rides : dict
        (supplier, case) -> ride record.
    reference_name : str
        Name shown for the reference row (config ``reference_tires.manufacturer``).
    robust : dict, optional
        supplier -> ``results/robust/<supplier>.json`` record.
    stats : dict, optional
        The rank statistics of the ranked suppliers.
    """
    robust = robust or {}
    stats = stats or {"order": [], "tie_group": {}}
    rows = []
    for (supplier, case), ride in sorted(rides.items()):
        manufacturer = reference_name if supplier == REFERENCE else manifests[supplier]["manufacturer"]
        row = dict.fromkeys(COLUMNS)
        row.update(supplier=supplier, manufacturer=manufacturer or supplier, status=ride["status"],
                   reason=ride["reason"], case=case)
        for pos in ("front", "rear"):
            fit = fits[(supplier, pos)]
            tire = fit.get("tire")
            row[f"{pos}_source"] = tire["source"] if tire else fit["status"]
            if tire:
                row[f"{pos}_model"] = tire["model"]
                row[f"k_{pos}_n_per_m"] = tire["k_n_per_m"]
                row[f"c_{pos}_n_s_per_m"] = tire["c_n_s_per_m"]
                row[f"{pos}_tire_law"] = tire_law_text(tire)
            elif supplier in manifests and pos in manifests[supplier].get("positions", {}):
                spec = manifests[supplier]["positions"][pos]
                row[f"{pos}_model"] = f"{spec['model']} {spec['size']}"
        if ride["status"] == "evaluated":
            row.update(_metric_columns(ride["metrics"]))
        rob = robust.get(supplier) or {}
        if rob.get("status") == "evaluated" and case in rob.get("cases", {}):
            rc = rob["cases"][case]
            row.update(a_w_seat_median_m_s2=rc["a_w_seat_median_m_s2"], a_w_seat_p05_m_s2=rc["a_w_seat_p05_m_s2"],
                       a_w_seat_p95_m_s2=rc["a_w_seat_p95_m_s2"], speeds_m_per_s=list(rob["speeds_m_per_s"]),
                       lift_off_fraction=rc["lift_off_fraction"])
        elif rob.get("status") == "skipped":
            row.update(status="skipped", reason=rob.get("reason") or row["reason"])
        if supplier in stats["order"]:
            row.update(rank=stats["order"].index(supplier) + 1, tie_group=stats["tie_group"][supplier])
        for col in FLOAT_COLUMNS:
            if row[col] is not None:
                row[col] = float(row[col])
                if math.isnan(row[col]):
                    row[col] = None
        row["paper_rank"] = None
        rows.append(row)
    # paper_rank: the rank in the load case on the paper's model, among the rows it evaluated
    ranked = sorted((r for r in rows if r["status"] == "evaluated" and r["a_w_seat_m_s2"] is not None),
                    key=lambda r: (r["case"], r["a_w_seat_m_s2"], r["supplier"]))
    for i, r in enumerate(ranked):
        r["paper_rank"] = 1 if i == 0 or ranked[i - 1]["case"] != r["case"] else ranked[i - 1]["paper_rank"] + 1
    return sorted(rows, key=lambda r: (r["case"], r["supplier"]))


def table_columns(rows: list[dict], columns: list[str] | None = None) -> dict:
    """``{column: values}`` of :func:`comparison_rows`' rows (for :func:`forkride.pipeline.jsonio.write_csv`),
    by default every column but the list columns: the comparison CSV."""
    columns = columns or [c for c in COLUMNS if c not in LIST_COLUMNS]
    return {c: [r[c] for r in rows] for c in columns}


def ranked_scores(robust: dict) -> dict:
    """supplier -> per-draw scores of every supplier the ranking model evaluated (the reference excluded)."""
    return {s: r["score"]["draws_m_s2"] for s, r in sorted(robust.items())
            if s != REFERENCE and r.get("status") == "evaluated"}


def _robust_case_text(row, ref_row) -> str:
    med = row["a_w_seat_median_m_s2"]
    text = (f"seat a_w {med:.2f} m/s² (90 % interval {row['a_w_seat_p05_m_s2']:.2f}-"
            f"{row['a_w_seat_p95_m_s2']:.2f})")
    if ref_row is not None and _num(ref_row.get("a_w_seat_median_m_s2")):
        text += f", {med / ref_row['a_w_seat_median_m_s2'] - 1:+.0%} against the reference tires"
    lift = row.get("lift_off_fraction")
    if _num(lift) and lift > 0:
        text += f", a wheel off the floor {lift:.0%} of the time"
    # no time to the EU action value: a seat a_w on a test track compares tires (an emission value in the
    # manner of an EN 13059 declaration), it is not a daily exposure
    return text


def _num(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def verdicts(table: list[dict], stats: dict, case_labels: dict, duplicate_of: dict | None = None, *,
             tie_probability: float | None = None) -> dict:
    """One paragraph per supplier: rank, tie group and letters, whom the draws cannot tell it apart from,
    seat a_w per load case with its interval, lift-off, the reference and the EU action value, on the
    ranking model. A supplier flagged as repeating an earlier one (``duplicate_of``: same manufacturer,
    folder or exports) is said to be so.

    ``table``: the rows of :func:`comparison_rows`; ``stats``: :func:`forkride.compare.ranking.rank_statistics`.
    Who is indistinguishable from whom comes from the pairwise results (``indistinguishable``), not from
    the neighbours in the ranking. With the tie rule's ``tie_probability``, each ranked supplier's
    P(better than the next) is stated, and every pair it heads whose P lies within :data:`MARGINAL_P` of
    the threshold is named as a verdict that can go either way."""
    duplicate_of = duplicate_of or {}
    ref = {r["case"]: r for r in table if r["supplier"] == REFERENCE}
    order = stats["order"]
    groups = stats["tie_group"]
    letters, peers_of, pairwise = stats["tie_letters"], stats["indistinguishable"], stats["pairwise_p_better"]
    names = {r["supplier"]: r["manufacturer"] for r in table}
    probs = stats.get("rank_probabilities", {})
    by_supplier: dict[str, dict] = {}
    for r in table:
        by_supplier.setdefault(r["supplier"], {})[r["case"]] = r
    out = {}
    for supplier in sorted(by_supplier):
        rows = by_supplier[supplier]
        name = next(iter(rows.values()))["manufacturer"]
        if supplier != REFERENCE and supplier not in order:
            reason = next((r["reason"] for r in rows.values() if r["reason"]), "not evaluated")
            out[supplier] = f"{name} is not ranked: {reason}."
            continue
        if supplier == REFERENCE:
            parts = ["The paper's Table 1 tires (not ranked)."]
        else:
            rank = order.index(supplier) + 1
            parts = [f"{name} ranks {rank} of {len(order)}"]
            p = probs.get(supplier, [None] * rank)[rank - 1]
            if _num(p):
                parts[0] += f" (P(rank {rank}) = {p:.2f})"
            where = f"tie group {groups[supplier]}, letters {letters[supplier]}"
            peers = peers_of[supplier]
            parts[0] += (f"; indistinguishable from {', '.join(names[o] for o in peers)} ({where})." if peers
                         else f"; told apart from every other supplier ({where}).")
            across = [o for o in peers if groups[o] != groups[supplier]]
            if across:
                parts.append(f"Of these, {', '.join(f'{names[o]} (group {groups[o]})' for o in across)} "
                             f"{'sits' if len(across) == 1 else 'sit'} in another tie group: the groups overlap, "
                             "the shared letters say where.")
            p_next = (stats.get("p_better_than_next") or {}).get(supplier)
            if _num(p_next) and tie_probability is not None:
                nxt = order[rank]
                parts.append(f"It scores lower than {names[nxt]} in {100 * p_next:.0f}% of the paired draws "
                             f"(two suppliers are told apart at {100 * tie_probability:.0f}%"
                             + ("; a verdict this close to the threshold can go either way)."
                                if abs(p_next - tie_probability) < MARGINAL_P else ")."))
                close = [(o, pairwise[supplier][o]) for o in order[rank + 1:]
                         if abs(pairwise[supplier][o] - tie_probability) < MARGINAL_P]
                if close:
                    parts.append("Close to the threshold as well, so either way with a few per cent of stiffness or "
                                 "another set of draws: lower than " + ", ".join(
                                     f"{names[o]} in {100 * q:.0f}% "
                                     f"({'told apart' if q >= tie_probability else 'not told apart'})"
                                     for o, q in close) + ".")
        for case, row in rows.items():
            if _num(row.get("a_w_seat_median_m_s2")):
                parts.append(f"{case_labels.get(case, case)}: "
                             f"{_robust_case_text(row, ref.get(case) if supplier != REFERENCE else None)}.")
        sources = {row[f"{p}_source"] for row in rows.values() for p in ("front", "rear")}
        if "reference" in sources and supplier != REFERENCE:
            first = next(iter(rows.values()))
            untested = [p for p in ("front", "rear") if first[f"{p}_source"] == "reference"]
            parts.append(f"Only one position was tested: the {', '.join(untested)} tire is the reference tire.")
        if supplier in duplicate_of:
            parts.append(f"Flagged as repeating {names.get(duplicate_of[supplier], duplicate_of[supplier])} "
                         "(same manufacturer, folder or exports): not an independent supplier.")
        out[supplier] = " ".join(parts)
    return out


def quality_items(manifests: dict, fits: dict, refused_folders: list[dict], rides: dict | None = None, *,
                  as_of_epoch: int | None = None, max_test_age_years: float | None = None) -> dict:
    """Every input item with its status (accepted, rejected, flagged) and reason, and the model notes.

    ``rejected`` and ``flagged`` concern a supplier's data: a file, a manifest, a fit, a test too old
    (``max_test_age_years`` before ``as_of_epoch``, the report's date). A ``note`` concerns the
    model, not the data: where the paper's linear tire model leaves its range (a tire force that
    goes tensile means the real wheel would lift off the floor; the ranking model lets it), or where a
    tire's operating point on the truck lies beyond the deflections its drops reached.
    ``flagged_count`` counts input flags only, ``note_count`` the notes.
    """
    from forkride.pipeline.dates import age_years, parse_iso_date, test_dates
    from forkride.pipeline.quality import MODEL_NOTE_CODES, supplier_items

    items = [{"supplier": r["supplier"], "item": r["item"], "kind": "supplier folder",
              "status": r.get("status", "rejected"), "reason": r["reason"]} for r in refused_folders]
    for supplier, man in sorted(manifests.items()):
        items.append({"supplier": supplier, "item": man["manifest_path"], "kind": "manifest",
                      "status": man["status"], "reason": man["reason"]})
    for (supplier, pos), fit in sorted(fits.items()):
        if supplier == REFERENCE:
            continue
        for drop in fit.get("drops", []):
            items.append({"supplier": supplier, "item": drop["path"], "kind": f"{pos} export",
                          "status": drop["status"], "reason": drop["reason"], "channel": drop.get("channel", "")})
        if fit["status"] == "rejected" and fit.get("drops"):
            items.append({"supplier": supplier, "item": f"{supplier} {pos} tire", "kind": "tire fit",
                          "status": "rejected", "reason": fit["reason"]})
        for flag in fit.get("flags", []):
            note = flag["code"] in MODEL_NOTE_CODES
            items.append({"supplier": supplier, "item": flag.get("item", f"{supplier} {pos} tire"),
                          "kind": "model validity" if note else "plausibility",
                          "status": "note" if note else "flagged", "code": flag["code"],
                          "reason": flag["message"]})
    if as_of_epoch is not None and max_test_age_years is not None:
        for supplier, man in sorted(manifests.items()):
            if man.get("status") != "accepted":
                continue
            own = [fit for (s, _pos), fit in sorted(fits.items()) if s == supplier]
            for d in test_dates(man, own):
                age = age_years(parse_iso_date(d["date"]), as_of_epoch)
                if age > max_test_age_years:
                    items.append({"supplier": supplier, "item": d["item"], "kind": "test date", "status": "flagged",
                                  "code": "old_test",
                                  "reason": f"tested {d['date']} ({d['source']}): {age:.1f} years before the "
                                            f"report's date, more than max_test_age_years = {max_test_age_years:g}"})
                elif age < 0:
                    items.append({"supplier": supplier, "item": d["item"], "kind": "test date", "status": "flagged",
                                  "code": "future_test_date",
                                  "reason": f"test date {d['date']} ({d['source']}) is after the report's date"})
    for (supplier, case), ride in sorted((rides or {}).items()):
        m = ride.get("metrics") or {}
        if m.get("wheel_lift_off"):
            low = min(m["min_tire_force_front_n"], m["min_tire_force_rear_n"])
            items.append({"supplier": supplier, "item": f"{supplier} ride, {case}", "kind": "model validity",
                          "status": "note", "code": "wheel_lift_off",
                          "reason": f"paper model: the linear tire force goes tensile (minimum {low / 1000:.1f} kN), "
                                    "the wheel would lift off; the ranking model lets it leave the floor"})
    cross, duplicate_of = supplier_items(manifests, fits)
    items += cross
    return {"items": items, "duplicate_of": duplicate_of,
            "rejected_count": sum(i["status"] == "rejected" for i in items),
            "flagged_count": sum(i["status"] == "flagged" for i in items),
            "note_count": sum(i["status"] == "note" for i in items)}
