"""Exact solvers for the linear time-invariant half-car (paper Eq. 12-15).

The model is ``M q'' + C q' + K q = b [r'; r]`` (:class:`forkride.ride.halfcar.Model`), driven by the
road displacement ``r`` under the front and rear wheel. Three solvers, none a general-purpose ODE
integrator:

- :func:`harmonic_solve`: complex amplitudes of the response harmonic by harmonic (batched
  ``np.linalg.solve``; leading batch axes on the matrices for parametric maps).
- :func:`steady_state`: the periodic steady state for a :class:`forkride.ride.road.HarmonicRoad`.
- :func:`from_rest_harmonic`: the response from rest to a harmonic road switched on at t = 0 (rear at
  its delay): periodic part plus the exact homogeneous transient (modal, ``exp(lambda t)``).
- :func:`from_rest_sampled`: the response from rest to any sampled road input by exact discretisation
  (matrix exponential, zero- or first-order hold) evaluated in modal coordinates with ``lfilter``.
"""

from __future__ import annotations

import numpy as np

from forkride.ride.halfcar import Model
from forkride.ride.modal import state_matrices


def harmonic_solve(M, C, K, b, omegas, R) -> np.ndarray:
    """Complex response amplitudes ``Q_n`` to road phasors ``R_n`` at angular frequencies ``omegas``.

    Parameters
    ----------
    M, C, K : array_like, shape (..., n, n)
        Mass, damping, stiffness (paper Eq. 15); leading axes are batch axes.
    b : array_like, shape (..., n, 4)
        Input matrix for ``[r_f', r_r', r_f, r_r]`` (Eq. 15 ordering).
    omegas : array_like, shape (N,)
        rad/s.
    R : array_like, shape (..., N, 2)
        Complex road amplitudes at the front and rear wheel.

    Returns
    -------
    Q : ndarray, shape (..., N, n)
        ``(K - w^2 M + j w C) Q = b [j w R; R]``, so ``q(t) = Re sum Q_n exp(j w_n t)``.
    """
    M, C, K, b = (np.asarray(a, dtype=float) for a in (M, C, K, b))
    w = np.asarray(omegas, dtype=float)
    R = np.asarray(R, dtype=complex)
    Z = (K[..., None, :, :] - (w**2)[:, None, None] * M[..., None, :, :]
         + (1j * w)[:, None, None] * C[..., None, :, :])
    U = np.concatenate([1j * w[:, None] * R, R], axis=-1)  # (..., N, 4)
    rhs = np.einsum("...ij,...nj->...ni", b, U)
    return np.linalg.solve(Z, rhs[..., None])[..., 0]


def exp_basis(omegas, tau, out=None) -> np.ndarray:
    """``exp(j w_n tau)``, shape (N, nt), into ``out`` (complex, that shape) if given.

    For harmonics of one fundamental (``w_n = n w_1``, every road of :mod:`forkride.ride.road`) the rows
    follow by complex multiplication, exactly re-anchored every 16 rows so rounding stays ~1e-15;
    that is several times faster than one complex exponential per entry.
    """
    w = np.asarray(omegas, dtype=float)
    tau = np.asarray(tau, dtype=float)
    N = w.size
    E = np.empty((N, tau.size), dtype=complex) if out is None else out
    if N < 2 or not np.allclose(w, w[0] * np.arange(1, N + 1), rtol=1e-12, atol=0.0):
        return np.exp(1j * np.outer(w, tau), out=E)
    e1 = np.exp(1j * w[0] * tau)
    for i in range(N):  # loop over harmonics (<= a few hundred), vectorised over time
        if i % 16 == 0:
            E[i] = np.exp(1j * w[i] * tau)
        else:
            np.multiply(E[i - 1], e1, out=E[i])
    return E


# Time samples per block of the basis: N x 2048 complex is 6.6 MB for 200 harmonics, reused block after
# block, where the whole basis of a 20 s record at 2 kHz would be 128 MB touched once (page faults cost
# more there than the arithmetic).
SERIES_BLOCK = 2048


def harmonic_series(coeffs, omegas, tau, block: int = SERIES_BLOCK) -> np.ndarray:
    """``Re(coeffs @ exp(j w tau))``: real series of several coefficient rows, shape (m, nt).

    Parameters
    ----------
    coeffs : array_like, shape (m, N)
        Complex amplitudes per row and harmonic.
    omegas : array_like, shape (N,)
        rad/s.
    tau : array_like, shape (nt,)
        Times, s.

    The basis :func:`exp_basis` is formed block by block of ``block`` times into one reused buffer; the
    result equals ``(coeffs @ exp_basis(omegas, tau)).real``.
    """
    coeffs = np.asarray(coeffs, dtype=complex)
    w = np.asarray(omegas, dtype=float)
    tau = np.asarray(tau, dtype=float)
    out = np.empty((coeffs.shape[0], tau.size))
    buf = np.empty((w.size, min(block, tau.size)), dtype=complex)
    for s in range(0, tau.size, block):
        nb = min(block, tau.size - s)
        out[:, s:s + nb] = (coeffs @ exp_basis(w, tau[s:s + nb], out=buf[:, :nb])).real
    return out


def _derivative_rows(Q, omegas) -> np.ndarray:
    """``[Q; j w Q; (j w)^2 Q]`` as rows over harmonics, shape (3 n, N), for :func:`harmonic_series`:
    a series and its two time derivatives."""
    jw = 1j * np.asarray(omegas, dtype=float)[:, None]
    return np.concatenate([Q.T, (jw * Q).T, (jw**2 * Q).T])


def _static(model: Model, mean_m) -> np.ndarray:
    """Static displacement under a constant road level (the n = 0 term)."""
    return np.linalg.solve(model.K, model.b[:, 2:] @ np.asarray(mean_m, dtype=float))


def _physical(model: Model, q, qd, qdd):
    T = model.T
    return T @ q, T @ qd, T @ qdd


def steady_state(model: Model, road, t) -> dict:
    """Periodic steady-state response to a harmonic road input, exact per harmonic.

    Parameters
    ----------
    model : Model
    road : HarmonicRoad
    t : array_like
        Times, s.

    Returns
    -------
    dict
        ``x, xd, xdd`` (4, nt) physical ``[theta, x_b, x_wf, x_wr]`` and derivatives; ``r, rd`` (2, nt)
        road input; ``Q`` (N, n) complex amplitudes; ``omegas`` (N,).
    """
    t = np.asarray(t, dtype=float)
    P = road.phasors()
    w = road.omegas
    Q = harmonic_solve(model.M, model.C, model.K, model.b, w, P)
    n = Q.shape[1]
    rows = harmonic_series(np.concatenate([_derivative_rows(Q, w), P.T, (1j * w[:, None] * P).T]), w, t)
    q, qd, qdd = rows[:n], rows[n:2 * n], rows[2 * n:3 * n]
    q = q + _static(model, road.mean_m)[:, None]
    r = rows[3 * n:3 * n + 2] + road.mean_m[:, None]
    rd = rows[3 * n + 2:]
    x, xd, xdd = _physical(model, q, qd, qdd)
    return {"x": x, "xd": xd, "xdd": xdd, "r": r, "rd": rd, "Q": Q, "omegas": w}


def _modal(A):
    lam, V = np.linalg.eig(A)
    return lam, V, np.linalg.inv(V)


def from_rest_harmonic(model: Model, road, t, rear_on_at_delay: bool = True) -> dict:
    """Response from rest to the harmonic road, the front switched on at t = 0 and the rear at its delay.

    Each wheel's input is zero before its start time ``t_c`` and ``mean + Re sum R_n exp(j w_n (t - d_c))``
    after, with ``d_c`` = 0 front, ``road.delay_s`` rear. By default the rear starts at ``t_c = d_c``
    (the rear wheel reaches the first bar one wheelbase later: a transport delay with zero initial
    output); ``rear_on_at_delay=False`` starts both at t = 0 (a truck set going on an endless track).
    The system is at rest at static equilibrium before t = 0. The switch-on step is treated like every
    edge of the pulse train: the tire damper passes the impulse ``c_w dr``, so ``q`` and
    ``q' - M^-1 B_c r`` are continuous (``B_c``: the damper columns of b) and the wheel starts with
    ``q'(t_c+) = M^-1 B_c r(t_c+)``; :func:`from_rest_sampled` uses the same convention.

    Notes
    -----
    For each wheel, ``s(t) = s_p(t - t_c) + exp(A (t - t_c)) (s(t_c+) - s_p(0))`` with ``s_p`` the particular
    (periodic plus static) solution and ``exp(A tau) = V exp(Lambda tau) V^-1`` (modal form of Eq. 14):
    exact up to rounding. Superposition over the two wheels.

    Returns
    -------
    dict
        As :func:`steady_state`.
    """
    t = np.asarray(t, dtype=float)
    n = model.n
    A, _ = state_matrices(model)
    lam, V, Vinv = _modal(A)
    G = np.linalg.solve(model.M, model.b[:, :2])
    w = road.omegas
    q = np.zeros((n, t.size))
    qd = np.zeros_like(q)
    qdd = np.zeros_like(q)
    r = np.zeros((2, t.size))
    rd = np.zeros_like(r)
    delays = (0.0, road.delay_s)
    starts = (0.0, road.delay_s if rear_on_at_delay else 0.0)
    for c, t0 in enumerate(starts):
        on = t >= t0
        tau = t[on] - t0
        coeffs = road.coeffs[c] * np.exp(-1j * w * (delays[c] - t0))  # phase at the start time
        P = np.zeros((w.size, 2), dtype=complex)
        P[:, c] = coeffs
        mean = np.zeros(2)
        mean[c] = road.mean_m[c]
        Q = harmonic_solve(model.M, model.C, model.K, model.b, w, P)
        rows = harmonic_series(np.concatenate([_derivative_rows(Q, w), [coeffs, 1j * w * coeffs]]), w, tau)
        qp, qdp, qddp = rows[:n], rows[n:2 * n], rows[2 * n:3 * n]
        q0 = _static(model, mean)
        qp = qp + q0[:, None]
        s_p0 = np.concatenate([Q.sum(axis=0).real + q0, (1j * w[:, None] * Q).sum(axis=0).real])
        r_start = coeffs.sum().real + road.mean_m[c]
        s_start = np.concatenate([np.zeros(n), G[:, c] * r_start])
        coef = Vinv @ (s_start - s_p0)
        Ex = np.exp(np.outer(lam, tau)) * coef[:, None]
        s_tr = V @ Ex
        sd_tr = V @ (lam[:, None] * Ex)
        q[:, on] += qp + s_tr[:n].real
        qd[:, on] += qdp + s_tr[n:].real
        qdd[:, on] += qddp + sd_tr[n:].real
        r[c, on] = rows[3 * n] + road.mean_m[c]
        rd[c, on] = rows[3 * n + 1]
    x, xd, xdd = _physical(model, q, qd, qdd)
    return {"x": x, "xd": xd, "xdd": xdd, "r": r, "rd": rd}


def discretise(A, B, h: float, hold: str = "foh"):
    """Exact discretisation of ``s' = A s + B u`` over a step ``h`` (matrix exponential).

    Parameters
    ----------
    hold : {"zoh", "foh"}
        Input held constant (ZOH) or linear (FOH) between samples; the result is exact for such inputs.

    Returns
    -------
    Ad, B0, B1 : ndarray
        ``s[k+1] = Ad s[k] + B0 u[k] + B1 u[k+1]`` (``B1 = 0`` for ZOH).
    """
    import scipy.linalg

    ns, m = B.shape
    if hold == "zoh":
        F = np.zeros((ns + m, ns + m))
        F[:ns, :ns] = A * h
        F[:ns, ns:] = B * h
        E = scipy.linalg.expm(F)
        return E[:ns, :ns], E[:ns, ns:], np.zeros((ns, m))
    if hold == "foh":
        F = np.zeros((ns + 2 * m, ns + 2 * m))
        F[:ns, :ns] = A * h
        F[:ns, ns:ns + m] = B * h
        F[ns:ns + m, ns + m:] = np.eye(m)
        E = scipy.linalg.expm(F)
        B1 = E[:ns, ns + m:]
        return E[:ns, :ns], E[:ns, ns:ns + m] - B1, B1
    raise ValueError(f"The parameter 'hold' must be 'zoh' or 'foh', got {hold!r}.")


def from_rest_sampled(model: Model, r, fs: float, hold: str = "foh", rd=None) -> dict:
    """Response from rest to a sampled road input by exact discretisation in modal coordinates.

    Parameters
    ----------
    model : Model
    r : array_like, shape (2, nt)
        Road displacement under the front and rear wheel at ``t = k / fs``, m.
    fs : float
        Sample rate, Hz.
    hold : {"foh", "zoh"}
        Input reconstruction between samples; the response is exact for that input.
    rd : array_like, shape (2, nt), optional
        Road rate, only for the direct feedthrough of the tire damper into wheel (or, rigid-mount,
        body) accelerations and tire forces; by default the slope of the held input.

    Notes
    -----
    The road rate enters Eq. 13 through ``b``; to keep only displacements as inputs the state is
    ``xi = [q, q' - M^-1 B_c r]`` (``B_c``: the damper columns of b), giving
    ``xi' = A xi + [M^-1 B_c; M^-1 (B_k - C M^-1 B_c)] r``. The recursion ``xi[k+1] = Ad xi[k] + ...``
    is diagonal in the eigenvectors of ``A`` (``Ad = V exp(Lambda h) V^-1``), so each mode is a first-order
    complex filter run by ``scipy.signal.lfilter`` (no Python loop over samples).

    Returns
    -------
    dict
        ``x, xd, xdd`` (4, nt), ``r, rd`` (2, nt).
    """
    if not (np.isfinite(fs) and fs > 0):
        raise ValueError(f"The parameter 'fs' must be a finite number > 0 Hz, got {fs!r}.")
    r = np.atleast_2d(np.asarray(r, dtype=float))
    if r.shape[0] != 2 or r.shape[1] < 2:
        raise ValueError(f"The parameter 'r' must have shape (2, nt >= 2), got {r.shape}.")
    h = 1.0 / fs
    n = model.n  # at rest on a level road before t = 0 (xi = 0); the first sample is r(0+)
    A, _ = state_matrices(model)
    Minv = np.linalg.inv(model.M)
    Bc, Bk = model.b[:, :2], model.b[:, 2:]
    G = Minv @ Bc
    Bxi = np.vstack([G, Minv @ (Bk - model.C @ G)])
    Ad, B0, B1 = discretise(A, Bxi, h, hold)
    lam, V, Vinv = _modal(A)
    # A real system's modes come in conjugate pairs: run one of each pair and take 2 Re(.)
    keep = lam.imag > 0
    real_modes = lam.imag == 0
    weight = np.where(real_modes, 1.0, 2.0)[keep | real_modes]
    sel = np.flatnonzero(keep | real_modes)
    phi = np.exp(lam[sel] * h)
    # Real-valued matrix products (a complex-by-real product bypasses BLAS); xi[0] = 0.
    VB0, VB1 = Vinv[sel] @ B0, Vinv[sel] @ B1
    r0, r1 = r[:, :-1], r[:, 1:]
    drive = (VB0.real @ r0 + VB1.real @ r1) + 1j * (VB0.imag @ r0 + VB1.imag @ r1)  # (modes, nt-1)
    import scipy.signal

    z = np.empty((sel.size, r.shape[1]), dtype=complex)
    z[:, 0] = 0.0
    for i in range(sel.size):  # one first-order filter per mode (4 here), not per sample
        z[i, 1:] = scipy.signal.lfilter([1.0], [1.0, -phi[i]], drive[i])
    xi = ((V[:, sel] * weight) @ z).real
    if rd is None:
        if hold == "foh":
            rd = np.gradient(r, h, axis=1)
        else:
            rd = np.zeros_like(r)
    rd = np.asarray(rd, dtype=float)
    q = xi[:n]
    qd = xi[n:] + G @ r
    qdd = A[n:] @ xi + Bxi[n:] @ r + G @ rd
    x, xd, xdd = _physical(model, q, qd, qdd)
    return {"x": x, "xd": xd, "xdd": xdd, "r": r, "rd": rd}
