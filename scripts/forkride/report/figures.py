"""The report's comparison figures: spectra of all suppliers, a_w by supplier, k x c maps, sweeps.

One function per figure; each takes result tables (``{column: values}`` from
:func:`forkride.pipeline.jsonio.read_table`, or pandas DataFrames, with the column names of the
results contract) and writes exactly one SVG file, styled by :mod:`forkride.report.style` through a
local ``rc_context`` (no global matplotlib state, no pyplot). The supplier figures are in
:mod:`forkride.report.supplier_figures`, the ranking model's in :mod:`forkride.report.robust_figures`.
"""

from __future__ import annotations

import math
import re

import matplotlib
import numpy as np
from matplotlib.ticker import MaxNLocator

from forkride.contracts import REFERENCE
from forkride.evaluate.iso2631 import EU_ACTION_A8_M_S2, EU_LIMIT_A8_M_S2
from forkride.report.style import (
    A_UNIT, REFERENCE_COLOR, STYLE, SWEEP_WINDOW_S, values_of, decimate_minmax, display_name,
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


#: Offsets [points] tried in turn for a marker's key, nearest first.
_KEY_OFFSETS = ((4, 3), (4, -3), (-4, 3), (-4, -3), (0, 6), (0, -6), (7, 0), (-7, 0),
                (6, 7), (-6, 7), (6, -7), (-6, -7), (0, 10), (0, -10), (11, 0), (-11, 0))


def _label_markers(ax, points, xlim, ylim, fontsize: float = 5.5) -> None:
    """Each marker's key as a small text beside it, at the first of :data:`_KEY_OFFSETS` whose box meets no
    key placed before and no other marker (else the least crowded one): deterministic, in marker order."""
    fig = ax.figure
    w_in, h_in = fig.get_size_inches()
    # the axes' size in points, before the layout engine runs: the figure less its margins and colour bar
    ax_w, ax_h = 72 * (w_in - 1.3), 72 * (h_in - 1.6)

    def to_pt(x, y):
        return ((x - xlim[0]) / (xlim[1] - xlim[0]) * ax_w, (y - ylim[0]) / (ylim[1] - ylim[0]) * ax_h)

    dots = [to_pt(x, y) for x, y, _ in points]
    boxes = []
    for (x, y, key), (px, py) in zip(points, dots):
        if not key:
            continue
        w, h = 0.62 * fontsize * len(key) + 1.5, fontsize + 1.0
        best = None
        for dx, dy in _KEY_OFFSETS:
            cx = px + dx + (w / 2 if dx > 0 else -w / 2 if dx < 0 else 0)
            cy = py + dy + (h / 2 if dy > 0 else -h / 2 if dy < 0 else 0)
            box = (cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2)
            hits = sum(not (box[2] < b[0] or b[2] < box[0] or box[3] < b[1] or b[3] < box[1]) for b in boxes)
            hits += sum(box[0] - 2 < qx < box[2] + 2 and box[1] - 2 < qy < box[3] + 2
                        for qx, qy in dots if (qx, qy) != (px, py))
            if best is None or hits < best[0]:
                best = (hits, dx, dy, box)
            if hits == 0:
                break
        _, dx, dy, box = best
        boxes.append(box)
        ax.annotate(key, (x, y), xytext=(dx, dy), textcoords="offset points", fontsize=fontsize, zorder=6,
                    ha="left" if dx > 0 else "right" if dx < 0 else "center",
                    va="bottom" if dy > 0 else "top" if dy < 0 else "center", color="#111111",
                    bbox={"boxstyle": "square,pad=0.08", "fc": "white", "ec": "none", "alpha": 0.75},
                    annotation_clip=False)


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
        figures), ``position`` (``front`` circle, ``rear`` square) and ``key`` (a short text drawn
        beside the marker and before the supplier's name in the legend: :func:`tire_markers` gives
        the rank).
    """
    k, c, aw = _kc_grid(kc)
    with matplotlib.rc_context(STYLE):
        entries = len({str(m.get("supplier", m.get("label", ""))) for m in markers}) + 2
        fig, (ax,) = new_figure(height_in=4.6 + (0.11 * -(-entries // 4) if entries > 18 else 0.0), sharex=False)
        what = kc.get("label") or kc.get("case") or kc.get("load_case")
        ax.set_title("Seat a_w over tire stiffness and damping" + (f" ({what})" if what else ""))
        K, C = np.meshgrid(k / 1e6, c / 1e3, indexing="ij")
        finite = aw[np.isfinite(aw)]
        if finite.size == 0:
            empty_message(ax, "no comfort map")
            return save(fig, path)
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
        if lo < EU_ACTION_A8_M_S2 < hi:
            ca = ax.contour(K, C, aw, levels=[EU_ACTION_A8_M_S2], colors="#b22222", linewidths=1.4)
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
        # Colour says the supplier, shape the position, and each marker carries its supplier's key (the
        # rank, R for the reference), placed where it collides least; the legend, below the axes, keys
        # the suppliers: colours repeat beyond twelve suppliers, keys do not.
        ax.set_xlim(k.min() / 1e6, k.max() / 1e6)
        ax.set_ylim(c.min() / 1e3, c.max() / 1e3)
        legend_entries = {}
        points = []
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
            key = str(m.get("key") or "")
            points.append((km / 1e6, cm / 1e3, key))
            legend_entries.setdefault(s, (colour, key))
        _label_markers(ax, points, (k.min() / 1e6, k.max() / 1e6), (c.min() / 1e3, c.max() / 1e3))
        from matplotlib.lines import Line2D

        handles = [Line2D([], [], ls="none", marker="o", mfc="#777777", mec="white", label="front tire"),
                   Line2D([], [], ls="none", marker="s", mfc="#777777", mec="white",
                          label="rear tire (front-equivalent)" if scaled else "rear tire")]
        many = len(legend_entries) > 16

        def entry_order(item):
            s, (_colour, key) = item
            return (s == REFERENCE, not key.isdigit(), int(key) if key.isdigit() else 0, key, s)

        handles += [Line2D([], [], ls="none", marker="o", mfc=colour, mec="white", ms=4.5 if many else 6,
                           label=(f"{key}  " if key else "") + short(display_name(s), 20 if many else 24))
                    for s, (colour, key) in sorted(legend_entries.items(), key=entry_order)]
        fig.legend(handles=handles, loc="outside lower center", ncol=min(len(handles), 4),
                   fontsize=6 if many else 7, handletextpad=0.3, columnspacing=1.0)
        if scaled:
            ax.set_xlabel("front tire stiffness k [MN/m]  (rear tire scaled with it)")
            ax.set_ylabel("front tire damping c [kN·s/m]")
        else:
            ax.set_xlabel("tire stiffness k [MN/m]")
            ax.set_ylabel("tire damping c [kN·s/m]")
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


def tire_markers(comparison) -> list[dict]:
    """k x c map markers for every evaluated supplier's front and rear tire, coloured as elsewhere and keyed
    by the supplier's rank (``R``: the reference tires; ``u1``, ``u2`` ...: suppliers not ranked, by id)."""
    if "supplier" not in comparison:
        return []
    colors = supplier_colors(str(s) for s in comparison["supplier"])
    rows = records(comparison)
    ranks = {}
    for row in rows:
        try:
            ranks.setdefault(str(row["supplier"]), int(float(row.get("rank"))))
        except (TypeError, ValueError):
            pass
    unranked = sorted({str(r["supplier"]) for r in rows} - set(ranks) - {REFERENCE})
    keys = {**{s: str(r) for s, r in ranks.items()}, **{s: f"u{i + 1}" for i, s in enumerate(unranked)},
            REFERENCE: "R"}
    markers = []
    seen = set()
    for row in rows:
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
                            "k_n_per_m": k, "c_n_s_per_m": c, "color": colors[sid][0], "key": keys[sid]})
    return markers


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
