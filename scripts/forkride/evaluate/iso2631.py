"""ISO 2631-1:1997 whole-body vibration evaluation and EU Directive 2002/44/EC daily exposure.

All constants of these standards live in this module. Frequency weightings are built from their
analytic definition (ISO 2631-1 Annex A, ISO 8041-1:2017 clause 5.6 and Annex B) and applied exactly
in the frequency domain, so they hold ISO 8041 tolerance at any sample rate above the minimum.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

Q_BUTTERWORTH = 1.0 / math.sqrt(2.0)


@dataclass(frozen=True)
class Weighting:
    """Parameters of an ISO 2631-1 Annex A / ISO 8041-1 frequency weighting (Hz; Q dimensionless).

    ``f5, q5, f6, q6`` are None for weightings without the upward step (Wd).
    """

    name: str
    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    f5: float | None = None
    q5: float | None = None
    f6: float | None = None
    q6: float | None = None
    gain: float = 1.0


#: ISO 2631-1 Table A.2 / ISO 8041-1 Table 4 weighting parameters.
WEIGHTINGS = {
    "Wk": Weighting("Wk", f1=0.4, f2=100.0, f3=12.5, f4=12.5, q4=0.63, f5=2.37, q5=0.91, f6=3.35, q6=0.91),
    "Wd": Weighting("Wd", f1=0.4, f2=100.0, f3=2.0, f4=2.0, q4=0.63),
}

#: Multiplying factors k for seated health assessment, ISO 2631-1 clause 7.2.3: z (Wk) 1.0, x/y (Wd) 1.4.
HEALTH_K = {"Wk": 1.0, "Wd": 1.4}

#: Running r.m.s. integration time, ISO 2631-1 clause 6.3.3.1 (Eq. 2), s.
RUNNING_RMS_TAU_S = 1.0

#: ISO 2631-1 clause 6.3.3: the basic method may underestimate when these ratios are exceeded.
MTVV_RATIO_LIMIT = 1.5
VDV_RATIO_LIMIT = 1.75
CREST_FACTOR_LIMIT = 9.0

#: ISO 2631-1 Annex C.2.3 comfort reactions (overlapping ranges), m/s^2: (lower, upper, reaction).
COMFORT_REACTIONS = (
    (0.0, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, math.inf, "extremely uncomfortable"),
)

#: EU Directive 2002/44/EC Art. 3(2), whole-body vibration, 8 h reference period.
EU_ACTION_A8_M_S2 = 0.5
EU_LIMIT_A8_M_S2 = 1.15
EU_ACTION_VDV_M_S175 = 9.1
EU_LIMIT_VDV_M_S175 = 21.0
EU_REFERENCE_H = 8.0

#: Lowest sample rate for the pre-warped biquad realisation (domain notes section 5, ISO 8041-1
#: clause 5.6): at 1 kHz it stays within 0.12 dB of the analytic weighting up to 80 Hz.
SOS_MIN_FS_HZ = 1000.0

#: Decay time allowed for the weighting's impulse response in the zero padding, s. The slowest pole is
#: the 0.4 Hz Butterworth high-pass (decay rate 2 pi 0.4 / sqrt(2) = 1.78 1/s): 12 s leaves < 1e-9.
PAD_S = 12.0


def min_sample_rate_hz(weighting: str = "Wk") -> float:
    """Lowest accepted sample rate: the Nyquist frequency must reach the band-limiting ``f2`` (100 Hz)."""
    return 2.0 * _weighting(weighting).f2


def _weighting(name: str) -> Weighting:
    if name not in WEIGHTINGS:
        raise ValueError(f"The parameter 'weighting' must be one of {sorted(WEIGHTINGS)}, got {name!r}.")
    return WEIGHTINGS[name]


def weighting_response(f, weighting: str = "Wk") -> np.ndarray:
    """Complex frequency response ``H(j 2 pi f)`` of an ISO 2631-1 weighting.

    Parameters
    ----------
    f : array_like
        Frequency, Hz (``f = 0`` gives 0).
    weighting : {"Wk", "Wd"}

    Notes
    -----
    ISO 2631-1 Annex A.2 (ISO 8041-1 Eq. 5-9), ``s = j 2 pi f``, ``w_i = 2 pi f_i``:
    high-pass ``1 / (1 + w1/(Q1 s) + (w1/s)^2)``, low-pass ``1 / (1 + s/(Q2 w2) + (s/w2)^2)``
    (``Q1 = Q2 = 1/sqrt(2)``), acceleration-velocity transition
    ``(1 + s/w3) / (1 + s/(Q4 w4) + (s/w4)^2)`` and upward step
    ``(w5/w6)^2 (1 + s/(Q5 w5) + (s/w5)^2) / (1 + s/(Q6 w6) + (s/w6)^2)``.
    The high-pass is written in the equivalent polynomial form ``s^2 / (s^2 + w1 s / Q1 + w1^2)`` so
    f = 0 is finite.
    """
    W = _weighting(weighting)
    s = 2j * np.pi * np.asarray(f, dtype=float)
    w1, w2, w3, w4 = (2 * np.pi * v for v in (W.f1, W.f2, W.f3, W.f4))
    h = s**2 / (s**2 + w1 * s / Q_BUTTERWORTH + w1**2)
    h = h / (1 + s / (Q_BUTTERWORTH * w2) + (s / w2) ** 2)
    h = h * W.gain * (1 + s / w3) / (1 + s / (W.q4 * w4) + (s / w4) ** 2)
    if W.f5 is not None:
        w5, w6 = 2 * np.pi * W.f5, 2 * np.pi * W.f6
        h = h * (w5 / w6) ** 2 * (1 + s / (W.q5 * w5) + (s / w5) ** 2) / (1 + s / (W.q6 * w6) + (s / w6) ** 2)
    return h


def next_fast_len(target: int) -> int:
    """Smallest 5-smooth integer ``>= target``: ``scipy.fft.next_fast_len(target, real=True)``."""
    if target <= 6:
        return max(int(target), 1)
    best = 2 ** (int(target - 1).bit_length())
    p5 = 1
    while p5 < best:
        p35 = p5
        while p35 < best:
            # the smallest power-of-two multiple of p35 reaching target
            n = p35 * 2 ** max(0, (-(-target // p35) - 1).bit_length())
            best = min(best, n)
            p35 *= 3
        p5 *= 5
    return best


def weighting_sos(weighting: str, fs: float) -> np.ndarray:
    """Second-order sections of the weighting by a bilinear transform pre-warped per section.

    Each factor of :func:`weighting_response` becomes one biquad, pre-warped at its own corner
    frequency (the upward step at the geometric mean of f5 and f6), so the digital sections match
    the analog ones where their shape changes. For streaming use; :func:`apply_weighting` defaults
    to the exact frequency-domain realisation.

    Returns
    -------
    sos : ndarray, shape (n_sections, 6)
        For ``scipy.signal.sosfilt`` (causal; never ``sosfiltfilt``, which squares the magnitude).
    """
    W = _weighting(weighting)
    if not (np.isfinite(fs) and fs >= SOS_MIN_FS_HZ):
        raise ValueError(f"The parameter 'fs' must be >= {SOS_MIN_FS_HZ:g} Hz for the biquad realisation "
                         f"of {weighting} (ISO 8041 tolerance), got {fs!r}.")
    w1, w2, w3, w4 = (2 * np.pi * v for v in (W.f1, W.f2, W.f3, W.f4))
    q = Q_BUTTERWORTH
    sections = [([1.0, 0.0, 0.0], [1.0, w1 / q, w1**2], w1),
                ([0.0, 0.0, w2**2], [1.0, w2 / q, w2**2], w2),
                ([0.0, W.gain * w4**2 / w3, W.gain * w4**2], [1.0, w4 / W.q4, w4**2], w4)]
    if W.f5 is not None:
        w5, w6 = 2 * np.pi * W.f5, 2 * np.pi * W.f6
        # (w5/w6)^2 (1 + s/(Q5 w5) + (s/w5)^2) / (1 + s/(Q6 w6) + (s/w6)^2), both monic in s
        sections.append(([1.0, w5 / W.q5, w5**2], [1.0, w6 / W.q6, w6**2], math.sqrt(w5 * w6)))
    rows = []
    for b, a, w0 in sections:
        # pre-warp: s = w0 / tan(w0 / 2 fs) (z - 1) / (z + 1) maps w0 exactly
        import scipy.signal  # the streaming realisation only

        bz, az = scipy.signal.bilinear(b, a, fs=w0 / math.tan(w0 / (2 * fs)) / 2)
        rows.append(np.concatenate([bz / az[0], az / az[0]]))
    return np.array(rows)


def _check_record(a, fs, weighting):
    a = np.asarray(a, dtype=float)
    if a.ndim != 1 or a.size < 2:
        raise ValueError(f"The parameter 'a' must be a 1-D record of >= 2 samples, got shape {a.shape}.")
    if not np.all(np.isfinite(a)):
        raise ValueError("The parameter 'a' must contain finite values only.")
    fmin = min_sample_rate_hz(weighting)
    if not (np.isfinite(fs) and fs >= fmin):
        raise ValueError(f"The parameter 'fs' must be >= {fmin:g} Hz for the {weighting} weighting band "
                         f"(Nyquist frequency up to f2 = {fmin / 2:g} Hz), got {fs!r}.")
    return a


def apply_weighting(a, fs: float, weighting: str = "Wk", method: str = "fft") -> np.ndarray:
    """Frequency-weighted acceleration ``a_w(t)`` (ISO 2631-1 clause 6.3, Annex A).

    Parameters
    ----------
    a : array_like
        Acceleration record, m/s^2, uniformly sampled.
    fs : float
        Sample rate, Hz (>= :func:`min_sample_rate_hz`).
    weighting : {"Wk", "Wd"}
    method : {"fft", "sos"}
        ``"fft"`` (default): exact, see Notes. ``"sos"``: the pre-warped biquads of
        :func:`weighting_sos` (fs >= 1 kHz), after the same mean removal.

    Notes
    -----
    The record's mean is removed (the weighting has zero gain at DC, and it would otherwise become a step
    at the ends of the record), the record is zero-padded by :data:`PAD_S` so the circular
    convolution equals the linear (causal) one, multiplied by the exact analog ``H(j 2 pi f)`` and
    transformed back. Magnitude and phase are exact up to Nyquist, unlike a bilinear filter; it is
    causal and not zero-phase (``filtfilt`` would square the magnitude).
    """
    a = _check_record(a, fs, weighting)
    if method == "sos":
        import scipy.signal  # the streaming realisation only

        return scipy.signal.sosfilt(weighting_sos(weighting, fs), a - a.mean())
    if method != "fft":
        raise ValueError(f"The parameter 'method' must be 'fft' or 'sos', got {method!r}.")
    n = a.size
    nfft = next_fast_len(n + int(math.ceil(PAD_S * fs)))
    X = np.fft.rfft(a - a.mean(), nfft)
    H = weighting_response(np.fft.rfftfreq(nfft, 1.0 / fs), weighting)
    if nfft % 2 == 0:
        H[-1] = H[-1].real  # a real signal's Nyquist bin is real
    return np.fft.irfft(X * H, nfft)[:n]


def running_rms(aw, fs: float, tau_s: float = RUNNING_RMS_TAU_S, method: str = "linear") -> np.ndarray:
    """Running r.m.s. of a weighted signal (ISO 2631-1 clause 6.3.3.1).

    ``method="linear"``: Eq. 2, ``sqrt(1/tau integral_{t-tau}^{t} a_w^2)``, evaluated once a full window
    is available (the first ``tau*fs - 1`` samples are dropped). ``method="exponential"``: ISO 8041-1
    exponential averaging ``sqrt(1/tau integral a_w^2(s) exp((s - t)/tau) ds)``, all samples.
    """
    aw = np.asarray(aw, dtype=float)
    if not (np.isfinite(tau_s) and tau_s > 0):
        raise ValueError(f"The parameter 'tau_s' must be > 0 s, got {tau_s!r}.")
    m = int(round(tau_s * fs))
    if method == "linear":
        if aw.size < m or m < 1:
            raise ValueError(f"The record must last at least tau = {tau_s} s for the running r.m.s., "
                             f"got {aw.size / fs:g} s.")
        c = np.concatenate([[0.0], np.cumsum(aw**2)])
        return np.sqrt(np.maximum(c[m:] - c[:-m], 0.0) / m)
    if method == "exponential":
        alpha = math.exp(-1.0 / (tau_s * fs))
        import scipy.signal

        y = scipy.signal.lfilter([(1 - alpha)], [1.0, -alpha], aw**2)
        return np.sqrt(y)
    raise ValueError(f"The parameter 'method' must be 'linear' or 'exponential', got {method!r}.")


def comfort_reaction(a_v: float) -> list[str]:
    """ISO 2631-1 Annex C.2.3 reactions whose (overlapping) range contains ``a_v`` (m/s^2)."""
    if not (np.isfinite(a_v) and a_v >= 0):
        raise ValueError(f"The parameter 'a_v' must be a finite number >= 0 m/s^2, got {a_v!r}.")
    return [label for lo, hi, label in COMFORT_REACTIONS if lo <= a_v < hi or (lo == 0 and a_v == 0)]


def daily_exposure(a_w: float, exposure_hours: float, k: float = 1.0) -> dict:
    """EU 2002/44/EC daily exposure A(8) and the hours to reach its action and limit values.

    ``A(8) = k a_w sqrt(T / 8 h)`` (Directive Annex B.1; ISO 2631-1 clause 7.2.3 k factors);
    the exposure time reaching value V is ``8 h (V / (k a_w))^2``.
    """
    if not (np.isfinite(exposure_hours) and exposure_hours > 0):
        raise ValueError(f"The parameter 'exposure_hours' must be a finite number > 0 h, got {exposure_hours!r}.")
    ka = k * a_w
    hours = (lambda v: EU_REFERENCE_H * (v / ka) ** 2 if ka > 0 else math.inf)
    return {
        "a8_m_s2": ka * math.sqrt(exposure_hours / EU_REFERENCE_H),
        "hours_to_action_value": hours(EU_ACTION_A8_M_S2),
        "hours_to_limit_value": hours(EU_LIMIT_A8_M_S2),
    }


def evaluate(a, fs: float, weighting: str = "Wk", exposure_hours: float = 8.0) -> dict:
    """ISO 2631-1 basic and additional evaluation of one acceleration record, and EU exposure.

    Parameters
    ----------
    a : array_like
        Unweighted acceleration, m/s^2 (a constant offset such as 1 g is removed).
    fs : float
        Sample rate, Hz.
    weighting : {"Wk", "Wd"}
        Wk for vertical (z), Wd for horizontal (x, y) seated vibration.
    exposure_hours : float
        Daily exposure time for A(8), h.

    Returns
    -------
    dict
        JSON-able, SI: ``a_w_m_s2`` (clause 6.4.1 Eq. 1), ``mtvv_m_s2`` (max running r.m.s., tau = 1 s,
        clause 6.3.3.1), ``vdv_m_s175`` (clause 6.3.3.2 Eq. 3), ``crest_factor`` (clause 6.2.1),
        ratios of clause 6.3.3 and whether the basic method suffices, ``comfort_reactions`` (Annex C,
        with k = 1), ``health_k``, EU A(8) and hours to the action and limit values (A(8) and VDV).
    """
    _weighting(weighting)
    a = _check_record(a, fs, weighting)
    aw = apply_weighting(a, fs, weighting)
    T = a.size / fs
    a_w = float(np.sqrt(np.mean(aw**2)))
    rr = running_rms(aw, fs) if T >= RUNNING_RMS_TAU_S else np.sqrt(np.cumsum(aw**2) / (RUNNING_RMS_TAU_S * fs))
    mtvv = float(rr.max())
    vdv = float((np.sum(aw**4) / fs) ** 0.25)
    peak = float(np.max(np.abs(aw)))
    crest = peak / a_w if a_w > 0 else math.inf
    k = HEALTH_K[weighting]
    exp = daily_exposure(a_w, exposure_hours, k)
    kvdv = k * vdv
    exposure_s = exposure_hours * 3600.0
    vdv_hours = (lambda v: T / 3600.0 * (v / kvdv) ** 4 if kvdv > 0 else math.inf)
    mtvv_ratio = mtvv / a_w if a_w > 0 else math.inf
    vdv_ratio = vdv / (a_w * T**0.25) if a_w > 0 else math.inf
    reactions = comfort_reaction(a_w)
    return {
        "weighting": weighting,
        "fs_hz": float(fs),
        "duration_s": float(T),
        "samples": int(a.size),
        "a_w_m_s2": a_w,
        "peak_weighted_m_s2": peak,
        "crest_factor": crest,
        "mtvv_m_s2": mtvv,
        "vdv_m_s175": vdv,
        "mtvv_to_a_w": mtvv_ratio,
        "vdv_to_a_w_t14": vdv_ratio,
        "basic_method_adequate": bool(crest <= CREST_FACTOR_LIMIT and mtvv_ratio <= MTVV_RATIO_LIMIT
                                      and vdv_ratio <= VDV_RATIO_LIMIT),
        "comfort_reactions": reactions,
        "comfort_reaction": " to ".join([reactions[0], reactions[-1]]) if len(reactions) > 1 else reactions[0],
        "health_k": k,
        "exposure_hours": float(exposure_hours),
        "a8_m_s2": exp["a8_m_s2"],
        "hours_to_action_value": exp["hours_to_action_value"],
        "hours_to_limit_value": exp["hours_to_limit_value"],
        "vdv_exposure_m_s175": kvdv * (exposure_s / T) ** 0.25,
        "hours_to_vdv_action_value": vdv_hours(EU_ACTION_VDV_M_S175),
        "hours_to_vdv_limit_value": vdv_hours(EU_LIMIT_VDV_M_S175),
        "eu_action_value_m_s2": EU_ACTION_A8_M_S2,
        "eu_limit_value_m_s2": EU_LIMIT_A8_M_S2,
    }


def evaluate_record(record, weighting: str = "Wk", exposure_hours: float = 8.0) -> dict:
    """:func:`evaluate` for an :class:`forkride.contracts.AccelerationRecord`; adds its provenance.

    Raises
    ------
    forkride.errors.InputError
        When the record cannot be evaluated (sample rate too low, too short, non-finite values); the
        message names the file.
    """
    from forkride.errors import InputError

    try:
        out = evaluate(record.a, float(record.fs), weighting=weighting, exposure_hours=exposure_hours)
    except ValueError as exc:
        raise InputError(record.source or "<record>", "acceleration", str(exc)) from exc
    out["source"] = str(record.source)
    out["channel"] = str(record.channel)
    return out


def _fmt_hours(h: float) -> str:
    if not math.isfinite(h):
        return "never"
    return f"{h:.3g} h" if h < 1e4 else "> 10^4 h"


def format_text(result: dict) -> str:
    """Human-readable summary of :func:`evaluate` / :func:`evaluate_record` output."""
    lines = []
    if result.get("source"):
        lines.append(f"file              {result['source']}")
    lines += [
        f"record            {result['duration_s']:.3f} s at {result['fs_hz']:g} Hz, weighting {result['weighting']}",
        f"a_w               {result['a_w_m_s2']:.4f} m/s^2 (ISO 2631-1 6.4.1)",
        f"MTVV (tau 1 s)    {result['mtvv_m_s2']:.4f} m/s^2   ratio to a_w {result['mtvv_to_a_w']:.2f}",
        f"VDV               {result['vdv_m_s175']:.4f} m/s^1.75 ratio to a_w T^1/4 {result['vdv_to_a_w_t14']:.2f}",
        f"crest factor      {result['crest_factor']:.2f}"
        + ("" if result["basic_method_adequate"] else "   (basic method not adequate: see MTVV/VDV)"),
        f"comfort (Annex C) {result['comfort_reaction']}",
        f"{'A(8), ' + format(result['exposure_hours'], 'g') + ' h/day':18s}{result['a8_m_s2']:.4f} m/s^2 "
        f"(EU 2002/44/EC, k = {result['health_k']:g})",
        f"EU action value   {EU_ACTION_A8_M_S2} m/s^2 reached after {_fmt_hours(result['hours_to_action_value'])}",
        f"EU limit value    {EU_LIMIT_A8_M_S2} m/s^2 reached after {_fmt_hours(result['hours_to_limit_value'])}",
    ]
    return "\n".join(lines) + "\n"


def harmonic_a_w(A, omegas, weighting: str = "Wk") -> np.ndarray:
    """Weighted r.m.s. of a periodic signal from its complex harmonic amplitudes (Parseval).

    ``a_w = sqrt(1/2 sum_n |W(f_n)|^2 |A_n|^2)`` over the last axis; ISO 2631-1 clause 6.4.1 Eq. 1
    for a periodic steady state.
    """
    W = np.abs(weighting_response(np.asarray(omegas) / (2 * np.pi), weighting))
    return np.sqrt(0.5 * np.sum((W * np.abs(A)) ** 2, axis=-1))
