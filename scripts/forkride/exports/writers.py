"""Writers for every export format the readers accept: demo data and round-trip tests.

Each writer produces what the corresponding instrument software writes (see the domain notes,
section 3), so a file written here and read back by :func:`forkride.exports.readers.read` exercises the
same code path as a supplier's export. A writer takes one record, or several records sharing one time
axis (a test-track ride's seat-base and seat-pad channels): each is then a channel named by its
``channel`` (a column, a PULSE y column, a UFF dataset 58 record).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from forkride.contracts import UNIT_SCALE, AccelerationRecord

#: Significant digits of exported values: 9 keeps 24-bit data and 1/fs time steps exact enough.
DIGITS = 9

#: How each unit is spelt in PULSE and UFF headers.
_UNIT_LABEL = {"m/s^2": "m/s^2", "g": "g", "mm/s^2": "mm/s^2"}


def _values_in(record: AccelerationRecord, units: str) -> np.ndarray:
    if units not in UNIT_SCALE:
        raise ValueError(f"Unknown unit {units!r}; use one of {sorted(UNIT_SCALE)}.")
    return np.asarray(record.a, dtype=float) / UNIT_SCALE[units]


def _records(record) -> list[AccelerationRecord]:
    """One record, or a sequence of records sharing one time axis, each named (distinct ``channel``)."""
    if isinstance(record, AccelerationRecord):
        return [record]
    recs = list(record)
    if not recs:
        raise ValueError("The parameter 'record' must hold at least one record.")
    first = recs[0]
    for r in recs[1:]:
        if r.fs != first.fs or len(r.a) != len(first.a) or not np.array_equal(r.t, first.t):
            raise ValueError("The records of one export must share one time axis (rate, length, start).")
    names = [r.channel for r in recs]
    if not all(names) or len(set(names)) < len(names):
        raise ValueError(f"The records of one export must have distinct channel names, got {names}.")
    return recs


def _fmt(values: np.ndarray, decimal: str, digits: int = DIGITS) -> list[str]:
    out = [f"{v:.{digits}g}" for v in values.tolist()]
    if decimal != ".":
        out = [s.replace(".", decimal) for s in out]
    return out


def write_delimited(path, record, *, delimiter=",", decimal=".", units="m/s^2",
                    time_column=True, header_lines=None, digits=DIGITS) -> None:
    """Write a delimited text export (CSV, semicolon or tab separated).

    Parameters
    ----------
    path : str or Path
        File to write.
    record : AccelerationRecord or sequence of AccelerationRecord
        The record; its acceleration is written in ``units`` in a column named ``Acceleration``. A
        sequence of records sharing one time axis is written as one column each, named
        ``"<channel> [<units>]"``.
    delimiter : {",", ";", "\\t"}
        Column separator.
    decimal : {".", ","}
        Decimal symbol; a decimal comma needs ``;`` or tab as separator.
    units : {"m/s^2", "g", "mm/s^2"}
        Unit of the written acceleration column.
    time_column : bool
        Write a time column (s) before the acceleration column; without it the header must give
        the sample rate (the default header does).
    header_lines : list of str, optional
        Lines written before the column names instead of the default header (title, sample rate).
        Pass ``[]`` for none.
    digits : int
        Significant digits of the acceleration values.
    """
    if delimiter not in (",", ";", "\t"):
        raise ValueError("The parameter 'delimiter' must be ',', ';' or a tab.")
    if decimal not in (".", ","):
        raise ValueError("The parameter 'decimal' must be '.' or ','.")
    if decimal == "," and delimiter == ",":
        raise ValueError("A decimal comma needs ';' or a tab as delimiter.")
    recs = _records(record)
    cols = [_fmt(_values_in(r, units), decimal, digits) for r in recs]
    if header_lines is None:
        fs = f"{recs[0].fs:.{DIGITS}g}".replace(".", decimal)
        header_lines = ["Drop test export", f"Channel{delimiter}" + delimiter.join(r.channel or "Z" for r in recs),
                        f"Sample rate{delimiter}{fs} Hz"]
    single = isinstance(record, AccelerationRecord)
    record = recs[0]
    signal = [f"Acceleration [{units}]"] if single else [f"{r.channel} [{units}]" for r in recs]
    names = (["Time [s]"] if time_column else []) + signal
    lines = list(header_lines) + [delimiter.join(names)]
    if time_column:
        cols.insert(0, _fmt(np.asarray(record.t, dtype=float), decimal))
    lines += [delimiter.join(row) for row in zip(*cols)] if len(cols) > 1 else cols[0]
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")


def write_pulse(path, record, *, overrun=False, units="m/s^2", decimal=".", digits=DIGITS,
                title="Drop test") -> None:
    """Write a B&K PULSE LabShop ASCII export (``Key:<TAB>Value`` header, index/x/y rows).

    Parameters
    ----------
    path : str or Path
        File to write.
    record : AccelerationRecord or sequence of AccelerationRecord
        The record; several sharing one time axis are written as further y columns, their names
        tab-separated in ``Channel``.
    overrun : bool
        Value of the ``Overrun`` flag (True marks an overloaded, untrustworthy record).
    units : {"m/s^2", "g", "mm/s^2"}
        ``SignalUnit`` of the written values.
    decimal : {".", ","}
        ``Decimal Symbol`` of the export.
    digits : int
        Significant digits of the acceleration values.
    title : str
        ``Title`` of the export.
    """
    recs = _records(record)
    record = recs[0]
    ys = [_fmt(_values_in(r, units), decimal, digits) for r in recs]
    y = ["\t".join(row) for row in zip(*ys)] if len(ys) > 1 else ys[0]
    x = _fmt(np.asarray(record.t, dtype=float), decimal)
    dx = f"{1.0 / record.fs:.{DIGITS}g}".replace(".", decimal)
    x0 = f"{float(record.t[0]):.{DIGITS}g}".replace(".", decimal)
    header = [
        ("Title", title),
        ("Decimal Symbol", decimal),
        ("Function", "Time(Response)"),
        ("Channel", "\t".join(r.channel or "Z" for r in recs)),
        ("X-Axis size", str(len(y))),
        ("X-Axis unit", "s"),
        ("X-Axis first value", x0),
        ("X-Axis delta", dx),
        ("SignalUnit", _UNIT_LABEL[units]),
        ("Overrun", "True" if overrun else "False"),
    ]
    header.insert(0, ("Header Size", str(len(header) + 1)))
    lines = [f"{k}:\t{v}" for k, v in header]
    lines += [f"{i}\t{xi}\t{yi}" for i, (xi, yi) in enumerate(zip(x, y))]
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")


def write_uff(path, record, *, binary=False, units="m/s^2", title="Drop test") -> None:
    """Write a UFF dataset 58 time record (ASCII ``58`` or binary ``58b``) through pyuff.

    Parameters
    ----------
    path : str or Path
        File to write (replaced if it exists).
    record : AccelerationRecord or sequence of AccelerationRecord
        The record, or several: one dataset 58 each (response nodes 1, 2, ...), named by ID line 2.
        Each: function type 1 (time response), abscissa 17 (time), ordinate 12
        (acceleration), response direction 3 (+Z).
    binary : bool
        Write ``58b`` (binary, double precision) instead of ASCII ``58``.
    units : {"m/s^2", "g", "mm/s^2"}
        Ordinate unit written in the axis label.
    title : str
        ID line 1 of each record.

    Notes
    -----
    pyuff 2.5.8 leaves an empty file when 58b is written with ``mode='overwrite'``, so the file is
    removed first and written with ``mode='add'``.
    """
    import pyuff

    path = Path(path)
    if path.exists():
        os.unlink(path)
    sets = []
    for node, rec in enumerate(_records(record), start=1):
        sets.append(pyuff.prepare_58(
            binary=1 if binary else 0,
            id1=title, id2=rec.channel or "Z", id3="", id4="", id5="",
            func_type=1, rsp_node=node, rsp_dir=3, ref_node=0, ref_dir=0,
            abscissa_spacing=1, abscissa_spec_data_type=17, abscissa_axis_units_lab="s",
            ordinate_spec_data_type=12, ordinate_axis_units_lab=_UNIT_LABEL[units],
            orddenom_spec_data_type=0, z_axis_spec_data_type=0,
            data=_values_in(rec, units), x=np.asarray(rec.t, dtype=float),
        ))
    pyuff.UFF(str(path)).write_sets(sets, mode="add")
