"""One substep of the law integrator (:mod:`forkride.ride.law.integrator`): its matrices and its tire force.

- :func:`_substep_matrices`: ``Phi, G0, G1`` of the exponential trapezoidal rule over a substep ``h``,
  from one exponential of the augmented matrix;
- :class:`_Law`: a group's tire laws and their force ``max(0, K d^n + C d^p d')`` (0 off the floor);
- :func:`_switch_moments`: the equivalent linear force on a substep where a tire's contact state changes;
- :func:`_candidate`, :func:`_pow`, :func:`_pad`: the candidate force, cheap powers, a matrix padded with zeros.

Contact switches: in a substep whose two ends differ in a tire's contact state, the switch
instant ``theta h`` is located by linear interpolation of ``d`` (``d = 0``) and of the candidate force
``K sd^n + C |d|^p d'`` (``sd^n = sign(d) |d|^n``) between the ends; the force is taken as linear on the
part of the substep in contact (from its end value to the value just inside the switch: ``C d'`` at a
``p = 0`` touchdown, 0 otherwise) and zero on the rest, and this piecewise force replaces the linear
interpolation through its first two moments on the substep (``m0 = int f dtau``, ``m1 = int tau f dtau``,
``tau = s / h``; equivalent linear force ``alpha + beta tau`` with ``alpha = 4 m0 - 6 m1``,
``beta = 12 m1 - 6 m0``): the impulse and its first moment of the switching substep are kept.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg


def _substep_matrices(A0, B, h):
    """``Phi, G0, G1`` of :mod:`forkride.ride.law.integrator`'s notes from one exponential of the
    augmented matrix."""
    N, m = A0.shape[0], B.shape[1]
    E = np.zeros((N + 2 * m, N + 2 * m))
    E[:N, :N] = A0 * h
    E[:N, N:N + m] = B * h
    E[N:N + m, N + m:] = np.eye(m)
    X = scipy.linalg.expm(E)
    return X[:N, :N], X[:N, N:N + m], X[:N, N + m:]


def _pow(x, e):
    """``x^e`` for ``x >= 0`` with a scalar or per-element exponent; the cheap forms where they exist."""
    if np.ndim(e) == 0:
        if e == 1.0:
            return x
        if e == 1.5:
            return x * np.sqrt(x)
        if e == 2.0:
            return x * x
        if e == 0.0:
            return np.ones_like(x)
    return x**e


class _Law:
    """One group's tire laws, with the exponents reduced to scalars where the group shares them."""

    def __init__(self, K, n, C, p):
        self.K, self.C = K, C
        self.n = float(n.flat[0]) if np.all(n == n.flat[0]) else n
        self.p = float(p.flat[0]) if np.all(p == p.flat[0]) else p
        self.hunt = bool(np.all(n == p))  # d^p = d^n: one power serves both terms
        self.viscous = bool(np.all(p == 0.0))

    def force(self, d, dd):
        """Tire force ``max(0, K d^n + C d^p d')`` for ``d > 0``, else 0."""
        dp = np.maximum(d, 0.0)
        dn = _pow(dp, self.n)
        if self.viscous:
            f = self.K * dn
            f += self.C * dd
        elif self.hunt:
            f = self.C * dd
            f *= dn
            f += self.K * dn
        else:
            f = self.C * _pow(dp, self.p)
            f *= dd
            f += self.K * dn
        np.maximum(f, 0.0, out=f)
        f *= d > 0
        return f


def _switch_moments(d0, dd0, F0, d1, dd1, F1, c0, c1, on0, C, p):
    """Equivalent linear force ``alpha + beta tau`` on a substep where the contact state changes.

    The switch is where the first condition of contact fails (lift-off) or the last one is met
    (touchdown): ``d = 0`` at ``theta_d = d0 / (d0 - d1)``, the candidate force ``c = K sd^n + C |d|^p d'``
    at ``theta_c = c0 / (c0 - c1)`` (linear interpolation; a condition that holds at both ends counts
    as met throughout).
    """
    def cross(a0, a1):
        crosses = (a0 > 0) != (a1 > 0)
        return crosses, np.clip(a0 / np.where(crosses, a0 - a1, 1.0), 0.0, 1.0)

    xd, th_d = cross(d0, d1)
    xc, th_c = cross(c0, c1)
    th_d = np.where(xd, th_d, np.where(on0, 1.0, 0.0))
    th_c = np.where(xc, th_c, np.where(on0, 1.0, 0.0))
    theta = np.where(on0, np.minimum(th_d, th_c), np.maximum(th_d, th_c))
    by_d = xd & np.where(on0, th_d <= th_c, th_d >= th_c)
    dd_t = dd0 + theta * (dd1 - dd0)
    f_t = np.where(by_d & (p == 0.0), np.maximum(C * dd_t, 0.0), 0.0)  # the jump to C d' at d = 0
    # on at the start: force from F0 (tau = 0) to f_t (theta); on at the end: from f_t (theta) to F1 (1)
    a = np.where(on0, 0.0, theta)
    b = np.where(on0, theta, 1.0)
    fa = np.where(on0, F0, f_t)
    fb = np.where(on0, f_t, F1)
    m0 = (b - a) * (fa + fb) / 2
    m1 = (b - a) * (fa * (2 * a + b) + fb * (a + 2 * b)) / 6
    return 4 * m0 - 6 * m1, 12 * m1 - 6 * m0


def _candidate(d, dd, K, n, C, p):
    """The candidate force ``K sd^n + C |d|^p d'`` (``sd^n = sign(d) |d|^n``), continuous through d = 0."""
    ad = np.abs(d)
    return K * np.sign(d) * ad**n + C * ad**p * dd


def _pad(a, rows, cols):
    """``a`` in the top left corner of a zero matrix rows x cols (``a`` itself where it has that shape)."""
    if a.shape == (rows, cols):
        return a
    out = np.zeros((rows, cols))
    out[:a.shape[0], :a.shape[1]] = a
    return out
