"""Accelerometer exports in, one :class:`~forkride.contracts.AccelerationRecord` out.

Formats (domain notes, section 3), chosen by content, not by file extension:

- ``delimited``: comma, semicolon, tab (or white-space) separated text; header lines; decimal
  comma; a time column, or a sample rate in the header or from the caller; units in the header;
- ``pulse``: B&K PULSE LabShop ASCII, ``Key:<TAB>Value`` header then ``index<TAB>x<TAB>y`` rows;
- ``uff58`` / ``uff58b``: UFF dataset 58 time records, ASCII or binary, through pyuff.

Every problem a user can cause raises :class:`~forkride.errors.InputError` (file, field, reason).
"""

from __future__ import annotations

import os
import re

from forkride.identify.bounce import UNIT_SCALE
from forkride.errors import InputError
from forkride.exports.readers._common import (FS_RANGE_HZ, FS_SNAP_REL, MAX_SAMPLES, MIN_SAMPLES, _HEAD_BYTES, _check_fs,
                                      canonical_unit, snap_sample_rate)
from forkride.exports.readers.delimited import _read_delimited
from forkride.exports.readers.pulse import _check_pulse_size, _read_pulse
from forkride.exports.readers.uff import _read_uff
from forkride.contracts import AccelerationRecord

__all__ = ["read", "canonical_unit", "snap_sample_rate", "FS_RANGE_HZ", "FS_SNAP_REL", "MAX_SAMPLES", "MIN_SAMPLES"]


_UFF_RE = re.compile(rb"\A\s*-1[ \t]*\r?\n[ \t]*(58b?)\b")


def _detect(head: bytes) -> str:
    m = _UFF_RE.match(head)
    if m:
        return "uff58b" if m.group(1) == b"58b" else "uff58"
    text = head.decode("utf-8", errors="replace")
    keys = re.findall(r"^([A-Za-z][^\t:\r\n]*):\t", text, flags=re.M)
    if "X-Axis size" in keys or ("Header Size" in keys and "SignalUnit" in keys):
        return "pulse"
    return "delimited"


def _decode(source, raw: bytes) -> str:
    if b"\x00" in raw:
        raise InputError(source, "encoding", "binary content (NUL bytes) in a text export")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(source, "encoding", f"not UTF-8 text (byte {exc.start})") from None


def read(path, *, fs_hz=None, units=None, max_bytes=64 * 2**20) -> AccelerationRecord:
    """Read one accelerometer channel from a drop-test export.

    Parameters
    ----------
    path : str or Path
        The export.
    fs_hz : float, optional
        Sample rate, Hz, for delimited files with neither a time column nor a rate in the header.
    units : {"m/s^2", "g", "mm/s^2"}, optional
        Acceleration unit for files whose header does not state it; must agree with the header
        if both are given.
    max_bytes : int
        Files larger than this are refused before they are read.

    Returns
    -------
    AccelerationRecord
        Time in s (uniform), acceleration in m/s^2 as measured, the unit found and the factor
        applied, the format detected.

    Raises
    ------
    InputError
        For anything that makes the record untrustworthy: missing, empty, too large, not UTF-8,
        header only, non-numeric, NaN/inf, non-monotonic or non-uniform time, unknown units,
        sample rate outside 100 Hz - 1 MHz, overload flag.
    """
    source = str(path)
    try:
        size = os.stat(path).st_size
    except OSError as exc:
        raise InputError(source, "file", f"cannot be opened ({exc.strerror})") from None
    if size == 0:
        raise InputError(source, "file", "empty file")
    if size > max_bytes:
        raise InputError(source, "file size", f"{size} bytes exceeds the limit of {max_bytes} bytes")
    if units is not None and units not in UNIT_SCALE:
        raise InputError(source, "units", f"unknown unit {units!r}")
    if fs_hz is not None:
        _check_fs(source, float(fs_hz), "the caller")
    with open(path, "rb") as fh:
        head = fh.read(_HEAD_BYTES)
    fmt = _detect(head)
    if fmt.startswith("uff"):
        return _read_uff(source, size, head, fmt, units)
    if fmt == "pulse":
        # encoding first (the more specific fault); a character cut by the end of the head is fine
        if b"\x00" in head:
            _decode(source, head)
        try:
            head.decode("utf-8-sig")
        except UnicodeDecodeError as exc:
            if len(head) == size or exc.start < len(head) - 4:
                raise InputError(source, "encoding", f"not UTF-8 text (byte {exc.start})") from None
        _check_pulse_size(source, head.decode("utf-8", errors="replace"), size)
    with open(path, "rb") as fh:
        text = _decode(source, fh.read())
    if not text.strip():
        raise InputError(source, "file", "empty file (white space only)")
    if fmt == "pulse":
        return _read_pulse(source, text, units)
    return _read_delimited(source, text, fs_hz, units)
