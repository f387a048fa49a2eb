"""Formatting of numbers, dates and paths for the report (the template's jinja filters)."""

from __future__ import annotations

import datetime as dt
import math
from pathlib import Path


def _is_num(x) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def fmt_num(x, digits: int = 3, dash: str = "–") -> str:
    if isinstance(x, str):
        try:
            x = float(x)
        except ValueError:
            return x or dash
    if not _is_num(x):
        return dash
    return f"{x:,.{digits}f}"


def fmt_scaled(x, scale: float, digits: int = 3) -> str:
    return fmt_num(x / scale, digits) if _is_num(x) else "–"


def fmt_pct(x, digits: int = 1) -> str:
    return f"{100 * x:.{digits}f} %" if _is_num(x) else "–"


def fmt_hours(x) -> str:
    if not _is_num(x):
        return "–"
    if x >= 1000:
        return "> 1000"
    return f"{x:.1f}" if x < 100 else f"{x:.0f}"


def fmt_ci(ci, scale: float = 1.0, digits: int = 3) -> str:
    if not isinstance(ci, (list, tuple)) or len(ci) != 2 or not all(_is_num(v) for v in ci):
        return "–"
    return f"{ci[0] / scale:.{digits}f} – {ci[1] / scale:.{digits}f}"


def fmt_date(epoch) -> str:
    return dt.datetime.fromtimestamp(int(epoch), dt.UTC).strftime("%d %B %Y")


def basename(path) -> str:
    return str(path or "").replace("\\", "/").rstrip("/").rsplit("/", 1)[-1]
