"""Tire identification from drop-test records: the public API of the pipeline and the CLI.

:func:`identify_record` segments the impacts (:mod:`forkride.identify.segment`), runs the three
methods side by side (:mod:`forkride.identify.methods`: ``paper`` = seed paper Eq. 5-7,
``impacts`` = flight-time restitution with the exact contact model, ``waveform`` = least squares
of the sensor signal) and recommends one; :func:`validation_trace` gives the data of the paper's
Figs 4-5. Results are plain JSON-able dicts in SI units. Repeat drops of one tire are merged by
:func:`forkride.identify.combine.combine_drops`.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from forkride.contracts import STANDARD_GRAVITY
from forkride.identify import bounce, drop_checks, plausibility, sensor
from forkride.errors import InputError
from forkride.identify.methods import eq5_damping, eq6_stiffness, impacts_method, paper_method, waveform_method
from forkride.identify.segment import find_impacts, free_fall_highpass_hz, release_time
from forkride.contracts import METHODS

#: Defaults of config.yaml ``protocol`` for callers without a study (the CLI): fitted natural
#: frequencies outside the band are refused (units, sensitivity or filtering wrong; the domain notes
#: give 15-60 Hz as the plausible band for these wheels); the waveform fit is recommended when its
#: NRMSE and CI half-widths (relative) are below the two limits.
NATURAL_FREQUENCY_BAND_HZ = (5.0, 200.0)
MAX_NRMSE = 0.15
MAX_CI_REL = 0.10
#: Ratio band of waveform impact speeds to flight-time speeds outside which the waveform fit failed.
SPEED_RATIO_BAND = (0.5, 2.0)
#: Band of the waveform fit's first touchdown speed over ``sqrt(2 g h0)`` outside which the fit ran
#: away (the drop height is known to a few centimetres: +-10 % in speed at 0.25 m +- 0.05 m).
TOUCHDOWN_RATIO_BAND = (0.8, 1.25)
#: Wider band for the check before any fit, from pulse areas: the high-pass takes a share of a long
#: pulse's area (about 2 pi f_c dT / 2), so only a gross scale error is refused there.
AREA_RATIO_BAND = (0.25, 4.0)
#: Default of config.yaml ``protocol.drop_height_tolerance_m``: the first fall in the record must be
#: the stated drop height within it (:func:`forkride.identify.drop_checks.first_fall`).
DROP_HEIGHT_TOLERANCE_M = 0.05


def _impact_speeds(impacts, drop_height_m):
    """Touchdown speed per impact: from the drop height for the first, flight times after."""
    v = [float(np.sqrt(2.0 * STANDARD_GRAVITY * drop_height_m))]
    for imp in impacts[:-1]:
        v.append(imp["rebound_speed_m_per_s"] if imp["rebound_speed_m_per_s"] else v[-1])
    return v


def _check_inputs(source, mass_kg, drop_height_m):
    if not (np.isfinite(mass_kg) and mass_kg > 0):
        raise InputError(source, "mass", f"must be a positive number of kg, got {mass_kg!r}")
    if not (np.isfinite(drop_height_m) and drop_height_m > 0):
        raise InputError(source, "drop height", f"must be a positive number of m, got {drop_height_m!r}")


def _check_scale(source, impacts):
    """Refuse a record whose pulse areas disagree with its flight times (units, sensitivity).

    The area of a contact pulse is ``v_in + v_out + g dT`` (Eq. 2 integrated); the speeds follow
    independently from the flight times before and after, ``v = g t_f / 2``.
    """
    ratios = []
    for i in range(1, min(len(impacts) - 1, 4)):
        tf0, tf1 = impacts[i - 1]["flight_time_s"], impacts[i]["flight_time_s"]
        if tf0 and tf1:
            expect = 0.5 * STANDARD_GRAVITY * (tf0 + tf1) + STANDARD_GRAVITY * impacts[i]["contact_time_s"]
            ratios.append(impacts[i]["area"] / expect)
    if ratios:
        ratio = float(np.median(ratios))
        if not AREA_RATIO_BAND[0] <= ratio <= AREA_RATIO_BAND[1]:
            raise InputError(source, "acceleration scale", f"impact speeds from the signal are {ratio:.3g} "
                             "times those from the flight times: wrong units or sensitivity")


def _check_fn(source, k, mass_kg, method, band):
    fn = bounce.natural_frequency_hz(k, mass_kg)
    lo, hi = band
    if not lo <= fn <= hi:
        raise InputError(source, "natural frequency", f"{fn:.4g} Hz from the {method} fit is outside "
                         f"{lo:g}-{hi:g} Hz: check units, sensitivity, filtering or the mass")
    return fn


def _refuse(source, refusals):
    raise InputError(source, refusals[0]["field"], "; ".join(p["message"] for p in refusals))


def identify_record(record, mass_kg, drop_height_m, *, natural_frequency_band_hz=NATURAL_FREQUENCY_BAND_HZ,
                    max_nrmse=MAX_NRMSE, max_ci_rel=MAX_CI_REL,
                    drop_height_tolerance_m=DROP_HEIGHT_TOLERANCE_M) -> dict:
    """Identify tire stiffness and damping from one drop record by three methods.

    Parameters
    ----------
    record : AccelerationRecord
        The measured record (m/s^2 as measured, AC- or DC-coupled).
    mass_kg : float
        Dropped mass including the wheel, kg.
    drop_height_m : float
        Lowest point of the tire above the ground at release, m.
    natural_frequency_band_hz : (float, float)
        Fits whose ``sqrt(k/m) / 2 pi`` lies outside are refused (config ``protocol``).
    max_nrmse, max_ci_rel : float
        The waveform fit is recommended only below this NRMSE and relative 95 % CI half-width
        (config ``protocol``); otherwise the flight-time restitution is.
    drop_height_tolerance_m : float
        The first fall in the record must match ``drop_height_m`` within this (config ``protocol``).

    Returns
    -------
    dict
        ``source``; ``methods`` with ``paper``, ``impacts``, ``waveform`` (each k [N/m], c [N s/m],
        eps, contact_time_s, n_bounces, ...; waveform adds k_ci95, c_ci95, nrmse; a method that
        failed has ``error`` instead); ``recommended`` (k, c, method, reason);
        ``natural_frequency_hz`` of the recommended k; ``impacts`` (start_s, end_s,
        contact_time_s, flight_time_s, rebound_speed_m_per_s, peak_m_per_s2); ``n_bounces``;
        ``highpass_hz_free_fall``, the AC-coupling corner read from the first free fall (0 if
        DC-coupled, None if the free fall is not in the record), which the waveform fit models;
        ``drop_height_from_record_m``, ``g t^2 / 2`` from the release seen in the record to the
        first touchdown (None if the record starts after the release); ``signal_flags``
        (:mod:`forkride.identify.plausibility`: dropouts repaired, clipped plateaus, spectral
        lines; :mod:`forkride.identify.drop_checks`: the release not in the record; a tire left to the
        paper's Eq. 5-7 alone), ``repaired_samples``.

    Raises
    ------
    InputError
        Clipped impacts, downward (inverted) pulses, fewer than two impacts, natural frequency
        outside ``natural_frequency_band_hz``, an acceleration scale inconsistent with the flight times (units or
        sensitivity wrong), bad mass or drop height, a record that is not a drop of this wheel as
        stated (:func:`forkride.identify.drop_checks.screen`: energy gained, no bounce decay, a start
        inside a contact, no free fall, a first fall other than the stated height), or no method
        succeeding.
    """
    src = record.source
    _check_inputs(src, mass_kg, drop_height_m)
    band = tuple(float(x) for x in natural_frequency_band_hz)
    # isolated dropout samples first: one -200 g sample would otherwise read as an inverted sensor
    a_fixed, repaired = plausibility.repair_dropouts(record.t, record.a, record.fs)
    if repaired:
        record = dataclasses.replace(record, a=a_fixed)
    impacts = find_impacts(record)
    _check_scale(src, impacts)
    t_r = release_time(record, impacts[0]["start_s"])  # once per drop: the corner and the height use it
    hp = free_fall_highpass_hz(record, impacts[0]["start_s"], drop_height_m, release_s=t_r)
    # is it a drop of this wheel at all? before any fit: the fits assume a fall from the stated height
    problems = drop_checks.screen(record, impacts, drop_height_m, float(drop_height_tolerance_m),
                                  release_s=t_r, highpass_hz=hp)
    refusals = [p for p in problems if p["refuse"]]
    # a tire outside the natural-frequency band (contacts as long as the baseline window, or far
    # shorter than a sample's worth of them) is not segmented as a drop: its fits say why (units,
    # filtering), before the drop checks, whose reading of its impacts means little
    fn_contact = bounce.natural_frequency_hz(eq6_stiffness(0.7, impacts[0]["contact_time_s"], mass_kg), mass_kg)
    if refusals and band[0] <= fn_contact <= band[1]:
        _refuse(src, refusals)
    signal_flags = plausibility.dropout_flags(repaired)
    signal_flags += plausibility.soft_clipping(record.a, record.fs, impacts)
    signal_flags += plausibility.spectral_lines(record.a, record.fs, impacts, hp if np.isfinite(hp) else 0.0)
    methods = {}
    try:
        methods["paper"] = paper_method(impacts, mass_kg, drop_height_m)
    except (ValueError, FloatingPointError) as exc:
        methods["paper"] = {"error": str(exc)}
    try:
        methods["impacts"] = impacts_method(impacts, mass_kg, drop_height_m, record.fs)
    except (ValueError, FloatingPointError) as exc:
        methods["impacts"] = {"error": str(exc)}
    dt = impacts[0]["contact_time_s"]
    starts = [methods[m] for m in ("impacts", "paper") if "k" in methods[m]]
    starts.append({"k": eq6_stiffness(0.7, dt, mass_kg), "c": eq5_damping(0.7, dt, mass_kg)})
    # the first start whose natural frequency is plausible; none: the record's scale is wrong
    start = next((s for s in starts if 0.5 * band[0] <= bounce.natural_frequency_hz(s["k"], mass_kg)
                  <= 2.0 * band[1]), None)
    if start is None:  # outside twice the band is outside the band: this raises
        _check_fn(src, starts[-1]["k"], mass_kg, "contact-time", band)
    v0 = _impact_speeds(impacts, drop_height_m)
    try:
        c_start = min(start["c"], 0.9 * 2.0 * np.sqrt(start["k"] * mass_kg))
        wf = waveform_method(record, impacts, mass_kg, start["k"], c_start, v0,
                             highpass_hz=hp if np.isfinite(hp) and hp >= 0.01 else None)
        methods["waveform"] = wf
    except (ValueError, FloatingPointError, np.linalg.LinAlgError) as exc:
        methods["waveform"] = {"error": str(exc)}
    wf = methods["waveform"]
    if "k" in wf:
        # a waveform fit whose touchdown speeds leave those of the drop height and the flight times
        # has absorbed model error: a failed fit, not a unit error (gross scale errors are refused
        # from the pulse areas above, before any fit)
        first = wf["impact_speed_m_per_s"][0] / v0[0]
        later = wf["impact_speed_m_per_s"][1:]
        ratio = float(np.median(np.asarray(later) / np.asarray(v0[1:len(later) + 1]))) if later else 1.0
        wf["speed_ratio_to_flight_times"] = ratio
        if not TOUCHDOWN_RATIO_BAND[0] <= first <= TOUCHDOWN_RATIO_BAND[1]:
            methods["waveform"] = {"error": f"fit ran away: first touchdown at {first:.3g} x sqrt(2 g h0), "
                                   f"outside {TOUCHDOWN_RATIO_BAND[0]:g}-{TOUCHDOWN_RATIO_BAND[1]:g}"}
        elif not SPEED_RATIO_BAND[0] <= ratio <= SPEED_RATIO_BAND[1]:
            methods["waveform"] = {"error": f"fit ran away: touchdown speeds {ratio:.3g} x those of the "
                                   "flight times"}
    rec = _recommend(methods, max_nrmse, max_ci_rel)
    if rec is None:
        if refusals:
            _refuse(src, refusals)
        raise InputError(src, "fit", "no identification method succeeded: "
                         + "; ".join(f"{m}: {methods[m].get('error', '')}" for m in METHODS))
    fn = _check_fn(src, rec["k"], mass_kg, rec["method"], band)
    if refusals:
        _refuse(src, refusals)
    signal_flags += [{"code": p["code"], "message": p["message"]} for p in problems]
    if rec["method"] == "paper":
        # Eq. 7 is ill-conditioned in n (domain notes, section 1): never the sole ground for a good tire
        signal_flags.append({"code": "paper_method_only", "message": (
            "neither the waveform fit nor the flight-time restitution identified the tire (waveform: "
            f"{methods['waveform'].get('error', 'not trusted')}; flight times: "
            f"{methods['impacts'].get('error', '')}): k and c rest on the paper's Eq. 5-7 alone, which is "
            "ill-conditioned in the bounce count")})
    public = [{k: v for k, v in imp.items() if k not in ("i0", "i1", "area")} for imp in impacts]
    h_rec = None if t_r is None else 0.5 * STANDARD_GRAVITY * (impacts[0]["start_s"] - t_r) ** 2
    return {"source": src, "mass_kg": float(mass_kg), "drop_height_m": float(drop_height_m),
            "drop_height_from_record_m": h_rec,
            "highpass_hz_free_fall": hp if np.isfinite(hp) else None,
            "fs_hz": float(record.fs), "unit_in_file": record.unit_in_file, "methods": methods,
            "recommended": rec, "natural_frequency_hz": fn, "impacts": public,
            "n_bounces": len(impacts), "signal_flags": signal_flags, "repaired_samples": repaired}


def _recommend(methods, max_nrmse, max_ci_rel):
    wf = methods.get("waveform", {})
    if "k" in wf:
        ci_k = (wf["k_ci95"][1] - wf["k_ci95"][0]) / (2 * wf["k"])
        ci_c = (wf["c_ci95"][1] - wf["c_ci95"][0]) / (2 * wf["c"])
        if wf["nrmse"] <= max_nrmse and ci_k <= max_ci_rel and ci_c <= max_ci_rel and wf["converged"]:
            return {"k": wf["k"], "c": wf["c"], "method": "waveform",
                    "reason": f"waveform fit over {wf['n_used']} impacts: NRMSE {wf['nrmse']:.3g}, "
                              f"95 % CI +-{100 * ci_k:.2g} % (k), +-{100 * ci_c:.2g} % (c); it uses "
                              "the whole pulse shape, not only its edges"}
        why = f"waveform fit not trusted (NRMSE {wf['nrmse']:.3g}, CI +-{100 * ci_k:.2g} % k, " \
              f"+-{100 * ci_c:.2g} % c{'' if wf['converged'] else ', did not converge'})"
    else:
        why = "waveform fit failed"
    if "k" in methods.get("impacts", {}):
        m = methods["impacts"]
        return {"k": m["k"], "c": m["c"], "method": "impacts",
                "reason": f"{why}; flight-time restitution over {m['n_used']} impacts with the exact "
                          "contact model"}
    if "k" in methods.get("paper", {}):
        m = methods["paper"]
        return {"k": m["k"], "c": m["c"], "method": "paper",
                "reason": f"{why}; impacts method failed; paper Eq. 5-7 (ill-conditioned in n)"}
    return None


def validation_trace(record, mass_kg, drop_height_m, k, c, *, analysis: dict | None = None) -> dict:
    """Measured record and the record re-synthesised from fitted k and c (paper Figs 4-5).

    The simulation uses the same sensor chain as :func:`forkride.identify.bounce.synthesise`: specific
    force, sample averaging, a first-order high-pass at the corner read from the first free fall
    (DC-coupled if below 0.01 Hz or if the sensor reads 0 in flight). It is released from
    ``drop_height_m`` and aligned on the first touchdown found in the record.

    ``analysis``: the :func:`identify_record` result of this record, whose first touchdown and
    free-fall corner are then reused (one segmentation per drop); without it they are found again.

    Returns
    -------
    dict
        ``t`` (s), ``measured`` and ``simulated`` (m/s^2), ``nrmse`` (r.m.s. difference / range
        of the measured record), ``highpass_hz`` (the corner used), ``k``, ``c``, ``mass_kg``.
    """
    src = record.source
    _check_inputs(src, mass_kg, drop_height_m)
    h = float(drop_height_m)
    if analysis is not None:
        t_touch = float(analysis["impacts"][0]["start_s"])
        hp = analysis["highpass_hz_free_fall"]
        hp = float("nan") if hp is None else float(hp)
    else:
        t_touch = find_impacts(record)[0]["start_s"]
        hp = free_fall_highpass_hz(record, t_touch, h)
    hp = hp if np.isfinite(hp) and hp >= 0.01 else 0.0
    fs = float(record.fs)
    t = np.asarray(record.t, dtype=float)
    t_rel = t_touch - np.sqrt(2.0 * h / STANDARD_GRAVITY)
    kin = bounce.simulate_kinematics(k, c, mass_kg, h, t_release_s=t_rel)
    # start the sensor chain at rest before the release, even if the record starts later
    n_pre = max(0, int(np.ceil((t[0] - t_rel) * fs)) + 1)
    t_ext = np.concatenate([t[0] - np.arange(n_pre, 0, -1) / fs, t])
    sim = sensor.sensor_chain(bounce.sampled_specific_force(t_ext, fs, kin), fs, hp)[n_pre:]
    meas = np.asarray(record.a, dtype=float)
    nrmse = float(np.sqrt(np.mean((meas - sim) ** 2)) / (np.max(meas) - np.min(meas)))
    return {"t": t, "measured": meas, "simulated": sim, "nrmse": nrmse, "highpass_hz": hp,
            "k": float(k), "c": float(c), "mass_kg": float(mass_kg)}


def format_text(result: dict) -> str:
    """Human-readable summary of :func:`identify_record` for ``forkride fit``."""
    lines = [f"{result['source']}: {result['n_bounces']} impacts, m = {result['mass_kg']:g} kg, "
             f"h0 = {result['drop_height_m']:g} m, fs = {result['fs_hz']:g} Hz",
             f"{'method':<9} {'k [MN/m]':>9} {'c [kN s/m]':>11} {'eps':>6} {'dT [ms]':>8} {'n':>3}  notes"]
    for m in ("paper", "impacts", "waveform"):
        r = result["methods"].get(m, {})
        if "k" not in r:
            lines.append(f"{m:<9} failed: {r.get('error', '')}")
            continue
        note = ""
        if m == "waveform":
            note = (f"k 95% CI [{r['k_ci95'][0] / 1e6:.4f}, {r['k_ci95'][1] / 1e6:.4f}] MN/m, "
                    f"c 95% CI [{r['c_ci95'][0] / 1e3:.4f}, {r['c_ci95'][1] / 1e3:.4f}] kN s/m, "
                    f"NRMSE {r['nrmse']:.4f}")
        elif m == "impacts":
            note = f"{r['n_used']} impacts used"
        elif m == "paper" and np.isfinite(r.get("c_n_minus_1", np.nan)):
            note = (f"with n-1 / n+1: c {r['c_n_minus_1'] / 1e3:.3f} / {r['c_n_plus_1'] / 1e3:.3f} kN s/m "
                    "(Eq. 7 is ill-conditioned in n)")
        lines.append(f"{m:<9} {r['k'] / 1e6:9.4f} {r['c'] / 1e3:11.4f} {r['eps']:6.3f} "
                     f"{1e3 * r['contact_time_s']:8.3f} {r['n_bounces']:3d}  {note}")
    rec = result["recommended"]
    lines.append(f"recommended: k = {rec['k'] / 1e6:.4f} MN/m, c = {rec['c'] / 1e3:.4f} kN s/m "
                 f"({rec['method']}; {rec['reason']})")
    lines.append(f"natural frequency sqrt(k/m)/2pi = {result['natural_frequency_hz']:.2f} Hz")
    h_rec = result.get("drop_height_from_record_m")
    if h_rec is not None:
        warn = "  (differs from the stated height by more than 10 %)" \
            if abs(h_rec / result["drop_height_m"] - 1) > 0.1 else ""
        lines.append(f"drop height from release to first touchdown in the record: {h_rec:.3f} m{warn}")
    hp = result.get("highpass_hz_free_fall")
    if hp is not None:
        lines.append("sensor coupling: DC" if hp == 0 else f"sensor coupling: AC, high-pass {hp:.3g} Hz "
                     "(from the first free fall)")
    return "\n".join(lines) + "\n"


def law_inputs(record, result) -> dict:
    """What :func:`forkride.identify.law_fit.fit_law` needs of one identified drop: the record as
    analysed (isolated dropouts repaired), its impacts with sample indices, touchdown speeds and
    white-noise level."""
    from forkride.identify.segment import baseline, noise_sigma

    a_fixed, repaired = plausibility.repair_dropouts(record.t, record.a, record.fs)
    if repaired:
        record = dataclasses.replace(record, a=a_fixed)
    impacts = find_impacts(record)
    a = np.asarray(record.a, dtype=float)
    return {"record": record, "result": result, "impacts": impacts,
            "speeds": _impact_speeds(impacts, result["drop_height_m"]),
            "noise_sigma": noise_sigma(a - baseline(a, record.fs))}
