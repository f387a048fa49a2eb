"""Pipeline stages as plain functions: one call per Snakemake job, no Snakemake import.

Each stage turns result records of the previous one into its own record. Bad supplier input
never raises out of a stage (unless ``strict``): it becomes a ``rejected`` entry with its reason,
and the other files and suppliers go on.
"""

from __future__ import annotations

import logging

from forkride.errors import InputError
from forkride.textsafe import console_safe

log = logging.getLogger("forkride")

TRACE_COLUMNS = ["t_s", "measured_m_s2", "simulated_m_s2"]


class StrictModeError(RuntimeError):
    """Raised instead of quarantining bad input when config ``strict: true``."""


def reader_meta(rec) -> dict:
    """What the reader noted about a record besides its data: datasets skipped, the writing program."""
    keys = ("skipped_datasets", "uff_program", "uff_date", "unit_from", "channel_number")
    return {k: rec.meta[k] for k in keys if k in rec.meta}


def reference_tire(reference_tires, position: str) -> dict:
    """The paper's Table 1 tire of ``position`` in the form the ride model takes.

    ``reference_tires``: the study's :class:`forkride.study.ReferenceTires` (or its config.yaml mapping).
    """
    from forkride.study import ReferenceTires

    return ReferenceTires.coerce(reference_tires).at(position).ride_tire("reference")


def fit_position(manifest: dict, position: str, *, reference_tires, protocol, max_file_bytes: int,
                 strict: bool = False, vehicle=None) -> tuple[dict, dict]:
    """Identify one supplier's tire at ``position`` from all its repeat drops.

    Parameters
    ----------
    manifest : dict
        The supplier's ``results/manifests/<supplier>.json`` record.
    position : {"front", "rear"}
    reference_tires, protocol : forkride.study.ReferenceTires, Protocol (or their config.yaml mappings)
        Sections of the study.
    max_file_bytes : int
        Size cap passed to the readers.
    strict : bool
        Raise :class:`StrictModeError` on the first rejected item, or signal flag
        (:data:`forkride.pipeline.quality.SIGNAL_FLAG_CODES`), instead of recording it.
    vehicle : forkride.study.Vehicle (or its config.yaml mapping), optional
        The truck whose static wheel loads give the tire's operating points; without it, the contact
        law is identified but not taken to the truck.

    Returns
    -------
    record : dict
        The ``results/fits/<supplier>/<position>.json`` record (see the README's output section).
    trace : dict
        ``bounce``: measured and re-simulated bounce of the first accepted drop (paper Figs 4-5);
        ``law``: its measured force against compression and rate per impact (the law figure).
    """
    from forkride import identify
    from forkride.identify.verdict import judge_file
    from forkride.pipeline.manifest import sha256_file
    from forkride.pipeline.quality import SIGNAL_FLAG_CODES, fit_flags
    from forkride.study import Protocol, ReferenceTires

    reference_tires, protocol = ReferenceTires.coerce(reference_tires), Protocol.coerce(protocol)
    reference = reference_tires.at(position)
    supplier = manifest["supplier"]
    base = {"supplier": supplier, "position": position, "drops": [], "combined": {},
            "recommended": {}, "flags": [], "validation": {}}
    from forkride.identify.law import LOOP_COLUMNS

    empty_trace = {"bounce": {c: [] for c in TRACE_COLUMNS}, "law": {c: [] for c in LOOP_COLUMNS}}

    if manifest["status"] != "accepted":
        if strict:
            raise StrictModeError(manifest["reason"])
        return {**base, "status": "rejected", "reason": f"manifest rejected: {manifest['reason']}",
                "tire": None}, empty_trace
    spec = manifest["positions"].get(position)
    if spec is None:
        return {**base, "status": "reference",
                "reason": f"{position} tire not tested by the supplier: reference tire of paper Table 1 used",
                "tire": reference.ride_tire("reference")}, empty_trace

    drops, accepted = [], []
    for f in spec["files"]:
        drop = {"path": f["path"] or f["name"], "sha256": "", "status": f["status"], "reason": f["reason"],
                "verdict": "rejected", "flags": []}
        if f["status"] == "accepted":
            try:
                drop["sha256"] = sha256_file(f["path"])
                # the record's verdict: the same function as forkride fit's
                rec, verdict = judge_file(f["path"], spec["mass_kg"], f.get("drop_height_m", spec["drop_height_m"]),
                                          protocol, fs_hz=spec["fs_hz"], units=spec["units"], channel=spec["channel"],
                                          max_bytes=max_file_bytes)
            except InputError as exc:  # reasons may quote file content: shown escaped everywhere
                drop.update(status="rejected", reason=console_safe(exc))
            except Exception as exc:  # noqa: BLE001 - one unreadable file must not cost the others
                if strict:
                    raise
                log.exception("analysis of %s failed", f["path"])
                drop.update(status="rejected", reason=console_safe(
                    f"{f['path']}: analysis: could not be analysed ({type(exc).__name__}: {exc})"))
            else:
                if verdict["status"] == "rejected":
                    drop.update(status="rejected", reason=verdict["reason"])
                else:
                    drop.update(fmt=rec.fmt, fs_hz=rec.fs, unit_in_file=rec.unit_in_file, channel=rec.channel,
                                channels=list(rec.channels), reader_meta=reader_meta(rec), result=verdict["result"],
                                verdict=verdict["status"], flags=verdict["flags"])
                    accepted.append((rec, drop))
        if drop["status"] == "rejected":
            log.warning("rejected %s: %s", drop["path"], drop["reason"])
            if strict:
                raise StrictModeError(drop["reason"])
        drops.append(drop)

    if not accepted:
        return {**base, "status": "rejected", "drops": drops, "tire": None,
                "reason": f"no accepted drop for the {position} tire"}, empty_trace

    combined = identify.combine_drops([d["result"] for _, d in accepted])
    rec_kc = combined["recommended"]
    tire = {"k_n_per_m": float(rec_kc["k"]), "c_n_s_per_m": float(rec_kc["c"]),
            "mass_kg": float(spec["mass_kg"]),
            # not stated in supplier.yaml: the reference tire's (config reference_tires, paper Table 1)
            "diameter_m": float(spec["diameter_m"] if spec.get("diameter_m") is not None
                                else reference.diameter_m),
            "model": f"{spec['model']} {spec['size']}", "source": "fitted"}
    law, points, loops = tire_law(accepted, spec, tire, vehicle, position)
    tire["law_form"] = law["form"]
    if law["form"] != "kelvin_voigt":
        tire["law"] = dict(law["parameters"])
    if law["form"] != "kelvin_voigt" and points:
        tire["operating_points"] = {case: {"k_n_per_m": op["tangent_stiffness_n_per_m"],
                                           "c_n_s_per_m": op["tangent_damping_n_s_per_m"]}
                                    for case, op in points.items()}
    flags = fit_flags(tire=tire, spec=spec, combined=combined, drops=[d for _, d in accepted],
                      protocol=protocol, reference_mass_kg=reference.mass_kg, law=law, operating_points=points)
    for flag in flags:
        if flag["code"] in SIGNAL_FLAG_CODES:
            log.warning("flagged %s %s tire: %s", supplier, position, flag["message"])
            if strict:
                raise StrictModeError(flag["message"])
    first_rec, first_drop = accepted[0]
    val = identify.validation_trace(first_rec, spec["mass_kg"], first_drop["result"]["drop_height_m"], tire["k_n_per_m"],
                                    tire["c_n_s_per_m"], analysis=first_drop["result"])
    trace = {"bounce": {"t_s": val["t"], "measured_m_s2": val["measured"], "simulated_m_s2": val["simulated"]},
             "law": loops}
    return {**base, "status": "fitted", "reason": "", "drops": drops, "tire": tire, "combined": combined,
            "recommended": rec_kc, "flags": flags, "law": law, "operating_points": points,
            "validation": {"path": first_drop["path"], "nrmse": val["nrmse"]}}, trace


def tire_law(accepted: list, spec: dict, tire: dict, vehicle, position: str) -> tuple[dict, dict]:
    """The contact law of one tire from its accepted drops and its operating points on the truck.

    ``accepted``: ``(record, drop)`` pairs of :func:`fit_position`. Returns the ``law`` record
    (:func:`forkride.identify.law.identify_law`), the ``operating_points`` per load case (empty
    without a vehicle) and the first drop's measured force-deflection loops
    (:func:`forkride.identify.law.measured_loops`).
    """
    from forkride.identify.fit import law_inputs
    from forkride.identify.law import identify_law, measured_loops, operating_points
    from forkride.ride.halfcar import static_tire_load_n
    from forkride.study import Vehicle

    inputs = [law_inputs(rec, d["result"]) for rec, d in accepted]
    law = identify_law(inputs, spec["mass_kg"], tire["k_n_per_m"], tire["c_n_s_per_m"])
    loops = measured_loops(inputs[0], spec["mass_kg"])
    if vehicle is None:
        return law, {}, loops
    vehicle = Vehicle.coerce(vehicle)
    loads = {cid: static_tire_load_n(case.body_mass_kg, case.cog_behind_front_axle_m, vehicle.wheelbase_m,
                                     position, spec["mass_kg"])
             for cid, case in vehicle.load_cases.items()}
    return law, operating_points(law, loads), loops


def ride_case(fits: dict, case: str, *, vehicle, road, analysis, supplier: str) -> dict:
    """Simulate one supplier's tires on the truck for load case ``case``.

    Parameters
    ----------
    fits : dict
        ``{"front": fit record, "rear": fit record}`` from :func:`fit_position` (for the reference
        pseudo-supplier, records with status ``reference``).
    vehicle, road, analysis : forkride.study.Vehicle, Road, Analysis (or their config.yaml mappings)
        Sections of the study.

    Returns
    -------
    dict
        ``{"record": ride JSON record, "timeseries", "spectrum", "third_octave", "psd": DataFrame or None}``.
    """
    from forkride.evaluate import ride as evaluate_ride
    from forkride.ride import paper

    record = {"supplier": supplier, "case": case, "front": fits["front"]["tire"], "rear": fits["rear"]["tire"]}
    missing = [pos for pos in ("front", "rear") if fits[pos]["tire"] is None]
    if missing:
        reasons = "; ".join(fits[pos]["reason"] for pos in missing)
        return {"record": {**record, "status": "skipped", "reason": f"not evaluated: {reasons}", "metrics": {}},
                "timeseries": None, "spectrum": None, "third_octave": None, "psd": None}
    resp = paper.simulate(vehicle, case, fits["front"]["tire"], fits["rear"]["tire"], road, analysis)
    out = evaluate_ride.evaluate(resp, case, frames=False)
    return {"record": {**record, "status": "evaluated", "reason": "", "metrics": out["metrics"]},
            "timeseries": out["timeseries"], "spectrum": out["spectrum"], "third_octave": out["third_octave"],
            "psd": out["psd"]}


def configure_logging(path: str) -> None:
    """Send the ``forkride`` logger (and warnings) of one job to its Snakemake log file."""
    logging.basicConfig(filename=path, filemode="w", level=logging.INFO,
                        format="%(levelname)s %(name)s: %(message)s", force=True)
    logging.captureWarnings(True)


def robust_supplier(fits: dict, supplier: str, *, vehicle, ranking, rigid: bool = False,
                    truck: dict | None = None) -> dict:
    """The ranking model's Monte Carlo for one supplier's tires (``results/robust/<supplier>.json``).

    Parameters
    ----------
    fits : dict
        ``{"front": fit record, "rear": fit record}``.
    vehicle, ranking : forkride.study.Vehicle, Ranking (or their config.yaml mappings)
        Sections of the study.
    rigid : bool
        The study's ``analysis.rigid_mount``.
    truck : dict, optional
        The truck's calibration record (``results/truck/calibration.json``), where the study has one.
    """
    from forkride.compare import robust
    from forkride.compare.uncertainty import tire_uncertainty
    from forkride.study import Ranking, Vehicle

    vehicle, ranking = Vehicle.coerce(vehicle), Ranking.coerce(ranking)

    missing = [pos for pos in ("front", "rear") if fits[pos]["tire"] is None]
    if missing:
        reasons = "; ".join(fits[pos]["reason"] for pos in missing)
        return {"supplier": supplier, "status": "skipped", "reason": f"not evaluated: {reasons}"}
    sigmas = {pos: tire_uncertainty(fits[pos], ranking.uncertainty) for pos in ("front", "rear")}
    out = robust.evaluate_supplier(supplier, fits["front"]["tire"], fits["rear"]["tire"], sigmas,
                                   vehicle=vehicle, ranking=ranking, rigid=rigid, truck=truck)
    return {**out, "status": "evaluated", "reason": "", "uncertainty": sigmas,
            "front": fits["front"]["tire"], "rear": fits["rear"]["tire"]}


def rank_fit_folder(fits_dir, *, vehicle, ranking, k_scale: float = 1.0, rigid: bool = False) -> dict:
    """The ranking of every supplier whose fits are in ``fits_dir`` (``results/fits``), the reference
    excluded, with every identified tire's stiffness scaled by ``k_scale`` at every operating point
    (:func:`forkride.compare.robust.scaled_tire`; stability checks).

    Returns :func:`forkride.compare.ranking.rank_statistics` of their Monte Carlo scores.
    """
    import json
    from pathlib import Path

    from forkride.compare.ranking import rank_statistics
    from forkride.compare.robust import scaled_tire
    from forkride.contracts import POSITIONS, REFERENCE
    from forkride.study import Ranking, Vehicle

    vehicle, ranking = Vehicle.coerce(vehicle), Ranking.coerce(ranking)

    scores = {}
    for folder in sorted(p for p in Path(fits_dir).iterdir() if p.is_dir() and p.name != REFERENCE):
        fits = {pos: json.loads((folder / f"{pos}.json").read_text(encoding="utf-8")) for pos in POSITIONS}
        for f in fits.values():
            if f.get("tire"):
                f["tire"] = scaled_tire(f["tire"], k_scale)
        rec = robust_supplier(fits, folder.name, vehicle=vehicle, ranking=ranking, rigid=rigid)
        if rec["status"] == "evaluated":
            scores[folder.name] = rec["score"]["draws_m_s2"]
    return rank_statistics(scores, Ranking.coerce(ranking).tie_probability)


def calibrate_truck(folder, fit_paths, *, vehicle, ranking, max_file_bytes: int, tires_problem: str = "") -> dict:
    """The truck's calibration (``results/truck/calibration.json``) from its folder and the fit records of
    the tires it rode on; a folder that cannot be read gives a refused calibration with its reason, so
    that the suppliers' ranking goes on with the configured truck."""
    import json
    from pathlib import Path

    from forkride.errors import InputError
    from forkride.study import Ranking, Vehicle
    from forkride.truck import calibrate, folder as truck_folder

    vehicle, ranking = Vehicle.coerce(vehicle), Ranking.coerce(ranking)
    log = logging.getLogger("forkride")
    try:
        data = truck_folder.read_truck_folder(folder, load_cases=vehicle.case_ids, max_file_bytes=max_file_bytes)
    except InputError as exc:
        log.warning("%s", exc)
        return {"truck": None, "tires": None, "status": "refused", "reason": str(exc), "parameters": {},
                "correlation": [], "rides": [], "problems": [str(exc)], "flags": [],
                "evaluation_point": "seat_pad" if getattr(vehicle, "seat", None) else "seat_base", "series": {}}
    fits = {Path(p).stem: json.loads(Path(p).read_text(encoding="utf-8")) for p in fit_paths}
    problem = tires_problem
    if not problem:
        refused = [f"{pos}: {fits[pos].get('reason')}" for pos in ("front", "rear")
                   if pos in fits and not fits[pos].get("tire")]
        if refused:
            problem = f"tires: supplier '{data.tires}' has no identified tire ({'; '.join(refused)})"
    out = calibrate.calibrate(data, fits, vehicle=vehicle, ranking=ranking, tires_problem=problem)
    for line in out.get("problems", []) + out.get("flags", []):
        log.warning("%s", line)
    log.info("truck %s: %s %s", data.truck, out["status"], out.get("reason", ""))
    return out
