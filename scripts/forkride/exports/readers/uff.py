"""UFF (universal file) exports: dataset 58 time records, ASCII (58) and binary (58b).

A universal file is a sequence of datasets, each opened and closed by a ``-1`` line. Measurement
software writes more than the time records: LMS Test.Lab / Simcenter and B&K PULSE put a dataset
151 (header: model, program, dates) and a dataset 164 (units) first, some add geometry (15, 18, 82,
2411, 2412) or results (2414). Every dataset other than the chosen 58 record is skipped and its
number listed in the record's ``meta["skipped_datasets"]``; 151's program and date go into the
record's meta for provenance; 164's length unit is the acceleration unit when the dataset 58
ordinate label does not state one.

The file is split into datasets here (a binary 58b block is skipped by the byte count its header
announces, so data bytes that happen to look like ``-1`` do not cut it); the dataset 58 fields are
decoded with pyuff's dataset 58 parser, so the field names are pyuff's.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from forkride.errors import InputError
from forkride.exports.readers._common import (MAX_SAMPLES, Channel, _check_values, _fs_from_time, _resolve_unit,
                                              snap_sample_rate)

#: A dataset delimiter: ``-1`` alone on its line (written as ``    -1``, I6).
_DELIM = re.compile(rb"^[ \t]*-1[ \t]*\r?$", re.M)
#: The dataset type line: ``58``, ``58b`` (binary, with byte counts), ``151``, ``2411`` ...
_TYPE = re.compile(rb"^[ \t]*([0-9]{1,6})([bB]?)(.*)$")
#: The start of a universal file: a ``-1`` line, then a dataset type line.
UFF_START = re.compile(rb"\A\s*-1[ \t]*\r?\n[ \t]*([0-9]{1,6})([bB]?)[ \t\r\n]")

#: Dataset 164 length factors (file unit per metre) this reader turns into an acceleration unit.
_LENGTH_UNIT = {1.0: "m/s^2", 1000.0: "mm/s^2"}
#: Dataset 58 record 6 response direction codes (ISO 10303 / UFF convention).
_DIRECTION = {0: "scalar", 1: "+X", 2: "+Y", 3: "+Z", -1: "-X", -2: "-Y", -3: "-Z",
              4: "+RX", 5: "+RY", 6: "+RZ", -4: "-RX", -5: "-RY", -6: "-RZ"}


@dataclass(frozen=True)
class Block:
    """One dataset of a universal file: its type, binary flag and the bytes pyuff's parsers take."""

    type: int
    binary: bool
    offset: int
    data: bytes  # from the opening "-1" line up to (not including) the closing one
    closed: bool


def _next_line(data: bytes, pos: int) -> int:
    nl = data.find(b"\n", pos)
    return len(data) if nl < 0 else nl + 1


def split_datasets(source, data: bytes) -> list[Block]:
    """Split a universal file into its datasets.

    Raises
    ------
    InputError
        Content outside a dataset, a dataset without a type line, a 58b header without byte counts,
        or a 58b block announcing more bytes than the file holds.
    """
    blocks = []
    pos = 0
    while True:
        m = _DELIM.search(data, pos)
        if m is None:
            if data[pos:].strip():
                raise InputError(source, "UFF", f"content after the last dataset at byte {pos}")
            return blocks
        if data[pos:m.start()].strip():
            raise InputError(source, "UFF", f"content outside a dataset at byte {pos}")
        start = m.start()
        type_at = _next_line(data, m.end())
        type_end = _next_line(data, type_at)
        tm = _TYPE.match(data[type_at:type_end].rstrip(b"\r\n"))
        if tm is None:
            raise InputError(source, "UFF header", f"dataset at byte {start} has no dataset type line: "
                             "truncated or malformed")
        dtype, binary = int(tm.group(1)), bool(tm.group(2))
        if binary:
            try:
                fields = tm.group(3).split()
                n_ascii, n_bytes = int(fields[2]), int(fields[3])
            except (IndexError, ValueError):
                raise InputError(source, "UFF header", f"dataset {dtype}b header is truncated or malformed "
                                 "(no byte counts)") from None
            body = type_end
            for _ in range(n_ascii):
                body = _next_line(data, body)
            ascii_part = data[type_end:body]
            if body >= len(data) or ascii_part.count(b"\n") < n_ascii or \
                    re.search(rb"[\x00-\x08\x0b\x0c\x0e-\x1f\x7f]", ascii_part):
                raise InputError(source, "UFF header", f"dataset {dtype}b header at byte {start} is truncated or "
                                 "malformed (its ASCII lines are missing or not text)")
            if n_bytes < 0 or body + n_bytes > len(data):
                raise InputError(source, "num_pts", f"the header announces {n_bytes} data bytes, the file has "
                                 f"{len(data) - body} bytes after the header: truncated")
            close = _DELIM.search(data, body + n_bytes)
        else:
            close = _DELIM.search(data, type_end)
        end = close.start() if close else len(data)
        blocks.append(Block(dtype, binary, start, data[start:end], close is not None))
        if close is None:
            return blocks
        pos = close.end()


def _header_151(block: Block) -> dict:
    """Dataset 151 (header), records 1-7: model file name, its description, program that created the
    database, date and time it was created (and versions), date and time last saved, program that
    wrote the universal file, date and time the file was written."""
    rec = block.data.decode("utf-8", errors="replace").splitlines()[2:]
    rec += [""] * (7 - len(rec))
    meta = {"uff_model": rec[0].strip(), "uff_description": rec[1].strip(),
            "uff_program": rec[5].strip() or rec[2].strip(),
            "uff_date": " ".join((rec[6] if rec[6].strip() else rec[3])[:20].split())}
    return {k: v for k, v in meta.items() if v}


def _units_164(source, block: Block) -> dict:
    """Dataset 164 (units): record 1 code and description, record 2-3 factors from file units to SI
    (SI = file value / factor), length first."""
    lines = block.data.decode("utf-8", errors="replace").splitlines()[2:]
    try:
        code = int(lines[0][:10])
        desc = lines[0][10:30].strip()
        length = float(" ".join(lines[1:]).split()[0].lower().replace("d", "e"))
    except (IndexError, ValueError):
        raise InputError(source, "dataset 164", "units dataset is truncated or malformed") from None
    unit = next((u for f, u in _LENGTH_UNIT.items() if abs(length / f - 1) < 1e-6), None)
    return {"code": code, "description": desc, "length_factor": length, "unit": unit}


def _extract_58(source, block: Block) -> dict:
    # Check the announced size (record 7, field 2) before the parser allocates and reads it.
    lines = block.data.split(b"\n", 13)
    try:
        num_pts = int(lines[8].decode("ascii")[10:20])  # Format(3I10, 3E13.5): field 2 is columns 11-20
    except (IndexError, ValueError, UnicodeDecodeError):
        raise InputError(source, "UFF header", "dataset 58 header is truncated or malformed") from None
    # narrowest encodings the format allows: float32 in 58b, E13.5 fields in ASCII 58
    min_bytes_per_value = 4 if block.binary else 13
    room = len(lines[13]) if len(lines) > 13 else 0
    if num_pts < 1 or num_pts > MAX_SAMPLES or num_pts * min_bytes_per_value > room:
        where = "" if block.offset == 0 else f" (dataset 58 at byte {block.offset})"
        raise InputError(source, "num_pts", f"{num_pts} samples cannot be in a file of {room} data bytes{where} "
                         "(truncated, or a damaged header)")
    if not block.closed and not block.binary:
        raise InputError(source, "num_pts", f"dataset 58 at byte {block.offset} has no closing -1 line: "
                         "the file is truncated")
    from pyuff.datasets.dataset_58 import _extract58

    try:
        ds = _extract58(block.data)
    except Exception as exc:  # pyuff raises bare Exceptions and struct/numpy errors on damage
        raise InputError(source, "UFF", f"dataset 58 at byte {block.offset} cannot be parsed "
                         f"({type(exc).__name__}: {exc})") from None
    n_read = len(np.atleast_1d(ds.get("data", [])))
    if n_read != int(ds.get("num_pts", n_read)):
        raise InputError(source, "num_pts", f"the header announces {ds.get('num_pts')} samples, the file has "
                         f"{n_read}: truncated")
    return ds


def _name(ds: dict) -> str:
    for key in ("id2", "id1"):
        text = str(ds.get(key, "") or "").strip()
        if text and text.upper() != "NONE":
            return text
    return f"{ds.get('rsp_node', '')}:{_DIRECTION.get(ds.get('rsp_dir'), ds.get('rsp_dir', ''))}"


def _is_acceleration(ds: dict) -> bool:
    return ds.get("ordinate_spec_data_type") in (12, 0, None) and ds.get("abscissa_spec_data_type") in (17, 0, None)


def read_uff(source, data: bytes, units) -> tuple[list[Channel], dict]:
    """The dataset 58 time records of a universal file as channels, and the file's meta.

    Returns
    -------
    channels : list of Channel
        One per dataset 58 time response (function type 1), in file order; ``candidate`` is False
        for records whose ordinate is not acceleration (a force reference, say).
    meta : dict
        ``format`` ("uff58" or "uff58b", after the first time record), ``skipped_datasets`` (dataset numbers other than 58 time records), dataset 151 program and
        date, the dataset 164 unit system.
    """
    blocks = split_datasets(source, data)
    if not blocks:
        raise InputError(source, "UFF", "no dataset in the file")
    meta: dict = {}
    units164 = None
    times = []  # (block index, block, ds)
    other_58 = []
    for i, b in enumerate(blocks):
        if b.type == 151:
            meta.update(_header_151(b))
        elif b.type == 164:
            units164 = _units_164(source, b)
            meta["uff_units"] = f"{units164['code']} {units164['description']}".strip()
        elif b.type == 58:
            ds = _extract_58(source, b)
            (times if ds.get("func_type") == 1 else other_58).append((i, b, ds))
    if not times:
        held = ", ".join(str(b.type) + ("b" if b.binary else "") for b in blocks)
        if other_58:
            ft = other_58[0][2].get("func_type")
            raise InputError(source, "func_type", f"no dataset 58 time response (function type 1) in the file: "
                             f"the dataset 58 records hold function type {ft}; the file holds datasets {held}")
        raise InputError(source, "UFF", f"no dataset 58 time response in the file: it holds datasets {held}")
    meta["format"] = "uff58b" if times[0][1].binary else "uff58"
    names = [_name(ds) for _, _, ds in times]
    channels = []
    for (i, b, ds), name in zip(times, names):
        if names.count(name) > 1:  # "Record 1" twice: tell them apart by node and direction
            name = f"{name} ({ds.get('rsp_node', '')}:{_DIRECTION.get(ds.get('rsp_dir'), ds.get('rsp_dir', ''))})"
        skipped = ", ".join(f"{o.type}{'b' if o.binary else ''}" for j, o in enumerate(blocks) if j != i)
        channels.append(Channel(name=name, candidate=_is_acceleration(ds),
                                load=_loader(source, b, ds, units164, units, skipped),
                                aliases=tuple(str(ds.get(k, "") or "").strip() for k in ("id1", "id2"))))
    return channels, meta


def _loader(source, block, ds, units164, units, skipped):
    def load():
        if ds.get("abscissa_spec_data_type") not in (17, 0, None):
            raise InputError(source, "abscissa_spec_data_type",
                             f"{ds.get('abscissa_spec_data_type')} is not time (17)")
        if ds.get("ordinate_spec_data_type") not in (12, 0, None):
            raise InputError(source, "ordinate_spec_data_type",
                             f"{ds.get('ordinate_spec_data_type')} is not acceleration (12)")
        y = np.asarray(ds["data"])
        if np.iscomplexobj(y):
            raise InputError(source, "ord_data_type", "complex ordinate: not a time record")
        y = y.astype(float)
        _check_values(source, y)
        label = str(ds.get("ordinate_axis_units_lab", "") or "").strip()
        label = "" if label.upper() == "NONE" else label
        extra = {}
        if not label and units164 is not None:
            if units164["unit"] is None:
                raise InputError(source, "dataset 164", f"unit system {units164['description'] or units164['code']} "
                                 f"(length factor {units164['length_factor']:g} per m) is not supported; "
                                 "only m and mm lengths are")
            label = units164["unit"]
            extra["unit_from"] = "dataset 164"
        unit = _resolve_unit(source, label, units)
        inc = float(ds.get("abscissa_inc") or 0.0)
        if ds.get("abscissa_spacing") == 0 or not inc > 0:
            fs = _fs_from_time(source, np.asarray(ds["x"], dtype=float))
        else:
            fs = snap_sample_rate(1.0 / inc)
        x0 = float(ds.get("abscissa_min") or 0.0)
        extra.update({"id1": str(ds.get("id1", "")), "rsp_node": str(ds.get("rsp_node", "")),
                      "rsp_dir": str(ds.get("rsp_dir", "")), "abscissa_inc": repr(inc),
                      "dataset_offset": str(block.offset), "skipped_datasets": skipped})
        return x0, y, fs, unit, extra, "the file"
    return load
