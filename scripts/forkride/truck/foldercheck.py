"""What ``forkride check <truck folder>`` and the workflow report of a truck folder: every ride's row and
every problem line (:func:`check_truck_folder`, :func:`truck_folder_problems`), whether the rides' tires
name an accepted supplier (:func:`accepted_suppliers`), and the text the command line prints
(:func:`format_check`). The folder is read by :mod:`forkride.truck.folder`."""

from __future__ import annotations

from pathlib import Path

from forkride.errors import InputError
from forkride.textsafe import console_safe
from forkride.truck.folder import TRUCK_NAME, TruckFolder, _none_read, _read

__all__ = ["check_truck_folder", "truck_folder_problems", "accepted_suppliers", "format_check"]


def _tires_problem(tf: TruckFolder, suppliers) -> str | None:
    if suppliers is None or tf.tires in suppliers:
        return None
    held = sorted(suppliers)
    known = (f"raw_data holds {', '.join(held[:12])}{', ...' if len(held) > 12 else ''}" if held
             else "raw_data holds no accepted supplier")
    source = console_safe((Path(tf.folder) / TRUCK_NAME).as_posix())
    return (f"{source}: tires: {tf.tires!r} names no accepted supplier of raw_data ({known}): the rides' tires "
            "are unknown and the calibration is refused")


def check_truck_folder(folder, *, load_cases, suppliers=None, max_file_bytes: int = 64 * 2**20,
                       schema_path=None) -> dict:
    """What ``forkride check <truck folder>`` reports: the folder, one row per ride, every problem line.

    Parameters are those of :func:`forkride.truck.folder.read_truck_folder`; ``suppliers`` (the accepted supplier ids of
    raw_data) checks ``tires``, None skips that check.

    Returns
    -------
    dict
        ``truck_yaml``, ``truck``, ``tires``, ``test_date``, ``seat_behind_front_axle_m``, ``seat``;
        ``rides``: per ride ``file``, ``load_case``, ``speed_m_per_s``, ``format``, ``channels_held``, the
        channels used (``seat_base``, ``seat_pad``, "" without one), ``fs_hz``, ``duration_s``, ``unit``,
        ``verdict`` (ok, warning: flagged, refused: left out), ``reason``, ``flags``; ``problems``: every
        problem line (rides left out, flags, tires); ``notes``: what is not a problem but changes the
        calibration (no seat-pad channel); ``status``: ``refused`` if a ride is left out or the tires are
        unknown, ``warning`` if a ride is flagged or no ride has a seat pad, else ``ok``.

    Raises
    ------
    InputError
        ``truck.yaml`` is missing, not plain YAML, or invalid against the schema.
    """
    tf, rows = _read(folder, load_cases, max_file_bytes, schema_path)
    problems = []
    for r in rows:
        problems += [r["reason"]] if r["verdict"] == "refused" else r["flags"]
    if not tf.rides:
        problems.append(str(_none_read(folder, rows)))
    tires = _tires_problem(tf, suppliers)
    problems += [tires] if tires else []
    notes = []
    if tf.rides and all(r.seat_pad is None for r in tf.rides):
        notes.append(f"{console_safe((Path(tf.folder) / TRUCK_NAME).as_posix())}: channels.seat_pad: no ride has a "
                     "seat-pad channel: the seat cannot be identified; the ranking is at the seat base unless "
                     "vehicle.seat of config.yaml states a seat")
    refused = tires is not None or any(r["verdict"] == "refused" for r in rows)
    status = "refused" if refused else "warning" if notes or any(r["verdict"] == "warning" for r in rows) else "ok"
    return {"truck_yaml": console_safe((Path(folder) / TRUCK_NAME).as_posix()), "truck": tf.truck, "tires": tf.tires,
            "test_date": tf.test_date, "seat_behind_front_axle_m": tf.seat_behind_front_axle_m, "seat": tf.seat,
            "rides": rows, "problems": problems, "notes": notes, "status": status}


def truck_folder_problems(folder, *, load_cases, suppliers, max_file_bytes: int = 64 * 2**20,
                          schema_path=None) -> list[str]:
    """Every problem line of a truck folder, as ``forkride check`` prints them (empty: none).

    ``truck.yaml`` missing or invalid is one line; else one per ride left out, one per flag (clipping),
    one if no ride could be read (the line :func:`forkride.truck.folder.read_truck_folder` raises), one if ``tires`` names none
    of ``suppliers`` (the accepted supplier ids of raw_data: the calibration is
    refused for it). Parameters are those of :func:`check_truck_folder`.
    """
    try:
        return check_truck_folder(folder, load_cases=load_cases, suppliers=suppliers, max_file_bytes=max_file_bytes,
                                  schema_path=schema_path)["problems"]
    except InputError as exc:
        return [str(exc)]


def accepted_suppliers(raw_root, supplier_schema) -> list[str]:
    """The supplier ids of ``raw_root`` (raw_data) whose ``supplier.yaml`` is accepted, sorted; ``[]`` if
    ``raw_root`` is not a folder. What a truck.yaml's ``tires`` may name."""
    from forkride.pipeline.manifest import try_load_manifest
    from forkride.pipeline.suppliers import discover_suppliers

    try:
        ids, _ = discover_suppliers(raw_root)
    except InputError:
        return []
    return [s for s in ids if not isinstance(try_load_manifest(Path(raw_root) / s, supplier_schema), InputError)]


# -- forkride check -------------------------------------------------------------------------------

def format_check(report: dict) -> str:
    """The text ``forkride check`` prints for :func:`check_truck_folder`'s ``report``: a head line, one row
    per ride and the channels its file holds, then every problem line and note."""
    n_ok = sum(r["verdict"] != "refused" for r in report["rides"])
    lines = [f"{report['truck_yaml']}: truck folder valid ({report['truck']}, tires {report['tires']}, "
             f"{n_ok} of {len(report['rides'])} ride(s) read)",
             f"{'file':<24} {'load case':<10} {'v [m/s]':>7} {'format':<9} {'seat base':<14} {'seat pad':<14} "
             f"{'fs [Hz]':>9} {'dur [s]':>8} {'unit':<7} verdict"]
    for r in report["rides"]:
        fs = f"{r['fs_hz']:9.6g}" if r["fs_hz"] else f"{'-':>9}"
        dur = f"{r['duration_s']:8.3f}" if r["duration_s"] is not None else f"{'-':>8}"
        lines.append(f"{r['file']:<24} {r['load_case']:<10} {r['speed_m_per_s']:7.3f} {r['format'] or '-':<9} "
                     f"{r['seat_base'] or '-':<14} {r['seat_pad'] or '-':<14} {fs} {dur} {r['unit'] or '-':<7} "
                     f"{r['verdict']}")
        if r["channels_held"]:
            held = ", ".join(f"{i} {console_safe(n)!r}" for i, n in enumerate(r["channels_held"], 1))
            lines.append(f"  channels in the file: {held}")
    lines += [f"problem: {p}" for p in report["problems"]]
    lines += [f"note: {n}" for n in report["notes"]]
    return "\n".join(lines) + "\n"
