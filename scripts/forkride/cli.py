"""Command line for test engineers: forkride fit, forkride check (a supplier or truck folder) and forkride evaluate.

Same readers and the same code as the pipeline. Exit status: 0 pass, 3 flagged (fit) or warnings
only (check), 2 refused input; bad input prints one line per problem (file: field: reason) on
stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import sys
from pathlib import Path

from forkride import __version__
from forkride.errors import InputError

EXIT_PASS, EXIT_REFUSED, EXIT_FLAGGED = 0, 2, 3
UNITS = ["m/s^2", "g", "mm/s^2"]
#: Where the project's own files are found when the command is run outside the project folder.
_PROJECT = Path(__file__).resolve().parents[2]
#: Below this sample rate a 10-25 ms contact has too few samples for the waveform fit; the lowest
#: rate seen in supplier exports is 12.8 kHz (domain notes, section 2).
CHECK_MIN_FS_HZ = 10_000.0
#: ``forkride evaluate`` picks this column of the project's own ``*_timeseries.csv`` by default.
SEAT_COLUMN = "seat_acc_m_s2"
#: The project's k/c keys and the unit-carrying names the command line's JSON uses for them.
_KC_UNITS = {"k": "n_per_m", "c": "n_s_per_m"}


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="forkride", description=__doc__.splitlines()[0])
    p.add_argument("--version", action="version", version=f"forkride {__version__}",
                   help="print the version and exit")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def reading(q):
        q.add_argument("--fs", type=float, default=None, metavar="HZ",
                       help="sample rate, Hz, for files with neither a time column nor a rate in the header; "
                            "refused if the file states a different one")
        q.add_argument("--units", default=None, choices=UNITS,
                       help="acceleration unit if the header does not say; refused if it says another")
        q.add_argument("--channel", default=None, metavar="C",
                       help="channel to read from a file holding several: its name as written in the file "
                            "or its 1-based number")

    fit = sub.add_parser("fit", help="identify tire stiffness k and damping c from drop-test exports",
                         description="Identify tire stiffness k and damping c from one or more repeat drops "
                                     "of one tire, check them against the protocol and print a verdict.")
    fit.add_argument("files", nargs="+", metavar="FILE", help="drop-test export(s) of repeat drops of one tire")
    fit.add_argument("--mass", type=float, required=True, metavar="KG", help="dropped mass incl. wheel, kg")
    fit.add_argument("--drop-height", type=float, required=True, metavar="M",
                     help="drop height, lowest point of tire to ground, m")
    reading(fit)
    fit.add_argument("--position", choices=["front", "rear"], default=None,
                     help="axle position, for the mass check against the reference wheel (default: the "
                          "position whose reference wheel mass is nearest --mass)")
    fit.add_argument("--config", default=None, metavar="FILE",
                     help="study configuration with the protocol checks (default: config.yaml here, else "
                          "the project's)")
    fit.add_argument("--plot", default=None, metavar="FILE",
                     help="write the measured versus simulated bounce of the first drop (.svg or .png)")
    fit.add_argument("--json", action="store_true", help="print the result as JSON (SI units)")

    chk = sub.add_parser("check", help="validate a supplier or truck folder and read every export without fitting",
                         description="Validate raw_data/<supplier>/supplier.yaml, or a truck folder's truck.yaml "
                                     "(docs/truck.md), against its schema and read every export it names; print "
                                     "one row per file.")
    chk.add_argument("folder", metavar="FOLDER", help="the supplier folder, e.g. raw_data/acme, or a truck folder "
                                                      "(one holding truck.yaml), e.g. truck")
    chk.add_argument("--schema", default=None, metavar="FILE",
                     help="supplier schema (default: the project's workflow/schemas/supplier.schema.yaml; for a "
                          "truck folder truck.schema.yaml)")
    chk.add_argument("--config", default=None, metavar="FILE",
                     help="study configuration for the protocol warnings, or a truck folder's load cases and "
                          "raw_data suppliers (default: config.yaml here, else the project's)")
    chk.add_argument("--max-file-mb", type=float, default=64.0, metavar="MB",
                     help="largest export accepted, MiB (default 64)")
    chk.add_argument("--json", action="store_true", help="print the table as JSON")

    ride = sub.add_parser("ride", help="one measured ride of a truck folder: its true speed, its seat a_w and its seat",
                          description="Read one ride of a truck folder (docs/truck.md) and show what it gives by "
                                      "itself: the true speed and the first touch from the bar hits, the seat-base and "
                                      "seat-pad a_w over the track, and the seat fitted to its transmissibility.")
    ride.add_argument("folder", metavar="FOLDER", help="the truck folder (holding truck.yaml), e.g. truck")
    ride.add_argument("file", metavar="FILE", help="the ride's file as truck.yaml names it")
    ride.add_argument("--config", default=None, metavar="FILE",
                      help="study configuration: load cases and the track (default: config.yaml here, else the project's)")
    ride.add_argument("--json", action="store_true", help="print the result as JSON (SI units)")

    ev = sub.add_parser("evaluate", help="ISO 2631-1 metrics of a measured acceleration record, tri-axial included",
                        description="ISO 2631-1 metrics of measured seat acceleration: one axis, or x, y and z "
                                    "(three files, three channels of one file, or a file whose channels are "
                                    "named for x, y and z), and the EU 2002/44/EC daily exposure of a day of "
                                    "tasks.")
    ev.add_argument("files", nargs="*", metavar="FILE",
                    help="one export (one axis, or three channels x, y, z) or three exports in the order x, y, z")
    reading(ev)
    ev.add_argument("--axes", default=None, metavar="X,Y,Z",
                    help="the channels of one file holding the x, y and z axes (names or 1-based numbers)")
    ev.add_argument("--weighting", default="Wk", choices=["Wk", "Wd"],
                    help="frequency weighting of a single-axis record: Wk vertical (default), Wd horizontal")
    ev.add_argument("--exposure-hours", type=float, default=8.0, metavar="H",
                    help="daily exposure time of the FILE(s), hours (default 8)")
    ev.add_argument("--task", action="append", default=[], metavar="FILE:HOURS",
                    help="a further task of the day: export and its daily hours; repeat for each task "
                         "(three files of one task: X.csv+Y.csv+Z.csv:HOURS)")
    ev.add_argument("--json", action="store_true", help="print the result as JSON (SI units)")
    return p


# -- helpers ------------------------------------------------------------------------------------

def _err(exc) -> None:
    print(f"forkride: error: {exc}", file=sys.stderr)


def _find(given, *names) -> Path:
    if given is not None:
        return Path(given)
    for base in (Path.cwd(), _PROJECT):
        cand = base.joinpath(*names)
        if cand.is_file():
            return cand
    raise InputError("/".join(names), "file", "not found here nor in the project; give it (--config/--schema)")


def _load_config(path):
    """The study's ``protocol`` and ``reference_tires`` (typed) from the configuration file ``path``."""
    import yaml

    from forkride.study import Protocol, ReferenceTires

    src = str(path)
    try:
        data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    except OSError as exc:
        raise InputError(src, "file", f"cannot be read ({exc.strerror})") from None
    except (UnicodeDecodeError, yaml.YAMLError) as exc:
        raise InputError(src, "YAML", f"not a readable configuration ({type(exc).__name__})") from None
    if not isinstance(data, dict) or "protocol" not in data or "reference_tires" not in data:
        raise InputError(src, "protocol", "the configuration has no protocol and reference_tires sections")
    try:
        return Protocol.coerce(data["protocol"]), ReferenceTires.coerce(data["reference_tires"])
    except ValueError as exc:
        raise InputError(src, "protocol", str(exc)) from None


def with_units(obj):
    """A copy of ``obj`` with the stiffness and damping keys named with their units (``k`` ->
    ``k_n_per_m``, ``c_ci95`` -> ``c_ci95_n_s_per_m``), as the project's other records name them."""
    if isinstance(obj, dict):
        out = {}
        for key, val in obj.items():
            m = re.fullmatch(r"(k|c)((?:_(?:ci95|mean|std|median|start))*)", str(key))
            out[f"{m.group(1)}{m.group(2)}_{_KC_UNITS[m.group(1)]}" if m else key] = with_units(val)
        return out
    if isinstance(obj, list):
        return [with_units(v) for v in obj]
    return obj


def _dumps(obj) -> str:
    from forkride.pipeline.jsonio import SCHEMA_VERSION, dumps

    return dumps({"schema_version": SCHEMA_VERSION, **obj})


# -- fit ----------------------------------------------------------------------------------------

def _save_plot(trace, path: Path, title: str, nrmse) -> None:
    from forkride.report import supplier_figures

    if path.suffix.lower() not in (".svg", ".png"):
        raise InputError(str(path), "--plot", f"unsupported figure type {path.suffix or '(none)'!r}; use .svg or .png")
    supplier_figures.bounce_overlay(trace, path, title=title, nrmse=nrmse)


def run_fit(args) -> tuple[int, str]:
    import pandas as pd

    from forkride import identify
    from forkride.identify.verdict import judge_file
    from forkride.pipeline.quality import fit_flags, tire_status
    from forkride.pipeline.stages import tire_law

    protocol, refs = _load_config(_find(args.config, "config.yaml"))
    position = args.position or min(("front", "rear"), key=lambda p: abs(refs.at(p).mass_kg - args.mass))
    records, drops, errors = [], [], []
    for f in args.files:
        # the record's verdict: the same function as the pipeline's fit stage
        rec, verdict = judge_file(f, args.mass, args.drop_height, protocol, fs_hz=args.fs, units=args.units,
                                  channel=args.channel)
        if verdict["status"] == "rejected":
            errors.append(verdict["reason"])
            continue
        records.append(rec)
        drops.append({"path": str(f), "fmt": rec.fmt, "channel": rec.channel, "fs_hz": rec.fs,
                      "unit_in_file": rec.unit_in_file, "verdict": verdict["status"], "flags": verdict["flags"],
                      "result": verdict["result"]})
    if errors:
        for reason in errors:
            _err(reason)
        return EXIT_REFUSED, ""
    combined = identify.combine_drops([d["result"] for d in drops])
    rec_kc = combined["recommended"]
    tire = {"k_n_per_m": float(rec_kc["k"]), "c_n_s_per_m": float(rec_kc["c"]), "mass_kg": args.mass}
    spec = {"mass_kg": args.mass, "drop_height_m": args.drop_height}
    # the tire's checks as the fit stage makes them: its contact law too (no truck: no operating points)
    law, points, _ = tire_law(list(zip(records, drops)), spec, tire, None, position)
    flags = fit_flags(tire=tire, spec=spec, combined=combined, drops=drops, protocol=protocol,
                      reference_mass_kg=refs.at(position).mass_kg, law=law, operating_points=points)
    val = identify.validation_trace(records[0], args.mass, args.drop_height, tire["k_n_per_m"], tire["c_n_s_per_m"],
                                    analysis=drops[0]["result"])
    if args.plot:
        trace = pd.DataFrame({"t_s": val["t"], "measured_m_s2": val["measured"], "simulated_m_s2": val["simulated"]})
        _save_plot(trace, Path(args.plot), f"{Path(args.files[0]).name}: drop test", val["nrmse"])
    flagged = tire_status(flags) == "flagged"
    verdict = "FLAGGED" if flagged else "PASS"
    out = {"schema": "forkride.cli.fit", "verdict": verdict, "flags": flags, "position": position,
           "drops": [{k: v for k, v in d.items()} for d in drops],
           "combined": combined, "recommended": rec_kc, "tire": tire, "law_form": law["form"],
           "validation": {"path": drops[0]["path"], "nrmse": val["nrmse"]}}
    if args.json:
        text = _dumps(with_units(out))
    else:
        from forkride.pipeline.quality import MODEL_NOTE_CODES

        parts = []
        for d in drops:
            parts.append(identify.format_text(d["result"]).rstrip("\n"))
            parts.append(f"channel   {d['channel'] or '(unnamed)'} ({d['fmt']}, unit in file {d['unit_in_file']})")
        if len(drops) > 1:
            parts.append(f"combined  {len(drops)} drops: k = {tire['k_n_per_m'] / 1e6:.4f} MN/m, "
                         f"c = {tire['c_n_s_per_m'] / 1e3:.4f} kN s/m ({rec_kc.get('method', '')})")
        parts.append(f"checks    protocol of the configuration, {position} reference wheel "
                     f"{refs.at(position).mass_kg:g} kg; contact law {law['form']}")
        parts.append(f"verdict   {verdict}")
        parts += [f"{'note' if fl['code'] in MODEL_NOTE_CODES else 'flag':<9} {fl['code']}: {fl['message']}"
                  for fl in flags]
        text = "\n".join(parts) + "\n"
    return (EXIT_FLAGGED if flagged else EXIT_PASS), text


# -- check --------------------------------------------------------------------------------------

def run_check(args) -> tuple[int, str]:
    from forkride.exports import readers
    from forkride.pipeline.manifest import load_manifest

    folder = Path(args.folder)
    if not folder.is_dir():
        raise InputError(str(folder), "folder", "not a supplier folder (not a directory)")
    if os.path.lexists(folder / "truck.yaml"):
        return _check_truck(args, folder)
    schema = _find(args.schema, "workflow", "schemas", "supplier.schema.yaml")
    max_bytes = int(args.max_file_mb * 2**20)
    manifest = load_manifest(folder, schema, max_file_bytes=max_bytes)
    protocol = None
    try:
        protocol = _load_config(_find(args.config, "config.yaml"))[0]
    except InputError:
        if args.config is not None:
            raise
    rows = []
    for pos, spec in sorted(manifest.positions.items()):
        pos_warn = []
        if protocol and abs(spec.drop_height_m - protocol.drop_height_m) > protocol.drop_height_tolerance_m:
            pos_warn.append(f"drop height {spec.drop_height_m:g} m departs from the protocol "
                            f"{protocol.drop_height_m:g} m")
        for f in spec.files:
            row = {"position": pos, "file": f.name, "format": "", "channel": "", "fs_hz": None, "duration_s": None,
                   "unit": "", "verdict": "", "reason": ""}
            if f.status != "accepted":
                row.update(verdict="refused", reason=f"{f.path or f.name}: file: {f.reason}")
                rows.append(row)
                continue
            try:
                rec = readers.read(f.path, fs_hz=spec.fs_hz, units=spec.units, channel=spec.channel,
                                   max_bytes=max_bytes)
            except InputError as exc:
                row.update(verdict="refused", reason=str(exc))
                rows.append(row)
                continue
            warn = list(pos_warn)
            if rec.fs < CHECK_MIN_FS_HZ:
                warn.append(f"sample rate {rec.fs:g} Hz below {CHECK_MIN_FS_HZ:g} Hz: few samples per contact")
            row.update(format=rec.fmt, channel=rec.channel, fs_hz=rec.fs, duration_s=rec.duration,
                       unit=rec.unit_in_file, verdict="warning" if warn else "ok", reason="; ".join(warn))
            rows.append(row)
    verdicts = {r["verdict"] for r in rows}
    status = EXIT_REFUSED if "refused" in verdicts else EXIT_FLAGGED if "warning" in verdicts else EXIT_PASS
    if args.json:
        return status, _dumps({"schema": "forkride.cli.check", "supplier": manifest.supplier,
                               "manifest": manifest.path, "files": rows})
    head = f"{'position':<8} {'file':<28} {'format':<9} {'channel':<16} {'fs [Hz]':>9} {'dur [s]':>8} {'unit':<7} verdict"
    lines = [f"{manifest.path}: manifest valid ({manifest.manufacturer})", head]
    for r in rows:
        fs = f"{r['fs_hz']:9.6g}" if r["fs_hz"] else f"{'-':>9}"
        dur = f"{r['duration_s']:8.3f}" if r["duration_s"] is not None else f"{'-':>8}"
        lines.append(f"{r['position']:<8} {r['file']:<28} {r['format'] or '-':<9} {r['channel'] or '-':<16} {fs} "
                     f"{dur} {r['unit'] or '-':<7} {r['verdict']}" + (f": {r['reason']}" if r["reason"] else ""))
    return status, "\n".join(lines) + "\n"


def _check_truck(args, folder: Path) -> tuple[int, str]:
    """``forkride check`` of a truck folder: its rides against the load cases of the configuration, its
    tires against the accepted suppliers of the configuration's raw_data (beside config.yaml)."""
    import yaml

    from forkride.study import resolve_data_folder
    from forkride.truck import foldercheck as truck

    config = _find(args.config, "config.yaml")
    try:
        data = yaml.safe_load(config.read_text(encoding="utf-8"))
        load_cases = sorted(data["vehicle"]["load_cases"])
    except OSError as exc:
        raise InputError(str(config), "file", f"cannot be read ({exc.strerror})") from None
    except (UnicodeDecodeError, yaml.YAMLError, TypeError, KeyError) as exc:
        raise InputError(str(config), "vehicle.load_cases", f"not a readable configuration ({type(exc).__name__})") from None
    raw = resolve_data_folder(data.get("raw_data", "raw_data"), config.parent)
    suppliers = truck.accepted_suppliers(raw, _find(None, "workflow", "schemas", "supplier.schema.yaml"))
    report = truck.check_truck_folder(folder, load_cases=load_cases, suppliers=suppliers,
                                      max_file_bytes=int(args.max_file_mb * 2**20),
                                      schema_path=_find(args.schema, "workflow", "schemas", "truck.schema.yaml"))
    status = {"ok": EXIT_PASS, "warning": EXIT_FLAGGED, "refused": EXIT_REFUSED}[report["status"]]
    if args.json:
        return status, _dumps({"schema": "forkride.cli.check_truck", **report})
    return status, truck.format_check(report)


def run_ride(args) -> tuple[int, str]:
    """``forkride ride FOLDER FILE``: one ride of a truck folder fitted by itself."""
    import yaml

    from forkride.study import Study
    from forkride.truck import folder as truck, rides as truck_rides

    config = _find(args.config, "config.yaml")
    try:
        study = Study.from_config(yaml.safe_load(config.read_text(encoding="utf-8")))
    except (OSError, yaml.YAMLError, ValueError, TypeError) as exc:
        raise InputError(str(config), "config", f"not a readable configuration ({type(exc).__name__})") from None
    data = truck.read_truck_folder(args.folder, load_cases=study.vehicle.case_ids,
                                   schema_path=_find(None, "workflow", "schemas", "truck.schema.yaml"))
    ride = next((r for r in data.rides if r.file == args.file), None)
    if ride is None:
        left = [p for p in data.problems if f"/{args.file}:" in p or p.startswith(f"{args.file}:")]
        raise InputError(f"{args.folder}/{args.file}", "file",
                         left[0].split(": ", 1)[-1] if left else
                         f"not a ride of truck.yaml (rides: {', '.join(r.file for r in data.rides)})")
    try:
        ref = study.reference_tires
        out = truck_rides.ride_summary(ride, vehicle=study.vehicle, ranking=study.ranking,
                                     radii=(ref.front.diameter_m / 2, ref.rear.diameter_m / 2))
    except ValueError as exc:
        raise InputError(f"{args.folder}/{args.file}", "seat_base", str(exc)) from None
    status = EXIT_FLAGGED if (out["flags"] or not out["covers_run_out"] or (out["seat"] or {}).get("lack_of_fit")) \
        else EXIT_PASS
    if args.json:
        return status, _dumps({"schema": "forkride.cli.ride", **out})
    lines = [f"{out['file']} ({out['load_case']}): speed {out['speed_m_per_s']:.3f} m/s nominal, "
             f"{out['speed_estimated_m_per_s']:.4f} m/s from the bar hits; first touch at {out['first_touch_s']:.3f} s",
             f"  seat base a_w {out['seat_base_aw_m_s2']:.3f} m/s^2 over {out['window_s'][0]:.2f}-{out['window_s'][1]:.2f} s"
             + ("" if out["covers_run_out"] else " (the record ends before the run-out)")]
    if out["seat_pad_aw_m_s2"] is not None:
        lines.append(f"  seat pad  a_w {out['seat_pad_aw_m_s2']:.3f} m/s^2 (SEAT {out['seat_pad_aw_m_s2'] / out['seat_base_aw_m_s2']:.2f})")
    if out["seat"]:
        s = out["seat"]
        lines.append(f"  seat: natural frequency {s['natural_frequency_hz']:.3f} +/- {s['natural_frequency_std_hz']:.3f} Hz, "
                     f"damping ratio {s['damping_ratio']:.3f} +/- {s['damping_ratio_std']:.3f}"
                     + (" (lack of fit: more than one suspension)" if s["lack_of_fit"] else ""))
    lines += [f"  flag: {f}" for f in out["flags"]]
    return status, "\n".join(lines) + "\n"


# -- evaluate -----------------------------------------------------------------------------------

def _records(files, args):
    """(axis labels, records, note) of one task: one axis, or x, y, z."""
    from forkride.exports import readers

    if len(files) == 3:
        return list("xyz"), [readers.read(f, fs_hz=args.fs, units=args.units, channel=args.channel) for f in files], ""
    if len(files) != 1:
        raise InputError(" ".join(files) or "(no file)", "files", f"{len(files)} files given: give one, or three (x, y, z)")
    export = readers.open_export(files[0], fs_hz=args.fs, units=args.units)
    if args.axes:
        axes = [a.strip() for a in args.axes.split(",")]
        if len(axes) != 3:
            raise InputError(files[0], "--axes", f"needs three channels x,y,z, got {args.axes!r}")
        return list("xyz"), [export.record(a) for a in axes], ""
    if args.channel is None and len(export.candidates) > 1:
        if SEAT_COLUMN in export.candidates:
            return ["z"], [export.record(SEAT_COLUMN)], "the seat: default for this file"
        from forkride.evaluate.exposure import xyz_channels

        xyz = xyz_channels(export.candidates)
        if xyz:
            return list("xyz"), [export.record(c) for c in xyz], "channels named for x, y and z: tri-axial"
    rec = export.record(args.channel)
    return [("z" if args.weighting == "Wk" else "xy")], [rec], ""


def _task_arg(text: str) -> tuple[list[str], float]:
    name, sep, hours = text.rpartition(":")
    try:
        h = float(hours)
    except ValueError:
        h = float("nan")
    if not sep or not name or not (math.isfinite(h) and h > 0):
        raise InputError(text, "--task", "expected FILE:HOURS with hours > 0, e.g. seat.csv:2.5")
    return name.split("+"), h


def run_evaluate(args) -> tuple[int, str]:
    from forkride.evaluate import exposure, iso2631

    specs = ([(args.files, args.exposure_hours)] if args.files else []) + [_task_arg(t) for t in args.task]
    if not specs:
        raise InputError("(no file)", "files", "give an export to evaluate (FILE or --task FILE:HOURS)")
    tasks = []
    for files, hours in specs:
        axes, recs, note = _records(files, args)
        task = exposure.evaluate_axes(axes, recs, hours, args.weighting)
        task.update(files=list(files), note=note, channels={a: r.channel for a, r in zip(axes, recs)})
        tasks.append(task)
    if len(tasks) == 1 and len(tasks[0]["axes"]) == 1:  # one axis, one task: the flat record as before
        (r,) = tasks[0]["axes"].values()
        r["channel_note"] = tasks[0]["note"]
        if args.json:
            return EXIT_PASS, _dumps({"schema": "forkride.cli.evaluate", **r})
        text = iso2631.format_text(r)
        chan = f"channel           {r['channel'] or '(unnamed)'}" + (f" ({tasks[0]['note']})" if tasks[0]["note"] else "")
        lines = text.splitlines()
        lines.insert(1 if lines and lines[0].startswith("file") else 0, chan)
        return EXIT_PASS, "\n".join(lines) + "\n"
    day = exposure.daily(tasks)
    if args.json:
        return EXIT_PASS, _dumps({"schema": "forkride.cli.evaluate", "tasks": tasks, "day": day})
    lines = []
    for t in tasks:
        lines.append(f"task {' + '.join(t['files'])}: {t['exposure_hours']:g} h/day" + (f" ({t['note']})" if t["note"] else ""))
        lines.append(f"  {'axis':<4} {'channel':<18} {'weight':<6} {'k':>4} {'a_w':>8} {'k a_w':>8} {'VDV':>8} {'A(8)':>8}")
        for a, r in t["axes"].items():
            lines.append(f"  {a:<4} {r['channel'] or '-':<18} {r['weighting']:<6} {r['health_k']:4.1f} {r['a_w_m_s2']:8.4f} "
                         f"{r['k_a_w_m_s2']:8.4f} {r['vdv_m_s175']:8.4f} {r['a8_m_s2']:8.4f}")
        if "a_v_health_m_s2" in t:
            lines.append(f"  a_v {t['a_v_health_m_s2']:.4f} m/s^2 (k 1.4, 1.4, 1.0); {t['a_v_comfort_m_s2']:.4f} m/s^2 "
                         f"with k = 1: {' to '.join(dict.fromkeys([t['comfort_reactions'][0], t['comfort_reactions'][-1]]))}")
        lines.append(f"  dominant axis {t['dominant_axis']}, A(8) {t['a8_m_s2']:.4f} m/s^2")
    lines.append(f"day: {day['hours']:g} h, A(8) {day['a8_m_s2']:.4f} m/s^2 (axis {day['dominant_axis']}), "
                 f"{day['points']:.0f} exposure points (action value {day['action_points']:.0f}, "
                 f"limit value {day['limit_points']:.0f})")
    lines.append("above the EU limit value" if day["above_limit_value"] else
                 "above the EU action value" if day["above_action_value"] else "below the EU action value")
    return EXIT_PASS, "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    run = {"fit": run_fit, "check": run_check, "ride": run_ride, "evaluate": run_evaluate}[args.command]
    try:
        status, text = run(args)
    except InputError as exc:
        _err(exc)
        return EXIT_REFUSED
    except OSError as exc:
        _err(f"{exc.filename or ''}: file: {exc.strerror or exc}")
        return EXIT_REFUSED
    except Exception as exc:  # noqa: BLE001 - a test engineer gets one line, never a traceback
        _err(f"{' '.join(getattr(args, 'files', []) or [getattr(args, 'folder', '')])}: analysis: "
             f"could not be analysed ({type(exc).__name__}: {exc})")
        return EXIT_REFUSED
    if text:
        sys.stdout.write(text)
    return status


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
