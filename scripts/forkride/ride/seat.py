"""The driver's seat: a suspension carrying the driver, from the seat base (the body) to the seat pad.

A suspension seat with its driver is, to first order, a mass on a spring and a damper excited at its
base: from seat-base acceleration ``a_b`` to seat-pad acceleration ``a_p``::

    H(s) = (2 zeta w_n s + w_n^2) / (s^2 + 2 zeta w_n s + w_n^2),    w_n = 2 pi f_n

(the same ratio as from base to mass displacement). ``|H| = 1`` at 0 Hz, a resonance near ``f_n``
(1.5-2.5 Hz for a suspension seat with its driver) and isolation above ``sqrt(2) f_n``. Where the data
shows more, the driver sits on a cushion of its own dynamics on the suspended seat top: two stages
(:class:`SeatModel`'s notes), a second resonance of the driver on the foam near 4-6 Hz.

- :func:`transmissibility` is that closed form;
- :func:`pad_acceleration` drives it with any seat-base acceleration, from rest, exactly for a seat-base
  acceleration that is linear between samples (first-order hold, scipy.signal);
- :func:`h1_estimate` is the measured transmissibility of one or more rides, the H1 estimate
  ``S_bp / S_bb`` with its coherence (scipy.signal.csd and welch, segments pooled over the rides);
- :func:`fit_seat` fits the seat to it, weighted by the coherence's random error, with each parameter's
  uncertainty and a lack-of-fit statistic in those error units: one suspension, or two stages where the
  single suspension lacks fit and the second stage is significant.

In the ride model the seat is coordinates of the half-car, its load acting back on the body
(:func:`forkride.ride.halfcar.with_seat`); here it is base-excited, as its test sees it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["SeatModel", "SeatFit", "PARAMETERS", "transmissibility", "pad_acceleration", "h1_estimate",
           "estimated_transmissibility", "fit_seat"]

#: Welch segment of the H1 estimate, s (0.25 Hz resolution: a 2 Hz seat resonance over several bins).
SEGMENT_S = 4.0
#: Points of the measured transmissibility that enter the fit: coherence at least this.
MIN_COHERENCE = 0.8
#: The seat's band: where a seat's transmissibility is defined by its test (EN 13490: 1-20 Hz) and the
#: suspension's dynamics lie; above, the measured ratio is the engine's and the cushion's.
SEAT_BAND_HZ = (0.8, 10.0)
#: Systematic relative error of an H1 estimate of transient records (leakage of a short ride's spectrum,
#: the seat's small nonlinearity) added to the coherence's random error, in quadrature.
H1_BIAS_REL = 0.03
#: A fit whose reduced chi-square (in the coherence's error units) exceeds this does not describe the
#: seat as a single suspension: the seat is still used, with a note and its uncertainty scaled.
MAX_SEAT_CHI2 = 4.0


@dataclass(frozen=True)
class SeatModel:
    """A suspension seat carrying its driver: one base-excited degree of freedom, or two (the driver on a
    cushion on the suspended seat top) where the cushion's fields are given.

    Attributes
    ----------
    natural_frequency_hz : float
        ``f_n``, undamped natural frequency of the suspension, Hz (of the whole suspended mass, the
        cushion locked).
    damping_ratio : float
        ``zeta``, of the suspension.
    cushion_frequency_hz, cushion_damping_ratio : float
        ``f_2`` and ``zeta_2``: the driver on the cushion with the seat top held (0: one stage).
    driver_mass_fraction : float
        ``mu``: the driver's share of the suspended mass, on the cushion (0: one stage).

    Notes
    -----
    With the suspended mass ``m`` split into the seat top ``m_1 = (1 - mu) m`` and the driver
    ``m_2 = mu m`` (``k_1 = m w_n^2``, ``c_1 = 2 zeta m w_n``, ``k_2 = m_2 w_2^2``,
    ``c_2 = 2 zeta_2 m_2 w_2``), from the base ``y`` to the driver ``x_2`` (the seat pad)::

        H(s) = (c_1 s + k_1)(c_2 s + k_2)
               / ((m_1 s^2 + (c_1 + c_2) s + k_1 + k_2)(m_2 s^2 + c_2 s + k_2) - (c_2 s + k_2)^2)

    which does not depend on ``m``; a stiff cushion gives back the one stage.
    """

    natural_frequency_hz: float
    damping_ratio: float
    cushion_frequency_hz: float = 0.0
    cushion_damping_ratio: float = 0.0
    driver_mass_fraction: float = 0.0

    def __post_init__(self):
        f, z = self.natural_frequency_hz, self.damping_ratio
        if not (isinstance(f, (int, float)) and math.isfinite(f) and f > 0):
            raise ValueError(f"The parameter 'natural_frequency_hz' must be a finite number > 0, got {f!r}.")
        if not (isinstance(z, (int, float)) and math.isfinite(z) and z >= 0):
            raise ValueError(f"The parameter 'damping_ratio' must be a finite number >= 0, got {z!r}.")
        for name in ("cushion_frequency_hz", "cushion_damping_ratio"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ValueError(f"The parameter '{name}' must be a finite number >= 0, got {v!r}.")
        mu = self.driver_mass_fraction
        if not (isinstance(mu, (int, float)) and math.isfinite(mu) and 0 <= mu < 1):
            raise ValueError(f"The parameter 'driver_mass_fraction' must lie in [0, 1), got {mu!r}.")

    def halfcar_fields(self) -> dict:
        """The seat's fields of :class:`forkride.ride.halfcar.HalfCarParams` (all but its mass)."""
        return {"seat_natural_frequency_hz": float(self.natural_frequency_hz),
                "seat_damping_ratio": float(self.damping_ratio),
                "seat_cushion_frequency_hz": float(self.cushion_frequency_hz),
                "seat_cushion_damping_ratio": float(self.cushion_damping_ratio),
                "seat_driver_mass_fraction": float(self.driver_mass_fraction)}

    @property
    def two_stage(self) -> bool:
        """The driver sits on a cushion of its own dynamics (two degrees of freedom)."""
        return self.cushion_frequency_hz > 0 and self.driver_mass_fraction > 0

    def _stages(self):
        """Per unit suspended mass: ``m_1, c_1, k_1, m_2, c_2, k_2``."""
        w1, w2 = 2 * math.pi * self.natural_frequency_hz, 2 * math.pi * self.cushion_frequency_hz
        mu = self.driver_mass_fraction
        return (1 - mu, 2 * self.damping_ratio * w1, w1 * w1, mu, 2 * self.cushion_damping_ratio * mu * w2,
                mu * w2 * w2)

    def transfer_function(self) -> tuple[np.ndarray, np.ndarray]:
        """Numerator and denominator of ``H(s)`` (highest power first, as scipy.signal takes them)."""
        w = 2 * math.pi * self.natural_frequency_hz
        z = self.damping_ratio
        if not self.two_stage:
            return np.array([2 * z * w, w * w]), np.array([1.0, 2 * z * w, w * w])
        m1, c1, k1, m2, c2, k2 = self._stages()
        num = np.polymul([c1, k1], [c2, k2])
        den = np.polysub(np.polymul([m1, c1 + c2, k1 + k2], [m2, c2, k2]), np.polymul([c2, k2], [c2, k2]))
        return num / den[0], den / den[0]


def transmissibility(seat: SeatModel, f_hz) -> np.ndarray:
    """Complex seat-base to seat-pad transmissibility ``H(j 2 pi f)`` (closed form)."""
    if seat.two_stage:
        s = 2j * math.pi * np.asarray(f_hz, dtype=float)
        m1, c1, k1, m2, c2, k2 = seat._stages()
        return (c1 * s + k1) * (c2 * s + k2) / ((m1 * s * s + (c1 + c2) * s + k1 + k2) * (m2 * s * s + c2 * s + k2)
                                                - (c2 * s + k2) ** 2)
    r = np.asarray(f_hz, dtype=float) / seat.natural_frequency_hz
    z = seat.damping_ratio
    return (1 + 2j * z * r) / (1 - r * r + 2j * z * r)


def pad_acceleration(seat: SeatModel, base_acc, fs: float) -> np.ndarray:
    """Seat-pad acceleration for the seat-base accelerations ``base_acc`` (..., nt), m/s^2, from rest.

    The seat starts at rest in its static position (the ride model's runs start at rest); the
    discretisation is exact for a seat-base acceleration linear between samples (scipy.signal's
    first-order-hold ``cont2discrete``), applied along the last axis by ``lfilter``.
    """
    import scipy.signal

    num, den = seat.transfer_function()
    if seat.two_stage:  # fourth order: as second-order sections (a polynomial in z of poles near 1 is ill-conditioned)
        Ad, Bd, Cd, Dd, _ = scipy.signal.cont2discrete(scipy.signal.tf2ss(num, den), 1.0 / float(fs), method="foh")
        sos = scipy.signal.zpk2sos(*scipy.signal.ss2zpk(Ad, Bd, Cd, Dd))
        return scipy.signal.sosfilt(sos, np.asarray(base_acc, dtype=float), axis=-1)
    bd, ad, _ = scipy.signal.cont2discrete((num, den), 1.0 / float(fs), method="foh")
    return scipy.signal.lfilter(np.ravel(bd), ad, np.asarray(base_acc, dtype=float), axis=-1)


def h1_estimate(bases, pads, fs: float, *, segment_s: float = SEGMENT_S) -> dict:
    """The measured transmissibility ``H1 = S_bp / S_bb`` and coherence of one or more rides.

    Parameters
    ----------
    bases, pads : sequence of array_like
        Seat-base and seat-pad accelerations of each ride (same length within a ride), m/s^2.
    fs : float
        Sample rate, Hz (the same for every ride).
    segment_s : float
        Welch segment length, s (Hann window, 50 % overlap).

    Returns
    -------
    dict
        ``f_hz``, ``H`` (complex), ``coherence``, ``segments`` (the number of Welch segments pooled),
        ``s_bb``, ``s_pp`` (auto-spectra, (m/s^2)^2/Hz). The rides' spectra are pooled by their segment
        counts, so a long ride weighs more, as a longer record would.
    """
    import scipy.signal

    nper = int(round(segment_s * fs))
    acc = {"bb": 0.0, "pp": 0.0, "bp": 0.0}
    total = 0
    f = None
    for b, p in zip(bases, pads):
        b, p = np.asarray(b, dtype=float), np.asarray(p, dtype=float)
        n = min(b.size, p.size)
        if n < nper:
            continue
        nseg = 1 + (n - nper) // (nper // 2)
        kw = dict(fs=fs, nperseg=nper, noverlap=nper // 2, window="hann", detrend="constant")
        f, s_bb = scipy.signal.welch(b[:n], **kw)
        _, s_pp = scipy.signal.welch(p[:n], **kw)
        _, s_bp = scipy.signal.csd(b[:n], p[:n], **kw)
        acc["bb"] = acc["bb"] + nseg * s_bb
        acc["pp"] = acc["pp"] + nseg * s_pp
        acc["bp"] = acc["bp"] + nseg * s_bp
        total += nseg
    if total == 0:
        raise ValueError(f"The rides are shorter than one segment of {segment_s} s: no transmissibility.")
    s_bb, s_pp, s_bp = (acc[k] / total for k in ("bb", "pp", "bp"))
    with np.errstate(invalid="ignore", divide="ignore"):
        H = s_bp / s_bb
        coh = np.abs(s_bp) ** 2 / (s_bb * s_pp)
    return {"f_hz": f, "H": H, "coherence": np.nan_to_num(coh), "segments": total, "s_bb": s_bb, "s_pp": s_pp,
            "bases": [np.asarray(b, dtype=float) for b in bases], "fs_hz": float(fs), "segment_s": float(segment_s)}


def estimated_transmissibility(model: SeatModel, estimate: dict) -> np.ndarray:
    """The transmissibility of ``model`` as :func:`h1_estimate` sees it: the H1 estimate of the estimate's
    own seat-base records and the pads ``model`` makes of them (:func:`pad_acceleration`), at its
    frequencies.

    A Welch estimate averages ``S_bp`` and ``S_bb`` over its window's bandwidth; where the base's spectrum
    is steep (a truck's bar hits put their energy above the seat's resonance), that weights each bin's
    ratio towards the richer side and shifts the measured resonance (about 1 % at 4 s segments). The model
    passed through the same estimator carries the same shift, so a fit against it does not."""
    fs = estimate["fs_hz"]
    pads = [pad_acceleration(model, b, fs) for b in estimate["bases"]]
    out = h1_estimate(estimate["bases"], pads, fs, segment_s=estimate["segment_s"])
    return out["H"]


#: The parameters of a seat of two stages, in :attr:`SeatFit.std`'s order (the first two: one stage).
PARAMETERS = ("natural_frequency_hz", "damping_ratio", "cushion_frequency_hz", "cushion_damping_ratio",
              "driver_mass_fraction")
#: A seat of two stages replaces the single suspension only where the single suspension lacks fit
#: (:data:`MAX_SEAT_CHI2`) and the second stage's three parameters lower the residual beyond chance: an
#: F-test on the two fits' residual sums at this significance.
TWO_STAGE_P = 1e-3
#: Starts of the cushion (Hz, driver's share) for a seat of two stages: a seated driver on a foam cushion
#: resonates near 4-6 Hz (ISO 5982's apparent mass), a seat top weighs a third to a half of the whole.
CUSHION_STARTS = tuple((f, mu) for f in (3.0, 4.5, 6.0, 8.0) for mu in (0.5, 0.7))


@dataclass(frozen=True)
class SeatFit:
    """A seat model fitted to a measured transmissibility.

    Attributes
    ----------
    model : SeatModel
    std : tuple
        Standard uncertainty of ``f_n`` (Hz) and ``zeta``, and of a two-stage seat's ``f_2`` (Hz),
        ``zeta_2`` and ``mu`` (:data:`PARAMETERS`' order).
    correlation : float
        Correlation of ``f_n`` and ``zeta``.
    chi2_reduced : float
        Mean squared residual in the coherence's error units (about 1 where the model holds).
    points : int
        Frequencies used (coherence at least :data:`MIN_COHERENCE` inside :data:`SEAT_BAND_HZ`).
    band_hz : (float, float)
        Lowest and highest frequency used.
    covariance : ndarray
        Covariance of the parameters, in ``std``'s order.
    one_stage_chi2 : float or None
        Where the fit has two stages: the single suspension's reduced chi-square that it replaced.
    """

    model: SeatModel
    std: tuple
    correlation: float
    chi2_reduced: float
    points: int
    band_hz: tuple
    covariance: np.ndarray | None = None
    one_stage_chi2: float | None = None

    @property
    def lack_of_fit(self) -> bool:
        return self.chi2_reduced > MAX_SEAT_CHI2

    @property
    def names(self) -> tuple:
        """The fitted parameters (:data:`PARAMETERS`), in ``std``'s order."""
        return PARAMETERS[:len(self.std)]

    def values(self) -> tuple:
        return tuple(float(getattr(self.model, n)) for n in self.names)


def _relative_error(coherence, segments):
    """Random relative error of an H1 estimate's magnitude (and its phase, rad): Bendat & Piersol,
    ``sqrt(1 - gamma^2) / (|gamma| sqrt(2 n_d))``."""
    g2 = np.clip(coherence, 1e-6, 1.0 - 1e-9)
    return np.sqrt(1.0 - g2) / (np.sqrt(g2) * math.sqrt(2.0 * segments))


def fit_seat(estimate: dict, *, band_hz=SEAT_BAND_HZ, min_coherence: float = MIN_COHERENCE,
             start: SeatModel | None = None) -> SeatFit:
    """Fit the seat to a measured transmissibility (:func:`h1_estimate`): a single suspension (``f_n``,
    ``zeta``), and a seat of two stages where the data shows more.

    The residuals are the log-magnitude and the phase differences at the frequencies where the coherence
    is at least ``min_coherence`` inside ``band_hz``, each divided by the estimate's error (the random
    error of :func:`_relative_error` and :data:`H1_BIAS_REL` in quadrature), against the model as the
    estimator sees it (:func:`estimated_transmissibility`, where the estimate holds its seat-base records;
    else the closed form); the covariance is the Gauss-Newton one, scaled by the reduced chi-square
    where that exceeds 1 (errors the coherence does not see: the seat's nonlinearity, a second input).

    Where the single suspension lacks fit (reduced chi-square above :data:`MAX_SEAT_CHI2`), the driver on
    a cushion is fitted as well (:class:`SeatModel`'s two stages, from the single suspension and
    :data:`CUSHION_STARTS`, or from ``start`` where that has two stages), and taken where an F-test on the
    two residual sums gives its three parameters a significance of :data:`TWO_STAGE_P`.

    Raises
    ------
    ValueError
        Fewer than four usable frequencies (no seat-pad signal that follows the seat base).
    """
    import scipy.optimize
    import scipy.stats

    f, H, coh = estimate["f_hz"], estimate["H"], estimate["coherence"]
    use = (f >= band_hz[0]) & (f <= band_hz[1]) & (coh >= min_coherence) & np.isfinite(H) & (np.abs(H) > 0)
    if use.sum() < 4:
        raise ValueError(
            f"seat_pad: only {int(use.sum())} frequencies in {band_hz[0]}-{band_hz[1]} Hz with a coherence of "
            f"at least {min_coherence} with the seat base: the seat's transmissibility cannot be fitted.")
    f, H = f[use], H[use]
    sig = np.hypot(_relative_error(coh[use], estimate["segments"]), H1_BIAS_REL)
    logm = np.log(np.abs(H))
    # start: the magnitude's peak (f_n near it) and its height (|H|max ~ 1 / (2 zeta) for a light seat)
    i = int(np.argmax(np.abs(H)))
    z0 = float(np.clip(0.5 / max(np.abs(H[i]), 1.01), 0.05, 0.9))
    x0 = np.array([f[i], z0]) if start is None else np.array([start.natural_frequency_hz, start.damping_ratio])

    through = estimate.get("bases") is not None

    def resid(x, closed=False):
        m = SeatModel(*(float(v) for v in x))
        Hm = estimated_transmissibility(m, estimate)[use] if through and not closed else transmissibility(m, f)
        dph = np.angle(Hm / H)
        return np.concatenate([(np.log(np.abs(Hm)) - logm) / sig, dph / sig])

    def solve(x_start, lo, hi, scale, closed=False):
        sol = scipy.optimize.least_squares(resid, x_start, bounds=(lo, hi), x_scale=scale, xtol=1e-12, ftol=1e-12,
                                           kwargs={"closed": closed})
        dof = max(sol.fun.size - len(x_start), 1)
        return sol, float(sol.fun @ sol.fun / dof), dof

    sol, chi2, _ = solve(x0, [0.05, 0.0], [50.0, 5.0], [1.0, 0.1])
    one = None
    if chi2 > MAX_SEAT_CHI2 and f.size > len(PARAMETERS):
        rss1 = float(sol.fun @ sol.fun)
        two = ([0.05, 0.0, 0.5, 0.0, 0.02], [50.0, 5.0, 50.0, 5.0, 0.98], [1.0, 0.1, 1.0, 0.1, 0.1])
        if start is not None and start.two_stage:
            x2 = np.array([getattr(start, n) for n in PARAMETERS])
        else:  # the starts on the closed form (cheap), the best of them polished as the estimator sees it
            x2 = min((solve(np.array([sol.x[0], sol.x[1], fc, 0.2, mu]), *two, closed=True)
                      for fc, mu in CUSHION_STARTS), key=lambda t: t[1])[0].x
        best = solve(x2, *two)
        rss2, dof2 = float(best[0].fun @ best[0].fun), best[2]
        F = (rss1 - rss2) / 3.0 / max(rss2 / dof2, 1e-300)
        if rss2 < rss1 and scipy.stats.f.sf(F, 3, dof2) < TWO_STAGE_P:
            one = chi2
            sol, chi2 = best[0], best[1]
    J = sol.jac
    cov = np.linalg.pinv(J.T @ J) * max(chi2, 1.0)
    std = np.sqrt(np.diag(cov))
    rho = float(cov[0, 1] / (std[0] * std[1])) if std[:2].all() else 0.0
    return SeatFit(model=SeatModel(*(float(v) for v in sol.x)), std=tuple(float(v) for v in std),
                   correlation=rho, chi2_reduced=chi2, points=int(f.size), band_hz=(float(f[0]), float(f[-1])),
                   covariance=cov, one_stage_chi2=one)
