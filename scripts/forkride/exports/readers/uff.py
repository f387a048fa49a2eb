"""UFF dataset 58 time records, ASCII (58) and binary (58b), through pyuff."""

from __future__ import annotations

import numpy as np

from forkride.errors import InputError
from forkride.exports.readers._common import (MAX_SAMPLES, _check_values, _fs_from_time, _make_record, _resolve_unit,
                                      snap_sample_rate)
from forkride.contracts import AccelerationRecord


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
