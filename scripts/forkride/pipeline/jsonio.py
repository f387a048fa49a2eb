"""Deterministic, atomic result files: JSON with sorted keys and fixed float precision, CSV."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np

SCHEMA_VERSION = 1
#: Significant digits kept in result files: far below any physical uncertainty here, far above
#: floating-point noise, so results are byte-identical across runs on the same inputs.
SIGNIFICANT_DIGITS = 10


def _clean(obj):
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return [_clean(v) for v in obj.tolist()]
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        x = float(obj)
        if not math.isfinite(x):
            return None
        return float(f"{x:.{SIGNIFICANT_DIGITS}g}")
    if isinstance(obj, Path):
        return obj.as_posix()
    return obj


def atomic_write_bytes(path: str | Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary sibling and a rename: the one atomic write of
    the project (results, figures, the PDF).

    A run killed mid-way never leaves a partial file under the final name. The temporary name is
    fixed (``.<name>.partial``), so the job that re-makes the output after an interrupted run
    overwrites and consumes any stale one instead of leaving it behind.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.partial")
    try:
        with open(tmp, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def atomic_write_text(path: str | Path, text: str) -> None:
    """:func:`atomic_write_bytes` of ``text`` as UTF-8 (line ends as given)."""
    atomic_write_bytes(path, text.encode("utf-8"))


def dumps(obj) -> str:
    """Serialise ``obj`` deterministically (sorted keys, fixed precision, NaN -> null)."""
    return json.dumps(_clean(obj), sort_keys=True, indent=2, ensure_ascii=False, allow_nan=False) + "\n"


def write_json(path: str | Path, obj: dict, *, schema: str | None = None) -> None:
    """Write a result record; adds ``schema_version`` (and ``schema`` name if given)."""
    obj = dict(obj)
    obj.setdefault("schema_version", SCHEMA_VERSION)
    if schema is not None:
        obj.setdefault("schema", schema)
    atomic_write_text(path, dumps(obj))


def read_table(path: str | Path) -> dict:
    """A result CSV (as :func:`write_csv` writes it) as ``{column: values}`` in file order, without pandas.

    A table of plain numbers reads as float arrays (``numpy.loadtxt``); any other table (text, an
    empty cell) as lists of the cells' text, an empty cell ``None``, which
    :func:`forkride.report.style.values_of` reads as numbers where a figure wants them. A skipped
    job's empty file reads as an empty table, a header alone as columns without rows.
    """
    import csv
    import io

    text = Path(path).read_text(encoding="utf-8")
    header, _, body = text.partition("\n")
    names = next(csv.reader([header]), [])
    if not names:
        return {}
    if not body.strip():
        return {name: np.empty(0) for name in names}
    try:
        data = np.loadtxt(io.StringIO(body), delimiter=",", comments=None, ndmin=2)
    except ValueError:
        data = None
    if data is not None and data.shape[1] == len(names):
        return dict(zip(names, np.ascontiguousarray(data.T)))
    rows = [row for row in csv.reader(io.StringIO(body)) if row]
    return {name: [row[i] if i < len(row) and row[i] != "" else None for row in rows]
            for i, name in enumerate(names)}


def read_json(path: str | Path) -> dict:
    with open(path, encoding="utf-8") as fh:
        return json.load(fh)


def _csv_cell(v) -> str:
    if v is None or (isinstance(v, (float, np.floating)) and math.isnan(v)):
        return ""
    if isinstance(v, (float, np.floating)):
        return f"%.{SIGNIFICANT_DIGITS}g" % v
    return str(v.item() if isinstance(v, np.generic) else v)


def _float_array(col) -> bool:
    return isinstance(col, np.ndarray) and col.dtype.kind == "f"


def _csv_cells(col) -> list[str]:
    """The cells of one column: a float array formatted in one pass over its values as Python floats
    (the same text as :func:`_csv_cell`, several times faster on the ride's 40,000-row tables)."""
    if _float_array(col):
        fmt = f"%.{SIGNIFICANT_DIGITS}g"
        return ["" if v != v else fmt % v for v in col.tolist()]  # v != v: NaN
    return [_csv_cell(v) for v in col]


def write_csv(path: str | Path, frame) -> None:
    """Write a table with fixed float formatting and no index.

    ``frame`` is a pandas DataFrame or a dict of equal-length columns (name -> sequence); both give
    the same text (``DataFrame.to_csv(index=False, float_format="%.<SIGNIFICANT_DIGITS>g")``), so a
    job that writes a small table needs no pandas.
    """
    if isinstance(frame, dict):
        import csv
        import io

        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator="\n")
        if frame:
            writer.writerow(frame)
            rows = zip(*(_csv_cells(col) for col in frame.values()))
            if len(frame) > 1 and all(map(_float_array, frame.values())):
                # numbers need no quoting (a lone empty cell would: one column goes through the writer)
                buf.writelines(",".join(row) + "\n" for row in rows)
            else:
                writer.writerows(rows)
        else:
            buf.write("\n")
        atomic_write_text(path, buf.getvalue())
        return
    text = frame.to_csv(index=False, float_format=f"%.{SIGNIFICANT_DIGITS}g", lineterminator="\n")
    atomic_write_text(path, text)
