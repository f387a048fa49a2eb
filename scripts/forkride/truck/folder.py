"""The truck folder: ``truck.yaml`` and the truck's measured test-track rides, read and validated.

The folder (config key ``truck_data``, default ``truck/``) holds ``truck.yaml`` and one export per ride
over the configured ranking track, each with the seat-base accelerometer and, where fitted, the
seat-pad accelerometer (docs/truck.md, issue 28's contract). It comes from outside, as supplier
folders do, and is read as they are (:mod:`forkride.pipeline.manifest`): plain YAML only
(:mod:`forkride.pipeline.safe_yaml`), validated against ``workflow/schemas/truck.schema.yaml`` with
unknown keys refused, file names kept inside the folder, sizes capped. The exports are read by the
drop readers (:mod:`forkride.exports.readers`: every format, channel by name or number, units,
rates).

A problem with ``truck.yaml`` itself raises :class:`~forkride.errors.InputError`; a problem with one
ride leaves that ride out, with one line (file, field, problem) in :attr:`TruckFolder.problems`; a
ride whose channel clips is read but flagged (:attr:`MeasuredRide.flags`,
:func:`forkride.truck.clipping.flat_tops`). What ``forkride check`` and the workflow's checks report of a
folder is :mod:`forkride.truck.foldercheck`.
"""

from __future__ import annotations

import datetime as dt
import os
import re
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

import numpy as np

from forkride.errors import InputError
from forkride.exports.readers import ChannelChoiceError, open_export
from forkride.exports.readers._common import channel_list, select_channel
from forkride.pipeline.dates import parse_iso_date
from forkride.pipeline.manifest import _check_numbers, _path_of, os_reason, sha256_file
from forkride.pipeline.safe_yaml import load_plain_yaml, schema_validator
from forkride.textsafe import console_safe, normalise_name, text_flags, visible
from forkride.truck.clipping import flat_tops

__all__ = ["MeasuredRide", "TruckFolder", "read_truck_folder", "truck_inputs", "TRUCK_NAME", "SCHEMA_PATH"]

TRUCK_NAME = "truck.yaml"
#: The schema of ``truck.yaml``, among the workflow's sources beside the package's folder.
SCHEMA_PATH = Path(__file__).resolve().parents[3] / "workflow" / "schemas" / "truck.schema.yaml"
#: ``truck.yaml`` is a few kilobytes; anything this large is not one (as a supplier manifest's cap).
MAX_TRUCK_YAML_BYTES = 256 * 1024
_CHANNEL_KEYS = ("seat_base", "seat_pad")
_HIDDEN_WORDS = {"bidi": "bidirectional control characters", "invisible": "zero-width characters",
                 "control": "control characters"}


@dataclass(frozen=True)
class MeasuredRide:
    """One ride as measured: the seat base's (and seat pad's) vertical acceleration over the track.

    Attributes
    ----------
    file : str
        The file name as ``truck.yaml`` gives it.
    load_case : str
        A key of ``vehicle.load_cases``.
    speed_m_per_s : float
        Nominal speed, as ``truck.yaml`` gives it (the true speed may differ by a few %).
    fs_hz : float
        Sample rate of both channels, Hz.
    seat_base : ndarray
        m/s^2, vertical, up positive, as recorded (AC coupled; not filtered).
    seat_pad : ndarray or None
        m/s^2, the same samples' times as ``seat_base``; None without a seat-pad channel.
    channels : dict
        ``{"seat_base": "<channel used>", "seat_pad": "<channel used>"}`` (``seat_pad`` absent without one).
    flags : tuple of str
        One line each (file, field, problem) for problems that do not refuse the ride: clipping or
        overload of a channel (the calibration then leaves the ride out).
    """

    file: str
    load_case: str
    speed_m_per_s: float
    fs_hz: float
    seat_base: np.ndarray
    seat_pad: np.ndarray | None
    channels: dict
    flags: tuple[str, ...] = ()

    @property
    def duration_s(self) -> float:
        """The record's length, s."""
        return len(self.seat_base) / self.fs_hz


@dataclass(frozen=True)
class TruckFolder:
    """``truck.yaml`` and the rides that could be read.

    Attributes
    ----------
    folder : str
        The folder as given.
    truck, test_date, tires, seat_behind_front_axle_m, seat
        ``truck.yaml``'s fields (text in its visible form, :func:`forkride.textsafe.visible`; the date as
        ``YYYY-MM-DD``; None where not given).
    rides : tuple of MeasuredRide
        The rides that could be read, in ``truck.yaml``'s order.
    problems : tuple of str
        One line per ride left out: ``"<folder>/<file>: <field>: <problem>"``.
    """

    folder: str
    truck: str
    test_date: str | None
    tires: str
    seat_behind_front_axle_m: float | None
    seat: str | None
    rides: tuple[MeasuredRide, ...]
    problems: tuple[str, ...] = ()


# -- truck.yaml ---------------------------------------------------------------------------------

def _read_yaml(folder: Path) -> dict:
    """``<folder>/truck.yaml`` as plain data, read as safely as a supplier manifest."""
    path = folder / TRUCK_NAME
    source = console_safe(path.as_posix())
    try:
        if path.is_symlink() and not os.path.exists(path):
            path.resolve(strict=True)  # a loop raises; a dangling link is "not found" below
        if not folder.is_dir():
            raise InputError(console_safe(folder.as_posix()), "folder", "the truck folder does not exist"
                             if not folder.exists() else "not a folder")
        if not path.is_file():
            raise InputError(source, TRUCK_NAME, "not found: a truck folder holds a truck.yaml (docs/truck.md)")
        if path.is_symlink() and not path.resolve().is_relative_to(folder.resolve()):
            raise InputError(source, TRUCK_NAME, "is a symlink leading outside the truck folder")
        if path.stat().st_size > MAX_TRUCK_YAML_BYTES:
            raise InputError(source, TRUCK_NAME, f"larger than {MAX_TRUCK_YAML_BYTES // 1024} KiB")
        raw = path.read_bytes()
    except InputError:
        raise
    except (OSError, RuntimeError, ValueError) as exc:
        raise InputError(source, TRUCK_NAME, f"cannot be read: {os_reason(exc)}") from None
    data = load_plain_yaml(source, raw)
    if not isinstance(data, dict):
        raise InputError(source, TRUCK_NAME, "expected a mapping of truck fields (truck, tires, rides, ...)")
    _check_numbers(source, data, [])
    if isinstance(data.get("test_date"), (dt.date, dt.datetime)):  # YAML reads an unquoted date as one
        data["test_date"] = data["test_date"].isoformat()
    return data


def _validated(folder: Path, schema_path) -> dict:
    source = console_safe((folder / TRUCK_NAME).as_posix())
    data = _read_yaml(folder)
    errors = sorted(schema_validator(schema_path).iter_errors(data),
                    key=lambda e: (list(map(str, e.absolute_path)), e.message))
    if errors:
        err = errors[0]
        message = console_safe(err.message)
        message = message if len(message) <= 160 else message[:157] + "..."
        raise InputError(source, _path_of(list(err.absolute_path)), message)
    if not normalise_name(data["truck"]):
        raise InputError(source, "truck", "is blank (white space or invisible characters only)")
    if "test_date" in data:
        try:
            data["test_date"] = parse_iso_date(data["test_date"]).isoformat()
        except ValueError as exc:
            raise InputError(source, "test_date", console_safe(exc)) from None
    return data


# -- one ride -----------------------------------------------------------------------------------

def _ride_file(folder: Path, name: str, max_bytes: int) -> Path:
    """The ride's export inside ``folder``, or InputError (field ``file``) saying why not."""
    candidate = folder / PurePosixPath(name)
    source = console_safe(candidate.as_posix())
    found = text_flags(name)
    if found:
        raise InputError(source, "file", f"file name holds {' and '.join(_HIDDEN_WORDS[f] for f in found)}, "
                         "shown escaped")
    if "\\" in name or PurePosixPath(name).is_absolute() or re.match(r"^[A-Za-z]:", name):
        raise InputError(source, "file", "absolute paths are not allowed; name files relative to the truck folder")
    if any(part in ("..", "") for part in name.split("/")) or name.startswith("./"):
        raise InputError(source, "file", "'..' and empty path parts are not allowed")
    try:
        if not candidate.resolve().is_relative_to(folder.resolve()):
            raise InputError(source, "file", "symlink leads outside the truck folder")
        if candidate.is_symlink() and not os.path.exists(candidate):
            candidate.resolve(strict=True)  # raises for a loop; else the link leads nowhere
        if not candidate.exists():
            raise InputError(source, "file", "file not found")
        if not candidate.is_file():
            raise InputError(source, "file", "not a regular file")
        size = candidate.stat().st_size
    except InputError:
        raise
    except (OSError, RuntimeError, ValueError) as exc:
        raise InputError(source, "file", f"cannot be read: {os_reason(exc)}") from None
    if size > max_bytes:
        raise InputError(source, "file", f"file is {size / 2**20:.1f} MiB, above the {max_bytes / 2**20:.0f} MiB "
                         "cap (max_file_mb)")
    return candidate


def _choose(source: str, export, key: str, choice) -> int:
    """0-based index of the channel ``channels.<key>`` names (None: the file's only acceleration channel)."""
    try:
        return select_channel(source, export.channels, choice)
    except ChannelChoiceError:
        held = [c for c in export.channels if c.candidate]
        raise InputError(source, f"channels.{key}", f"{len(held)} acceleration channels and none chosen: "
                         f"{channel_list(held)}; name the seat base (and the seat pad) under the ride's "
                         "channels: in truck.yaml, by name or number") from None
    except InputError as exc:
        raise InputError(source, f"channels.{key}", exc.reason) from None


def _clip_flag(source: str, key: str, name: str, a: np.ndarray) -> str | None:
    tops = flat_tops(a)
    if not tops:
        return None
    longest = max(stop - start for start, stop, _ in tops)
    values = " and ".join(f"{v:+.4g} m/s^2" for v in sorted({v for _, _, v in tops}, reverse=True))
    return (f"{source}: channels.{key}: clipping or overload of {name!r}: {len(tops)} flat top(s) at {values}, "
            f"held for up to {longest} samples; the calibration leaves this ride out")


def _read_ride(folder: Path, entry: dict, load_cases, max_bytes: int, seen: dict) -> tuple[MeasuredRide | None, dict]:
    """One ride of ``truck.yaml``: the ride (None if left out) and its row for ``forkride check``.

    ``seen`` maps the content hash of each ride file read so far to its path (updated here): a recording named twice
    (by two names, or twice by one) would count twice in the calibration, and is left out the second time.
    """
    name = entry["file"]
    source = console_safe((folder / PurePosixPath(name)).as_posix())
    row = {"file": console_safe(name), "load_case": entry["load_case"], "speed_m_per_s": float(entry["speed_m_per_s"]),
           "format": "", "channels_held": [], "seat_base": "", "seat_pad": "", "fs_hz": None, "duration_s": None,
           "unit": "", "verdict": "refused", "reason": "", "flags": []}
    try:
        if entry["load_case"] not in load_cases:
            raise InputError(source, "load_case", f"{entry['load_case']!r} is not a load case of vehicle.load_cases "
                             f"(known: {', '.join(sorted(load_cases))})")
        path = _ride_file(folder, name, max_bytes)
        digest = sha256_file(path)
        if digest in seen:
            raise InputError(source, "file", f"the same recording as {seen[digest]} (same content): each ride "
                             "is a recording of its own")
        export = open_export(path, fs_hz=entry.get("fs_hz"), units=entry.get("units"), max_bytes=max_bytes)
        row.update(format=export.fmt, channels_held=export.names)
        chosen = entry.get("channels") or {}
        picks = {"seat_base": _choose(source, export, "seat_base", chosen.get("seat_base"))}
        if chosen.get("seat_pad") is not None:
            picks["seat_pad"] = _choose(source, export, "seat_pad", chosen["seat_pad"])
            if picks["seat_pad"] == picks["seat_base"]:
                raise InputError(source, "channels", "seat_base and seat_pad name the same channel "
                                 f"{channel_list([export.channels[picks['seat_base']]])}")
        records = {key: export.record(i + 1) for key, i in picks.items()}
    except InputError as exc:
        row["reason"] = str(exc)
        return None, row
    except Exception as exc:  # noqa: BLE001 - a failure the readers did not foresee leaves this ride out, not all
        row["reason"] = str(InputError(source, "file", f"could not be read ({console_safe(type(exc).__name__)}: "
                                       f"{console_safe(exc)[:200]})"))
        return None, row
    base = records["seat_base"]
    pad = records.get("seat_pad")
    used = {key: (rec.channel or f"channel {picks[key] + 1}") for key, rec in records.items()}
    row.update(seat_base=used["seat_base"], seat_pad=used.get("seat_pad", ""), fs_hz=base.fs,
               duration_s=len(base.a) / base.fs,
               unit=" / ".join(dict.fromkeys(rec.unit_in_file for rec in records.values())))
    if pad is not None and (pad.fs != base.fs or len(pad.a) != len(base.a) or abs(pad.t[0] - base.t[0]) > 0.5 / base.fs):
        row["reason"] = str(InputError(source, "channels", f"seat_base {used['seat_base']!r} has {len(base.a)} samples "
                                       f"at {base.fs:g} Hz from {base.t[0]:g} s, seat_pad {used['seat_pad']!r} "
                                       f"{len(pad.a)} at {pad.fs:g} Hz from {pad.t[0]:g} s: both channels of a ride "
                                       "must have the same rate, start and length"))
        return None, row
    seen[digest] = source
    flags = tuple(f for key, rec in records.items() if (f := _clip_flag(source, key, used[key], rec.a)))
    row.update(verdict="warning" if flags else "ok", flags=list(flags), reason="; ".join(flags))
    ride = MeasuredRide(file=name, load_case=entry["load_case"], speed_m_per_s=float(entry["speed_m_per_s"]),
                        fs_hz=float(base.fs), seat_base=base.a, seat_pad=None if pad is None else pad.a,
                        channels=used, flags=flags)
    return ride, row


# -- the folder ---------------------------------------------------------------------------------

def _read(folder, load_cases, max_file_bytes, schema_path) -> tuple[TruckFolder, list[dict]]:
    folder_p = Path(folder)
    data = _validated(folder_p, SCHEMA_PATH if schema_path is None else schema_path)
    rides, rows, seen = [], [], {}
    for entry in data["rides"]:
        ride, row = _read_ride(folder_p, entry, load_cases, max_file_bytes, seen)
        rows.append(row)
        if ride is not None:
            rides.append(ride)
    tf = TruckFolder(
        folder=str(folder),
        truck=visible(data["truck"]),
        test_date=data.get("test_date"),
        tires=data["tires"],
        seat_behind_front_axle_m=float(data["seat_behind_front_axle_m"]) if "seat_behind_front_axle_m" in data
        else None,
        seat=visible(data["seat"]) if "seat" in data else None,
        rides=tuple(rides),
        problems=tuple(r["reason"] for r in rows if r["verdict"] == "refused"),
    )
    return tf, rows


def read_truck_folder(folder, *, load_cases, max_file_bytes: int = 64 * 2**20, schema_path=None) -> TruckFolder:
    """Read and validate a truck folder: ``truck.yaml`` and every ride it names.

    Parameters
    ----------
    folder : str or Path
        The truck folder (``truck_data`` of config.yaml, resolved by
        :meth:`forkride.study.Study.truck_folder`).
    load_cases : mapping or collection of str
        The load cases of the study (``vehicle.load_cases``; its keys are what a ride's ``load_case`` may name).
    max_file_bytes : int
        Ride exports larger than this are left out (``max_file_mb`` of config.yaml).
    schema_path : str or Path, optional
        ``workflow/schemas/truck.schema.yaml`` (default: the one beside the package, :data:`SCHEMA_PATH`).

    Returns
    -------
    TruckFolder
        The rides that could be read, and one line per ride left out. A ride is left out for an unknown
        load case, a missing file, a missing or ambiguous channel (the file's channels listed), a bad unit
        or rate, channels of different rate, start or length, a recording another ride already named.

    Raises
    ------
    InputError
        One line (file, field, problem): ``truck.yaml`` is missing, not plain YAML, or invalid against the
        schema (an unknown key included), or no ride could be read.
    """
    tf, rows = _read(folder, load_cases, max_file_bytes, schema_path)
    if not tf.rides:
        raise _none_read(folder, rows)
    return tf


def _none_read(folder, rows) -> InputError:
    return InputError(console_safe((Path(folder) / TRUCK_NAME).as_posix()), "rides",
                      f"none of the {len(rows)} ride(s) could be read; first: {rows[0]['reason']}")


def truck_inputs(folder, *, schema_path=None) -> list[str]:
    """The files a truck folder's reader reads: ``truck.yaml`` and the ride files it names that exist inside
    the folder (for a rule's ``input:``); ``[]`` without a ``truck.yaml``, only it when it is invalid."""
    folder = Path(folder)
    if not (folder / TRUCK_NAME).is_file():
        return []
    out = [(folder / TRUCK_NAME).as_posix()]
    try:
        data = _validated(folder, SCHEMA_PATH if schema_path is None else schema_path)
    except InputError:
        return out
    for entry in data["rides"]:
        try:
            out.append(_ride_file(folder, entry["file"], 2**62).as_posix())
        except InputError:
            continue
    return list(dict.fromkeys(out))
