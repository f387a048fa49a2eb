"""Delimited text exports: comma, semicolon, tab or white-space separated; header lines; decimal
comma; a time column, or a sample rate in the header or from the caller; units in the header."""

from __future__ import annotations

import io
import re

from forkride.errors import InputError
from forkride.exports.readers._common import (_check_fs, _check_values, _fs_from_time, _make_record, _resolve_unit,
                                      snap_sample_rate)
from forkride.contracts import AccelerationRecord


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
