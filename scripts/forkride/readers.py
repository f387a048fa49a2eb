"""Accelerometer exports in, one :class:`~forkride.records.AccelerationRecord` out.

Formats (domain notes, section 3), chosen by content, not by file extension:

- ``delimited``: comma, semicolon, tab (or white-space) separated text; header lines; decimal
  comma; a time column, or a sample rate in the header or from the caller; units in the header;
- ``pulse``: B&K PULSE LabShop ASCII, ``Key:<TAB>Value`` header then ``index<TAB>x<TAB>y`` rows;
- ``uff58`` / ``uff58b``: UFF dataset 58 time records, ASCII or binary, through pyuff.

Every problem a user can cause raises :class:`~forkride.errors.InputError` (file, field, reason).
"""

from __future__ import annotations

import io
import os
import re
from pathlib import Path

import numpy as np

from forkride.bounce import UNIT_SCALE
from forkride.errors import InputError
from forkride.records import AccelerationRecord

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

_UNIT_ALIASES = {
    "m/s^2": "m/s^2", "m/s2": "m/s^2", "m/s²": "m/s^2", "m/s**2": "m/s^2", "ms^-2": "m/s^2",
    "ms-2": "m/s^2", "m s^-2": "m/s^2", "m*s^-2": "m/s^2", "m/s/s": "m/s^2", "m/sec^2": "m/s^2",
    "g": "g", "gn": "g", "g0": "g", "g_n": "g",
    "mm/s^2": "mm/s^2", "mm/s2": "mm/s^2", "mm/s²": "mm/s^2", "mm/s**2": "mm/s^2", "mms^-2": "mm/s^2",
}


def canonical_unit(source, text: str) -> str:
    """The unit key of :data:`forkride.bounce.UNIT_SCALE` for a unit as spelt in a file."""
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


def _make_record(source, fmt, t0, a_file, fs, unit, channel, meta):
    _check_fs(source, fs, "the file")
    scale = UNIT_SCALE[unit]
    a = np.asarray(a_file, dtype=float) * scale
    t = float(t0) + np.arange(len(a)) / fs
    return AccelerationRecord(t=t, a=a, fs=float(fs), source=str(source), fmt=fmt, channel=channel,
                              unit_in_file=unit, scale_to_si=scale, meta=meta)


def _resolve_unit(source, in_file, given):
    if in_file and given and canonical_unit(source, in_file) != given:
        raise InputError(source, "units", f"the file says {in_file!r} but {given!r} was given")
    if in_file:
        return canonical_unit(source, in_file)
    if given:
        if given not in UNIT_SCALE:
            raise InputError(source, "units", f"unknown unit {given!r}")
        return given
    raise InputError(source, "units", "the file does not state the acceleration unit; "
                     "give it (--units m/s^2, g or mm/s^2)")


# --------------------------------------------------------------------------------------------- #
# format detection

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


# --------------------------------------------------------------------------------------------- #
# delimited text

_FS_KEY = re.compile(r"^\s*#?\s*(sample[ _-]?rate|sampling[ _-]?(rate|frequency)|sample[ _-]?frequency|fs)"
                     r"\s*(\[\s*(k?hz)\s*\])?\s*[:=;,\t]\s*([-+0-9.,eE]+)\s*(k?hz)?\s*$", re.I)
_DT_KEY = re.compile(r"^\s*#?\s*(sample[ _-]?interval|delta[ _-]?t|dt|time[ _-]?step)"
                     r"\s*(\[\s*(m?s)\s*\])?\s*[:=;,\t]\s*([-+0-9.,eE]+)\s*(m?s)?\s*$", re.I)
_UNIT_KEY = re.compile(r"^\s*#?\s*(units?|acceleration[ _-]?units?|signal[ _-]?unit|y[ _-]?unit)"
                       r"\s*[:=;,\t]\s*(.+?)\s*$", re.I)
_BRACKET = re.compile(r"[\[(]([^\])]+)[\])]")
_TIME_NAMES = re.compile(r"^\s*(time|t|zeit|temps|tiempo|x)\b", re.I)


def _number(text: str) -> float:
    return float(text.strip().replace(",", "."))


def _numeric_layout(line: str):
    """(delimiter, decimal, n fields) if ``line`` is a row of numbers, else None.

    The decimal is None when no field has a fractional part ("0;0"), which fits either symbol.
    """
    s = line.strip()
    if not s:
        return None
    for delim in ("\t", ";", ","):
        if delim in s:
            fields = [f.strip() for f in s.split(delim)]
            if fields and fields[-1] == "":
                fields = fields[:-1]  # trailing separator, as some loggers write
            for dec in ((".", ",") if delim != "," else (".",)):
                try:
                    [float(f.replace(",", ".")) if dec == "," else float(f) for f in fields]
                except ValueError:
                    continue
                if not any(dec in f for f in fields):
                    dec = None if delim != "," else "."
                return delim, dec, len(fields)
            return None
    if len(s.split()) > 1:  # white-space separated columns, as some loggers write
        fields = s.split()
        for dec in (".", ","):
            try:
                [float(f.replace(",", ".")) if dec == "," else float(f) for f in fields]
            except ValueError:
                continue
            return " ", (dec if any(dec in f for f in fields) else None), len(fields)
        return None
    for dec in (".", ","):
        try:
            float(s.replace(",", ".") if dec == "," else s)
        except ValueError:
            continue
        if dec == "." and "," in s:
            return None
        return None, (dec if dec in s else None), 1
    return None


def _same_layout(a, b):
    return b is not None and a[0] == b[0] and a[2] == b[2] and (a[1] is None or b[1] is None or a[1] == b[1])


def _read_delimited(source, text, fs_hz, units) -> AccelerationRecord:
    lines = text.splitlines()
    start = layout = None
    for i, line in enumerate(lines[:5000]):
        lay = _numeric_layout(line)
        if lay is None:
            continue
        follow = [ln for ln in lines[i + 1:i + 4] if ln.strip()]
        if all(_same_layout(lay, _numeric_layout(ln)) for ln in follow):
            start, layout = i, lay
            if lay[1] is None:  # rows of whole numbers first: take the decimal from later rows
                decs = (_numeric_layout(ln) for ln in lines[i + 1:i + 2000])
                dec = next((d[1] for d in decs if d is not None and d[1] is not None), ".")
                layout = (lay[0], dec, lay[2])
            break
    if start is None:
        if any(_numeric_layout(ln) for ln in lines[:5000]):
            raise InputError(source, "data", "numeric rows are interrupted by non-numeric ones")
        raise InputError(source, "data", "no numeric data rows (header only, or not a data export)")
    delim, dec, ncol = layout
    header = lines[:start]
    if delim == "," and ncol == 2 and header and "," not in header[-1] and header[-1].strip():
        # "0,125" under a one-name column header is one value with a decimal comma, not two
        delim, dec, ncol = None, ",", 1
    names = []
    if header:
        last = header[-1]
        if delim == " ":  # "time [s]  acc [g]": a unit in brackets belongs to the name before it
            parts = []
            for tok in last.split():
                if parts and tok[:1] in "[(":
                    parts[-1] += " " + tok
                else:
                    parts.append(tok)
        else:
            parts = last.split(delim) if delim else [last]
        parts = [p.strip().strip('"').strip("'").strip() for p in parts]
        if len(parts) >= ncol and not _UNIT_KEY.match(last):
            names = parts[:ncol]
    meta = {"header": "\n".join(header)[:4000]}

    # Header values: sample rate, units, decimal symbol
    fs_header = None
    unit_in_file = None
    for ln in header:
        m = _FS_KEY.match(ln)
        if m:
            v = _number(m.group(5))
            if "k" in ((m.group(4) or "") + (m.group(6) or "")).lower():
                v *= 1e3
            fs_header = v
            continue
        m = _DT_KEY.match(ln)
        if m:
            v = _number(m.group(4))
            if ((m.group(3) or "") + (m.group(5) or "")).lower().startswith("m"):
                v *= 1e-3
            if v > 0:
                fs_header = 1.0 / v
            continue
        m = _UNIT_KEY.match(ln)
        if m:
            unit_in_file = m.group(2).split(delim)[0] if delim else m.group(2)

    # Columns: time column by name or by position, acceleration the last non-time column
    time_col = None
    if names:
        for j, nm in enumerate(names):
            if _TIME_NAMES.match(nm):
                time_col = j
                break
    elif ncol >= 2:
        time_col = 0
    acc_col = ncol - 1 if time_col != ncol - 1 else ncol - 2
    if names:
        for j, nm in enumerate(names):
            if j != time_col and re.search(r"acc|vib|ch|z\b", nm, re.I):
                acc_col = j
                break
        br = _BRACKET.search(names[acc_col])
        if br:
            unit_in_file = br.group(1)
        if time_col is not None:
            bt = _BRACKET.search(names[time_col])
            if bt and bt.group(1).strip().lower() not in ("s", "sec", "ms"):
                raise InputError(source, "time", f"unknown time unit {bt.group(1)!r}")
    unit = _resolve_unit(source, unit_in_file, units)

    body = "\n".join(lines[start:])
    import pandas as pd

    try:
        sep = r"\s+" if delim == " " else delim if delim else ";"
        frame = pd.read_csv(io.StringIO(body), sep=sep, decimal=dec, header=None,
                            dtype=float, engine="c", skip_blank_lines=True, comment=None,
                            usecols=range(ncol))
    except (ValueError, pd.errors.ParserError) as exc:
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(source, "data", f"non-numeric or malformed row ({msg})") from None
    data = frame.to_numpy()
    a = data[:, acc_col]
    _check_values(source, a)
    if time_col is not None:
        t = data[:, time_col]
        if names and _BRACKET.search(names[time_col]) and \
                _BRACKET.search(names[time_col]).group(1).strip().lower() == "ms":
            t = t * 1e-3
        fs = _fs_from_time(source, t)
        if fs_header is not None and abs(fs - fs_header) > 1e-3 * fs:
            raise InputError(source, "sample rate", f"header says {fs_header:.6g} Hz, "
                             f"the time column {fs:.6g} Hz")
        t0 = t[0]
        where = "the time column"
    else:
        fs = fs_header if fs_header is not None else fs_hz
        if fs is None:
            raise InputError(source, "sample rate", "no time column and no sample rate in the header; "
                             "give it (--fs)")
        if fs_header is not None and fs_hz is not None and abs(fs_header - fs_hz) > 1e-3 * fs_hz:
            raise InputError(source, "sample rate", f"header says {fs_header:.6g} Hz but "
                             f"{float(fs_hz):.6g} Hz was given")
        fs = snap_sample_rate(float(fs))
        t0 = 0.0
        where = "the header" if fs_header is not None else "the caller"
    _check_fs(source, fs, where)
    channel = names[acc_col] if names else ""
    return _make_record(source, "delimited", t0, a, fs, unit, channel, meta)


# --------------------------------------------------------------------------------------------- #
# B&K PULSE LabShop ASCII

def _check_pulse_size(source, head_text, size):
    """Refuse an ``X-Axis size`` the file cannot hold, from the header alone, before reading data."""
    m = re.search(r"^X-Axis size:\t?\s*([0-9]+)\s*$", head_text, flags=re.M)
    if m:
        n = int(m.group(1))
        # each row "i<TAB>x<TAB>y\n" takes at least 6 bytes
        if n > MAX_SAMPLES or n * 6 > size:
            raise InputError(source, "X-Axis size", f"{n} samples cannot be in a file of {size} bytes")


def _read_pulse(source, text, units) -> AccelerationRecord:
    lines = text.splitlines()
    hdr = {}
    start = None
    for i, ln in enumerate(lines):
        m = re.match(r"^([^\t:]+):\t?(.*)$", ln)
        if m and not re.match(r"^\s*[-+0-9]", ln):
            hdr[m.group(1).strip()] = m.group(2).strip()
            continue
        if ln.strip():
            start = i
            break
    meta = {k: v for k, v in hdr.items()}
    if hdr.get("Overrun", "").strip().lower() in ("true", "yes", "1"):
        raise InputError(source, "Overrun", "the record is flagged as overloaded (Overrun: True)")
    dec = hdr.get("Decimal Symbol", ".") or "."
    if dec not in (".", ","):
        raise InputError(source, "Decimal Symbol", f"unsupported decimal symbol {dec!r}")

    def num(key):
        if key not in hdr:
            raise InputError(source, key, "missing from the PULSE header")
        try:
            return float(hdr[key].replace(dec, "."))
        except ValueError:
            raise InputError(source, key, f"not a number: {hdr[key]!r}") from None

    n_hdr = num("X-Axis size")
    if n_hdr != int(n_hdr) or n_hdr < 1:
        raise InputError(source, "X-Axis size", f"not a positive whole number: {hdr['X-Axis size']!r}")
    # Each row "i<TAB>x<TAB>y\n" takes at least 6 characters: a larger count cannot be in the file.
    if n_hdr > MAX_SAMPLES or n_hdr * 6 > len(text):
        raise InputError(source, "X-Axis size", f"{int(n_hdr)} samples cannot be in a file of "
                         f"{len(text)} characters")
    x_unit = hdr.get("X-Axis unit", "s").strip().lower()
    if x_unit not in ("s", "ms"):
        raise InputError(source, "X-Axis unit", f"{hdr.get('X-Axis unit')!r} is not a time axis")
    x_scale = 1e-3 if x_unit == "ms" else 1.0
    delta = num("X-Axis delta") * x_scale
    if not delta > 0:
        raise InputError(source, "X-Axis delta", f"must be positive, got {hdr['X-Axis delta']!r}")
    unit = _resolve_unit(source, hdr.get("SignalUnit", ""), units)
    if start is None:
        raise InputError(source, "data", "no data rows (header only)")
    import pandas as pd

    try:
        frame = pd.read_csv(io.StringIO("\n".join(lines[start:])), sep="\t", decimal=dec, header=None,
                            dtype=float, engine="c", skip_blank_lines=True)
    except (ValueError, pd.errors.ParserError) as exc:
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise InputError(source, "data", f"non-numeric or malformed row ({msg})") from None
    data = frame.to_numpy()
    if data.shape[1] < 2:
        raise InputError(source, "data", "rows need index, x and y columns")
    if data.shape[0] != int(n_hdr):
        raise InputError(source, "X-Axis size", f"header says {int(n_hdr)} samples, the file has {data.shape[0]}")
    a = data[:, -1]
    _check_values(source, a)
    t = data[:, -2] * x_scale if data.shape[1] >= 3 else None
    if t is not None:
        _fs_from_time(source, t)
    fs = snap_sample_rate(1.0 / delta)
    x0 = num("X-Axis first value") * x_scale if "X-Axis first value" in hdr else 0.0
    return _make_record(source, "pulse", x0, a, fs, unit, hdr.get("Channel", ""), meta)


# --------------------------------------------------------------------------------------------- #
# UFF 58 / 58b

def _read_uff(source, size, head, fmt, units) -> AccelerationRecord:
    # Check the announced size (record 7, field 2) before pyuff allocates and reads it.
    try:
        first = head.split(b"\n", 12)
        rec7 = first[8].decode("ascii")
        num_pts = int(rec7[10:20])  # Format(3I10, 3E13.5): field 2 is columns 11-20
        n_bytes = int(first[1].decode("ascii").split()[4]) if fmt == "uff58b" else 0
    except (IndexError, ValueError, UnicodeDecodeError):
        raise InputError(source, "UFF header", "dataset 58 header is truncated or malformed") from None
    if n_bytes > size:
        raise InputError(source, "num_pts", f"the header announces {n_bytes} data bytes, the file has "
                         f"{size} bytes in all: truncated")
    # narrowest encodings the format allows: float32 in 58b, E13.5 fields in ASCII 58
    min_bytes_per_value = 4 if fmt == "uff58b" else 13
    if num_pts < 1 or num_pts > MAX_SAMPLES or num_pts * min_bytes_per_value > size:
        raise InputError(source, "num_pts", f"{num_pts} samples cannot be in a file of {size} bytes "
                         "(truncated, or a damaged header)")
    import pyuff

    try:
        sets = pyuff.UFF(source).read_sets()
    except Exception as exc:  # pyuff raises bare Exceptions and struct/numpy errors on damage
        raise InputError(source, "UFF", f"cannot be parsed ({type(exc).__name__}: {exc})") from None
    if isinstance(sets, dict):  # pyuff returns a dict, not a list, for a one-set file
        sets = [sets]
    time_sets = [s for s in sets if s.get("type") == 58 and s.get("func_type") == 1]
    if not time_sets:
        if not any(st.get("type") == 58 for st in sets):
            raise InputError(source, "UFF", "dataset 58 could not be read: the file is truncated or damaged")
        raise InputError(source, "func_type", "no dataset 58 time response (function type 1) in the file")
    ds = time_sets[0]
    n_read = len(np.atleast_1d(ds.get("data", [])))
    if n_read != int(ds.get("num_pts", n_read)):
        raise InputError(source, "num_pts", f"the header announces {ds.get('num_pts')} samples, the file has "
                         f"{n_read}: truncated")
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
    unit = _resolve_unit(source, "" if label.upper() == "NONE" else label, units)
    inc = float(ds.get("abscissa_inc") or 0.0)
    if ds.get("abscissa_spacing") == 0 or not inc > 0:
        x = np.asarray(ds["x"], dtype=float)
        fs = _fs_from_time(source, x)
    else:
        fs = snap_sample_rate(1.0 / inc)
    x0 = float(ds.get("abscissa_min") or 0.0)
    meta = {"id1": str(ds.get("id1", "")), "rsp_dir": str(ds.get("rsp_dir", "")),
            "abscissa_inc": repr(inc)}
    return _make_record(source, fmt, x0, y, fs, unit, str(ds.get("id2", "")).strip(), meta)
