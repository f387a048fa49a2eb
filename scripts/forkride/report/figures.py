"""The report's comparison figures: spectra of all suppliers, a_w by supplier, k x c maps, sweeps.

One function per figure; each takes result tables (``{column: values}`` from
:func:`forkride.pipeline.jsonio.read_table`, or pandas DataFrames, with the column names of the
results contract) and writes exactly one SVG file, styled by :mod:`forkride.report.style` through a
local ``rc_context`` (no global matplotlib state, no pyplot). The supplier figures are in
:mod:`forkride.report.supplier_figures`, the ranking model's in :mod:`forkride.report.robust_figures`, the
k x c map in :mod:`forkride.report.kcmap`.
"""

from __future__ import annotations

import math
import re

import matplotlib
import numpy as np

from forkride.contracts import REFERENCE
from forkride.evaluate.iso2631 import EU_ACTION_A8_M_S2, EU_LIMIT_A8_M_S2
from forkride.report.kcmap import kc_map, tire_markers
from forkride.report.style import (
    A_UNIT, STYLE, SWEEP_WINDOW_S, values_of, decimate_minmax, display_name,
    empty_message, has_data, new_figure, number, records, save, shade_band, short, spectrum_xlim, supplier_colors,
)


def spectra_overlay(spectra: dict, path, *, title: str, band_hz=(2.5, 5.5),
                    column: str = "seat_amplitude_m_s2"):
    """Spectra of all suppliers on one axis, one colour per supplier, band shaded.

    Parameters
    ----------
    spectra : ``{supplier: table with f_hz and column}``; ``_reference`` is drawn dashed grey.
    column : amplitude column to plot [m/s^2].
    """
    colors = supplier_colors(spectra)
    order = sorted(spectra, key=lambda s: (s == REFERENCE, s))
    with matplotlib.rc_context(STYLE):
        n = len(order)
        fig, (ax,) = new_figure(height_in=3.0 if n <= 12 else 3.6)
        ax.set_title(title)
        usable = [s for s in order if has_data(spectra[s], ["f_hz", column])]
        if not usable:
            empty_message(ax, "no evaluated supplier")
            return save(fig, path)
        top = spectrum_xlim([spectra[s] for s in usable], band_hz)
        shade_band(ax, band_hz)
        for s in usable:
            frame = spectra[s]
            f = values_of(frame, "f_hz")
            keep = f <= top * 1.02
            colour, ls = colors[s]
            ax.plot(f[keep], values_of(frame, column)[keep], color=colour, ls=ls,
                    lw=1.1 if s == REFERENCE else 0.9, label=short(display_name(s), 24),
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
        return save(fig, path)


def _missing(value) -> bool:
    return value is None or (isinstance(value, float) and math.isnan(value))


def aw_by_supplier(comparison, path, *, case_order=None):
    """Seat a_w per supplier and load case with the EU action and limit values.

    Parameters
    ----------
    comparison : the comparison table (``supplier``, ``case``, ``a_w_seat_m_s2`` [m/s^2],
        ``status``); suppliers are ordered by their mean a_w over the load cases (best on top),
        the reference row among them with hatched bars.
    case_order : load cases in the order of their bars; cases not in it follow in table order.
    """
    kept = []  # (supplier, case, a_w) of the evaluated rows with a finite a_w, in table order
    if "supplier" in comparison and "a_w_seat_m_s2" in comparison:
        for row in records(comparison):
            status = row.get("status")
            a_w = number(row["a_w_seat_m_s2"])
            if (_missing(status) or str(status) == "evaluated") and math.isfinite(a_w):
                kept.append((row["supplier"], row.get("case"), a_w))
    cases = list(dict.fromkeys(str(case) for _, case, _ in kept))
    if case_order:
        rank = {c: i for i, c in enumerate(case_order)}
        cases.sort(key=lambda c: rank.get(c, len(rank)))
    with matplotlib.rc_context(STYLE):
        if not kept:
            fig, (ax,) = new_figure(height_in=2.2)
            ax.set_title("Seat a_w per supplier and load case")
            empty_message(ax, "no evaluated supplier")
            return save(fig, path)
        by_supplier, first = {}, {}  # supplier -> its a_w values; (supplier, case) -> the first a_w
        for s, case, a_w in kept:
            if _missing(s):
                continue
            by_supplier.setdefault(s, []).append(a_w)
            if not _missing(case):
                first.setdefault((s, case), a_w)
        mean = {s: math.fsum(v) / len(v) for s, v in by_supplier.items()}
        suppliers = sorted(sorted(mean), key=mean.get)
        drawn = {case for _, case in first}
        n = len(suppliers)
        height = min(max(1.6 + 0.24 * n * max(len(cases), 1) * 0.6, 2.4), 9.2)
        fig, (ax,) = new_figure(height_in=height, sharex=False)
        ax.set_title("Seat a_w per supplier and load case (ISO 2631-1, W_k)")
        case_colours = ("#0072B2", "#E69F00", "#009E73", "#CC79A7")
        bar_h = 0.8 / max(len(cases), 1)
        y0 = np.arange(n)
        for j, case in enumerate(cases):
            if case not in drawn:
                continue
            yy = y0 - 0.4 + bar_h * (j + 0.5)
            v = np.array([first.get((s, case), np.nan) for s in suppliers], dtype=float)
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
        ax.set_yticks(y0, [short(display_name(s), 26) for s in suppliers],
                      fontsize=7.5 if n <= 20 else 6)
        palette = supplier_colors(str(s) for s in comparison["supplier"])  # all suppliers, as elsewhere
        for tick, s in zip(ax.get_yticklabels(), suppliers):
            tick.set_color(palette[s][0])
        ax.invert_yaxis()
        ax.grid(axis="y", visible=False)
        vmax = max(a_w for _, _, a_w in kept)
        xmax = max(vmax * 1.18, EU_ACTION_A8_M_S2 * 1.12)
        for value, label, colour in ((EU_ACTION_A8_M_S2, "EU action value 0.5 m/s²", "#b8860b"),
                                     (EU_LIMIT_A8_M_S2, "EU limit value 1.15 m/s²", "#b22222")):
            if value <= xmax * 1.05 or value == EU_ACTION_A8_M_S2:
                ax.axvline(value, color=colour, lw=1.0, ls="--", zorder=3, label=label)
                xmax = max(xmax, value * 1.02)
        ax.set_xlim(0, xmax * 1.08)
        ax.set_xlabel(f"seat a_w [{A_UNIT}]   (load case bars; A(8) = a_w at 8 h daily exposure)")
        fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center",
                   ncol=len(ax.get_legend_handles_labels()[0]), title=None)
        return save(fig, path)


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


def parametric_sweep(frame, path, *, title: str, label_unit: str):
    """Acceleration time histories for a sweep of one tire parameter (paper Figs 12-13).

    Parameters
    ----------
    frame : table with ``t_s`` [s] and one acceleration column [m/s^2] per swept value,
        named by the value (e.g. the factor on the reference tire, ``"0.5"``).
    label_unit : appended to each column name in the legend (e.g. ``"× k_ref"``).
    """
    columns = [c for c in frame if c != "t_s"] if frame is not None else []
    with matplotlib.rc_context(STYLE):
        fig, (ax,) = new_figure(height_in=2.8)
        ax.set_title(title)
        if not columns or not has_data(frame, ["t_s", columns[0]]):
            empty_message(ax, "no sweep")
            return save(fig, path)
        t = values_of(frame, "t_s")
        t0, t1 = float(np.nanmin(t)), float(np.nanmax(t))
        if t1 - t0 > SWEEP_WINDOW_S * 1.5:
            # Several overlaid traces of a long record are unreadable: show the last few seconds
            # (the periodic steady state, also for a response from rest) and say so.
            t0 = t1 - SWEEP_WINDOW_S
            ax.set_title(f"{title} (last {SWEEP_WINDOW_S:g} s)")
        keep = t >= t0
        seq = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9")
        for i, col in enumerate(columns):
            ax.plot(*decimate_minmax(t[keep], values_of(frame, col)[keep]), color=seq[i % len(seq)], lw=0.8,
                    alpha=0.9, label=_factor_label(col, label_unit))
        ax.set_xlim(t0, t1)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"body CoM acceleration [{A_UNIT}]")
        fig.legend(loc="outside lower center", ncol=min(len(columns), 6))
        return save(fig, path)


# --------------------------------------------------------------------------------------------
# the comparison figures of one run


def comparison_figures(*, comparison, parametric: dict, stiffness, damping, spectra: dict, outputs: dict,
                       case_labels: dict | None = None, band_hz=(2.5, 5.5)) -> None:
    """All comparison figures of a run (the ``figures`` rule).

    Parameters
    ----------
    comparison : comparison.csv as a table.
    parametric : parametric.json (its ``kc_map`` is drawn).
    stiffness, damping : the sweep tables (paper Figs 12-13).
    spectra : ``{case: {supplier: spectrum table}}``.
    outputs : ``{"spectra_<case>": path, "aw_by_supplier", "kc_map", "parametric_stiffness",
        "parametric_damping": path}``; figures without an output path are skipped.
    case_labels : printable load-case names (config ``vehicle.load_cases.<case>.label``).
    """
    case_labels = case_labels or {}
    listed = {str(s) for s in comparison["supplier"]} if "supplier" in comparison else set()
    everyone = sorted(listed | {s for d in spectra.values() for s in d})
    for case, frames in spectra.items():
        path = outputs.get(f"spectra_{case}")
        if path is None:
            continue
        # Every supplier of the run is a key (empty tables are not drawn) so colours match the
        # other figures.
        full = {s: frames.get(s, {"f_hz": [], "seat_amplitude_m_s2": []}) for s in everyone}
        spectra_overlay(full, path, title=f"Seat acceleration spectra, {case_labels.get(case, case)}",
                        band_hz=band_hz)
    if outputs.get("aw_by_supplier"):
        aw_by_supplier(comparison, outputs["aw_by_supplier"], case_order=list(case_labels))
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
