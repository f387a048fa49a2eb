"""The report's figures of one supplier: bounce fits, ride time histories and spectra.

One function per figure; each takes result tables (``{column: values}`` from
:func:`forkride.pipeline.jsonio.read_table`, or pandas DataFrames, with the column names of the
results contract) and writes exactly one SVG file, styled by :mod:`forkride.report.style` through a
local ``rc_context`` (no global matplotlib state, no pyplot).
"""

from __future__ import annotations

import math

import matplotlib
import numpy as np

from forkride.report.style import (
    A_UNIT, FULL_WIDTH_IN, HALF_WIDTH_IN, STYLE, values_of, decimate_minmax, empty_message, has_data,
    legend_above, new_figure, save, set_title, shade_band, spectrum_xlim,
)


def bounce_overlay(trace, path, *, title: str, nrmse: float | None = None):
    """Measured versus simulated drop-test acceleration at the probe (paper Figs 4-5).

    Parameters
    ----------
    trace : table with ``t_s`` [s], ``measured_m_s2``, ``simulated_m_s2`` [m/s^2];
        may be empty (no accepted drop), then the figure says so.
    path : output SVG path.
    title : figure title.
    nrmse : normalised r.m.s. error of the waveform fit, printed in the legend when given.
    """
    cols = ["t_s", "measured_m_s2"]
    with matplotlib.rc_context(STYLE):
        fig, (ax,) = new_figure(width_in=HALF_WIDTH_IN, height_in=2.2)
        set_title(ax, title, HALF_WIDTH_IN)
        if not has_data(trace, cols):
            empty_message(ax, "no accepted drop")
        else:
            t = values_of(trace, "t_s")
            ax.plot(*decimate_minmax(t, values_of(trace, "measured_m_s2")), color="#0072B2", lw=0.9,
                    label="measured")
            if "simulated_m_s2" in trace and np.isfinite(values_of(trace, "simulated_m_s2")).any():
                label = "simulated (Eq. 1-2)"
                if nrmse is not None and math.isfinite(nrmse):
                    label += f", NRMSE {nrmse:.3f}"
                ax.plot(*decimate_minmax(t, values_of(trace, "simulated_m_s2")), color="#D55E00",
                        lw=0.9, ls="--", label=label)
            ax.set_xlim(float(np.nanmin(t)), float(np.nanmax(t)))
            ax.set_xlabel("time [s]")
            ax.set_ylabel(f"acceleration [{A_UNIT}]")
            # The bounces decay: the upper right corner is free.
            ax.legend(loc="upper right", fontsize=6.8, handlelength=1.6)
        return save(fig, path)


def ride_time_history(ts, path, *, title: str):
    """Body centre-of-mass and driver's seat vertical acceleration versus time (Figs 8-9).

    Parameters
    ----------
    ts : table with ``t_s`` [s], ``body_com_acc_m_s2``, ``seat_acc_m_s2`` and optionally
        ``seat_acc_weighted_m_s2`` [m/s^2] (ISO 2631-1 W_k weighted).
    """
    with matplotlib.rc_context(STYLE):
        fig, axes = new_figure(height_in=3.2, nrows=2)
        set_title(axes[0], title, FULL_WIDTH_IN - 2.2)  # the legend shares the strip
        if not has_data(ts, ["t_s", "body_com_acc_m_s2"]):
            empty_message(axes[0], "not evaluated")
            empty_message(axes[1], "")
            return save(fig, path)
        t = values_of(ts, "t_s")
        axes[0].plot(*decimate_minmax(t, values_of(ts, "body_com_acc_m_s2")), color="#0072B2", lw=0.7,
                     label="body centre of mass")
        axes[0].set_ylabel(f"CoM [{A_UNIT}]")
        if "seat_acc_m_s2" in ts:
            axes[1].plot(*decimate_minmax(t, values_of(ts, "seat_acc_m_s2")), color="#009E73", lw=0.7,
                         label="seat, unweighted")
        if "seat_acc_weighted_m_s2" in ts:
            axes[1].plot(*decimate_minmax(t, values_of(ts, "seat_acc_weighted_m_s2")), color="#D55E00",
                         lw=0.7, label="seat, W_k weighted")
        axes[1].set_ylabel(f"seat [{A_UNIT}]")
        axes[1].set_xlabel("time [s]")
        axes[1].set_xlim(float(np.nanmin(t)), float(np.nanmax(t)))
        for ax in axes:
            legend_above(ax)
        return save(fig, path)


def ride_spectrum(spec, path, *, title: str, band_hz=(2.5, 5.5)):
    """Amplitude spectrum of body CoM and seat acceleration with the comfort band shaded
    (paper Figs 10-11).

    Parameters
    ----------
    spec : table with ``f_hz`` [Hz], ``com_amplitude_m_s2`` and ``seat_amplitude_m_s2``
        (single-sided amplitude [m/s^2]).
    band_hz : (low, high) band to shade [Hz]; ``None`` for none.
    """
    with matplotlib.rc_context(STYLE):
        fig, (ax,) = new_figure(width_in=HALF_WIDTH_IN, height_in=2.2)
        set_title(ax, title, HALF_WIDTH_IN)
        if not has_data(spec, ["f_hz", "com_amplitude_m_s2"]):
            empty_message(ax, "not evaluated")
            return save(fig, path)
        f = values_of(spec, "f_hz")
        top = spectrum_xlim([spec], band_hz)
        shade_band(ax, band_hz)
        keep = f <= top * 1.02
        for col, colour, label in (("com_amplitude_m_s2", "#0072B2", "body centre of mass"),
                                   ("seat_amplitude_m_s2", "#D55E00", "seat")):
            if col in spec:
                y = values_of(spec, col)[keep]
                ax.plot(f[keep], y, color=colour, lw=0.9, label=label,
                        marker="o" if keep.sum() <= 80 else None, ms=2.2)
        ax.set_xlim(0, top)
        ax.set_ylim(bottom=0)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(f"amplitude [{A_UNIT}]")
        ax.legend(loc="upper right", bbox_to_anchor=(1.0, 0.9), fontsize=6.8, handlelength=1.6)
        return save(fig, path)


def law_curves(fit: dict, loops, path, *, title: str):
    """The tire's measured force against compression and compression rate, with its contact law and the
    linear fit over it; the truck's static operating points marked and the drops' range shaded.

    Parameters
    ----------
    fit : the ``results/fits/<supplier>/<position>.json`` record (``law``, ``operating_points``, ``tire``).
    loops : table with ``impact``, ``deflection_m``, ``deflection_rate_m_per_s``, ``force_n``
        (:func:`forkride.identify.law.measured_loops`); may be empty.
    path : output SVG path.
    title : figure title.
    """
    from forkride.identify.law import law_of

    with matplotlib.rc_context(STYLE):
        fig, axes = new_figure(width_in=FULL_WIDTH_IN, height_in=2.5, ncols=2)
        set_title(axes[0], title, FULL_WIDTH_IN)
        law = fit.get("law")
        if not law or not has_data(loops, ["deflection_m", "force_n"]):
            for ax in axes:
                empty_message(ax, "no contact law identified")
            return save(fig, path)
        tl = law_of(law)
        k, c = fit["tire"]["k_n_per_m"], fit["tire"]["c_n_s_per_m"]
        d, w, f = (values_of(loops, col) for col in ("deflection_m", "deflection_rate_m_per_s", "force_n"))
        imp = values_of(loops, "impact")
        points = fit.get("operating_points") or {}
        d_top = max([float(np.nanmax(d))] + [op["static_deflection_m"] for op in points.values()]) * 1.1
        dd = np.linspace(0.0, d_top, 200)
        ax = axes[0]
        d_max = law.get("max_deflection_m")
        if d_max:
            ax.axvspan(0.0, 1e3 * d_max, color="#999999", alpha=0.15, lw=0, label="drops' range")
        for j in np.unique(imp):
            sel = imp == j
            ax.plot(1e3 * d[sel], 1e-3 * f[sel], color="#0072B2", lw=0.7, alpha=0.8,
                    label="measured (first drop)" if j == imp[0] else None)
        form = "linear" if tl.is_linear else f"law n {tl.n:.2f}, p {tl.p:.2f}"
        ax.plot(1e3 * dd, 1e-3 * tl.force(dd, 0.0), color="#D55E00", lw=1.2, label=f"spring of the {form}")
        ax.plot(1e3 * dd, 1e-3 * k * dd, color="#009E73", lw=1.0, ls="--", label="linear fit k d")
        for case, op in sorted(points.items()):
            ax.plot(1e3 * op["static_deflection_m"], 1e-3 * op["static_load_n"], marker="o", ms=4,
                    color="#CC79A7", ls="none")
            ax.annotate(case, (1e3 * op["static_deflection_m"], 1e-3 * op["static_load_n"]), fontsize=6,
                        xytext=(3, -8), textcoords="offset points")
        ax.set_xlabel("compression d [mm]")
        ax.set_ylabel("tire force [kN]")
        ax.set_xlim(0.0, 1e3 * d_top)
        ax.set_ylim(bottom=0.0)
        ax.legend(loc="upper left", fontsize=6.2, handlelength=1.4)
        ax = axes[1]
        spring = tl.force(d, 0.0)
        ax.plot(w, 1e-3 * (f - spring), color="#0072B2", lw=0.7, alpha=0.8, label="measured - spring")
        ax.plot(w, 1e-3 * (tl.force(d, w) - spring), color="#D55E00", lw=1.0, label="law's damping")
        ax.plot(w, 1e-3 * (np.maximum(k * d + c * w, 0.0) - k * d), color="#009E73", lw=1.0, ls="--",
                label="linear fit c d'")
        ax.axhline(0.0, color="#666666", lw=0.5)
        ax.set_xlabel("compression rate d' [m/s]")
        ax.set_ylabel("force beyond the spring [kN]")
        ax.legend(loc="upper left", fontsize=6.2, handlelength=1.4)
        return save(fig, path)
