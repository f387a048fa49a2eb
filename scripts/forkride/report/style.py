"""Figure style shared by the report's figures: sizes, rc settings, saving, small helpers.

Determinism: the SVG hash salt is fixed (clip-path ids), the ``Date`` metadata is dropped, so the
same inputs give byte-identical files. Text stays text (``svg.fonttype: none``) in DejaVu Sans,
the family of the report itself: WeasyPrint draws it with the same font matplotlib measured it
with, the PDF embeds one font subset instead of thousands of glyph paths (about 30 % faster to
render, smaller files) and the figure text is searchable in the PDF.
Supplier text is drawn with mathtext parsing switched off, so a ``$`` in a manufacturer's name
is printed, not interpreted.

Tables: the figures take result tables as :func:`forkride.pipeline.jsonio.read_table` reads them
(``{column: values}``) or as pandas DataFrames, and read them only through ``name in table``,
``list(table)``, ``table[name]`` and the helpers :func:`values_of`, :func:`has_data` and
:func:`records`, so a figure job needs no pandas.

Colours: one per supplier, the same in every figure and table, from :mod:`forkride.report.palette`
(its names are importable from here too).
"""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from forkride.report.palette import REFERENCE_COLOR, REFERENCE_LABEL, display_name, supplier_colors  # noqa: F401

#: Print width of a full-width figure on A4 with 17 mm margins, in inches; the half-width
#: figures (drop tests, spectra) are printed two side by side (front/rear, unloaded/loaded).
FULL_WIDTH_IN = 6.6
HALF_WIDTH_IN = 3.25
#: Points kept per trace after min/max decimation: far above what a printed line resolves,
#: far below the 40 000 samples of a 20 s record at 2 kHz.
MAX_POINTS = 800
#: Time window of the parametric sweep figures [s]: about five bar passes at the paper's speed.
SWEEP_WINDOW_S = 4.0

STYLE = {
    "svg.hashsalt": "forkride",
    # No tick marks (the grid carries the scale): a third fewer SVG elements to draw.
    "xtick.major.size": 0,
    "ytick.major.size": 0,
    "xtick.major.pad": 3,
    "ytick.major.pad": 3,
    "svg.fonttype": "none",
    "svg.image_inline": True,
    "path.simplify": True,
    "text.parse_math": False,
    "font.family": "DejaVu Sans",
    "font.size": 8.5,
    "axes.titlesize": 9.5,
    "axes.titleweight": "bold",
    "axes.titlelocation": "left",
    "axes.labelsize": 8.5,
    "axes.linewidth": 0.7,
    "axes.edgecolor": "#444444",
    "axes.labelcolor": "#222222",
    "axes.grid": True,
    "axes.axisbelow": True,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "grid.color": "#dddddd",
    "grid.linewidth": 0.5,
    "xtick.labelsize": 7.5,
    "ytick.labelsize": 7.5,
    "xtick.color": "#333333",
    "ytick.color": "#333333",
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "legend.fontsize": 7.5,
    "legend.frameon": False,
    "lines.linewidth": 1.0,
    "figure.dpi": 100,
    "savefig.bbox": None,
}

A_UNIT = "m/s²"


# --------------------------------------------------------------------------------------------
# helpers


def short(text: str, n: int = 32) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= n else text[: n - 1] + "…"


def decimate_minmax(x, y, max_points: int = MAX_POINTS):
    """Reduce a long trace to per-bin minimum and maximum, keeping every peak visible.

    The printed line is indistinguishable from the full trace (each bin is far narrower than the
    line width at print size) but the SVG stays small and fast to render.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    n = x.size
    if n <= max_points:
        return x, y
    n_bins = max_points // 2
    edges = np.linspace(0, n, n_bins + 1).astype(int)
    lo, hi = edges[:-1], edges[1:]
    keep = hi > lo
    lo, hi = lo[keep], hi[keep]
    # the bins as rows of one padded index matrix (their lengths differ by at most one sample)
    idx = lo[:, None] + np.arange(int((hi - lo).max()))[None, :]
    inside = idx < hi[:, None]
    seg = y[np.minimum(idx, n - 1)]
    nan = np.isnan(seg) | ~inside
    i_min = lo + np.argmin(np.where(nan, np.inf, seg), axis=1)  # first minimum, as numpy.nanargmin
    i_max = lo + np.argmax(np.where(nan, -np.inf, seg), axis=1)
    rows = (np.isfinite(seg) & inside).any(axis=1)  # a bin without a finite value is left out
    pairs = np.sort(np.stack([i_min, i_max], axis=1)[rows], axis=1).ravel()
    return x[pairs], y[pairs]


def new_figure(width_in: float = FULL_WIDTH_IN, height_in: float = 2.6, nrows: int = 1,
                sharex: bool = True, ncols: int = 1):
    """A figure of ``nrows`` stacked axes sharing x (or ``ncols`` side by side, each its own x)."""
    fig = Figure(figsize=(width_in, height_in), layout="constrained")
    fig.get_layout_engine().set(h_pad=0.04, w_pad=0.04, hspace=0.02, wspace=0.02)
    if ncols > 1:
        return fig, fig.subplots(nrows, ncols, squeeze=False).ravel()
    axes = fig.subplots(nrows, 1, sharex=sharex, squeeze=False)[:, 0]
    return fig, axes


def save(fig: Figure, path) -> Path:
    """Write the figure atomically: deterministic SVG, or a 200 dpi PNG where ``path`` ends in .png."""
    import io

    from forkride.pipeline.jsonio import atomic_write_bytes

    path = Path(path)
    buf = io.BytesIO()
    if path.suffix.lower() == ".png":
        fig.savefig(buf, format="png", dpi=200, metadata={"Software": "forkride"})
    else:
        fig.savefig(buf, format="svg", metadata={"Date": None, "Creator": "forkride"})
    atomic_write_bytes(path, buf.getvalue())
    return path


def legend_above(ax, ncol: int = 2) -> None:
    """Legend in the strip above the axes, right-aligned: never over the data."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(handles, labels, loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=ncol,
                  borderaxespad=0.15, handlelength=1.8, columnspacing=1.2)


def set_title(ax, title: str, width_in: float) -> None:
    """Left-aligned title, shrunk (then wrapped) to fit the figure width; never clipped."""
    avail = width_in - 0.55  # the y tick labels and axis label take the left margin
    size = float(STYLE["axes.titlesize"])

    def width(text, fs):  # DejaVu Sans Bold averages about 0.62 em per character
        return max((len(line) for line in text.split("\n")), default=0) * 0.62 * fs / 72

    while size > 7.5 and width(title, size) > avail:
        size -= 0.5
    if width(title, size) > avail:
        title = textwrap.fill(title, max(int(avail / (0.62 * size / 72)), 10))
    ax.set_title(title, fontsize=size)


def empty_message(ax, message: str) -> None:
    ax.set_xticks([])
    ax.set_yticks([])
    ax.grid(False)
    for side in ("left", "bottom"):
        ax.spines[side].set_visible(False)
    ax.text(0.5, 0.5, message, transform=ax.transAxes, ha="center", va="center",
            fontsize=10, color="#777777")


def number(value) -> float:
    """``value`` as a float; NaN where it is no number (empty, text)."""
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def values_of(table, name: str) -> np.ndarray:
    """Column ``name`` of a table as floats, NaN where a cell is no number
    (``pandas.to_numeric(errors="coerce")``)."""
    column = table[name]
    try:
        return np.asarray(column, dtype=float)
    except (TypeError, ValueError):
        return np.array([number(v) for v in column], dtype=float)


def has_data(table, cols) -> bool:
    """Whether ``table`` has all columns ``cols`` and a finite number in the last of them."""
    if table is None or any(c not in table for c in cols):
        return False
    return bool(np.isfinite(values_of(table, cols[-1])).any())


def records(table) -> list[dict]:
    """The rows of a table as ``{column: value}``, in table order."""
    names = list(table)
    return [dict(zip(names, row)) for row in zip(*(table[n] for n in names))]


def shade_band(ax, band_hz) -> None:
    if band_hz is None:
        return
    lo, hi = band_hz
    # Named in the legend, not on the plot: the spectral peaks rise through the band.
    ax.axvspan(lo, hi, color="#f2c14e", alpha=0.28, lw=0, zorder=0, label=f"{lo:g}–{hi:g} Hz band")


def spectrum_xlim(frames, band_hz) -> float:
    """Upper frequency of a spectrum plot: the band and the body modes, not the wheel hop tail."""
    top = 30.0
    if band_hz is not None:
        top = max(top, 2 * band_hz[1])
    fmax = max((float(np.nanmax(values_of(f, "f_hz"))) for f in frames if has_data(f, ["f_hz"])),
               default=top)
    return min(top, fmax)
