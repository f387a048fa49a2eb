"""High-level ride simulation: one load case over the obstacle track, and the parametric study.

These are the functions the workflow's rules call; they take the study config's sections as plain
dicts (``vehicle``, ``road``, ``analysis``, ``parametric``) and tire dicts
``{"k_n_per_m", "c_n_s_per_m", "mass_kg", "diameter_m"}``, and return tables and JSON-able metrics.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from forkride.ride import halfcar
from forkride.evaluate import iso2631
from forkride.compare import parametric
from forkride.evaluate import spectra
from forkride.ride import solvers
from forkride.ride import road as road_mod

SOLVERS = ("steady_state", "from_rest")
START_FROM_REST = ("at rest at t = 0; front input on at t = 0 (centre of a bar, as Eq. 16's cosine series "
                   "puts it), rear input on at the rear delay; exact modal transient")
SPECTRUM_SCALING = "single-sided amplitude, rectangular window, 2|X_k|/N (a sinusoid of amplitude A reads A)"


def _analysis(analysis: dict) -> dict:
    fs = float(analysis.get("fs_hz", 2000.0))
    T = float(analysis.get("duration_s", 20.0))
    solver = analysis.get("solver", "steady_state")
    if not (math.isfinite(fs) and fs > 0):
        raise ValueError(f"The parameter 'analysis.fs_hz' must be a finite number > 0 Hz, got {fs!r}.")
    if not (math.isfinite(T) and T > 0):
        raise ValueError(f"The parameter 'analysis.duration_s' must be a finite number > 0 s, got {T!r}.")
    if solver not in SOLVERS:
        raise ValueError(f"The parameter 'analysis.solver' must be one of {list(SOLVERS)}, got {solver!r}.")
    n = int(round(T * fs))
    if n < 2:
        raise ValueError(f"The parameters 'analysis.duration_s' x 'analysis.fs_hz' must give >= 2 samples, "
                         f"got {n}.")
    return {
        "fs": fs, "duration": T, "solver": solver, "n": n,
        "comfort_band": tuple(float(v) for v in analysis.get("comfort_band_hz", (2.5, 5.5))),
        "peak_band": tuple(float(v) for v in analysis.get("peak_band_hz", (4.0, 5.0))),
        "exposure_h": float(analysis.get("daily_exposure_h", 8.0)),
        "rigid": bool(analysis.get("rigid_mount", False)),
    }


def _check_road(road: dict):
    v = road.get("speed_m_per_s", 1.0)
    if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
        raise ValueError(f"The parameter 'road.speed_m_per_s' must be a finite number > 0 m/s, got {v!r}.")


def simulate(model: halfcar.Model, rd: road_mod.HarmonicRoad, t, solver: str) -> dict:
    """Motions of ``model`` over road ``rd`` at times ``t`` with the named exact solver."""
    if solver == "steady_state":
        return solvers.steady_state(model, rd, t)
    return solvers.from_rest_harmonic(model, rd, t)


def _peaks(prefix, f, amp, peak_band):
    pf, pa = spectra.peak(f, amp)
    bf, ba = spectra.peak(f, amp, peak_band)
    return {f"{prefix}_peak_hz": pf, f"{prefix}_peak_m_s2": pa,
            f"{prefix}_band_peak_hz": bf, f"{prefix}_band_peak_m_s2": ba}


def run_load_case(vehicle: dict, load_case: str, front: dict, rear: dict, road: dict, analysis: dict) -> dict:
    """Simulate one load case over the obstacle track and evaluate it (paper section 3, Figs 8-11).

    Parameters
    ----------
    vehicle, road, analysis : dict
        The ``vehicle``, ``road`` and ``analysis`` sections of the study config.
        ``analysis.solver``: ``"steady_state"`` (periodic, exact per harmonic) or ``"from_rest"``
        (switched on at t = 0, rear at its delay; exact modal transient); optional
        ``analysis.rigid_mount`` (bool) uses the rigid-mount limit model.
    load_case : str
        Key of ``vehicle["load_cases"]``.
    front, rear : dict
        Tires ``{"k_n_per_m", "c_n_s_per_m", "mass_kg", "diameter_m"}``.

    Returns
    -------
    dict
        ``timeseries`` (DataFrame: t_s, road_front_m, road_rear_m, body_com_acc_m_s2, seat_acc_m_s2,
        seat_acc_weighted_m_s2 (Wk), x_wf_m, x_wr_m, tire_force_front_n, tire_force_rear_n: total contact
        force, static plus dynamic, compression positive), ``spectrum`` (DataFrame: f_hz,
        com_amplitude_m_s2, seat_amplitude_m_s2), ``third_octave`` (DataFrame: f_centre_hz,
        seat_rms_m_s2, seat_weighted_rms_m_s2) and ``metrics`` (JSON-able dict).
    """
    a = _analysis(analysis)
    _check_road(road)
    p = halfcar.params_from_config(vehicle, load_case, front, rear)
    model = halfcar.build(p, a["rigid"])
    rd = road_mod.from_config(road, p.wheelbase_m, front, rear)
    fs = a["fs"]
    t = np.arange(a["n"]) / fs
    sol = simulate(model, rd, t, a["solver"])
    out = halfcar.outputs(p, sol["x"], sol["xd"], sol["xdd"], sol["r"], sol["rd"])
    static_f, static_r = halfcar.static_tire_loads_n(p)
    com = out["body_com_acc"]
    seat = out["seat_acc"]
    seat_w = iso2631.apply_weighting(seat, fs, "Wk")
    ts = pd.DataFrame({
        "t_s": t,
        "road_front_m": sol["r"][0], "road_rear_m": sol["r"][1],
        "body_com_acc_m_s2": com, "seat_acc_m_s2": seat, "seat_acc_weighted_m_s2": seat_w,
        "x_wf_m": out["x_wf"], "x_wr_m": out["x_wr"],
        "tire_force_front_n": static_f + out["tire_force_front"],
        "tire_force_rear_n": static_r + out["tire_force_rear"],
    })
    f, amp_com = spectra.amplitude_spectrum(com, fs)
    _, amp_seat = spectra.amplitude_spectrum(seat, fs)
    spec = pd.DataFrame({"f_hz": f, "com_amplitude_m_s2": amp_com, "seat_amplitude_m_s2": amp_seat})
    fc, seat_rms = spectra.third_octave_rms(seat, fs)
    _, seat_w_rms = spectra.third_octave_rms(seat_w, fs)
    keep = fc < fs / 2
    third = pd.DataFrame({"f_centre_hz": fc[keep], "seat_rms_m_s2": seat_rms[keep],
                          "seat_weighted_rms_m_s2": seat_w_rms[keep]})

    iso = iso2631.evaluate(seat, fs, "Wk", exposure_hours=a["exposure_h"])
    com_iso = iso2631.evaluate(com, fs, "Wk", exposure_hours=a["exposure_h"])
    # Exact periodic steady-state values, independent of record length and window (Parseval per line).
    Q = solvers.harmonic_solve(model.M, model.C, model.K, model.b, rd.omegas, rd.phasors())
    A_com = parametric.point_harmonics(model, Q, rd.omegas, 0.0)
    A_seat = parametric.point_harmonics(model, Q, rd.omegas, p.seat_offset_m)
    f_lines = rd.omegas / (2 * np.pi)
    metrics = {
        "load_case": load_case,
        **_peaks("com", f, amp_com, a["peak_band"]),
        **_peaks("seat", f, amp_seat, a["peak_band"]),
        "com_line_peak_hz": float(f_lines[np.argmax(np.abs(A_com))]),
        "com_line_peak_m_s2": float(np.abs(A_com).max()),
        "seat_line_peak_hz": float(f_lines[np.argmax(np.abs(A_seat))]),
        "seat_line_peak_m_s2": float(np.abs(A_seat).max()),
        "com_comfort_band_rms_m_s2": spectra.band_rms(com, fs, a["comfort_band"]),
        "seat_comfort_band_rms_m_s2": spectra.band_rms(seat, fs, a["comfort_band"]),
        "com_rms_m_s2": float(np.sqrt(np.mean((com - com.mean()) ** 2))),
        "seat_rms_m_s2": float(np.sqrt(np.mean((seat - seat.mean()) ** 2))),
        "com_a_w_m_s2": com_iso["a_w_m_s2"],
        "a_w_m_s2": iso["a_w_m_s2"],
        "a_w_steady_state_m_s2": float(parametric.harmonic_a_w(A_seat, rd.omegas)),
        "mtvv_m_s2": iso["mtvv_m_s2"],
        "vdv_m_s175": iso["vdv_m_s175"],
        "crest_factor": iso["crest_factor"],
        "basic_method_adequate": iso["basic_method_adequate"],
        "comfort_reaction": iso["comfort_reaction"],
        "comfort_reactions": iso["comfort_reactions"],
        "a8_m_s2": iso["a8_m_s2"],
        "daily_exposure_h": a["exposure_h"],
        "hours_to_action_value": iso["hours_to_action_value"],
        "hours_to_limit_value": iso["hours_to_limit_value"],
        "min_tire_force_front_n": float(ts["tire_force_front_n"].min()),
        "min_tire_force_rear_n": float(ts["tire_force_rear_n"].min()),
        "wheel_lift_off": bool(min(ts["tire_force_front_n"].min(), ts["tire_force_rear_n"].min()) < 0),
        "natural_frequencies_hz": [m.natural_frequency_hz for m in halfcar.modes(model)],
        "damping_ratios": [m.damping_ratio for m in halfcar.modes(model)],
        "choices": {
            "solver": a["solver"], "duration_s": a["duration"], "fs_hz": fs,
            "start": (START_FROM_REST if a["solver"] == "from_rest" else
                      "periodic steady state (no start transient), exact per harmonic"),
            "road_model": rd.model, "harmonics": rd.harmonics, "fundamental_hz": rd.omega / (2 * np.pi),
            "rear_delay_s": rd.delay_s, "spectrum_scaling": SPECTRUM_SCALING,
            "weighting": "Wk (exact analog response applied in the frequency domain)",
            "rigid_mount": a["rigid"], "wheelbase_m": p.wheelbase_m,
            "seat_behind_front_axle_m": p.seat_behind_front_axle_m,
            "mount_k_front_n_per_m": p.k_bf, "mount_k_rear_n_per_m": p.k_br,
            "mount_c_front_n_s_per_m": p.c_bf, "mount_c_rear_n_s_per_m": p.c_br,
        },
    }
    return {"timeseries": ts, "spectrum": spec, "third_octave": third, "metrics": metrics}


def _sweep(p, rd, t, solver, factors, kind, rigid):
    cols = {"t_s": t}
    rows = []
    for fac in factors:  # three factors (paper Figs 12-13): one solve each
        q = parametric.scaled_tires(p, k_factor=fac if kind == "k" else 1.0,
                                    c_factor=fac if kind == "c" else 1.0)
        m = halfcar.build(q, rigid)
        sol = simulate(m, rd, t, solver)
        out = halfcar.outputs(q, sol["x"], sol["xd"], sol["xdd"], sol["r"], sol["rd"])
        cols[f"com_acc_{kind}x{fac:g}_m_s2"] = out["body_com_acc"]
        Q = solvers.harmonic_solve(m.M, m.C, m.K, m.b, rd.omegas, rd.phasors())
        rows.append({
            "factor": float(fac),
            "k_front_n_per_m": q.k_wf, "k_rear_n_per_m": q.k_wr,
            "c_front_n_s_per_m": q.c_wf, "c_rear_n_s_per_m": q.c_wr,
            "com_a_w_m_s2": float(parametric.harmonic_a_w(parametric.point_harmonics(m, Q, rd.omegas, 0.0),
                                                          rd.omegas)),
            "seat_a_w_m_s2": float(parametric.harmonic_a_w(
                parametric.point_harmonics(m, Q, rd.omegas, q.seat_offset_m), rd.omegas)),
            "com_peak_abs_m_s2": float(np.max(np.abs(out["body_com_acc"]))),
        })
    return pd.DataFrame(cols), pd.DataFrame(rows)


def parametric_study(vehicle: dict, front: dict, rear: dict, road: dict, analysis: dict,
                     parametric_cfg: dict, load_case: str = "unloaded") -> dict:
    """The paper's tire stiffness and damping sweeps (section 4, Figs 12-13) and a k x c comfort map.

    Parameters
    ----------
    vehicle, road, analysis : dict
        Config sections, as for :func:`run_load_case`.
    front, rear : dict
        The tires the sweeps start from.
    parametric_cfg : dict
        The ``parametric`` config section: ``stiffness_factors``, ``damping_factors``, ``map_points``,
        ``map_k_range_n_per_m``, ``map_c_range_n_s_per_m``.
    load_case : str
        The paper studies the unloaded truck.

    Returns
    -------
    dict
        ``stiffness_sweep``, ``damping_sweep``: DataFrames of t_s and one body CoM acceleration column
        per factor (both tires scaled together); ``stiffness_summary``, ``damping_summary``: DataFrames
        of factor, tire constants and steady-state a_w (CoM and seat) per factor; ``kc_map``: dict of
        ``k_n_per_m``, ``c_n_s_per_m`` (front tire axes; the rear tire scaled by the same factor),
        ``a_w_m_s2`` seat grid (nk, nc).
    """
    a = _analysis(analysis)
    _check_road(road)
    p = halfcar.params_from_config(vehicle, load_case, front, rear)
    rd = road_mod.from_config(road, p.wheelbase_m, front, rear)
    t = np.arange(a["n"]) / a["fs"]
    kf = parametric.check_factors("parametric.stiffness_factors",
                                  parametric_cfg.get("stiffness_factors", [0.5, 1.0, 1.5]))
    cf = parametric.check_factors("parametric.damping_factors",
                                  parametric_cfg.get("damping_factors", [0.5, 1.0, 1.5]))
    n = int(parametric_cfg.get("map_points", 60))
    if n < 2:
        raise ValueError(f"The parameter 'parametric.map_points' must be an integer >= 2, got {n!r}.")
    klo, khi = (float(v) for v in parametric_cfg.get("map_k_range_n_per_m", (0.5e6, 4.0e6)))
    clo, chi = (float(v) for v in parametric_cfg.get("map_c_range_n_s_per_m", (0.5e3, 4.0e3)))
    if not 0 < klo < khi:
        raise ValueError(f"The parameter 'parametric.map_k_range_n_per_m' must satisfy 0 < lo < hi, "
                         f"got {[klo, khi]}.")
    if not 0 <= clo < chi:
        raise ValueError(f"The parameter 'parametric.map_c_range_n_s_per_m' must satisfy 0 <= lo < hi, "
                         f"got {[clo, chi]}.")
    ks, ksum = _sweep(p, rd, t, a["solver"], kf, "k", a["rigid"])
    cs, csum = _sweep(p, rd, t, a["solver"], cf, "c", a["rigid"])
    kc = parametric.kc_map(p, rd, np.linspace(klo, khi, n), np.linspace(clo, chi, n), rigid=a["rigid"])
    kc["load_case"] = load_case
    return {"stiffness_sweep": ks, "damping_sweep": cs, "stiffness_summary": ksum,
            "damping_summary": csum, "kc_map": kc}
