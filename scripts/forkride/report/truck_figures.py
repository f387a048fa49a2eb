"""Figures of the truck's calibration: the rides as measured and as modelled, their spectra, and the
seat's transmissibility (measured, with its coherence, and the fitted seat's).

Same style and determinism as the other figures (:mod:`forkride.report.style`).
"""

from __future__ import annotations

import matplotlib
import numpy as np

from forkride.report.style import FULL_WIDTH_IN, STYLE, empty_message, legend_above, new_figure, save

MEASURED, MODEL = "#222222", "#d95f02"


def rides(series: dict, path):
    """Seat-base and seat-pad acceleration of every ride over the bars (band-passed as compared)."""
    items = series.get("rides") or []
    with matplotlib.rc_context(STYLE):
        n = max(len(items), 1)
        fig, axes = new_figure(height_in=1.25 * n + 0.6, nrows=n, sharex=False)
        axes = np.atleast_1d(axes)
        if not items:
            empty_message(axes[0], "no ride calibrated")
            return save(fig, path)
        for ax, it in zip(axes, items):
            base = np.asarray(it["measured_seat_base"])
            t = it["t0_s"] + it["dt_s"] * np.arange(base.size)
            ax.plot(t, base, color=MEASURED, lw=0.6, label="seat base, measured")
            ax.plot(t, it["model_seat_base"], color=MODEL, lw=0.6, label="seat base, model")
            if it.get("measured_seat_pad") is not None:
                ax.plot(t, it["measured_seat_pad"], color="#1b9e77", lw=0.8, label="seat pad, measured")
            if it.get("model_seat_pad") is not None:
                ax.plot(t, it["model_seat_pad"], color="#7570b3", lw=0.8, ls="--", label="seat pad, model")
            ax.set_ylabel("m/s²")
            ax.set_title(f"{it['file']} ({it['load_case']})", fontsize=8, loc="left")
        axes[-1].set_xlabel("time in the model's run, s")
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="outside lower center", ncol=4, frameon=False)
        return save(fig, path)


def spectra(series: dict, path):
    """Amplitude spectra of the measured and the model seat-base and seat-pad accelerations, all rides."""
    items = series.get("rides") or []
    with matplotlib.rc_context(STYLE):
        fig, (ax_b, ax_p) = new_figure(height_in=3.6, nrows=2, sharex=True)
        if not items:
            empty_message(ax_b, "no ride calibrated")
            return save(fig, path)

        def amp(x, dt):
            x = np.asarray(x, dtype=float)
            X = np.abs(np.fft.rfft(x - x.mean())) * dt
            return np.fft.rfftfreq(x.size, dt), X

        for k, it in enumerate(items):
            for ax, kind in ((ax_b, "seat_base"), (ax_p, "seat_pad")):
                for src, color, ls in (("measured", MEASURED, "-"), ("model", MODEL, "--")):
                    x = it.get(f"{src}_{kind}")
                    if x is None:
                        continue
                    f, X = amp(x, it["dt_s"])
                    ax.plot(f, X, color=color, ls=ls, lw=0.6, alpha=0.8,
                            label=f"{src}" if k == 0 else None)
        for ax, name in ((ax_b, "seat base"), (ax_p, "seat pad")):
            ax.set_xlim(0.5, 20.0)
            ax.set_ylabel(f"{name}, m/s² s")
        ax_p.set_xlabel("frequency, Hz")
        legend_above(ax_b, ncol=2)
        return save(fig, path)


def transmissibility(series: dict, calibration: dict, path):
    """The measured seat transmissibility (H1, magnitude and phase) with its coherence, and the model's."""
    from forkride.ride.seat import PARAMETERS, SeatModel, transmissibility as closed_form

    tr = series.get("transmissibility")
    par = calibration.get("parameters") or {}
    with matplotlib.rc_context(STYLE):
        fig, (ax_m, ax_c) = new_figure(width_in=FULL_WIDTH_IN, height_in=3.4, nrows=2, sharex=True)
        if not tr:
            empty_message(ax_m, "no seat-pad channel: no measured transmissibility")
            return save(fig, path)
        f = np.asarray(tr["f_hz"])
        keep = f > 0
        ax_m.plot(f[keep], np.asarray(tr["magnitude"])[keep], color=MEASURED, lw=0.8, label="measured (H1)")
        if "seat_natural_frequency_hz" in par:
            seat = SeatModel(*(float(par[f"seat_{n}"]["value"]) for n in PARAMETERS if f"seat_{n}" in par))
            label = f"seat model: {seat.natural_frequency_hz:.2f} Hz, ζ {seat.damping_ratio:.2f}"
            if seat.two_stage:
                label += (f"; cushion {seat.cushion_frequency_hz:.2f} Hz, ζ {seat.cushion_damping_ratio:.2f}, "
                          f"driver {100 * seat.driver_mass_fraction:.0f} %")
            ax_m.plot(f[keep], np.abs(closed_form(seat, f[keep])), color=MODEL, lw=1.0, ls="--", label=label)
        ax_m.axhline(1.0, color="#999999", lw=0.5)
        ax_m.set_ylabel("|pad / base|")
        ax_m.set_ylim(bottom=0)
        ax_c.plot(f[keep], np.asarray(tr["coherence"])[keep], color=MEASURED, lw=0.8)
        ax_c.axhline(0.8, color="#999999", lw=0.5, ls=":")
        ax_c.set_ylim(0, 1.05)
        ax_c.set_ylabel("coherence")
        ax_c.set_xlabel("frequency, Hz")
        ax_c.set_xlim(0.5, 20.0)
        legend_above(ax_m, ncol=2)
        return save(fig, path)
