"""Checks and conversions shared by the export readers: units, sample rate, values, the record."""

from __future__ import annotations

import io
import re
from dataclasses import dataclass
from typing import Callable

import numpy as np

from forkride.contracts import UNIT_SCALE
from forkride.errors import InputError
from forkride.contracts import AccelerationRecord

#: Plausible sample rates of a drop-test export, Hz: outside, the header or the time column is wrong.
FS_RANGE_HZ = (100.0, 1.0e6)
#: Largest record accepted, samples (about 13 min at 131 kHz).
MAX_SAMPLES = 100_000_000
#: Fewest samples that can hold a drop test at all.
MIN_SAMPLES = 16
#: Relative distance within which a sample rate is snapped to the nearest whole Hz: UFF stores the
#: abscissa increment with 6 significant digits (1/51200 s reads back as 51199.87 Hz), a 5e-6 error.
FS_SNAP_REL = 1e-5
#: How many bytes of a text file are inspected to find the format and the header.
_HEAD_BYTES = 65536
#: Bytes a body may hold to go straight to ``numpy.loadtxt`` (with the field separator); anything
#: else (letters, quotes, missing-value texts, other white space) is read by ``pandas.read_csv``.
_PLAIN_BYTES = b"0123456789+-.eE \t\n"

_UNIT_ALIASES = {
    "m/s^2": "m/s^2", "m/s2": "m/s^2", "m/s²": "m/s^2", "m/s**2": "m/s^2", "ms^-2": "m/s^2",
    "ms-2": "m/s^2", "m s^-2": "m/s^2", "m*s^-2": "m/s^2", "m/s/s": "m/s^2", "m/sec^2": "m/s^2",
    "g": "g", "gn": "g", "g0": "g", "g_n": "g",
    "mm/s^2": "mm/s^2", "mm/s2": "mm/s^2", "mm/s²": "mm/s^2", "mm/s**2": "mm/s^2", "mms^-2": "mm/s^2",
}


def canonical_unit(source, text: str) -> str:
    """The unit key of :data:`forkride.contracts.UNIT_SCALE` for a unit as spelt in a file."""
    key = " ".join(text.strip().strip("[]()").split()).lower()
    if key in _UNIT_ALIASES:
        return _UNIT_ALIASES[key]
    if key.replace(" ", "") in _UNIT_ALIASES:
        return _UNIT_ALIASES[key.replace(" ", "")]
    raise InputError(source, "units", f"unknown acceleration unit {text.strip()!r} "
                     f"(known: {', '.join(sorted(UNIT_SCALE))})")


def snap_sample_rate(fs_hz: float) -> float:
    """Round a sample rate to the nearest whole Hz if within :data:`FS_SNAP_REL` of it."""
    nearest = round(fs_hz)
    if nearest > 0 and abs(fs_hz - nearest) <= FS_SNAP_REL * nearest:
        return float(nearest)
    return float(fs_hz)


def _check_fs(source, fs_hz, where):
    if not np.isfinite(fs_hz) or not FS_RANGE_HZ[0] <= fs_hz <= FS_RANGE_HZ[1]:
        raise InputError(source, "sample rate", f"{fs_hz:.6g} Hz from {where} is outside "
                         f"{FS_RANGE_HZ[0]:g} Hz - {FS_RANGE_HZ[1]:g} Hz")


def _check_values(source, a, field="acceleration"):
    if len(a) < MIN_SAMPLES:
        raise InputError(source, field, f"only {len(a)} samples; a drop test needs at least {MIN_SAMPLES}")
    bad = ~np.isfinite(a)
    if np.any(bad):
        raise InputError(source, field, f"NaN or infinite value at data row {int(np.argmax(bad)) + 1}")


def _fs_from_time(source, t):
    """Sample rate from a time column, after checking it is increasing and uniform."""
    if not np.all(np.isfinite(t)):
        raise InputError(source, "time", f"NaN or infinite time at data row {int(np.argmax(~np.isfinite(t))) + 1}")
    d = np.diff(t)
    if np.any(d <= 0):
        i = int(np.argmax(d <= 0)) + 2
        what = "duplicated" if d[i - 2] == 0 else "decreasing"
        raise InputError(source, "time", f"non-monotonic time: {what} at data row {i}")
    dt = (t[-1] - t[0]) / (len(t) - 1)
    # Rows carry rounded times; a gap or a changing rate shows as steps far from the mean step or
    # times drifting from the uniform grid by a sizeable part of a step.
    drift = np.max(np.abs(t - (t[0] + dt * np.arange(len(t)))))
    if np.max(np.abs(d - dt)) > 0.5 * dt or drift > 0.25 * dt:
        raise InputError(source, "time", "non-uniform sampling: time steps vary "
                         f"from {d.min():.6g} s to {d.max():.6g} s")
    return snap_sample_rate(1.0 / dt)


def _make_record(source, fmt, t0, a_file, fs, unit, channel, meta, channels=()):
    _check_fs(source, fs, "the file")
    scale = UNIT_SCALE[unit]
    a = np.asarray(a_file, dtype=float) * scale
    t = float(t0) + np.arange(len(a)) / fs
    return AccelerationRecord(t=t, a=a, fs=float(fs), source=str(source), fmt=fmt, channel=channel,
                              unit_in_file=unit, scale_to_si=scale, meta=meta, channels=tuple(channels))


def check_fs_agrees(source, fs_file, where, fs_given, given_by="was given"):
    """Refuse a sample rate given by the caller that disagrees with the one the file states."""
    if fs_given is not None and abs(float(fs_file) - float(fs_given)) > 1e-3 * float(fs_given):
        raise InputError(source, "sample rate", f"{where} says {fs_file:.6g} Hz but {float(fs_given):.6g} Hz "
                         f"{given_by}: they disagree")


@dataclass(frozen=True)
class Channel:
    """One signal an export holds, loaded on demand.

    ``load()`` returns ``(t0 [s], values as in the file, fs [Hz], unit key, meta, where)`` where
    ``where`` says where the sample rate came from ("the header", "the time column", "the caller").
    ``candidate`` is False for signals that are not acceleration (a force reference, an index
    column): they can be chosen by name but are never picked by default.
    """

    name: str
    candidate: bool
    load: Callable[[], tuple]
    aliases: tuple = ()


class ChannelChoiceError(InputError):
    """Several acceleration channels and none chosen; ``channels`` lists their names."""

    def __init__(self, source, channels, reason):
        self.channels = list(channels)
        super().__init__(source, "channel", reason)


def channel_list(channels) -> str:
    """``1 'ax [g]', 2 'ay [g]'``: channels numbered as ``channel:`` / ``--channel`` count them."""
    return ", ".join(f"{i} {c.name!r}" for i, c in enumerate(channels, 1))


def _plain(name: str) -> str:
    return " ".join(re.sub(r"[\[(][^\])]*[\])]", " ", name).split()).lower()


def select_channel(source, channels, choice) -> int:
    """Index (0-based) of the channel chosen by ``choice``: a name as written in the file, or a
    1-based number; None picks the only acceleration channel.

    Raises
    ------
    ChannelChoiceError
        More than one acceleration channel and no choice.
    InputError
        ``choice`` names no channel of the file.
    """
    if choice is None or str(choice).strip() == "":
        cand = [i for i, c in enumerate(channels) if c.candidate]
        if len(cand) == 1:
            return cand[0]
        if not cand:
            return 0  # not acceleration: its own load() says why
        held = [channels[i] for i in cand]
        raise ChannelChoiceError(source, [c.name for c in held],
                                 f"{len(cand)} acceleration channels and none chosen: {channel_list(held)}; "
                                 "choose one (channel: in supplier.yaml, --channel on the command line) "
                                 "by name or number")
    text = str(choice).strip()
    if re.fullmatch(r"[0-9]+", text):
        i = int(text)
        if 1 <= i <= len(channels):
            return i - 1
        raise InputError(source, "channel", f"channel number {i} is out of range: the file holds "
                         f"{len(channels)} channel(s): {channel_list(channels)}")
    for test in (lambda c: c.name == text, lambda c: text in c.aliases,
                 lambda c: c.name.lower() == text.lower() or _plain(c.name) == _plain(text)):
        hits = [i for i, c in enumerate(channels) if test(c)]
        if len(hits) == 1:
            return hits[0]
        if len(hits) > 1:
            raise InputError(source, "channel", f"channel {text!r} matches {len(hits)} channels: "
                             f"{channel_list([channels[i] for i in hits])}; choose by number")
    raise InputError(source, "channel", f"no channel {text!r} in the file; it holds: {channel_list(channels)}")


def _resolve_unit(source, in_file, given):
    if in_file and given and canonical_unit(source, in_file) != given:
        raise InputError(source, "units", f"the file says {in_file!r} but {given!r} was given: they disagree")
    if in_file:
        return canonical_unit(source, in_file)
    if given:
        if given not in UNIT_SCALE:
            raise InputError(source, "units", f"unknown unit {given!r}")
        return given
    raise InputError(source, "units", "the file does not state the acceleration unit; "
                     "give it (--units m/s^2, g or mm/s^2)")


def _read_plain(body, delim, dec, ncol):
    """The table by ``numpy.loadtxt`` if the body holds only plain numbers and separators, else None."""
    if dec == ",":
        if "." in body:
            return None
        body = body.replace(",", ".")  # never the field separator when the decimal is a comma
    if not body.isascii() or body.encode("ascii").translate(None, _PLAIN_BYTES + delim.encode("ascii")):
        return None
    try:
        return np.loadtxt(io.StringIO(body), dtype=float, delimiter=None if delim == " " else delim,
                          comments=None, usecols=None if ncol is None else range(ncol), ndmin=2)
    except ValueError:  # an empty field, a short row, a malformed number: pandas reads it
        return None


def _read_pandas(source, body, delim, dec, ncol):
    import pandas as pd

    try:
        frame = pd.read_csv(io.StringIO(body), sep=r"\s+" if delim == " " else delim, decimal=dec, header=None,
                            dtype=float, engine="c", skip_blank_lines=True, comment=None,
                            usecols=None if ncol is None else range(ncol))
    except (ValueError, pd.errors.ParserError) as exc:
        msg = _first_bad_field(body, delim, dec, ncol) or (str(exc).splitlines()[0] if str(exc) else
                                                           type(exc).__name__)
        raise InputError(source, "data", f"non-numeric or malformed row ({msg})") from None
    return frame.to_numpy()


#: Field texts pandas reads as a missing value (its defaults): not the field a refusal names.
_NA_TEXT = frozenset({"", "#N/A", "#N/A N/A", "#NA", "-1.#IND", "-1.#QNAN", "-NaN", "-nan", "1.#IND", "1.#QNAN",
                      "<NA>", "N/A", "NA", "NULL", "NaN", "None", "n/a", "nan", "null"})


def _first_bad_field(body, delim, dec, ncol):
    """Where a body ``pandas.read_csv`` refused goes wrong, for the message: the first field that is no
    number (or a row longer than the first), as ``"data row N, column J: 'text' is not a number"``;
    None if no such field is found (quoted fields are not split here)."""
    d = re.escape(dec)
    number = re.compile(rf"\s*[-+]?(?:\d+(?:{d}\d*)?|{d}\d+)(?:[eE][-+]?\d+)?\s*|\s*[-+]?(?i:inf(?:inity)?)\s*")
    width = None
    rows = (ln for ln in body.split("\n") if ln.strip(" \t\r"))
    for n, line in enumerate(rows, 1):
        line = line.rstrip("\r")
        fields = line.split() if delim == " " else line.split(delim)
        width = width or len(fields)
        if ncol is None and len(fields) > width:
            return f"data row {n} has {len(fields)} fields, the first row {width}"
        for j, text in enumerate(fields[:ncol], 1):
            if text not in _NA_TEXT and not number.fullmatch(text):
                return f"data row {n}, column {j}: {text[:40]!r} is not a number"
    return None


def read_table(source, body, delim, dec, ncol=None) -> np.ndarray:
    """The numeric rows of an export's data section as a (rows, columns) float array.

    ``delim`` is the field separator (one character, or ``" "`` for runs of spaces and tabs),
    ``dec`` the decimal symbol (``"."`` or ``","``, never the same as ``delim``); with ``ncol``, the
    first ``ncol`` fields of each row. A body of plain numbers and separators (what instruments
    write) is read by ``numpy.loadtxt``; anything else (quotes, missing-value texts such as ``NaN`` or an
    empty field, short rows) by ``pandas.read_csv``, imported only then, with its rules: a short row
    and the missing-value texts read as NaN, which the value checks refuse naming the row. Both
    round correctly, so a file gives the same values either way.

    Raises
    ------
    InputError
        A row that is not numeric or is malformed (field ``data``).
    """
    if delim not in (",", ";", "\t", " ") or dec not in (".", ",") or delim == dec:
        raise ValueError(f"unsupported separator {delim!r} with decimal {dec!r}")
    table = _read_plain(body, delim, dec, ncol)
    if table is None:
        table = _read_pandas(source, body, delim, dec, ncol)
    return np.asfortranarray(table)
