"""Obstacle-track road inputs (paper section 3, Eq. 16, and beyond).

Every input is periodic with fundamental ``omega`` and is held as its Fourier coefficients, so the
solvers treat it harmonic by harmonic: ``r(t) = mean + Re sum_n R_n exp(j n omega t)``, one row of
coefficients per wheel. The rear wheel sees the front profile (or its own) ``delay_s`` later.

- :func:`eq16`: the paper's series exactly as printed (0.00013, 0.009, 0.0287, 7.23 rad/s).
- :func:`pulse_train`: the same rectangular pulse train from the track geometry.
- :func:`rolling_wheel`: the path of the centre of a rigid wheel of the tire's own radius rolling
  over the real rectangular bar, which is continuous (no step) and longer than the bar.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Eq. 16 as printed: mean (m), 2A (m), duty, fundamental (rad/s) and rear delay (s).
EQ16_MEAN_M = 0.00013
EQ16_TWO_A_M = 0.009
EQ16_DUTY = 0.0287
EQ16_OMEGA_RAD_S = 7.23
EQ16_REAR_DELAY_S = 1.472


@dataclass(frozen=True, eq=False)
class HarmonicRoad:
    """A periodic two-wheel road input held as Fourier coefficients.

    Attributes
    ----------
    omega : float
        Fundamental angular frequency, rad/s.
    mean_m : ndarray, shape (2,)
        Mean level under the front and rear wheel, m.
    coeffs : ndarray, shape (2, N), complex
        ``R_n`` for n = 1..N, front and rear, *without* the rear delay (the front-wheel time base).
    delay_s : float
        Rear input = rear profile delayed by this time (paper: 1.472 s).
    model : str
        ``"eq16"``, ``"pulse"`` or ``"rolling"``.
    """

    omega: float
    mean_m: np.ndarray
    coeffs: np.ndarray
    delay_s: float
    model: str

    @property
    def harmonics(self) -> int:
        return self.coeffs.shape[1]

    @property
    def omegas(self) -> np.ndarray:
        """Angular frequencies of the harmonics, rad/s, shape (N,)."""
        return self.omega * np.arange(1, self.harmonics + 1)

    def phasors(self) -> np.ndarray:
        """Complex amplitudes at the wheels including the rear delay, shape (N, 2)."""
        R = self.coeffs.copy()
        R[1] = R[1] * np.exp(-1j * self.omegas * self.delay_s)
        return R.T

    def evaluate(self, t) -> tuple[np.ndarray, np.ndarray]:
        """Road displacement and rate under both wheels at times ``t`` (periodic, all t).

        Returns
        -------
        r, rd : ndarray, shape (2, len(t))
        """
        t = np.asarray(t, dtype=float)
        w = self.omegas
        from forkride.ride.solvers import harmonic_series

        P = self.phasors()  # (N, 2)
        rows = harmonic_series(np.concatenate([P.T, (1j * w[:, None] * P).T]), w, t)
        return rows[:2] + self.mean_m[:, None], rows[2:]


def _check_positive(**kw):
    for name, v in kw.items():
        if not (isinstance(v, (int, float, np.floating, np.integer)) and math.isfinite(v) and v > 0):
            raise ValueError(f"The parameter '{name}' must be a finite number > 0, got {v!r}.")


def _check_harmonics(n):
    if not (isinstance(n, (int, np.integer)) and n >= 1):
        raise ValueError(f"The parameter 'harmonics' must be an integer >= 1, got {n!r}.")


def eq16(harmonics: int = 200, delay_s: float = EQ16_REAR_DELAY_S) -> HarmonicRoad:
    """Paper Eq. 16 exactly as printed, truncated at ``harmonics`` terms.

    Notes
    -----
    ``x_rf(t) = 0.00013 + sum_n 0.009/(n pi) sin(0.0287 n pi) cos(7.23 n t)``; the rear input is the
    same delayed by 1.472 s. This is the Fourier series of a rectangular pulse train of height
    ``A = 0.0045`` m and duty 0.0287 centred on t = 0 (its exact mean ``A d`` is 0.000129 m, printed
    rounded as 0.00013).
    """
    _check_harmonics(harmonics)
    _check_positive(delay_s=delay_s)
    n = np.arange(1, harmonics + 1)
    c = EQ16_TWO_A_M / (n * np.pi) * np.sin(EQ16_DUTY * n * np.pi)
    coeffs = np.vstack([c, c]).astype(complex)
    return HarmonicRoad(EQ16_OMEGA_RAD_S, np.array([EQ16_MEAN_M, EQ16_MEAN_M]), coeffs, float(delay_s), "eq16")


def pulse_train(bar_height_m: float, bar_width_m: float, bar_spacing_m: float, speed_m_per_s: float,
                wheelbase_m: float, harmonics: int = 200) -> HarmonicRoad:
    """Rectangular pulse train from the track geometry (the idealisation behind Eq. 16).

    Parameters
    ----------
    bar_height_m, bar_width_m, bar_spacing_m : float
        Bar thickness, bar length along the track and centre-to-centre spacing, m.
    speed_m_per_s : float
        Truck speed, m/s.
    wheelbase_m : float
        Front to rear axle, m; the rear delay is ``wheelbase_m / speed_m_per_s``.
    harmonics : int

    Notes
    -----
    A pulse of height ``h`` and duty ``d = w / s`` centred on t = 0 has the series
    ``h d + sum_n (2 h / (n pi)) sin(n pi d) cos(n omega t)`` with ``omega = 2 pi v / s`` (Eq. 16's form).
    Eq. 16's 7.23 rad/s at 0.92 m/s gives s = 0.7995 m; its 1.472 s delay gives a 1.354 m wheelbase.
    Its printed duty 0.0287 is a 25 ms pulse (25 mm at 1 m/s); 25 mm at 0.92 m/s gives 0.0313.
    """
    _check_positive(bar_height_m=bar_height_m, bar_width_m=bar_width_m, bar_spacing_m=bar_spacing_m,
                    speed_m_per_s=speed_m_per_s, wheelbase_m=wheelbase_m)
    _check_harmonics(harmonics)
    if bar_width_m >= bar_spacing_m:
        raise ValueError(f"The parameter 'bar_width_m' must be < bar_spacing_m = {bar_spacing_m} m, "
                         f"got {bar_width_m!r}.")
    d = bar_width_m / bar_spacing_m
    n = np.arange(1, harmonics + 1)
    c = 2 * bar_height_m / (n * np.pi) * np.sin(n * np.pi * d)
    mean = bar_height_m * d
    return HarmonicRoad(2 * np.pi * speed_m_per_s / bar_spacing_m, np.array([mean, mean]),
                        np.vstack([c, c]).astype(complex), wheelbase_m / speed_m_per_s, "pulse")


def wheel_centre_lift(x_m, radius_m: float, bar_height_m: float, bar_width_m: float) -> np.ndarray:
    """Lift of the centre of a rigid wheel over one rectangular bar, as a function of its position.

    Parameters
    ----------
    x_m : array_like
        Horizontal position of the wheel centre relative to the bar's middle, m.
    radius_m, bar_height_m, bar_width_m : float

    Notes
    -----
    The wheel rests on whichever is higher: the ground (lift 0) or the bar's top face/corner. With
    ``e`` the horizontal distance from the centre to the bar top (0 above it), the corner contact
    gives ``h - R + sqrt(R^2 - e^2)``; the lift starts ``sqrt(2 R h - h^2)`` before the bar, so the
    wheel climbs and descends continuously instead of stepping.
    """
    _check_positive(radius_m=radius_m, bar_height_m=bar_height_m, bar_width_m=bar_width_m)
    if bar_height_m >= radius_m:
        raise ValueError(f"The parameter 'bar_height_m' must be < the wheel radius {radius_m} m, "
                         f"got {bar_height_m!r}.")
    x = np.asarray(x_m, dtype=float)
    e = np.maximum(np.abs(x) - bar_width_m / 2, 0.0)
    inside = e < radius_m
    z = np.where(inside, bar_height_m - radius_m + np.sqrt(np.maximum(radius_m**2 - e**2, 0.0)), 0.0)
    return np.maximum(z, 0.0)


def rolling_wheel(bar_height_m: float, bar_width_m: float, bar_spacing_m: float, speed_m_per_s: float,
                  wheelbase_m: float, front_radius_m: float, rear_radius_m: float,
                  harmonics: int = 200, samples_per_period: int = 1 << 16) -> HarmonicRoad:
    """Wheel-centre path of rigid wheels of each tire's own radius rolling over the real bars.

    The path of one period is sampled finely (``samples_per_period``) and its Fourier coefficients
    taken by FFT; the path is continuous with slope jumps, so they decay as 1/n^2 and the truncation
    at ``harmonics`` is mild. Front and rear differ through their radii.
    """
    _check_positive(bar_spacing_m=bar_spacing_m, speed_m_per_s=speed_m_per_s, wheelbase_m=wheelbase_m)
    _check_harmonics(harmonics)
    for name, R in (("front_radius_m", front_radius_m), ("rear_radius_m", rear_radius_m)):
        _check_positive(**{name: R})
        if bar_width_m + 2 * math.sqrt(max(2 * R * bar_height_m - bar_height_m**2, 0.0)) >= bar_spacing_m:
            raise ValueError(f"The parameter 'bar_spacing_m' must exceed the length over which a wheel "
                             f"of radius {R} m is lifted by the bar, got {bar_spacing_m!r}.")
    if samples_per_period < 4 * harmonics:
        raise ValueError(f"The parameter 'samples_per_period' must be >= 4 x harmonics, "
                         f"got {samples_per_period!r}.")
    x = (np.arange(samples_per_period) / samples_per_period - 0.5) * bar_spacing_m
    x = np.fft.ifftshift(x)  # start the period at the bar's middle: t = 0 is on the bar as in Eq. 16
    rows, means = [], []
    for R in (front_radius_m, rear_radius_m):
        z = wheel_centre_lift(x, R, bar_height_m, bar_width_m)
        F = np.fft.rfft(z) / samples_per_period
        means.append(F[0].real)
        rows.append(2 * F[1:harmonics + 1])
    return HarmonicRoad(2 * np.pi * speed_m_per_s / bar_spacing_m, np.array(means), np.vstack(rows),
                        wheelbase_m / speed_m_per_s, "rolling")


def from_config(road, wheelbase_m: float, front: dict | None = None,
                rear: dict | None = None) -> HarmonicRoad:
    """The road input described by the study's ``road`` section (:class:`forkride.study.Road`, or its
    config.yaml mapping).

    ``road.model``: ``"eq16"`` (as printed; the geometry keys are ignored), ``"pulse"`` or
    ``"rolling"`` (needs the tires' ``diameter_m``).
    """
    from forkride.study import Road

    road = Road.coerce(road)
    if road.model == "eq16":
        return eq16(road.harmonics)
    geo = dict(bar_height_m=road.bar_height_m, bar_width_m=road.bar_width_m, bar_spacing_m=road.bar_spacing_m,
               speed_m_per_s=road.speed_m_per_s, wheelbase_m=float(wheelbase_m), harmonics=road.harmonics)
    if road.model == "pulse":
        return pulse_train(**geo)
    if front is None or rear is None:
        raise ValueError("The 'rolling' road model needs the front and rear tires (diameter_m).")
    return rolling_wheel(**geo, front_radius_m=float(front["diameter_m"]) / 2,
                         rear_radius_m=float(rear["diameter_m"]) / 2)
