"""The tire's contact law: a force that can only push, progressive in deflection.

One family holds the linear tire of the paper and the progressive tires of real rubber::

    F(d, d') = max(0, K d^n + C d^p d')     for d > 0,   F = 0 otherwise

with ``d`` the tire's compression (m, positive when loaded), ``d'`` its rate (m/s, positive closing),
``K`` in N/m^n and ``C`` in N s/m^(1+p).

- ``n = 1, p = 0``: the Kelvin-Voigt tire ``k d + c d'`` (paper Eq. 2), here unable to pull: the force
  jumps to ``c d'`` at touchdown and the tire leaves the floor where the force returns to zero, before
  the wheel is back at touch height.
- ``p = n``: Hunt & Crossley's law ``K d^n (1 + 1.5 alpha d')`` with ``C = 1.5 alpha K``: no jump at
  touchdown, no tension at release, a restitution that falls with impact speed.
- ``n = 1.5``: Hertz's elastic contact.

Operating point under a static load ``W`` (the tire carrying its share of the truck and its own wheel):
the static deflection ``d_s = (W / K)^(1/n)``, the tangent stiffness ``dF/dd = n K d_s^(n-1) = n W / d_s``
and the tangent damping ``dF/dd' = C d_s^p``. A linear fit of a drop is a secant over the drop's own
range of deflection; the tangent at the truck's load is what the body rides on.

References
----------
.. [1] K. H. Hunt, F. R. E. Crossley, "Coefficient of restitution interpreted as damping in
   vibroimpact", J. Appl. Mech. 42 (1975) 440-445.
.. [2] K. L. Johnson, Contact Mechanics, Cambridge University Press (1985), section 11.4: the Hertzian
   impact ``F = K d^1.5`` without gravity lasts ``t_c = 2.9432 d_max / v``, with
   ``d_max = (5 m v^2 / 4 K)^(2/5)``: ``t_c = 3.2181 (m^2 / (K^2 v))^(1/5)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["TireLaw", "linear", "SpringDashpot", "cubic_stiffening", "hertz_then_linear"]

#: The Kelvin-Voigt exponents.
LINEAR_N, LINEAR_P = 1.0, 0.0


@dataclass(frozen=True)
class TireLaw:
    """``F = max(0, K d^n + C d^p d')`` for ``d > 0``: a tire that can only push.

    Attributes
    ----------
    K : float
        Stiffness coefficient, N/m^n (> 0).
    n : float
        Stiffness exponent (1: linear, 1.5: Hertz); 0.5 <= n <= 3.
    C : float
        Damping coefficient, N s/m^(1+p) (>= 0).
    p : float
        Damping exponent (0: viscous dashpot, n: Hunt-Crossley); 0 <= p <= 3.
    """

    K: float
    n: float = LINEAR_N
    C: float = 0.0
    p: float = LINEAR_P

    def __post_init__(self):
        for name in ("K", "n", "C", "p"):
            v = getattr(self, name)
            if not isinstance(v, (int, float, np.floating, np.integer)) or not math.isfinite(v):
                raise ValueError(f"The parameter '{name}' must be a finite number, got {v!r}.")
        if not self.K > 0:
            raise ValueError(f"The parameter 'K' must be > 0, got {self.K!r}.")
        if not self.C >= 0:
            raise ValueError(f"The parameter 'C' cannot be negative, got {self.C!r}.")
        if not 0.5 <= self.n <= 3.0:
            raise ValueError(f"The parameter 'n' must lie in [0.5, 3], got {self.n!r}.")
        if not 0.0 <= self.p <= 3.0:
            raise ValueError(f"The parameter 'p' must lie in [0, 3], got {self.p!r}.")

    @property
    def is_linear(self) -> bool:
        """True for the Kelvin-Voigt exponents (``n = 1``, ``p = 0``)."""
        return self.n == LINEAR_N and self.p == LINEAR_P

    @property
    def form(self) -> str:
        """``kelvin_voigt``, ``hunt_crossley`` (``p = n``) or ``power`` (any other exponents)."""
        if self.is_linear:
            return "kelvin_voigt"
        return "hunt_crossley" if self.p == self.n else "power"

    def force(self, d, d_dot):
        """Contact force, N: ``max(0, K d^n + C d^p d')`` where ``d > 0``, else 0 (broadcasts)."""
        d = np.asarray(d, dtype=float)
        dp = np.clip(d, 0.0, None)
        f = self.K * dp**self.n + self.C * dp**self.p * np.asarray(d_dot, dtype=float)
        return np.where(d > 0.0, np.clip(f, 0.0, None), 0.0)

    def spring_force(self, d):
        """The elastic part ``K d^n`` at compression ``d >= 0``, N."""
        return self.K * np.asarray(d, dtype=float) ** self.n

    def unclipped_force(self, d, d_dot):
        """``K d^n + C d^p d'`` with ``d`` clipped at 0, before the push-only clip (the contact ends
        where it falls to zero), N."""
        dp = np.clip(np.asarray(d, dtype=float), 0.0, None)
        return self.K * dp**self.n + self.C * dp**self.p * np.asarray(d_dot, dtype=float)

    def static_deflection_m(self, load_n):
        """Deflection under a static load ``W`` (N): ``(W / K)^(1/n)``."""
        w = np.asarray(load_n, dtype=float)
        if np.any(w < 0):
            raise ValueError("The parameter 'load_n' cannot be negative.")
        return (w / self.K) ** (1.0 / self.n)

    def tangent_stiffness_n_per_m(self, load_n):
        """``dF/dd`` at the static point: ``n K d_s^(n-1)`` (``n W / d_s``), N/m."""
        d = self.static_deflection_m(load_n)
        return self.n * self.K * d ** (self.n - 1.0)

    def tangent_damping_n_s_per_m(self, load_n):
        """``dF/dd'`` at the static point: ``C d_s^p``, N s/m."""
        return self.C * self.static_deflection_m(load_n) ** self.p

    def secant_stiffness_n_per_m(self, d_m):
        """``F / d`` of the spring part at deflection ``d``: ``K d^(n-1)``, N/m."""
        return self.K * np.asarray(d_m, dtype=float) ** (self.n - 1.0)

    def as_dict(self) -> dict:
        return {"K": float(self.K), "n": float(self.n), "C": float(self.C), "p": float(self.p)}

    def units(self) -> dict:
        """Units of the parameters, as text."""
        return {"K": f"N/m^{self.n:.4g}", "n": "1", "C": f"N s/m^{1 + self.p:.4g}", "p": "1"}


def linear(k_n_per_m: float, c_n_s_per_m: float) -> TireLaw:
    """The Kelvin-Voigt tire ``k d + c d'`` (that can only push) as a :class:`TireLaw`."""
    return TireLaw(K=float(k_n_per_m), n=LINEAR_N, C=float(c_n_s_per_m), p=LINEAR_P)


class SpringDashpot:
    """A tire outside the family: any elastic curve plus a viscous dashpot, ``F = max(0, f(d) + c d')``.

    For testing what the identification and the ranking make of a tire no ``K d^n + C d^p d'`` follows
    (:func:`forkride.identify.drop_law.simulate_drop`, :func:`forkride.ride.law.reference.reference_run`
    take it). ``spring`` and ``slope``: ``f(d)`` (N) and ``f'(d)`` (N/m) for ``d >= 0``, increasing.
    ``K`` is the slope at 10 mm, a stiffness scale for event functions.
    """

    def __init__(self, spring, slope, c_n_s_per_m: float, name: str = "spring-dashpot"):
        self.spring, self.slope, self.c, self.name = spring, slope, float(c_n_s_per_m), name
        self.K = float(slope(0.01))

    def spring_force(self, d):
        return self.spring(max(float(d), 0.0))

    def unclipped_force(self, d, d_dot):
        return self.spring(max(float(d), 0.0)) + self.c * float(d_dot)

    def static_deflection_m(self, load_n):
        from scipy.optimize import brentq

        return brentq(lambda d: self.spring(d) - float(load_n), 0.0, 0.5, xtol=1e-15)

    def tangent_stiffness_n_per_m(self, load_n):
        return float(self.slope(self.static_deflection_m(load_n)))

    def tangent_damping_n_s_per_m(self, load_n):
        return self.c

    def as_dict(self) -> dict:
        return {"name": self.name, "c": self.c}


def cubic_stiffening(k_ref: float, c: float) -> SpringDashpot:
    """``0.6 k d + 0.4 k d^3 / (10 mm)^2 + c d'``: secant ``k_ref`` at 10 mm, stiffening faster than any
    single power over the truck's loads."""
    k1, k3 = 0.6 * k_ref, 0.4 * k_ref / 1e-4
    return SpringDashpot(lambda d: k1 * d + k3 * d**3, lambda d: k1 + 3 * k3 * d * d, c, "cubic stiffening")


def hertz_then_linear(k_ref: float, c: float, d1: float = 0.006) -> SpringDashpot:
    """Hertz's ``K d^1.5`` up to ``d1``, then its tangent line, ``+ c d'``: secant ``k_ref`` at 10 mm
    (a press-on tire whose band stops stiffening)."""
    K = k_ref * 0.01 / (d1**1.5 + 1.5 * d1**0.5 * (0.01 - d1))

    def spring(d):
        return K * d**1.5 if d < d1 else K * d1**1.5 + 1.5 * K * d1**0.5 * (d - d1)

    return SpringDashpot(spring, lambda d: 1.5 * K * min(d, d1) ** 0.5, c, "Hertz then linear")
