"""Accelerometer exports in, one :class:`~forkride.contracts.AccelerationRecord` out.

Formats (domain notes, section 3), chosen by content, not by file extension:

- ``delimited``: comma, semicolon, tab (or white-space) separated text; header lines; decimal
  comma; a time column, or a sample rate in the header or from the caller; units in the header;
  every column but the time column is a channel;
- ``pulse``: B&K PULSE LabShop ASCII, ``Key:<TAB>Value`` header then ``index<TAB>x<TAB>y`` rows
  (further y columns are further channels);
- ``uff58`` / ``uff58b``: universal files holding dataset 58 time records, ASCII or binary, with
  any other datasets (151 header, 164 units, geometry) before, between or after them.

An export may hold several channels: :func:`read` takes the one named by ``channel`` (as written in
the file, or a 1-based number) and refuses to guess when more than one acceleration channel is held.
Every problem a user can cause raises :class:`~forkride.errors.InputError` (file, field, reason).
"""

from __future__ import annotations

import os
import re
import stat
from dataclasses import dataclass

from forkride.contracts import UNIT_SCALE
from forkride.errors import InputError
from forkride.exports.readers._common import (FS_RANGE_HZ, FS_SNAP_REL, MAX_SAMPLES, MIN_SAMPLES, _HEAD_BYTES, Channel,
                                              ChannelChoiceError, _check_fs, _make_record, canonical_unit,
                                              channel_list, check_fs_agrees, select_channel, snap_sample_rate)
from forkride.exports.readers.delimited import _read_delimited
from forkride.exports.readers.pulse import _check_pulse_size, _read_pulse
from forkride.exports.readers.uff import UFF_START, read_uff
from forkride.contracts import AccelerationRecord

__all__ = ["read", "open_export", "Export", "ChannelChoiceError", "canonical_unit", "snap_sample_rate",
           "FS_RANGE_HZ", "FS_SNAP_REL", "MAX_SAMPLES", "MIN_SAMPLES"]

#: Dataset numbers of the universal file format that measurement software writes.
_UFF_TYPES = {15, 18, 55, 58, 82, 151, 164, 1858, 2400, 2411, 2412, 2414, 2420, 2429, 2467}


#: The UTF-8 byte-order mark Windows editors put before the first line of a file they save.
_BOM = b"\xef\xbb\xbf"


def _detect(head: bytes) -> str:
    m = UFF_START.match(head.removeprefix(_BOM))
    if m:
        # a one-column text export of whole numbers ("-1", "5", "3") is not a universal file
        rest = head[m.end():].split(b"\n", 1)[0].strip()
        if int(m.group(1)) in _UFF_TYPES or m.group(2) or not re.fullmatch(rb"[-+0-9.eE,]+", rest):
            return "uff"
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


@dataclass(frozen=True)
class Export:
    """An opened export: its format and channels; :meth:`record` loads one channel."""

    source: str
    fmt: str
    channels: tuple
    meta: dict
    fs_hz: float | None = None

    @property
    def names(self) -> list[str]:
        """Channel names as written in the file (numbered from 1 by ``channel:`` / ``--channel``)."""
        return [c.name for c in self.channels]

    @property
    def candidates(self) -> list[str]:
        """Names of the acceleration channels (the ones a default choice considers)."""
        return [c.name for c in self.channels if c.candidate]

    def record(self, channel=None) -> AccelerationRecord:
        """The channel chosen by ``channel`` (name or 1-based number; None: the only acceleration one)."""
        i = select_channel(self.source, self.channels, channel)
        t0, values, fs, unit, extra, where = self.channels[i].load()
        if where != "the caller":
            check_fs_agrees(self.source, fs, f"the file ({where})", self.fs_hz)
        meta = {**self.meta, **extra}
        if len(self.channels) > 1:
            meta["channel_number"] = str(i + 1)
        return _make_record(self.source, self.fmt, t0, values, fs, unit, self.channels[i].name, meta,
                            channels=self.names)


def open_export(path, *, fs_hz=None, units=None, max_bytes=64 * 2**20) -> Export:
    """Open a drop-test export and list its channels, without loading their data.

    Parameters are those of :func:`read`. Raises :class:`~forkride.errors.InputError` for a file
    that cannot be opened or whose format and header are unusable.
    """
    source = str(path)
    try:
        st = os.stat(path)
    except OSError as exc:
        raise InputError(source, "file", f"cannot be opened ({exc.strerror})") from None
    if stat.S_ISDIR(st.st_mode):
        raise InputError(source, "file", "is a directory, not an export file")
    if not stat.S_ISREG(st.st_mode):
        kind = "a FIFO" if stat.S_ISFIFO(st.st_mode) else "a device or socket"
        raise InputError(source, "file", f"is {kind}, not a regular file")
    size = st.st_size
    if size == 0:
        raise InputError(source, "file", "empty file")
    if size > max_bytes:
        raise InputError(source, "file size", f"{size} bytes exceeds the limit of {max_bytes} bytes")
    if units is not None and units not in UNIT_SCALE:
        raise InputError(source, "units", f"unknown unit {units!r}")
    if fs_hz is not None:
        _check_fs(source, float(fs_hz), "the caller")
    try:
        with open(path, "rb") as fh:
            head = fh.read(_HEAD_BYTES)
            fmt = _detect(head)
            if fmt.startswith("uff") or fmt == "delimited" or len(head) == size:
                raw = head + fh.read()
            else:
                raw = None
    except OSError as exc:
        raise InputError(source, "file", f"cannot be read ({exc.strerror})") from None
    if fmt.startswith("uff"):
        # a universal file re-saved by a Windows editor: the mark is no content of the first dataset
        channels, meta = read_uff(source, raw.removeprefix(_BOM), units)
        fmt = meta.pop("format")
        return Export(source, fmt, tuple(channels), meta, fs_hz)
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
        if raw is None:
            try:
                with open(path, "rb") as fh:
                    raw = fh.read()
            except OSError as exc:
                raise InputError(source, "file", f"cannot be read ({exc.strerror})") from None
    text = _decode(source, raw)
    if not text.strip():
        raise InputError(source, "file", "empty file (white space only)")
    if fmt == "pulse":
        channels, meta = _read_pulse(source, text, units)
    else:
        channels, meta = _read_delimited(source, text, fs_hz, units)
    return Export(source, fmt, tuple(channels), meta, fs_hz)


def read(path, *, fs_hz=None, units=None, channel=None, max_bytes=64 * 2**20) -> AccelerationRecord:
    """Read one accelerometer channel from a drop-test export.

    Parameters
    ----------
    path : str or Path
        The export.
    fs_hz : float, optional
        Sample rate, Hz, for delimited files with neither a time column nor a rate in the header;
        when the file states a rate too, the two must agree.
    units : {"m/s^2", "g", "mm/s^2"}, optional
        Acceleration unit for files whose header does not state it; must agree with the header
        if both are given.
    channel : str or int, optional
        The channel to read: its name as written in the file, or its 1-based number. Needed when
        the file holds more than one acceleration channel.
    max_bytes : int
        Files larger than this are refused before they are read.

    Returns
    -------
    AccelerationRecord
        Time in s (uniform), acceleration in m/s^2 as measured, the unit found and the factor
        applied, the format detected, the channel read and the channels held.

    Raises
    ------
    InputError
        For anything that makes the record untrustworthy: missing, not a regular file, empty, too
        large, not UTF-8, header only, non-numeric, NaN/inf, non-monotonic or non-uniform time,
        unknown units, sample rate outside 100 Hz - 1 MHz or disagreeing with the caller's, overload
        flag; :class:`ChannelChoiceError` for several acceleration channels and no ``channel``.
    """
    return open_export(path, fs_hz=fs_hz, units=units, max_bytes=max_bytes).record(channel)
