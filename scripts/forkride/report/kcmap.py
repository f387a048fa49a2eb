"""The report's k x c map: seat a_w over tire stiffness and damping, with every supplier's tires marked.

:func:`kc_map` draws ``parametric.json``'s ``kc_map`` (or the ranking model's, ``robust_kc_map.json``) as a
filled contour, with the EU action value's contour where the map crosses it; :func:`tire_markers` gives
the markers of a comparison's tires, keyed by rank and coloured as in the other figures
(:mod:`forkride.report.figures`).
"""

from __future__ import annotations

import math

import matplotlib
import numpy as np
from matplotlib.ticker import MaxNLocator

from forkride.contracts import REFERENCE
from forkride.evaluate.iso2631 import EU_ACTION_A8_M_S2
from forkride.report.style import (
    A_UNIT, REFERENCE_COLOR, STYLE, display_name, empty_message, new_figure, records, save, short, supplier_colors,
)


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
