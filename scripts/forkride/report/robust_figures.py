"""Figures of the robust ranking: P(rank) per supplier and seat a_w against speed.

Same style, colours and determinism as the other figures (:mod:`forkride.report.style`).
"""

from __future__ import annotations

import matplotlib
import numpy as np

from forkride.contracts import REFERENCE
from forkride.report.style import (A_UNIT, FULL_WIDTH_IN, REFERENCE_COLOR, STYLE, empty_message, new_figure, save, short,
                                   supplier_colors)


def rank_probabilities(order: list[str], probabilities: dict, groups: dict, names: dict, path):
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
    """
    n = len(order)
    with matplotlib.rc_context(STYLE):
        fig, (ax,) = new_figure(height_in=max(1.6, 0.42 * n + 1.0), sharex=False)
        ax.set_title("Probability of each rank over the Monte Carlo draws")
        if n == 0:
            empty_message(ax, "no supplier ranked")
            return save(fig, path)
        P = np.array([probabilities[s] for s in order], dtype=float)
        # vector cells (pcolormesh), not an embedded raster image: the report fetches no data: URLs
        ax.pcolormesh(np.arange(n + 1) - 0.5, np.arange(n + 1) - 0.5, P, cmap="Blues", vmin=0.0, vmax=1.0,
                      edgecolors="white", linewidth=0.5)
        ax.set_xlim(-0.5, n - 0.5)
        ax.set_ylim(n - 0.5, -0.5)
        for i in range(n):
            for j in range(n):
                if P[i, j] >= 0.005:
                    ax.text(j, i, f"{P[i, j]:.2f}", ha="center", va="center", fontsize=7,
                            color="white" if P[i, j] > 0.55 else "#222222")
        ax.set_xticks(range(n), [str(r + 1) for r in range(n)])
        ax.set_yticks(range(n), [f"{short(names.get(s, s), 30)}  [group {groups[s]}]" for s in order])
        ax.set_xlabel("rank")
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
        fig, axes = new_figure(width_in=FULL_WIDTH_IN, height_in=2.5 * max(len(cases), 1) + 0.6,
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
                ax.fill_between(v, lo, hi, color=colour, alpha=0.15, lw=0)
                ax.plot(v, rc["nominal"]["a_w_seat_m_s2"], color=colour, ls=ls, marker="o", ms=2.5,
                        label=short(names.get(s, s), 28) if case == cases[0] else None)
            ax.set_ylabel(f"seat a_w [{A_UNIT}]")
            ax.set_ylim(bottom=0)
        axes[-1].set_xlabel("speed [m/s]")
        axes[0].legend(loc="upper left", ncol=2, fontsize=6.5)
        return save(fig, path)


__all__ = ["rank_probabilities", "aw_vs_speed", "REFERENCE"]
