"""One comparison table across suppliers and load cases, the ranking, verdicts and data quality."""

from __future__ import annotations

import math

import pandas as pd

REFERENCE = "_reference"

COLUMNS = [
    "supplier", "manufacturer", "status", "reason", "case", "front_model", "rear_model",
    "front_source", "rear_source", "k_front_n_per_m", "c_front_n_s_per_m", "k_rear_n_per_m",
    "c_rear_n_s_per_m", "a_w_seat_m_s2", "a_w_com_m_s2", "vdv_seat_m_s1_75", "mtvv_seat_m_s2",
    "crest_factor", "peak_com_m_s2", "peak_com_hz", "comfort_reaction", "hours_to_action",
    "hours_to_limit", "rank",
]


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


def comparison_rows(manifests: dict, fits: dict, rides: dict, reference_name: str) -> pd.DataFrame:
    """The comparison table: one row per supplier (and the reference) and load case.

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
    """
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
            elif supplier in manifests and pos in manifests[supplier].get("positions", {}):
                spec = manifests[supplier]["positions"][pos]
                row[f"{pos}_model"] = f"{spec['model']} {spec['size']}"
        if ride["status"] == "evaluated":
            row.update(_metric_columns(ride["metrics"]))
        rows.append(row)
    table = pd.DataFrame(rows, columns=COLUMNS)
    ok = table["status"] == "evaluated"
    table["rank"] = pd.NA
    for case, grp in table[ok].groupby("case"):
        order = grp.sort_values(["a_w_seat_m_s2", "supplier"]).index
        table.loc[order, "rank"] = range(1, len(order) + 1)
    table["rank"] = table["rank"].astype("Int64")
    return table.sort_values(["case", "supplier"]).reset_index(drop=True)


def ranking(table: pd.DataFrame) -> list[str]:
    """Suppliers best first by the mean seat a_w over the load cases.

    Only suppliers evaluated in every load case are ranked; ties break by supplier id.
    """
    ok = table[table["status"] == "evaluated"]
    n_cases = table["case"].nunique()
    counts = ok.groupby("supplier")["case"].nunique()
    complete = counts[counts == n_cases].index
    mean = ok[ok["supplier"].isin(complete)].groupby("supplier")["a_w_seat_m_s2"].mean()
    return sorted(mean.index, key=lambda s: (round(float(mean[s]), 12), s))


def verdicts(table: pd.DataFrame, order: list[str], case_labels: dict, action_value: float = 0.5) -> dict:
    """One paragraph per supplier: rank, a_w per case against the reference and the EU action value."""
    ref = table[table["supplier"] == REFERENCE].set_index("case")
    out = {}
    n = len(order)
    for supplier, grp in table.groupby("supplier"):
        grp = grp.set_index("case")
        name = grp["manufacturer"].iloc[0]
        if supplier not in order:
            reason = next((r for r in grp["reason"] if r), "not evaluated")
            out[supplier] = f"{name} is not ranked: {reason}."
            continue
        parts = [f"{name} ranks {order.index(supplier) + 1} of {n}."]
        for case, row in grp.iterrows():
            aw = row["a_w_seat_m_s2"]
            text = f"{case_labels.get(case, case)}: seat a_w {aw:.2f} m/s²"
            if supplier != REFERENCE and case in ref.index and ref.loc[case, "status"] == "evaluated":
                rel = aw / ref.loc[case, "a_w_seat_m_s2"] - 1
                text += f" ({rel:+.0%} against the reference tires)"
            text += f", {row['comfort_reaction']}"
            hours = row["hours_to_action"]
            if hours is not None and not (isinstance(hours, float) and math.isnan(hours)):
                text += (f", EU action value ({action_value} m/s²) reached after {hours:.1f} h of driving"
                         if hours < 24 else ", EU action value not reached in a working day")
            parts.append(text + ".")
        sources = {row[f"{p}_source"] for _, row in grp.iterrows() for p in ("front", "rear")}
        if "reference" in sources and supplier != REFERENCE:
            untested = [p for p in ("front", "rear") if grp[f"{p}_source"].iloc[0] == "reference"]
            parts.append(f"Only one position was tested: the {', '.join(untested)} tire is the reference tire.")
        out[supplier] = " ".join(parts)
    return out


def quality_items(manifests: dict, fits: dict, refused_folders: list[dict], rides: dict | None = None) -> dict:
    """Every input item with its status (accepted, rejected, flagged) and reason.

    Ride results are flagged where the linear tire model leaves its range: a tire force that goes
    tensile means the real wheel would lift off the floor.
    """
    from forkride.pipeline.quality import supplier_items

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
                          "status": drop["status"], "reason": drop["reason"]})
        if fit["status"] == "rejected" and fit.get("drops"):
            items.append({"supplier": supplier, "item": f"{supplier} {pos} tire", "kind": "tire fit",
                          "status": "rejected", "reason": fit["reason"]})
        for flag in fit.get("flags", []):
            items.append({"supplier": supplier, "item": flag.get("item", f"{supplier} {pos} tire"),
                          "kind": "plausibility", "status": "flagged", "code": flag["code"],
                          "reason": flag["message"]})
    for (supplier, case), ride in sorted((rides or {}).items()):
        m = ride.get("metrics") or {}
        if m.get("wheel_lift_off"):
            low = min(m["min_tire_force_front_n"], m["min_tire_force_rear_n"])
            items.append({"supplier": supplier, "item": f"{supplier} ride, {case}", "kind": "model validity",
                          "status": "flagged",
                          "reason": f"tire force goes tensile (minimum {low / 1000:.1f} kN): the wheel would "
                                    "lift off, beyond the linear tire model"})
    cross, duplicate_of = supplier_items(manifests, fits)
    items += cross
    return {"items": items, "duplicate_of": duplicate_of,
            "rejected_count": sum(i["status"] == "rejected" for i in items),
            "flagged_count": sum(i["status"] == "flagged" for i in items)}
