"""Writers for every export format the readers accept: demo data and round-trip tests.

Each writer produces what the corresponding instrument software writes (see the domain notes,
section 3), so a file written here and read back by :func:`forkride.exports.readers.read` exercises the
same code path as a supplier's export.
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


def _fmt(values: np.ndarray, decimal: str) -> list[str]:
    out = [f"{v:.{DIGITS}g}" for v in values.tolist()]
    if decimal != ".":
        out = [s.replace(".", decimal) for s in out]
    return out


def write_delimited(path, record: AccelerationRecord, *, delimiter=",", decimal=".", units="m/s^2",
                    time_column=True, header_lines=None) -> None:
    """Write a delimited text export (CSV, semicolon or tab separated).

    Parameters
    ----------
    path : str or Path
        File to write.
    record : AccelerationRecord
        The record; its acceleration is written in ``units``.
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
    """
    if delimiter not in (",", ";", "\t"):
        raise ValueError("The parameter 'delimiter' must be ',', ';' or a tab.")
    if decimal not in (".", ","):
        raise ValueError("The parameter 'decimal' must be '.' or ','.")
    if decimal == "," and delimiter == ",":
        raise ValueError("A decimal comma needs ';' or a tab as delimiter.")
    a = _fmt(_values_in(record, units), decimal)
    if header_lines is None:
        fs = f"{record.fs:.{DIGITS}g}".replace(".", decimal)
        header_lines = ["Drop test export", f"Channel{delimiter}{record.channel or 'Z'}",
                        f"Sample rate{delimiter}{fs} Hz"]
    names = (["Time [s]"] if time_column else []) + [f"Acceleration [{units}]"]
    lines = list(header_lines) + [delimiter.join(names)]
    if time_column:
        t = _fmt(np.asarray(record.t, dtype=float), decimal)
        lines += [f"{ti}{delimiter}{ai}" for ti, ai in zip(t, a)]
    else:
        lines += a
    Path(path).write_text("\n".join(lines) + "\n", encoding="utf-8")


def write_pulse(path, record: AccelerationRecord, *, overrun=False, units="m/s^2", decimal=".") -> None:
    """Write a B&K PULSE LabShop ASCII export (``Key:<TAB>Value`` header, index/x/y rows).

    Parameters
    ----------
    path : str or Path
        File to write.
    record : AccelerationRecord
        The record.
    overrun : bool
        Value of the ``Overrun`` flag (True marks an overloaded, untrustworthy record).
    units : {"m/s^2", "g", "mm/s^2"}
        ``SignalUnit`` of the written values.
    decimal : {".", ","}
        ``Decimal Symbol`` of the export.
    """
    y = _fmt(_values_in(record, units), decimal)
    x = _fmt(np.asarray(record.t, dtype=float), decimal)
    dx = f"{1.0 / record.fs:.{DIGITS}g}".replace(".", decimal)
    x0 = f"{float(record.t[0]):.{DIGITS}g}".replace(".", decimal)
    header = [
        ("Title", "Drop test"),
        ("Decimal Symbol", decimal),
        ("Function", "Time(Response)"),
        ("Channel", record.channel or "Z"),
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


def write_uff(path, record: AccelerationRecord, *, binary=False, units="m/s^2") -> None:
    """Write a UFF dataset 58 time record (ASCII ``58`` or binary ``58b``) through pyuff.

    Parameters
    ----------
    path : str or Path
        File to write (replaced if it exists).
    record : AccelerationRecord
        The record: function type 1 (time response), abscissa 17 (time), ordinate 12
        (acceleration), response direction 3 (+Z).
    binary : bool
        Write ``58b`` (binary, double precision) instead of ASCII ``58``.
    units : {"m/s^2", "g", "mm/s^2"}
        Ordinate unit written in the axis label.

    Notes
    -----
    pyuff 2.5.8 leaves an empty file when 58b is written with ``mode='overwrite'``, so the file is
    removed first and written with ``mode='add'``.
    """
    import pyuff

    path = Path(path)
    if path.exists():
        os.unlink(path)
    y = _values_in(record, units)
    x = np.asarray(record.t, dtype=float)
    ds = pyuff.prepare_58(
        binary=1 if binary else 0,
        id1="Drop test", id2=record.channel or "Z", id3="", id4="", id5="",
        func_type=1, rsp_node=1, rsp_dir=3, ref_node=0, ref_dir=0,
        abscissa_spacing=1, abscissa_spec_data_type=17, abscissa_axis_units_lab="s",
        ordinate_spec_data_type=12, ordinate_axis_units_lab=_UNIT_LABEL[units],
        orddenom_spec_data_type=0, z_axis_spec_data_type=0,
        data=y, x=x,
    )
    pyuff.UFF(str(path)).write_sets([ds], mode="add")
