"""Delimited text exports: comma, semicolon, tab or white-space separated; header lines; decimal
comma; a time column, or a sample rate in the header or from the caller; units in the header."""

from __future__ import annotations

import csv
import re
from itertools import islice

from forkride.errors import InputError
from forkride.exports.readers._common import (MIN_SAMPLES, Channel, _check_values, _fs_from_time, _resolve_unit, canonical_unit,
                                              read_table, snap_sample_rate)


_FS_KEY = re.compile(r"^\s*#?\s*(sample[ _-]?rate|sampling[ _-]?(rate|frequency)|sample[ _-]?frequency|fs)"
                     r"\s*(\[\s*(k?hz)\s*\])?(?:\s*[:=;,\t]\s*|\s+)([-+0-9.,eE]+)\s*(k?hz)?\s*$", re.I)
_DT_KEY = re.compile(r"^\s*#?\s*(sample[ _-]?interval|delta[ _-]?t|dt|time[ _-]?step)"
                     r"\s*(\[\s*([muµ]?s)\s*\])?(?:\s*[:=;,\t]\s*|\s+)([-+0-9.,eE]+)\s*([muµ]?s)?\s*$", re.I)
_UNIT_KEY = re.compile(r"^\s*#?\s*(units?|acceleration[ _-]?units?|signal[ _-]?unit|y[ _-]?unit)"
                       r"\s*[:=;,\t]\s*(.+?)\s*$", re.I)
_BRACKET = re.compile(r"[\[(]([^\])]+)[\])]")
_TIME_NAMES = re.compile(r"^\s*(time|t|zeit|temps|tiempo|x)(_s|_ms)?\b", re.I)
#: Unit written as a column-name suffix, as this project's own result tables do (``seat_acc_m_s2``).
_SUFFIX_UNIT = {"_m_s2": "m/s^2", "_mm_s2": "mm/s^2", "_g": "g"}
_INDEX_NAMES = re.compile(r"^\s*(index|idx|sample|samples|nr|no|n|#|point)\s*$", re.I)


def _number(text: str) -> float:
    return float(text.strip().replace(",", "."))


def _split(line: str, delim: str) -> list[str]:
    """The fields of a line, each stripped; quoted fields (as spreadsheets and pandas' ``QUOTE_ALL`` write
    them, a separator inside quotes included) without their quotes."""
    if '"' not in line:
        return [f.strip() for f in line.split(delim)]
    return [f.strip() for f in next(csv.reader([line.strip()], delimiter=delim, skipinitialspace=True), [])]


def _unquote(line: str, delim) -> str:
    """A header line with its quoted fields unquoted, rejoined by the separator."""
    return delim.join(_split(line, delim)) if delim and delim != " " and '"' in line else line


def _numeric_layout(line: str):
    """(delimiter, decimal, n fields) if ``line`` is a row of numbers, else None.

    The decimal is None when no field has a fractional part ("0;0"), which fits either symbol. Fields may
    be quoted.
    """
    s = line.strip()
    if not s:
        return None
    for delim in ("\t", ";", ","):
        if delim in s:
            fields = _split(s, delim)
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
    s = s[1:-1].strip() if len(s) > 1 and s[0] == s[-1] == '"' else s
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


def _refuse_transposed(source, rows: list[str], *, labelled: bool) -> None:
    """Refuse a transposed export: the samples across a few rows instead of down columns.

    A spreadsheet that holds the record in a row (or a table transposed before saving) writes one
    line of thousands of values, with its label in the first cell or without one. Read as columns,
    that is one sample of thousands of channels; the refusal says what the file holds instead.
    ``rows``: the file's non-blank lines from its first numeric row (``labelled``: all of them, none
    being numeric throughout, for rows whose first cell is a label).
    """
    if not rows or len(rows) >= MIN_SAMPLES:
        return
    widths = []
    for line in rows:
        if labelled:
            delim = next((d for d in ("\t", ";", ",") if d in line), None)
            fields = _split(line, delim)[1:] if delim else []
            if fields and fields[-1] == "":
                fields = fields[:-1]
            lay = _numeric_layout(delim.join(fields)) if len(fields) >= MIN_SAMPLES else None
            if lay is None or lay[0] != delim:
                continue
            widths.append(lay[2])
        else:
            lay = _numeric_layout(line)
            if lay is None:
                return  # numeric rows interrupted: not this fault
            widths.append(lay[2])
    if not widths or max(widths) < MIN_SAMPLES:
        return
    what = "one row" if len(widths) == 1 else f"{len(widths)} rows"
    label = " after a label" if labelled else ""
    raise InputError(source, "data", f"the file holds {what} of {max(widths)} values{label} and no samples in "
                     "columns (a transposed export?): export the samples down a column, one row per sample")


def _read_delimited(source, text, fs_hz, units) -> tuple[list[Channel], dict]:
    """The signal columns of a delimited export as channels (every column but the time column)."""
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
        _refuse_transposed(source, [ln for ln in lines[:5000] if ln.strip()], labelled=True)
        if any(_numeric_layout(ln) for ln in lines[:5000]):
            raise InputError(source, "data", "numeric rows are interrupted by non-numeric ones")
        raise InputError(source, "data", "no numeric data rows (header only, or not a data export)")
    delim, dec, ncol = layout
    if ncol >= MIN_SAMPLES:
        _refuse_transposed(source, list(islice((ln for ln in lines[start:] if ln.strip()), MIN_SAMPLES)),
                           labelled=False)
    header = [_unquote(ln, delim) for ln in lines[:start]]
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
    rates = []  # (Hz, header line)
    unit_in_file = None
    for ln in header:
        m = _FS_KEY.match(ln)
        if m:
            v = _number(m.group(5))
            if "k" in ((m.group(4) or "") + (m.group(6) or "")).lower():
                v *= 1e3
            rates.append((v, ln.strip()))
            continue
        m = _DT_KEY.match(ln)
        if m:
            v = _number(m.group(4))
            prefix = ((m.group(3) or "") + (m.group(5) or "")).lower()[:1]
            v *= {"m": 1e-3, "u": 1e-6, "µ": 1e-6}.get(prefix, 1.0)
            if v > 0:
                rates.append((1.0 / v, ln.strip()))
            continue
        m = _UNIT_KEY.match(ln)
        if m:
            unit_in_file = m.group(2).split(delim)[0] if delim else m.group(2)
    fs_header = rates[0][0] if rates else None
    for v, ln in rates[1:]:
        if abs(v - fs_header) > 1e-6 * fs_header:
            raise InputError(source, "sample rate", f"the header states {fs_header:.6g} Hz ({rates[0][1]!r}) and "
                             f"{v:.6g} Hz ({ln!r}): they disagree")

    # Columns: the time column by name (or the first of two or more unnamed ones); every other
    # column is a channel, an acceleration candidate unless its unit says otherwise
    time_col = None
    if names:
        lower = [nm.strip().lower() for nm in names]
        for j, nm in enumerate(names):
            if _TIME_NAMES.match(nm) and not (lower[j] == "x" and {"y", "z"} <= set(lower)):
                time_col = j
                break
    elif ncol >= 2:
        time_col = 0
    time_scale = 1.0
    if time_col is not None and names:
        bt = _BRACKET.search(names[time_col])
        if bt and bt.group(1).strip().lower() not in ("s", "sec", "ms"):
            raise InputError(source, "time", f"unknown time unit {bt.group(1)!r}")
        if (bt and bt.group(1).strip().lower() == "ms") or names[time_col].strip().lower().endswith("_ms"):
            time_scale = 1e-3

    def column_unit(j):
        if not names:
            return unit_in_file, True
        br = _BRACKET.search(names[j])
        if br:
            try:
                canonical_unit(source, br.group(1))
            except InputError:
                return br.group(1), False
            return br.group(1), True
        low = names[j].strip().lower()
        for suffix, unit in _SUFFIX_UNIT.items():
            if low.endswith(suffix):
                return unit, True
        if re.search(r"_(m|n|v|rad|mm|pa|k)$", low):  # a displacement, force, voltage ... column
            return None, False
        return unit_in_file, not _INDEX_NAMES.match(names[j])

    body = "\n".join(lines[start:])
    frame_cache = {}

    def data():
        if "d" not in frame_cache:
            # one column without a separator in its rows: ";" splits nothing, as it did before
            frame_cache["d"] = read_table(source, body, delim if delim else ";", dec, ncol)
        return frame_cache["d"]

    def loader(j, unit_text):
        def load():
            unit = _resolve_unit(source, unit_text, units)
            d = data()
            a = d[:, j]
            _check_values(source, a)
            if time_col is not None:
                t = d[:, time_col] * time_scale
                fs = _fs_from_time(source, t)
                if fs_header is not None and abs(fs - fs_header) > 1e-3 * fs:
                    raise InputError(source, "sample rate", f"header says {fs_header:.6g} Hz, "
                                     f"the time column {fs:.6g} Hz: they disagree")
                return t[0], a, fs, unit, {}, "the time column"
            if fs_header is not None:
                return 0.0, a, snap_sample_rate(float(fs_header)), unit, {}, "the header"
            if fs_hz is None:
                raise InputError(source, "sample rate", "no time column and no sample rate in the header; "
                                 "give it (--fs)")
            return 0.0, a, snap_sample_rate(float(fs_hz)), unit, {}, "the caller"
        return load

    channels = []
    for j in range(ncol):
        if j == time_col:
            continue
        unit_text, candidate = column_unit(j)
        name = names[j] if names else ("" if ncol - (time_col is not None) == 1 else f"column {j + 1}")
        channels.append(Channel(name=name, candidate=candidate, load=loader(j, unit_text)))
    if not channels:
        raise InputError(source, "data", "only a time column: no signal column")
    return channels, meta
