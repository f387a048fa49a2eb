"""Evaluation of a ride response: time-history table, spectra, one-third octaves, ISO 2631-1 metrics.

Takes a :class:`forkride.ride.paper.Response` and returns the tables and JSON-able metrics of the
``results/ride/<supplier>/<case>`` files (paper Figs 8-11 and beyond).
"""

from __future__ import annotations

import numpy as np

from forkride.evaluate import iso2631, spectra

SPECTRUM_SCALING = "single-sided amplitude, rectangular window, 2|X_k|/N (a sinusoid of amplitude A reads A)"
WEIGHTING_NOTE = "Wk (exact analog response applied in the frequency domain)"
TIMESERIES_COLUMNS = ["t_s", "road_front_m", "road_rear_m", "body_com_acc_m_s2", "seat_acc_m_s2",
                      "seat_acc_weighted_m_s2", "x_wf_m", "x_wr_m", "tire_force_front_n", "tire_force_rear_n"]


def _peaks(prefix, f, amp, peak_band):
    pf, pa = spectra.peak(f, amp)
    bf, ba = spectra.peak(f, amp, peak_band)
    return {f"{prefix}_peak_hz": pf, f"{prefix}_peak_m_s2": pa,
            f"{prefix}_band_peak_hz": bf, f"{prefix}_band_peak_m_s2": ba}


def evaluate(resp, load_case: str, *, frames: bool = True) -> dict:
    """Spectra and ISO 2631-1 metrics of one load case's response.

    Returns
    -------
    dict
        ``timeseries`` (DataFrame, :data:`TIMESERIES_COLUMNS`; tire forces total, compression positive),
        ``spectrum`` (f_hz, com_amplitude_m_s2, seat_amplitude_m_s2), ``third_octave`` (f_centre_hz,
        seat_rms_m_s2, seat_weighted_rms_m_s2), ``psd`` (f_hz, seat_psd_m2_s4_per_hz, com_psd_m2_s4_per_hz)
        and ``metrics`` (JSON-able dict). With ``frames=False`` the tables are dicts of columns
        (name -> array, for :func:`forkride.pipeline.jsonio.write_csv`), so a job needs no pandas.
    """
    from forkride.ride.paper import choices

    if frames:
        import pandas as pd

    def table(columns, order=None):
        if frames:
            return pd.DataFrame(columns, columns=order)
        return {c: columns[c] for c in order} if order else dict(columns)

    s = resp.settings
    fs = s.fs_hz
    com, seat = resp.com_acc, resp.seat_acc
    seat_w = iso2631.apply_weighting(seat, fs, "Wk")
    tf, tr = resp.tire_forces_n
    ts = table({
        "t_s": resp.t, "road_front_m": resp.r[0], "road_rear_m": resp.r[1],
        "body_com_acc_m_s2": com, "seat_acc_m_s2": seat, "seat_acc_weighted_m_s2": seat_w,
        "x_wf_m": resp.outputs["x_wf"], "x_wr_m": resp.outputs["x_wr"],
        "tire_force_front_n": tf, "tire_force_rear_n": tr,
    }, TIMESERIES_COLUMNS)
    f, amp_com = spectra.amplitude_spectrum(com, fs)
    _, amp_seat = spectra.amplitude_spectrum(seat, fs)
    spec = table({"f_hz": f, "com_amplitude_m_s2": amp_com, "seat_amplitude_m_s2": amp_seat})
    fp, p_seat = spectra.psd(seat, fs)
    _, p_com = spectra.psd(com, fs)
    psd = table({"f_hz": fp, "seat_psd_m2_s4_per_hz": p_seat, "com_psd_m2_s4_per_hz": p_com})
    fc, seat_rms = spectra.third_octave_rms(seat, fs)
    _, seat_w_rms = spectra.third_octave_rms(seat_w, fs)
    keep = fc < fs / 2
    third = table({"f_centre_hz": fc[keep], "seat_rms_m_s2": seat_rms[keep],
                          "seat_weighted_rms_m_s2": seat_w_rms[keep]})

    iso = iso2631.evaluate(seat, fs, "Wk", exposure_hours=s.daily_exposure_h)
    com_iso = iso2631.evaluate(com, fs, "Wk", exposure_hours=s.daily_exposure_h)
    # Exact periodic steady-state values, independent of record length and window (Parseval per line).
    A_com = resp.line_accelerations(0.0)
    A_seat = resp.line_accelerations(resp.params.seat_offset_m)
    f_lines = resp.line_frequencies_hz
    modes = resp.modes
    metrics = {
        "load_case": load_case,
        **_peaks("com", f, amp_com, s.peak_band_hz),
        **_peaks("seat", f, amp_seat, s.peak_band_hz),
        "com_line_peak_hz": float(f_lines[np.argmax(np.abs(A_com))]),
        "com_line_peak_m_s2": float(np.abs(A_com).max()),
        "seat_line_peak_hz": float(f_lines[np.argmax(np.abs(A_seat))]),
        "seat_line_peak_m_s2": float(np.abs(A_seat).max()),
        "com_comfort_band_rms_m_s2": spectra.band_rms(com, fs, s.comfort_band_hz),
        "seat_comfort_band_rms_m_s2": spectra.band_rms(seat, fs, s.comfort_band_hz),
        "com_rms_m_s2": float(np.sqrt(np.mean((com - com.mean()) ** 2))),
        "seat_rms_m_s2": float(np.sqrt(np.mean((seat - seat.mean()) ** 2))),
        "com_a_w_m_s2": com_iso["a_w_m_s2"],
        "a_w_m_s2": iso["a_w_m_s2"],
        "a_w_steady_state_m_s2": float(iso2631.harmonic_a_w(A_seat, resp.road.omegas)),
        "mtvv_m_s2": iso["mtvv_m_s2"],
        "vdv_m_s175": iso["vdv_m_s175"],
        "crest_factor": iso["crest_factor"],
        "basic_method_adequate": iso["basic_method_adequate"],
        "comfort_reaction": iso["comfort_reaction"],
        "comfort_reactions": iso["comfort_reactions"],
        "a8_m_s2": iso["a8_m_s2"],
        "daily_exposure_h": s.daily_exposure_h,
        "hours_to_action_value": iso["hours_to_action_value"],
        "hours_to_limit_value": iso["hours_to_limit_value"],
        "min_tire_force_front_n": float(tf.min()),
        "min_tire_force_rear_n": float(tr.min()),
        "wheel_lift_off": bool(min(tf.min(), tr.min()) < 0),
        "natural_frequencies_hz": [m.natural_frequency_hz for m in modes],
        "damping_ratios": [m.damping_ratio for m in modes],
        "choices": {**choices(resp), "spectrum_scaling": SPECTRUM_SCALING, "weighting": WEIGHTING_NOTE},
    }
    return {"timeseries": ts, "spectrum": spec, "third_octave": third, "psd": psd, "metrics": metrics}
