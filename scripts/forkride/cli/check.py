"""``forkride check``: a supplier folder's manifest and exports, or a truck folder, read without fitting."""

from __future__ import annotations

import os
from pathlib import Path

from forkride.cli.common import EXIT_FLAGGED, EXIT_PASS, EXIT_REFUSED, dumps, find, load_config
from forkride.errors import InputError

#: Below this sample rate a 10-25 ms contact has too few samples for the waveform fit; the lowest
#: rate seen in supplier exports is 12.8 kHz (domain notes, section 2).
CHECK_MIN_FS_HZ = 10_000.0


def run_check(args) -> tuple[int, str]:
    from forkride.exports import readers
    from forkride.pipeline.manifest import load_manifest

    folder = Path(args.folder)
    if not folder.is_dir():
        raise InputError(str(folder), "folder", "not a supplier folder (not a directory)")
    if os.path.lexists(folder / "truck.yaml"):
        return _check_truck(args, folder)
    schema = find(args.schema, "workflow", "schemas", "supplier.schema.yaml")
    max_bytes = int(args.max_file_mb * 2**20)
    manifest = load_manifest(folder, schema, max_file_bytes=max_bytes)
    protocol = None
    try:
        protocol = load_config(find(args.config, "config.yaml"))[0]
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
        return status, dumps({"schema": "forkride.cli.check", "supplier": manifest.supplier,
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

    config = find(args.config, "config.yaml")
    try:
        data = yaml.safe_load(config.read_text(encoding="utf-8"))
        load_cases = sorted(data["vehicle"]["load_cases"])
    except OSError as exc:
        raise InputError(str(config), "file", f"cannot be read ({exc.strerror})") from None
    except (UnicodeDecodeError, yaml.YAMLError, TypeError, KeyError) as exc:
        raise InputError(str(config), "vehicle.load_cases", f"not a readable configuration ({type(exc).__name__})") from None
    raw = resolve_data_folder(data.get("raw_data", "raw_data"), config.parent)
    suppliers = truck.accepted_suppliers(raw, find(None, "workflow", "schemas", "supplier.schema.yaml"))
    report = truck.check_truck_folder(folder, load_cases=load_cases, suppliers=suppliers,
                                      max_file_bytes=int(args.max_file_mb * 2**20),
                                      schema_path=find(args.schema, "workflow", "schemas", "truck.schema.yaml"))
    status = {"ok": EXIT_PASS, "warning": EXIT_FLAGGED, "refused": EXIT_REFUSED}[report["status"]]
    if args.json:
        return status, dumps({"schema": "forkride.cli.check_truck", **report})
    return status, truck.format_check(report)
