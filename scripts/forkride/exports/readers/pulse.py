"""B&K PULSE LabShop ASCII exports: ``Key:<TAB>Value`` header, then ``index<TAB>x<TAB>y`` rows.

Several signals sharing one x axis are exported as further y columns (``index<TAB>x<TAB>y1<TAB>y2``);
their names (``Channel``) and units (``SignalUnit``) are then tab-separated lists in the header,
one entry per y column (a single unit applies to all).
"""

from __future__ import annotations

import re

from forkride.errors import InputError
from forkride.exports.readers._common import (MAX_SAMPLES, Channel, _check_values, _fs_from_time, _resolve_unit,
                                              read_table, snap_sample_rate)


def _check_pulse_size(source, head_text, size):
    """Refuse an ``X-Axis size`` the file cannot hold, from the header alone, before reading data."""
    m = re.search(r"^X-Axis size:\t?\s*([0-9]+)\s*$", head_text, flags=re.M)
    if m:
        n = int(m.group(1))
        # each row "i<TAB>x<TAB>y\n" takes at least 6 bytes
        if n > MAX_SAMPLES or n * 6 > size:
            raise InputError(source, "X-Axis size", f"{n} samples cannot be in a file of {size} bytes")


def _read_pulse(source, text, units) -> tuple[list[Channel], dict]:
    lines = text.splitlines()
    hdr = {}
    start = None
    for i, ln in enumerate(lines):
        m = re.match(r"^([^\t:]+):\t?(.*)$", ln)
        if m and not re.match(r"^\s*[-+0-9]", ln):
            hdr[m.group(1).strip()] = m.group(2).strip(" \r\n")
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
    if start is None:
        raise InputError(source, "data", "no data rows (header only)")
    data = read_table(source, "\n".join(lines[start:]), "\t", dec)
    if data.shape[1] < 2:
        raise InputError(source, "data", "rows need index, x and y columns")
    if data.shape[0] != int(n_hdr):
        raise InputError(source, "X-Axis size", f"header says {int(n_hdr)} samples, the file has {data.shape[0]}")
    n_y = max(1, data.shape[1] - 2)
    first_y = data.shape[1] - n_y
    t = data[:, first_y - 1] * x_scale if first_y >= 2 else None
    fs = snap_sample_rate(1.0 / delta)
    x0 = num("X-Axis first value") * x_scale if "X-Axis first value" in hdr else 0.0

    def entries(key):
        vals = [v.strip() for v in hdr.get(key, "").split("\t")]
        if len(vals) == n_y:
            return vals
        if n_y > 1 and len(vals) > 1:
            raise InputError(source, key, f"{len(vals)} entries for {n_y} signal columns")
        return [hdr.get(key, "").strip()] * n_y

    names = entries("Channel")
    if n_y > 1 and len(set(names)) < n_y:
        names = [f"{nm} ({j + 1})".strip() if nm else f"signal {j + 1}" for j, nm in enumerate(names)]
    unit_texts = entries("SignalUnit")

    def loader(j):
        def load():
            unit = _resolve_unit(source, unit_texts[j], units)
            a = data[:, first_y + j]
            _check_values(source, a)
            if t is not None:
                _fs_from_time(source, t)
            return x0, a, fs, unit, {}, "the header"
        return load

    return [Channel(name=names[j], candidate=True, load=loader(j)) for j in range(n_y)], meta
