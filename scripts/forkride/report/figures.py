"""Report figures: one function per figure, consistent styling, deterministic vector SVG.

Every function takes the result tables of the pipeline (pandas DataFrames with the column names
of the results contract) and writes exactly one SVG file. Styling is applied through a local
``rc_context`` so importing this module changes no global matplotlib state, and no pyplot
figure manager is involved (safe in parallel jobs, no display needed).

Determinism: the SVG hash salt is fixed (clip-path ids), the ``Date`` metadata is dropped, so the
same inputs give byte-identical files. Text stays text (``svg.fonttype: none``) in DejaVu Sans,
the family of the report itself: WeasyPrint draws it with the same font matplotlib measured it
with, the PDF embeds one font subset instead of thousands of glyph paths (about 30 % faster to
render, smaller files) and the figure text is searchable in the PDF.
Supplier text is drawn with mathtext parsing switched off, so a ``$`` in a manufacturer's name
is printed, not interpreted.

Colours: :func:`supplier_colors` assigns each supplier a fixed colour from its position in the
sorted list of suppliers; the report uses the same mapping for its table swatches, so a supplier
has one colour in every figure and table. The paper's reference tires are always dark grey,
dashed.
"""

from __future__ import annotations

import math
import re
import textwrap
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from forkride.contracts import REFERENCE
from forkride.evaluate.iso2631 import EU_ACTION_A8_M_S2, EU_LIMIT_A8_M_S2

REFERENCE_LABEL = "Reference (Table 1)"
REFERENCE_COLOR = "#3a3a3a"

#: Colour-blind-safe qualitative palette (Okabe & Ito 2008, plus Tol's muted set for more
#: than eight suppliers); cycled with line styles beyond that.
PALETTE = (
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#882255", "#117733",
    "#999933", "#AA4499", "#44AA99", "#332288",
)
LINESTYLES = ("-", "--", "-.", ":", (0, (6, 1.5, 1, 1.5, 1, 1.5)))

#: EU Directive 2002/44/EC whole-body daily exposure A(8): action and limit values [m/s^2], from
#: their one home in :mod:`forkride.evaluate.iso2631`.
EU_ACTION_M_S2 = EU_ACTION_A8_M_S2
EU_LIMIT_M_S2 = EU_LIMIT_A8_M_S2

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


def supplier_colors(suppliers) -> dict[str, tuple[str, str]]:
    """Colour and line style per supplier: ``{supplier: (colour, linestyle)}``.

    Deterministic from the sorted set of supplier ids; the reference is dark grey, dashed.
    """
    out = {}
    ordinary = sorted({s for s in suppliers if s != REFERENCE})
    for i, s in enumerate(ordinary):
        out[s] = (PALETTE[i % len(PALETTE)], LINESTYLES[(i // len(PALETTE)) % len(LINESTYLES)])
    out[REFERENCE] = (REFERENCE_COLOR, "--")
    return out


def case_order(load_cases: dict) -> list[str]:
    """Load cases in report order: lightest body first (the paper's no-load case before the loaded).

    Mapping order is not relied on: configuration may arrive with its keys sorted.
    """
    return sorted(load_cases, key=lambda c: (float(load_cases[c].get("body_mass_kg", 0.0)), str(c)))


def display_name(supplier: str) -> str:
    """Label used in figures for a supplier id."""
    return REFERENCE_LABEL if supplier == REFERENCE else str(supplier)


def _short(text: str, n: int = 32) -> str:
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
    xs, ys = [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        if hi <= lo:
            continue
        seg = y[lo:hi]
        finite = np.isfinite(seg)
        if not finite.any():
            continue
        i_min = lo + int(np.nanargmin(seg))
        i_max = lo + int(np.nanargmax(seg))
        for i in sorted((i_min, i_max)):
            xs.append(x[i])
            ys.append(y[i])
    return np.asarray(xs), np.asarray(ys)


def _new_figure(width_in: float = FULL_WIDTH_IN, height_in: float = 2.6, nrows: int = 1,
                sharex: bool = True):
    fig = Figure(figsize=(width_in, height_in), layout="constrained")
    fig.get_layout_engine().set(h_pad=0.04, w_pad=0.04, hspace=0.02, wspace=0.02)
    axes = fig.subplots(nrows, 1, sharex=sharex, squeeze=False)[:, 0]
    return fig, axes


def _save(fig: Figure, path) -> Path:
    import io

    from forkride.pipeline.jsonio import atomic_write_bytes

    path = Path(path)
    buf = io.BytesIO()
    fig.savefig(buf, format="svg", metadata={"Date": None, "Creator": "forkride"})
    atomic_write_bytes(path, buf.getvalue())
    return path


def _legend_above(ax, ncol: int = 2) -> None:
    """Legend in the strip above the axes, right-aligned: never over the data."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(handles, labels, loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=ncol,
                  borderaxespad=0.15, handlelength=1.8, columnspacing=1.2)


def _set_title(ax, title: str, width_in: float) -> None:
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


def _empty_message(ax, message: str) -> None:
    ax.set_xticks([])
    ax.set_yticks([])
    ax.grid(False)
    for side in ("left", "bottom"):
        ax.spines[side].set_visible(False)
    ax.text(0.5, 0.5, message, transform=ax.transAxes, ha="center", va="center",
            fontsize=10, color="#777777")


def _col(frame: pd.DataFrame, name: str) -> np.ndarray:
    return pd.to_numeric(frame[name], errors="coerce").to_numpy(dtype=float)


def _has_data(frame: pd.DataFrame | None, cols) -> bool:
    if frame is None or len(frame) == 0:
        return False
    if any(c not in frame.columns for c in cols):
        return False
    return bool(np.isfinite(_col(frame, cols[-1])).any())


def _shade_band(ax, band_hz) -> None:
    if band_hz is None:
        return
    lo, hi = band_hz
    # Named in the legend, not on the plot: the spectral peaks rise through the band.
    ax.axvspan(lo, hi, color="#f2c14e", alpha=0.28, lw=0, zorder=0, label=f"{lo:g}–{hi:g} Hz band")


def _spectrum_xlim(frames, band_hz) -> float:
    """Upper frequency of a spectrum plot: the band and the body modes, not the wheel hop tail."""
    top = 30.0
    if band_hz is not None:
        top = max(top, 2 * band_hz[1])
    fmax = max((float(np.nanmax(_col(f, "f_hz"))) for f in frames if _has_data(f, ["f_hz"])),
               default=top)
    return min(top, fmax)


# --------------------------------------------------------------------------------------------
# per supplier


def bounce_overlay(trace: pd.DataFrame, path, *, title: str, nrmse: float | None = None):
    """Measured versus simulated drop-test acceleration at the probe (paper Figs 4-5).

    Parameters
    ----------
    trace : DataFrame with ``t_s`` [s], ``measured_m_s2``, ``simulated_m_s2`` [m/s^2];
        may be empty (no accepted drop), then the figure says so.
    path : output SVG path.
    title : figure title.
    nrmse : normalised r.m.s. error of the waveform fit, printed in the legend when given.
    """
    cols = ["t_s", "measured_m_s2"]
    with matplotlib.rc_context(STYLE):
        fig, (ax,) = _new_figure(width_in=HALF_WIDTH_IN, height_in=2.2)
        _set_title(ax, title, HALF_WIDTH_IN)
        if not _has_data(trace, cols):
            _empty_message(ax, "no accepted drop")
        else:
            t = _col(trace, "t_s")
            ax.plot(*decimate_minmax(t, _col(trace, "measured_m_s2")), color="#0072B2", lw=0.9,
                    label="measured")
            if "simulated_m_s2" in trace.columns and np.isfinite(_col(trace, "simulated_m_s2")).any():
                label = "simulated (Eq. 1-2)"
                if nrmse is not None and math.isfinite(nrmse):
                    label += f", NRMSE {nrmse:.3f}"
                ax.plot(*decimate_minmax(t, _col(trace, "simulated_m_s2")), color="#D55E00",
                        lw=0.9, ls="--", label=label)
            ax.set_xlim(float(np.nanmin(t)), float(np.nanmax(t)))
            ax.set_xlabel("time [s]")
            ax.set_ylabel(f"acceleration [{A_UNIT}]")
            # The bounces decay: the upper right corner is free.
            ax.legend(loc="upper right", fontsize=6.8, handlelength=1.6)
        return _save(fig, path)


def ride_time_history(ts: pd.DataFrame, path, *, title: str):
    """Body centre-of-mass and driver's seat vertical acceleration versus time (Figs 8-9).

    Parameters
    ----------
    ts : DataFrame with ``t_s`` [s], ``body_com_acc_m_s2``, ``seat_acc_m_s2`` and optionally
        ``seat_acc_weighted_m_s2`` [m/s^2] (ISO 2631-1 W_k weighted).
    """
    with matplotlib.rc_context(STYLE):
        fig, axes = _new_figure(height_in=3.2, nrows=2)
        _set_title(axes[0], title, FULL_WIDTH_IN - 2.2)  # the legend shares the strip
        if not _has_data(ts, ["t_s", "body_com_acc_m_s2"]):
            _empty_message(axes[0], "not evaluated")
            _empty_message(axes[1], "")
            return _save(fig, path)
        t = _col(ts, "t_s")
        axes[0].plot(*decimate_minmax(t, _col(ts, "body_com_acc_m_s2")), color="#0072B2", lw=0.7,
                     label="body centre of mass")
        axes[0].set_ylabel(f"CoM [{A_UNIT}]")
        if "seat_acc_m_s2" in ts.columns:
            axes[1].plot(*decimate_minmax(t, _col(ts, "seat_acc_m_s2")), color="#009E73", lw=0.7,
                         label="seat, unweighted")
        if "seat_acc_weighted_m_s2" in ts.columns:
            axes[1].plot(*decimate_minmax(t, _col(ts, "seat_acc_weighted_m_s2")), color="#D55E00",
                         lw=0.7, label="seat, W_k weighted")
        axes[1].set_ylabel(f"seat [{A_UNIT}]")
        axes[1].set_xlabel("time [s]")
        axes[1].set_xlim(float(np.nanmin(t)), float(np.nanmax(t)))
        for ax in axes:
            _legend_above(ax)
        return _save(fig, path)


def ride_spectrum(spec: pd.DataFrame, path, *, title: str, band_hz=(2.5, 5.5)):
    """Amplitude spectrum of body CoM and seat acceleration with the comfort band shaded
    (paper Figs 10-11).

    Parameters
    ----------
    spec : DataFrame with ``f_hz`` [Hz], ``com_amplitude_m_s2`` and ``seat_amplitude_m_s2``
        (single-sided amplitude [m/s^2]).
    band_hz : (low, high) band to shade [Hz]; ``None`` for none.
    """
    with matplotlib.rc_context(STYLE):
        fig, (ax,) = _new_figure(width_in=HALF_WIDTH_IN, height_in=2.2)
        _set_title(ax, title, HALF_WIDTH_IN)
        if not _has_data(spec, ["f_hz", "com_amplitude_m_s2"]):
            _empty_message(ax, "not evaluated")
            return _save(fig, path)
        f = _col(spec, "f_hz")
        top = _spectrum_xlim([spec], band_hz)
        _shade_band(ax, band_hz)
        keep = f <= top * 1.02
        for col, colour, label in (("com_amplitude_m_s2", "#0072B2", "body centre of mass"),
                                   ("seat_amplitude_m_s2", "#D55E00", "seat")):
            if col in spec.columns:
                y = _col(spec, col)[keep]
                ax.plot(f[keep], y, color=colour, lw=0.9, label=label,
                        marker="o" if keep.sum() <= 80 else None, ms=2.2)
        ax.set_xlim(0, top)
        ax.set_ylim(bottom=0)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(f"amplitude [{A_UNIT}]")
        ax.legend(loc="upper right", bbox_to_anchor=(1.0, 0.9), fontsize=6.8, handlelength=1.6)
        return _save(fig, path)


# --------------------------------------------------------------------------------------------
# comparisons


def spectra_overlay(spectra: dict[str, pd.DataFrame], path, *, title: str, band_hz=(2.5, 5.5),
                    column: str = "seat_amplitude_m_s2"):
    """Spectra of all suppliers on one axis, one colour per supplier, band shaded.

    Parameters
    ----------
    spectra : ``{supplier: DataFrame with f_hz and column}``; ``_reference`` is drawn dashed grey.
    column : amplitude column to plot [m/s^2].
    """
    colors = supplier_colors(spectra)
    order = sorted(spectra, key=lambda s: (s == REFERENCE, s))
    with matplotlib.rc_context(STYLE):
        n = len(order)
        fig, (ax,) = _new_figure(height_in=3.0 if n <= 12 else 3.6)
        ax.set_title(title)
        usable = [s for s in order if _has_data(spectra[s], ["f_hz", column])]
        if not usable:
            _empty_message(ax, "no evaluated supplier")
            return _save(fig, path)
        top = _spectrum_xlim([spectra[s] for s in usable], band_hz)
        _shade_band(ax, band_hz)
        for s in usable:
            frame = spectra[s]
            f = _col(frame, "f_hz")
            keep = f <= top * 1.02
            colour, ls = colors[s]
            ax.plot(f[keep], _col(frame, column)[keep], color=colour, ls=ls,
                    lw=1.1 if s == REFERENCE else 0.9, label=_short(display_name(s), 24),
                    zorder=3 if s == REFERENCE else 2)
        ax.set_xlim(0, top)
        ax.set_ylim(bottom=0)
        ax.set_xlabel("frequency [Hz]")
        where = "seat" if column.startswith("seat") else "body centre of mass"
        ax.set_ylabel(f"{where} amplitude [{A_UNIT}]")
        ncol = 1 if len(usable) <= 8 else (2 if len(usable) <= 20 else 4)
        if len(usable) <= 8:
            ax.legend(loc="upper right", bbox_to_anchor=(1.0, 0.9), ncol=ncol)
        else:
            fig.legend(loc="outside lower center", ncol=max(ncol, 4), fontsize=6.5)
        return _save(fig, path)


def aw_by_supplier(comparison: pd.DataFrame, path):
    """Seat a_w per supplier and load case with the EU action and limit values.

    Parameters
    ----------
    comparison : the comparison table (``supplier``, ``case``, ``a_w_seat_m_s2`` [m/s^2],
        ``status``); suppliers are ordered by their mean a_w over the load cases (best on top),
        the reference row among them with hatched bars.
    """
    frame = comparison.copy()
    if "supplier" not in frame.columns or "a_w_seat_m_s2" not in frame.columns:
        frame = pd.DataFrame(columns=["supplier", "case", "a_w_seat_m_s2"])
    if "status" in frame.columns:
        frame = frame[frame["status"].fillna("evaluated").astype(str) == "evaluated"]
    frame["a_w"] = pd.to_numeric(frame.get("a_w_seat_m_s2"), errors="coerce")
    frame = frame[np.isfinite(frame["a_w"])]
    cases = list(dict.fromkeys(frame["case"].astype(str))) if len(frame) else []
    with matplotlib.rc_context(STYLE):
        if frame.empty:
            fig, (ax,) = _new_figure(height_in=2.2)
            ax.set_title("Seat a_w per supplier and load case")
            _empty_message(ax, "no evaluated supplier")
            return _save(fig, path)
        mean = frame.groupby("supplier")["a_w"].mean().sort_values(kind="stable")
        suppliers = list(mean.index)
        n = len(suppliers)
        height = min(max(1.6 + 0.24 * n * max(len(cases), 1) * 0.6, 2.4), 9.2)
        fig, (ax,) = _new_figure(height_in=height, sharex=False)
        ax.set_title("Seat a_w per supplier and load case (ISO 2631-1, W_k)")
        case_colours = ("#0072B2", "#E69F00", "#009E73", "#CC79A7")
        bar_h = 0.8 / max(len(cases), 1)
        y0 = np.arange(n)
        pivot = frame.pivot_table(index="supplier", columns="case", values="a_w", aggfunc="first")
        for j, case in enumerate(cases):
            vals = pivot.reindex(index=suppliers).get(case)
            if vals is None:
                continue
            yy = y0 - 0.4 + bar_h * (j + 0.5)
            v = vals.to_numpy(dtype=float)
            ok = np.isfinite(v)
            bars = ax.barh(yy[ok], v[ok], height=bar_h * 0.92, color=case_colours[j % 4],
                           label=case, zorder=2)
            for bar, s in zip(bars, np.asarray(suppliers)[ok]):
                if s == REFERENCE:
                    bar.set_hatch("////")
                    bar.set_edgecolor("white")
            if n <= 20:
                for yv, xv in zip(yy[ok], v[ok]):
                    ax.text(xv, yv, f" {xv:.3f}", va="center", ha="left", fontsize=6.3,
                            color="#333333")
        ax.set_yticks(y0, [_short(display_name(s), 26) for s in suppliers],
                      fontsize=7.5 if n <= 20 else 6)
        palette = supplier_colors(comparison["supplier"].astype(str))  # all suppliers, as elsewhere
        for tick, s in zip(ax.get_yticklabels(), suppliers):
            tick.set_color(palette[s][0])
        ax.invert_yaxis()
        ax.grid(axis="y", visible=False)
        vmax = float(frame["a_w"].max())
        xmax = max(vmax * 1.18, EU_ACTION_M_S2 * 1.12)
        for value, label, colour in ((EU_ACTION_M_S2, "EU action value 0.5 m/s²", "#b8860b"),
                                     (EU_LIMIT_M_S2, "EU limit value 1.15 m/s²", "#b22222")):
            if value <= xmax * 1.05 or value == EU_ACTION_M_S2:
                ax.axvline(value, color=colour, lw=1.0, ls="--", zorder=3, label=label)
                xmax = max(xmax, value * 1.02)
        ax.set_xlim(0, xmax * 1.08)
        ax.set_xlabel(f"seat a_w [{A_UNIT}]   (load case bars; A(8) = a_w at 8 h daily exposure)")
        fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center",
                   ncol=len(ax.get_legend_handles_labels()[0]), title=None)
        return _save(fig, path)


def _kc_grid(kc: dict):
    k = np.asarray(kc["k_n_per_m"], dtype=float)
    c = np.asarray(kc["c_n_s_per_m"], dtype=float)
    aw = np.asarray(kc["a_w"], dtype=float)
    axes = kc.get("a_w_axes") or kc.get("axes")
    if axes is not None and list(axes)[:2] == ["c_n_s_per_m", "k_n_per_m"]:
        aw = aw.T
    elif aw.shape == (c.size, k.size) and aw.shape != (k.size, c.size):
        aw = aw.T
    if aw.shape != (k.size, c.size):
        raise ValueError(f"kc_map: a_w has shape {aw.shape}, expected ({k.size}, {c.size}) "
                         "for (k_n_per_m, c_n_s_per_m)")
    return k, c, aw  # aw[i, j] at k[i], c[j]


def kc_map(kc: dict, path, *, markers: list[dict]):
    """Seat a_w over tire stiffness k and damping c, with suppliers' tires marked.

    Parameters
    ----------
    kc : ``parametric.json["kc_map"]``: ``k_n_per_m`` [N/m], ``c_n_s_per_m`` [N s/m] axes and
        ``a_w`` [m/s^2] with ``a_w[i][j]`` at ``k_n_per_m[i]``, ``c_n_s_per_m[j]`` (the
        transpose is recognised by shape, or by an ``a_w_axes`` entry). Optional ``case``/
        ``label`` text for the title.
    markers : ``[{"label", "k_n_per_m", "c_n_s_per_m"}]``, optionally with ``supplier`` (for its
        colour), ``color`` (overrides it, so the caller can keep one colour per supplier across
        figures) and ``position`` (``front`` circle, ``rear`` square).
    """
    k, c, aw = _kc_grid(kc)
    with matplotlib.rc_context(STYLE):
        fig, (ax,) = _new_figure(height_in=4.6, sharex=False)
        what = kc.get("label") or kc.get("case") or kc.get("load_case")
        ax.set_title("Seat a_w over tire stiffness and damping" + (f" ({what})" if what else ""))
        K, C = np.meshgrid(k / 1e6, c / 1e3, indexing="ij")
        finite = aw[np.isfinite(aw)]
        if finite.size == 0:
            _empty_message(ax, "no comfort map")
            return _save(fig, path)
        lo, hi = float(finite.min()), float(finite.max())
        if hi <= lo:
            lo, hi = lo * 0.99, lo * 1.01 + 1e-9
        if lo > 0 and hi / lo > 4:
            # a_w spans decades near the wheel-hop corner of the map: geometric levels keep the
            # comfortable region (where the tires are) resolved.
            levels = np.geomspace(lo, hi, 14)
            norm = matplotlib.colors.LogNorm(vmin=lo, vmax=hi)
        else:
            levels = MaxNLocator(nbins=12).tick_values(lo, hi)
            step = levels[1] - levels[0]
            levels = levels[(levels >= lo - step) & (levels <= hi + step)]
            norm = None
        cf = ax.contourf(K, C, aw, levels=levels, cmap="viridis_r", norm=norm)
        # Contour lines through every other level, labelled; the EU action value in red.
        cs = ax.contour(K, C, aw, levels=levels[1:-1:2], colors="white", linewidths=0.4, alpha=0.8)
        ax.clabel(cs, fmt=lambda v: f"{v:.2g}", fontsize=6, inline=True)
        if lo < EU_ACTION_M_S2 < hi:
            ca = ax.contour(K, C, aw, levels=[EU_ACTION_M_S2], colors="#b22222", linewidths=1.4)
            ax.clabel(ca, fmt=lambda v: "0.5 (EU action)", fontsize=6.5, inline=True)
        cb = fig.colorbar(cf, ax=ax, pad=0.01, fraction=0.05)
        cb.set_label(f"seat a_w [{A_UNIT}]")
        cb.ax.tick_params(labelsize=7)
        if norm is not None:
            ticks = [v for v in (0.2, 0.3, 0.5, 1, 2, 3, 5, 10, 20, 30, 50, 100) if lo <= v <= hi]
            cb.set_ticks(ticks, labels=[f"{v:g}" for v in ticks])
        ax.grid(False)
        suppliers = [str(m.get("supplier", m.get("label", ""))) for m in markers]
        colors = supplier_colors(suppliers)
        # The map's axes are the front tire; the rear tire moves with it at a fixed ratio. A rear
        # tire is marked where a front tire of the same relative stiffness and damping would be.
        rear_k, rear_c, scaled = 1.0, 1.0, False
        if kc.get("k_rear_n_per_m") is not None and kc.get("c_rear_n_s_per_m") is not None:
            rear_k = float(k[0]) / float(np.asarray(kc["k_rear_n_per_m"], dtype=float)[0])
            rear_c = float(c[0]) / float(np.asarray(kc["c_rear_n_s_per_m"], dtype=float)[0])
            scaled = True
        # Colour says the supplier, shape the position; a legend (not per-marker text, which
        # collides when tires cluster) names the suppliers.
        legend_entries = {}
        for m, s in zip(markers, suppliers):
            pos = str(m.get("position") or "").lower()
            if not pos:
                pos = "rear" if str(m.get("label", "")).lower().endswith("rear") else "front"
            colour = m.get("color") or colors.get(s, (REFERENCE_COLOR, "-"))[0]
            km, cm = float(m["k_n_per_m"]), float(m["c_n_s_per_m"])
            if pos == "rear":
                km, cm = km * rear_k, cm * rear_c
            ax.plot(km / 1e6, cm / 1e3, ls="none",
                    marker="s" if pos == "rear" else "o", ms=6 if len(markers) <= 24 else 4.5,
                    mfc=colour, mec="white", mew=0.8, zorder=5)
            legend_entries.setdefault(s, colour)
        from matplotlib.lines import Line2D

        handles = [Line2D([], [], ls="none", marker="o", mfc="#777777", mec="white", label="front tire"),
                   Line2D([], [], ls="none", marker="s", mfc="#777777", mec="white",
                          label="rear tire (front-equivalent)" if scaled else "rear tire")]
        if len(legend_entries) <= 16:
            handles += [Line2D([], [], ls="none", marker="o", mfc=colour, mec="white", ms=6,
                               label=_short(display_name(s), 24))
                        for s, colour in sorted(legend_entries.items(), key=lambda kv: (kv[0] == REFERENCE, kv[0]))]
        fig.legend(handles=handles, loc="outside lower center", ncol=min(len(handles), 4),
                   fontsize=7)
        ax.set_xlim(k.min() / 1e6, k.max() / 1e6)
        ax.set_ylim(c.min() / 1e3, c.max() / 1e3)
        if scaled:
            ax.set_xlabel("front tire stiffness k [MN/m]  (rear tire scaled with it)")
            ax.set_ylabel("front tire damping c [kN·s/m]")
        else:
            ax.set_xlabel("tire stiffness k [MN/m]")
            ax.set_ylabel("tire damping c [kN·s/m]")
        return _save(fig, path)


def _factor_label(name: str, label_unit: str) -> str:
    """Legend text of a sweep column: ``"0.5"`` or ``"com_acc_kx0.5_m_s2"`` -> ``"0.5 × k"``."""
    text = str(name)
    try:
        value = float(text)
    except ValueError:
        m = re.search(r"x(\d+(?:\.\d+)?(?:e[-+]?\d+)?)", text)
        if m is None:
            return f"{text} {label_unit}".strip()
        value = float(m.group(1))
    text = f"{value:,.4g}" if abs(value) >= 1e4 else f"{value:g}"
    return f"{text} {label_unit}".strip()


def parametric_sweep(frame: pd.DataFrame, path, *, title: str, label_unit: str):
    """Acceleration time histories for a sweep of one tire parameter (paper Figs 12-13).

    Parameters
    ----------
    frame : DataFrame with ``t_s`` [s] and one acceleration column [m/s^2] per swept value,
        named by the value (e.g. the factor on the reference tire, ``"0.5"``).
    label_unit : appended to each column name in the legend (e.g. ``"× k_ref"``).
    """
    columns = [c for c in frame.columns if c != "t_s"] if frame is not None else []
    with matplotlib.rc_context(STYLE):
        fig, (ax,) = _new_figure(height_in=2.8)
        ax.set_title(title)
        if not columns or not _has_data(frame, ["t_s", columns[0]]):
            _empty_message(ax, "no sweep")
            return _save(fig, path)
        t = _col(frame, "t_s")
        t0, t1 = float(np.nanmin(t)), float(np.nanmax(t))
        if t1 - t0 > SWEEP_WINDOW_S * 1.5:
            # Several overlaid traces of a long record are unreadable: show the last few seconds
            # (the periodic steady state, also for a response from rest) and say so.
            t0 = t1 - SWEEP_WINDOW_S
            ax.set_title(f"{title} (last {SWEEP_WINDOW_S:g} s)")
        keep = t >= t0
        seq = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9")
        for i, col in enumerate(columns):
            ax.plot(*decimate_minmax(t[keep], _col(frame, col)[keep]), color=seq[i % len(seq)], lw=0.8,
                    alpha=0.9, label=_factor_label(col, label_unit))
        ax.set_xlim(t0, t1)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"body CoM acceleration [{A_UNIT}]")
        fig.legend(loc="outside lower center", ncol=min(len(columns), 6))
        return _save(fig, path)


# --------------------------------------------------------------------------------------------
# the comparison figures of one run


def tire_markers(comparison: pd.DataFrame) -> list[dict]:
    """k x c map markers for every evaluated supplier's front and rear tire, coloured as elsewhere."""
    if "supplier" not in comparison.columns:
        return []
    colors = supplier_colors(comparison["supplier"].astype(str))
    markers = []
    seen = set()
    for row in comparison.to_dict("records"):
        sid = str(row["supplier"])
        for pos in ("front", "rear"):
            k, c = row.get(f"k_{pos}_n_per_m"), row.get(f"c_{pos}_n_s_per_m")
            try:
                k, c = float(k), float(c)
            except (TypeError, ValueError):
                continue
            if not (math.isfinite(k) and math.isfinite(c)) or (sid, pos) in seen:
                continue
            seen.add((sid, pos))
            markers.append({"label": f"{display_name(sid)} {pos}", "supplier": sid, "position": pos,
                            "k_n_per_m": k, "c_n_s_per_m": c, "color": colors[sid][0]})
    return markers


def comparison_figures(*, comparison: pd.DataFrame, parametric: dict, stiffness: pd.DataFrame,
                       damping: pd.DataFrame, spectra: dict[str, dict[str, pd.DataFrame]],
                       outputs: dict, case_labels: dict | None = None, band_hz=(2.5, 5.5)) -> None:
    """All comparison figures of a run (the ``figures`` rule).

    Parameters
    ----------
    comparison : comparison.csv as a DataFrame.
    parametric : parametric.json (its ``kc_map`` is drawn).
    stiffness, damping : the sweep tables (paper Figs 12-13).
    spectra : ``{case: {supplier: spectrum DataFrame}}``.
    outputs : ``{"spectra_<case>": path, "aw_by_supplier", "kc_map", "parametric_stiffness",
        "parametric_damping": path}``; figures without an output path are skipped.
    case_labels : printable load-case names (config ``vehicle.load_cases.<case>.label``).
    """
    case_labels = case_labels or {}
    listed = set(comparison["supplier"].astype(str)) if "supplier" in comparison.columns else set()
    everyone = sorted(listed | {s for d in spectra.values() for s in d})
    for case, frames in spectra.items():
        path = outputs.get(f"spectra_{case}")
        if path is None:
            continue
        # Every supplier of the run is a key (empty frames are not drawn) so colours match the
        # other figures.
        full = {s: frames.get(s, pd.DataFrame(columns=["f_hz", "seat_amplitude_m_s2"])) for s in everyone}
        spectra_overlay(full, path, title=f"Seat acceleration spectra, {case_labels.get(case, case)}",
                        band_hz=band_hz)
    if outputs.get("aw_by_supplier"):
        ordered = comparison
        if case_labels and "case" in comparison.columns:
            rank = {c: i for i, c in enumerate(case_labels)}
            ordered = comparison.sort_values("case", key=lambda col: col.map(rank).fillna(len(rank)),
                                             kind="stable")
        aw_by_supplier(ordered, outputs["aw_by_supplier"])
    if outputs.get("kc_map"):
        kc = dict(parametric["kc_map"])
        if kc.get("load_case") in case_labels:
            kc.setdefault("label", case_labels[kc["load_case"]])
        kc_map(kc, outputs["kc_map"], markers=tire_markers(comparison))
    if outputs.get("parametric_stiffness"):
        parametric_sweep(stiffness, outputs["parametric_stiffness"],
                         title="Stiffness of both tires varied, damping as Table 1 (paper Fig. 12)",
                         label_unit="× k")
    if outputs.get("parametric_damping"):
        parametric_sweep(damping, outputs["parametric_damping"],
                         title="Damping of both tires varied, stiffness as Table 1 (paper Fig. 13)",
                         label_unit="× c")
