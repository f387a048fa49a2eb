"""A day of whole-body vibration: the tasks of a shift, each one axis or three, and its EU exposure.

:func:`evaluate_axes` evaluates one task (ISO 2631-1 clause 7.2.3 seated health: x and y weighted
Wd with k = 1.4, z weighted Wk with k = 1.0; the vector sum of clause 6.5); :func:`daily` combines
the tasks of a day into the daily A(8) and the EU 2002/44/EC exposure points.
"""

from __future__ import annotations

import math
import re

from forkride.evaluate import iso2631
from forkride.evaluate.iso2631 import EU_ACTION_A8_M_S2, EU_LIMIT_A8_M_S2


_AXIS_NAME = re.compile(r"(?:^|[^a-z])(?:a|acc|accel|acceleration)?[ _-]?([xyz])(?:$|[^a-z])", re.I)


def xyz_channels(names) -> list[str] | None:
    """The channels named for x, y and z, in that order, if a file holds exactly those three."""
    found = {}
    for nm in names:
        m = _AXIS_NAME.search(re.sub(r"[\[(][^\])]*[\])]", "", nm).strip())
        if m:
            found.setdefault(m.group(1).lower(), []).append(nm)
    if len(names) == 3 and all(len(found.get(a, [])) == 1 for a in "xyz"):
        return [found[a][0] for a in "xyz"]
    return None


def evaluate_axes(axes, records, exposure_hours, weighting="Wk") -> dict:
    """ISO 2631-1 health evaluation of one task: per axis a_w, VDV and A(8), the vector sum.

    Seated health (ISO 2631-1 clause 7.2.3): x and y weighted Wd with k = 1.4, z weighted Wk with
    k = 1.0; A(8) is that of the dominant axis (largest k a_w). ``a_v`` (clause 6.5) is given with the
    health factors and with k = 1 (comfort, Annex C).
    """
    per = {}
    for axis, rec in zip(axes, records):
        w = weighting if axis not in ("x", "y", "z") else ("Wk" if axis == "z" else "Wd")
        r = iso2631.evaluate_record(rec, weighting=w, exposure_hours=exposure_hours)
        r["k_a_w_m_s2"] = r["health_k"] * r["a_w_m_s2"]
        r["k_vdv_m_s175"] = r["health_k"] * r["vdv_m_s175"]
        per[axis] = r
    dominant = max(per, key=lambda a: per[a]["k_a_w_m_s2"])
    out = {"axes": per, "dominant_axis": dominant, "exposure_hours": float(exposure_hours),
           "a8_m_s2": per[dominant]["a8_m_s2"]}
    if len(per) == 3:
        out["a_v_health_m_s2"] = math.sqrt(sum(r["k_a_w_m_s2"] ** 2 for r in per.values()))
        out["a_v_comfort_m_s2"] = math.sqrt(sum(r["a_w_m_s2"] ** 2 for r in per.values()))
        out["comfort_reactions"] = iso2631.comfort_reaction(out["a_v_comfort_m_s2"])
    return out


def exposure_points(a8_m_s2: float) -> float:
    """EU exposure points of a (partial) daily exposure: 100 (A(8) / action value)^2, so the action
    value 0.5 m/s^2 is 100 points and the limit value 1.15 m/s^2 is 529 points; partial exposures'
    points add up."""
    return 100.0 * (a8_m_s2 / EU_ACTION_A8_M_S2) ** 2


def daily(tasks: list[dict]) -> dict:
    """A day of tasks: per axis A(8) = sqrt(sum of partial A(8)^2), the daily A(8) of the dominant
    axis, and the EU exposure points against the action (100) and limit (529) points."""
    axes = sorted({a for t in tasks for a in t["axes"]})
    per_axis = {a: math.sqrt(sum(t["axes"][a]["a8_m_s2"] ** 2 for t in tasks if a in t["axes"])) for a in axes}
    dominant = max(per_axis, key=per_axis.get)
    a8 = per_axis[dominant]
    return {"a8_per_axis_m_s2": per_axis, "dominant_axis": dominant, "a8_m_s2": a8,
            "points": exposure_points(a8), "points_per_axis": {a: exposure_points(v) for a, v in per_axis.items()},
            "action_points": exposure_points(EU_ACTION_A8_M_S2), "limit_points": exposure_points(EU_LIMIT_A8_M_S2),
            "hours": sum(t["exposure_hours"] for t in tasks),
            "above_action_value": a8 > EU_ACTION_A8_M_S2, "above_limit_value": a8 > EU_LIMIT_A8_M_S2}
