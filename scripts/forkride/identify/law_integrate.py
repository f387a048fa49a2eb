"""The drop's contact integrated for the law fit (:mod:`forkride.identify.law_fit`): many trial laws
and touchdown speeds at once, one column each.

From touchdown, the compression ``d`` obeys ``d'' = g - F / m`` with the push-only law
``F = max(0, K d^n + C d^p d')`` (written about ``d_ref``: ``k_ref d_ref (d/d_ref)^n + c_ref (d/d_ref)^p d'``),
integrated by the classical Runge-Kutta scheme on a fixed grid; the compression rate between grid points
is the cubic Hermite interpolant, and before touchdown the free fall.
"""

from __future__ import annotations

import numpy as np

from forkride.contracts import STANDARD_GRAVITY

__all__ = ["integrate", "rate_at"]

G = STANDARD_GRAVITY


def _accel(d, w, kref, n, cref, p, dref, m):
    """``d''`` of the compression: ``g - F / m`` with the push-only law (contact from ``d = 0`` closing)."""
    on = (d > 0) | ((d == 0) & (w > 0))
    x = np.maximum(d, 0.0) / dref
    f = kref * dref * x**n + cref * x**p * w
    return G - np.where(on, np.maximum(f, 0.0), 0.0) / m


def _accel_fn(law, m):
    """:func:`_accel` for one integration, in fewer array operations where the exponents allow (the
    same law, to rounding): the linear tire (``n = 1``, ``p = 0``: no powers, the force per unit mass
    ``k/m d + c/m d'``) and a law with ``p > 0`` in every column (the force then vanishes by itself out
    of contact: no contact mask)."""
    kref, n, cref, p, dref = law
    kd = kref * dref
    if np.all(n == 1.0) and np.all(p == 0.0):
        km, cm = kref / m, cref / m

        def accel(d, w):
            # out of contact where d < 0; at d = 0 the clipped force is C d' when closing, else 0
            f = np.maximum(d, 0.0)
            f *= km
            f += cm * w
            np.maximum(f, 0.0, out=f)
            f *= d >= 0.0
            return G - f
    elif np.all(p > 0.0) and np.all(n > 0.0):
        kdm, cm = kd / m, cref / m

        def accel(d, w):
            x = np.maximum(d, 0.0)
            x /= dref
            f = x**n
            f *= kdm
            g = x**p
            g *= cm
            g *= w
            f += g
            np.maximum(f, 0.0, out=f)
            return G - f
    else:
        def accel(d, w):
            return _accel(d, w, kref, n, cref, p, dref, m)
    return accel


def integrate(v0, law, m, h, nsteps):
    """Compression ``d``, rate ``w`` and ``d''`` on the grid ``tau = j h`` from touchdown (RK4).

    The state ``(d, w)`` of all columns is one array, so that each Runge-Kutta stage is one operation
    (the same arithmetic, element by element, as the stages written per variable). Where no column is
    in contact, the flight is filled in closed form up to the first step whose Runge-Kutta stages
    would touch the floor again: there the acceleration is ``g`` and the scheme is exact for it.
    """
    accel = _accel_fn(law, m)
    ncol = v0.shape[0]
    Y = np.empty((nsteps + 1, 2, ncol))  # d, w
    A = np.empty((nsteps + 1, ncol))
    K = np.empty((4, 2, ncol))  # stage slopes: (w, d'') per stage
    y = np.zeros((2, ncol))
    y[1] = v0
    hh = 0.5 * h
    j = 0
    while True:
        d, w = y
        # at touchdown the force's right limit: d^p rises from 0 within a vanishing deflection for a
        # small p, so the first stage is taken a thousandth of a step into the contact (the law is then
        # continuous in p at p = 0, where the force jumps to C d')
        K[0, 0] = w
        K[0, 1] = accel(d + 1e-3 * h * v0 if j == 0 else d, w)
        Y[j], A[j] = y, K[0, 1]
        if j == nsteps:
            break
        if j > 0 and d.max() < 0.0:
            m_fl = _flight_steps(d, w, h, nsteps - j)
            if m_fl > 0:
                tau = h * np.arange(1, m_fl + 1)[:, None]
                Y[j + 1:j + m_fl + 1, 0] = d + w * tau + 0.5 * G * tau * tau
                Y[j + 1:j + m_fl + 1, 1] = w + G * tau
                A[j + 1:j + m_fl + 1] = G
                j += m_fl
                y = Y[j].copy()
                if j == nsteps:
                    break
                continue
        y2 = y + hh * K[0]
        K[1, 0] = y2[1]
        K[1, 1] = accel(y2[0], y2[1])
        y3 = y + hh * K[1]
        K[2, 0] = y3[1]
        K[2, 1] = accel(y3[0], y3[1])
        y4 = y + h * K[2]
        K[3, 0] = y4[1]
        K[3, 1] = accel(y4[0], y4[1])
        y = y + h / 6.0 * (K[0] + 2 * K[1] + 2 * K[2] + K[3])
        j += 1
    return Y[:, 0], Y[:, 1], A


def _flight_steps(d, w, h, most):
    """How many of the next ``most`` Runge-Kutta steps from a state in flight (every ``d < 0``) keep
    all their stages off the floor, so that the acceleration is ``g`` throughout and the steps are the
    closed-form flight. The stages of a step from ``(d_k, w_k)`` sit at ``d_k + h w_k / 2``,
    ``d_k + h w_k / 2 + g h^2 / 4`` and ``d_k + h w_k + g h^2 / 2``."""
    tau = h * np.arange(most)[:, None]
    dk = d + w * tau + 0.5 * G * tau * tau
    wk = w + G * tau
    hh = 0.5 * h
    top = np.maximum(np.maximum(dk + hh * wk + G * hh * hh, dk + h * wk + 0.5 * G * h * h), dk)
    bad = (top >= 0.0).any(axis=1)
    return int(np.argmax(bad)) if bad.any() else most


def rate_at(tau, cols, W, A, v0, h):
    """Compression rate at times ``tau`` (sets x samples) of the trajectories ``cols`` (one per set):
    free fall before touchdown, cubic Hermite on the grid after it."""
    nst = W.shape[0] - 1
    x = tau / h
    i = np.clip(x.astype(int), 0, nst - 1)
    s = x - i
    c = cols[:, None]
    w0, w1 = W[i, c], W[i + 1, c]
    a0, a1 = A[i, c], A[i + 1, c]
    s2 = s * s
    s3 = s2 * s
    herm = ((2 * s3 - 3 * s2 + 1) * w0 + (s3 - 2 * s2 + s) * h * a0 + (-2 * s3 + 3 * s2) * w1
            + (s3 - s2) * h * a1)
    return np.where(tau >= 0, herm, v0[cols][:, None] + G * tau)
