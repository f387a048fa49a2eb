"""Figures of the robust ranking: pairwise separability, P(rank) per supplier and seat a_w against speed.

Same style, colours and determinism as the other figures (:mod:`forkride.report.style`).
"""

from __future__ import annotations

import matplotlib
import numpy as np

from forkride.contracts import REFERENCE
from forkride.report.style import (A_UNIT, FULL_WIDTH_IN, REFERENCE_COLOR, STYLE, empty_message, new_figure, save, short,
                                   supplier_colors)


#: Above this many suppliers a matrix figure prints its values as whole percentages, smaller.
DENSE_N = 12


def _matrix_height(n: int) -> float:
    """Height [in] of an n x n matrix figure at full width: square cells up to a page's height."""
    return min(8.6, max(1.6, 0.42 * n + 1.0) if n <= DENSE_N else 0.2 * n + 2.2)


def _label(names: dict, s: str, rank: int, groups: dict, letters: dict | None, n: int) -> str:
    tag = f"group {groups[s]}" + (f", {letters[s]}" if letters else "")
    return f"{rank}. {short(names.get(s, s), 30 if n <= DENSE_N else 22)}  [{tag}]"


def pairwise_p_better(order: list[str], pairwise: dict, groups: dict, letters: dict, names: dict,
                      tie_probability: float, path):
    """P(row supplier scores lower than column supplier) over the paired draws, suppliers in ranking order.

    Pairs that the draws separate (one better in at least ``tie_probability`` of them) are shaded strongly,
    blue where the row is the better, orange where the column is; pairs that cannot be told apart are pale
    and carry their percentage. Rules mark the tie groups; the row labels give each supplier's group and
    letters (:mod:`forkride.compare.ranking`).

    Parameters
    ----------
    order : list of str
        Suppliers best first.
    pairwise : dict
        a -> b -> P(a scores lower than b) (``comparison.json["pairwise_p_better"]``).
    groups, letters : dict
        supplier -> tie group number, supplier -> its letters.
    names : dict
        supplier -> display name.
    tie_probability : float
        The tie rule's threshold.
    """
    from matplotlib.colors import BoundaryNorm, ListedColormap

    n = len(order)
    t = float(tie_probability)
    with matplotlib.rc_context(STYLE):
        fig, (ax,) = new_figure(height_in=_matrix_height(n), sharex=False)
        ax.set_title("P(row scores lower than column) over the paired draws")
        if n == 0:
            empty_message(ax, "no supplier ranked")
            return save(fig, path)
        P = np.array([[pairwise[a][b] if a != b else np.nan for b in order] for a in order], dtype=float)
        bounds = [0.0, 0.05, 1 - t, 0.5, t, 0.95, 1.0]
        cmap = ListedColormap(["#a63603", "#f16913", "#fde0c5", "#deebf7", "#4292c6", "#08306b"])
        cmap.set_bad("#9ca3af")
        norm = BoundaryNorm(bounds, cmap.N)
        mesh = ax.pcolormesh(np.arange(n + 1) - 0.5, np.arange(n + 1) - 0.5, np.ma.masked_invalid(P), cmap=cmap,
                             norm=norm, edgecolors="white", linewidth=0.4 if n <= DENSE_N else 0.25)
        ax.set_xlim(-0.5, n - 0.5)
        ax.set_ylim(n - 0.5, -0.5)
        fs = 7 if n <= DENSE_N else max(4.0, min(6.0, 150 / n))
        for i in range(n):
            for j in range(n):
                v = P[i, j]
                if not np.isfinite(v):
                    continue
                if n <= DENSE_N:
                    ax.text(j, i, f"{v:.2f}", ha="center", va="center", fontsize=fs,
                            color="white" if (v >= 0.95 or v < 0.05) else "#222222")
                elif 1 - t < v < t:  # the pairs the draws cannot tell apart: their percentage
                    ax.text(j, i, f"{100 * v:.0f}", ha="center", va="center", fontsize=fs, color="#222222")
        ax.set_xticks(range(n), [str(r + 1) for r in range(n)], fontsize=7.5 if n <= DENSE_N else 5.5)
        ax.set_yticks(range(n), [_label(names, s, r + 1, groups, letters, n) for r, s in enumerate(order)],
                      fontsize=7.5 if n <= DENSE_N else 5.5)
        ax.set_xlabel("column: supplier by rank")
        ax.xaxis.set_label_position("top")
        ax.xaxis.tick_top()
        ax.grid(False)
        for i in range(1, n):  # rules between tie groups
            if groups[order[i]] != groups[order[i - 1]]:
                ax.axhline(i - 0.5, color="#111111", lw=0.9)
                ax.axvline(i - 0.5, color="#111111", lw=0.9)
        cb = fig.colorbar(mesh, ax=ax, location="bottom", fraction=0.035 if n > DENSE_N else 0.06, pad=0.02,
                          aspect=40)
        cb.set_ticks([0, 1 - t, 0.5, t, 1], labels=["0", f"{1 - t:.2g}", "0.5", f"{t:.2g}", "1"])
        cb.ax.tick_params(labelsize=7)
        cb.set_label(f"P(row better); pale: not told apart (between {1 - t:.2g} and {t:.2g}); "
                     "dark: in 95 % of the draws or more", fontsize=7)
        return save(fig, path)


def rank_probabilities(order: list[str], probabilities: dict, groups: dict, names: dict, path,
                       letters: dict | None = None):
    """P(rank r) of every ranked supplier as a shaded matrix, suppliers in ranking order.

    Parameters
    ----------
    order : list of str
        Suppliers best first.
    probabilities : dict
        supplier -> list, entry r-1 is P(rank r).
    groups : dict
        supplier -> tie group number.
    names : dict
        supplier -> display name.
    letters : dict, optional
        supplier -> its tie letters, shown beside the group.
    """
    n = len(order)
    with matplotlib.rc_context(STYLE):
        fig, (ax,) = new_figure(height_in=_matrix_height(n), sharex=False)
        ax.set_title("Probability of each rank over the Monte Carlo draws")
        if n == 0:
            empty_message(ax, "no supplier ranked")
            return save(fig, path)
        P = np.array([probabilities[s] for s in order], dtype=float)
        # vector cells (pcolormesh), not an embedded raster image: the report fetches no data: URLs
        ax.pcolormesh(np.arange(n + 1) - 0.5, np.arange(n + 1) - 0.5, P, cmap="Blues", vmin=0.0, vmax=1.0,
                      edgecolors="white", linewidth=0.5 if n <= DENSE_N else 0.25)
        ax.set_xlim(-0.5, n - 0.5)
        ax.set_ylim(n - 0.5, -0.5)
        dense = n > DENSE_N
        for i in range(n):
            for j in range(n):
                if P[i, j] >= (0.005 if not dense else 0.05):
                    ax.text(j, i, f"{100 * P[i, j]:.0f}" if dense else f"{P[i, j]:.2f}", ha="center", va="center",
                            fontsize=max(4.0, min(6.0, 150 / n)) if dense else 7,
                            color="white" if P[i, j] > 0.55 else "#222222")
        ax.set_xticks(range(n), [str(r + 1) for r in range(n)], fontsize=5.5 if dense else 7.5)
        ax.set_yticks(range(n), [_label(names, s, r + 1, groups, letters, n) for r, s in enumerate(order)],
                      fontsize=5.5 if dense else 7.5)
        ax.set_xlabel("rank" + (" (cells: P in %, shown from 5 %)" if dense else ""))
        ax.grid(False)
        for i in range(1, n):  # a rule between tie groups
            if groups[order[i]] != groups[order[i - 1]]:
                ax.axhline(i - 0.5, color="#b22222", lw=1.0)
        return save(fig, path)


def aw_vs_speed(robust: dict, cases: list[str], case_labels: dict, names: dict, path):
    """Seat a_w against speed per supplier and load case: identified tires (line) and the 5-95 %
    range over the tire draws (band)."""
    ids = sorted(s for s, r in robust.items() if r.get("status") == "evaluated")
    colors = supplier_colors(ids)
    with matplotlib.rc_context(STYLE):
        legend_rows = 0 if len(ids) <= 8 else -(-len(ids) // (3 if len(ids) <= 24 else 4))
        fig, axes = new_figure(width_in=FULL_WIDTH_IN, height_in=2.5 * max(len(cases), 1) + 0.6 + 0.13 * legend_rows,
                                nrows=max(len(cases), 1))
        if not ids:
            empty_message(axes[0], "no supplier evaluated")
            return save(fig, path)
        for ax, case in zip(axes, cases):
            ax.set_title(f"Seat a_w over the test track: {case_labels.get(case, case)}")
            for s in ids:
                r = robust[s]
                v = np.asarray(r["speeds_m_per_s"], dtype=float)
                rc = r["cases"].get(case)
                if rc is None:
                    continue
                colour, ls = colors.get(s, (REFERENCE_COLOR, "--"))
                draws = np.asarray(rc["draws"]["a_w_seat_m_s2"], dtype=float)
                lo, hi = np.percentile(draws, [5, 95], axis=0)
                ax.fill_between(v, lo, hi, color=colour, alpha=0.15 if len(ids) <= 8 else 0.05, lw=0)
                ax.plot(v, rc["nominal"]["a_w_seat_m_s2"], color=colour, ls=ls, marker="o", ms=2.5,
                        label=short(names.get(s, s), 28) if case == cases[0] else None)
            ax.set_ylabel(f"seat a_w [{A_UNIT}]")
            ax.set_ylim(bottom=0)
        axes[-1].set_xlabel("speed [m/s]")
        if len(ids) <= 8:
            axes[0].legend(loc="upper left", ncol=2, fontsize=6.5)
        else:  # a legend of many suppliers goes below the axes, never over the data
            fig.legend(loc="outside lower center", ncol=3 if len(ids) <= 24 else 4, fontsize=5.5,
                       handlelength=2.6, columnspacing=1.0)
        return save(fig, path)


__all__ = ["pairwise_p_better", "rank_probabilities", "aw_vs_speed", "REFERENCE"]
