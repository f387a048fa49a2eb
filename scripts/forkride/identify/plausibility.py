"""Signal checks that catch what biases k and c while the fit itself still looks good.

Each check returns flags ``{"code", "message"}``; a flag keeps the result but puts a warning next to
it (and fails a strict run). The checks, and what they guard against:

- :func:`repair_dropouts`: isolated samples far off both neighbours (a logger or cable dropout).
  One -200 g sample dominates the record's minimum and would read as an inverted sensor; it is
  replaced by the mean of its neighbours and reported.
- :func:`soft_clipping`: an impact whose top is a plateau. A clipped pulse with noise on top has no
  samples exactly equal to its maximum (the flat-top test of :mod:`forkride.identify.segment` misses
  it), but far more of its contact lies near its maximum than a smooth pulse allows: a pulse with
  curvature at its peak stays within ``r`` of the peak for ``(2 / pi) acos(1 - r)`` of a half sine.
- :func:`spectral_lines`: narrow-band interference (mains hum at 50/60 Hz and harmonics, a ground
  loop, a shaker nearby): a line in the free flights, where the wheel carries no vibration.
- :func:`method_disagreement`: the waveform fit and the flight-time restitution measure damping
  from different features of the record (pulse shape against pulse timing); a bias of one (hum,
  clipping, filtering) shows as their disagreement.
"""

from __future__ import annotations

import numpy as np

from forkride.contracts import STANDARD_GRAVITY
from forkride.identify.segment import baseline, noise_sigma

__all__ = ["method_disagreement", "repair_dropouts", "soft_clipping", "spectral_lines"]

#: An isolated sample is a dropout when it departs from both neighbours (in the same direction) by
#: more than this many noise sigmas and more than this fraction of the record's robust range.
DROPOUT_SIGMAS = 50.0
DROPOUT_RANGE_FRACTION = 0.5
#: More repaired samples than this: the record is flagged as unreliable rather than mended quietly.
MAX_DROPOUTS = 5
#: Plateau test: samples within ``PLATEAU_REL`` of the (lightly smoothed) impact maximum, or within
#: ``PLATEAU_SIGMAS`` noise sigmas of it, whichever is wider; flagged when their share of the contact
#: exceeds ``PLATEAU_FACTOR`` times what a smooth pulse gives, plus ``PLATEAU_SLACK``.
PLATEAU_REL = 0.01
PLATEAU_SIGMAS = 4.0
PLATEAU_FACTOR = 2.0
PLATEAU_SLACK = 0.05
#: Only impacts this many noise sigmas above the baseline are tested for a plateau.
PLATEAU_MIN_SNR = 50.0
#: A spectral line in the free flights: amplitude above this (m/s^2, 0.05 g) and this many times
#: the median spectral amplitude, between ``LINE_BAND_HZ[0]`` and ``LINE_BAND_HZ[1] * fs``.
LINE_MIN_AMPLITUDE = 0.05 * STANDARD_GRAVITY
LINE_PROMINENCE = 20.0
LINE_BAND_HZ = (10.0, 0.4)
#: Free flights shorter than this are not used for the spectrum (s); edges trimmed after lift-off
#: and before touchdown (s).
MIN_FLIGHT_S = 0.08
FLIGHT_TRIM_S = 0.005


def _flag(code: str, message: str) -> dict:
    return {"code": code, "message": message}


def repair_dropouts(t, a, fs_hz):
    """Replace isolated dropout samples by the mean of their neighbours.

    Parameters
    ----------
    t, a : array
        Time (s) and acceleration (m/s^2) of the record.
    fs_hz : float
        Sample rate (Hz).

    Returns
    -------
    a : array
        The record with dropouts repaired (a copy if any were found).
    repaired : list of dict
        ``{"t_s", "value_m_per_s2"}`` per repaired sample.
    """
    a = np.asarray(a, dtype=float)
    if len(a) < 5:
        return a, []
    d = a - baseline(a, fs_hz)
    sigma = noise_sigma(d)
    lo, hi = np.percentile(d, [0.5, 99.5])
    thr = max(DROPOUT_SIGMAS * sigma, DROPOUT_RANGE_FRACTION * (hi - lo))
    left = a[1:-1] - a[:-2]
    right = a[1:-1] - a[2:]
    spike = (np.abs(left) > thr) & (np.abs(right) > thr) & (np.sign(left) == np.sign(right))
    idx = np.nonzero(spike)[0] + 1
    if len(idx) == 0:
        return a, []
    out = a.copy()
    out[idx] = 0.5 * (a[idx - 1] + a[idx + 1])
    return out, [{"t_s": float(t[i]), "value_m_per_s2": float(a[i])} for i in idx]


def dropout_flags(repaired) -> list[dict]:
    """The flag of :func:`repair_dropouts`' result (none if nothing was repaired)."""
    if not repaired:
        return []
    first = repaired[0]
    many = len(repaired) > MAX_DROPOUTS
    return [_flag("dropout_samples" if many else "dropout_repaired",
                  f"{len(repaired)} isolated dropout sample(s) (first at {first['t_s']:.4f} s, "
                  f"{first['value_m_per_s2'] / STANDARD_GRAVITY:.3g} g) "
                  + ("replaced by their neighbours' mean: too many for a sound record" if many
                     else "replaced by their neighbours' mean"))]


def soft_clipping(a, fs_hz, impacts) -> list[dict]:
    """Flag impacts whose top is a plateau (clipped, with noise on top).

    Parameters
    ----------
    a : array
        The record (m/s^2).
    fs_hz : float
        Sample rate (Hz).
    impacts : list of dict
        :func:`forkride.identify.segment.find_impacts` output (``i0``, ``i1`` contact samples).
    """
    a = np.asarray(a, dtype=float)
    d = a - baseline(a, fs_hz)
    sigma = noise_sigma(d)
    worst = None
    for k, imp in enumerate(impacts):
        seg = d[imp["i0"]:imp["i1"]]
        if len(seg) < 12:
            continue
        sm = np.convolve(seg, np.ones(3) / 3, mode="same")[1:-1]
        top = float(np.max(sm))
        if top < PLATEAU_MIN_SNR * sigma:
            continue
        tol = max(PLATEAU_REL * top, PLATEAU_SIGMAS * sigma)
        share = float(np.count_nonzero(sm >= top - tol)) / len(seg)
        smooth = (2.0 / np.pi) * float(np.arccos(max(-1.0, 1.0 - tol / top)))
        limit = PLATEAU_FACTOR * smooth + PLATEAU_SLACK
        if share > limit and (worst is None or share / limit > worst[0]):
            worst = (share / limit, k, share, smooth, top)
    if worst is None:
        return []
    _, k, share, smooth, top = worst
    return [_flag("clipped_plateau",
                  f"impact {k + 1} stays within {100 * PLATEAU_REL:g} % of its peak "
                  f"({top / STANDARD_GRAVITY:.3g} g) for {share:.0%} of the contact, a smooth pulse for "
                  f"{smooth:.0%}: clipped (input range exceeded) or saturated; k and c are biased")]


def _flights(impacts, fs_hz):
    trim = int(FLIGHT_TRIM_S * fs_hz)
    out = []
    for first, nxt in zip(impacts[:-1], impacts[1:]):
        lo, hi = first["i1"] + trim, nxt["i0"] - trim
        if hi - lo >= MIN_FLIGHT_S * fs_hz:
            out.append((lo, hi))
    return out


def spectral_lines(a, fs_hz, impacts, highpass_hz=0.0) -> list[dict]:
    """Flag a narrow-band line (mains hum, ground loop) in the free flights of the record.

    The flights between impacts are detrended (a quadratic and, for an AC-coupled sensor of corner
    ``highpass_hz``, the exponential decay of its baseline), Hann-windowed and transformed; their
    amplitude spectra are averaged on the frequency grid of the shortest one. A line is flagged
    when it exceeds ``LINE_MIN_AMPLITUDE``, stands ``LINE_PROMINENCE`` times above the median and
    is narrow (three bins away it has fallen to a quarter: leakage of a trend falls smoothly).
    """
    a = np.asarray(a, dtype=float)
    segs = _flights(impacts, fs_hz)
    if not segs:
        return []
    n = min(hi - lo for lo, hi in segs)
    w = np.hanning(n)
    spec = np.zeros(n // 2 + 1)
    x = np.arange(n, dtype=float) / fs_hz
    basis = [np.ones(n), x, x * x]
    if highpass_hz and np.isfinite(highpass_hz) and highpass_hz > 0:
        basis.append(np.exp(-2.0 * np.pi * highpass_hz * x))
    basis = np.column_stack(basis)
    for lo, hi in segs:
        y = a[lo:lo + n]
        y = y - basis @ np.linalg.lstsq(basis, y, rcond=None)[0]
        spec += 2.0 * np.abs(np.fft.rfft(y * w)) / np.sum(w)
    spec /= len(segs)
    f = np.fft.rfftfreq(n, 1.0 / fs_hz)
    band = (f >= LINE_BAND_HZ[0]) & (f <= LINE_BAND_HZ[1] * fs_hz)
    if np.count_nonzero(band) < 8:
        return []
    sb, fb = spec[band], f[band]
    j = int(np.argmax(sb))
    amp = float(sb[j])
    floor = float(np.median(sb))
    f_line = float(fb[j])
    if 0 < j < len(sb) - 1:  # parabolic interpolation of the peak bin
        den = sb[j - 1] - 2 * sb[j] + sb[j + 1]
        f_line += 0.5 * float(sb[j - 1] - sb[j + 1]) / float(den) * (f[1] - f[0]) if den < 0 else 0.0
    side = max(sb[j - 3] if j >= 3 else 0.0, sb[j + 3] if j + 3 < len(sb) else 0.0)
    if amp >= LINE_MIN_AMPLITUDE and amp >= LINE_PROMINENCE * max(floor, 1e-12) and side < 0.25 * amp:
        return [_flag("spectral_line",
                      f"a {f_line:.0f} Hz line of {amp / STANDARD_GRAVITY:.2g} g in the free flights "
                      f"({amp / max(floor, 1e-12):.0f} times the noise floor): mains hum or other "
                      "interference; it biases the waveform fit's damping")]
    return []


def method_disagreement(methods: dict, max_rel: float) -> list[dict]:
    """Flag k or c of the waveform fit and the flight-time restitution differing by more than ``max_rel``.

    The paper's Eq. 5-7 method is left out: its ill-conditioning in ``n`` makes it disagree on good
    records too (domain notes, section 1).
    """
    wf, imp = methods.get("waveform") or {}, methods.get("impacts") or {}
    flags = []
    if "ran away" in wf.get("error", "") and "k" in imp:
        # the pulse shape left the contact model so far that its fit ran away: the widest disagreement
        return [_flag("method_disagreement",
                      f"the waveform fit and the flight-time restitution ({imp['k'] / 1e6:.4g} MN/m, "
                      f"{imp['c'] / 1e3:.4g} kN s/m) differ by more than the fit can hold: the waveform "
                      f"{wf['error']} (protocol.max_method_disagreement_rel)")]
    if "k" not in wf or "k" not in imp:
        return flags
    for key, label, unit, scale in (("k", "stiffness", "MN/m", 1e6), ("c", "damping", "kN s/m", 1e3)):
        ref = 0.5 * (abs(wf[key]) + abs(imp[key]))
        rel = abs(wf[key] - imp[key]) / ref if ref > 0 else 0.0
        if rel > max_rel:
            flags.append(_flag("method_disagreement",
                               f"{label} of the waveform fit ({wf[key] / scale:.4g} {unit}) and of the "
                               f"flight-time restitution ({imp[key] / scale:.4g} {unit}) differ by "
                               f"{rel:.0%}, above {max_rel:.0%} (protocol.max_method_disagreement_rel)"))
    return flags
