"""The ranking on the configured truck against the ranking on the calibrated truck (or at the seat pad).

Both sides ride each supplier's identified tires (the Monte Carlo's nominal runs), scored as the ranking
scores a draw: the median seat a_w over the speeds and load cases. One side is the configured truck at
the body's seat point (the paper's evaluation), the other the truck the ranking uses (calibrated, at the
seat pad where a seat is known). A pair of suppliers whose order differs between the two is a pair the
truck (or the seat) changes.
"""

from __future__ import annotations

import numpy as np


def nominal_score(record: dict) -> float:
    """The identified tires' score of a robust record: median of the nominal seat a_w over speeds and cases."""
    vals = [v for c in record["cases"].values() for v in c["nominal"]["a_w_seat_m_s2"]]
    return float(np.median(vals))


def truck_side_by_side(robust: dict) -> dict | None:
    """``{"configured": {supplier: score}, "used": {supplier: score}, "configured_order", "used_order",
    "changed_pairs": [[a, b], ...]}`` (a before b on the used truck, after it on the configured one), or
    None where the ranking rides the configured truck at the body's seat point (nothing to compare)."""
    rows = {s: r for s, r in robust.items() if r.get("configured_truck")}
    if not rows:
        return None
    conf = {s: float(r["configured_truck"]["score_m_s2"]) for s, r in rows.items()}
    used = {s: nominal_score(r) for s, r in rows.items()}
    conf_order = sorted(conf, key=lambda s: (conf[s], s))
    used_order = sorted(used, key=lambda s: (used[s], s))
    changed = [[a, b] for i, a in enumerate(used_order) for b in used_order[i + 1:]
               if conf_order.index(a) > conf_order.index(b)]
    return {"configured": conf, "used": used, "configured_order": conf_order, "used_order": used_order,
            "changed_pairs": changed}
