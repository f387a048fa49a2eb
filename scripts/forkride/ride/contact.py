"""Exact piecewise-linear response of a vehicle whose tires can only push (unilateral contact).

Model
-----
Generalised coordinates ``q`` (n of them) are measured from static equilibrium with every tire in
contact. Contact ``w`` (m of them) sits under the wheel centre ``x_w = W_w q`` on a floor of height
``r_w(t)``. Its compression and force are

    d_w = static_load_w / k_w + r_w - x_w
    F_w = k_w d_w + c_w d_w'   if  d_w > 0  and  k_w d_w + c_w d_w' > 0,   else  F_w = 0

(a Kelvin-Voigt tire that can only push). Separation happens when the force falls to zero;
re-contact when the compression is positive with a positive candidate force, e.g. at touchdown at
``d = 0`` with a closing speed, where the force starts at ``c d'``. Equivalently a contact is on when
``g_w = min(k_w d_w, k_w d_w + c_w d_w') > 0``. The equation of motion is

    M q'' + C0 q' + K0 q = W^T (F - static_load)

with ``M, C0, K0`` the matrices without the tires (mounts only). With every contact on this is the
linear model ``M q'' + C q' + K q = b [r'; r]`` with ``K = K0 + W^T diag(k) W``, ``C`` likewise and
``b = W^T [diag(c), diag(k)]``.

Road input: ``r`` sampled at ``fs`` with a first-order hold (linear between samples), so ``r'`` is
constant on each sample interval. Time ``t_k = k / fs``.

Method
------
Each of the ``2^m`` contact configurations is linear. Over an interval the augmented state
``z = [q, q', rho, r', 1]`` (``rho`` the road height, ``r'`` the slope of the interval) obeys
``z' = F_sigma z`` exactly, so ``z(t + tau) = expm(F_sigma tau) z(t)`` (batched ``scipy.linalg.expm``
over runs and configurations, once per step length; free flight, with a singular stiffness, needs
nothing special). Inside a step, a switch is found as a sign change of ``g_w`` between the step's
ends, located by safeguarded Newton iterations on the exact intra-step solution (to ~1e-13 of the
step), and the rest of the step is propagated exactly in the new configuration.

Scheme: time is processed in chunks. For runs in the all-on configuration, the chunk is first
propagated speculatively with the all-on exact discretisation in modal coordinates (one complex
multiply-add per step, vectorised over runs; the all-on configuration must be diagonalisable).
The contact condition is then checked at every sample of the chunk (both one-sided limits of
``r'``); a run that violates it is stepped by the exact event-locating stepper from the sample
before the violation until the chunk's end, and stays with that stepper while any contact is off.
Switches are detected from the signs of ``g`` at the ends of each step: a contact that separates
and re-contacts (or the reverse) entirely within one sample interval is not seen.

Sample convention
-----------------
Acceleration, tire force and contact state at sample ``t_k`` are right limits ``t_k+``: they use
the road slope of the interval ``[t_k, t_k+1]`` (the last sample uses the slope of the last
interval) and the configuration in force just after ``t_k``. The state ``q, q'`` is continuous.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
import scipy.linalg

G = 9.80665  # standard gravity, m/s^2 (static tire loads of :func:`from_halfcar`)

_CHUNK = 200  # samples per speculative chunk
_MAX_SEGMENTS = 12  # switches allowed inside one step (further ones are deferred to the next step)


@dataclass(frozen=True, eq=False)
class ContactModel:
    """Batched unilateral-contact model (leading axis: runs, size 1 broadcasts).

    Attributes
    ----------
    M, C0, K0 : ndarray, shape (B, n, n)
        Mass, damping and stiffness without the tires.
    W : ndarray, shape (B, m, n)
        ``x_w = W q``: vertical displacement of each wheel centre.
    k, c : ndarray, shape (B, m)
        Tire stiffness (N/m) and damping (N s/m).
    static_load : ndarray, shape (B, m)
        Static tire force, N (compression positive).
    """

    M: np.ndarray
    C0: np.ndarray
    K0: np.ndarray
    W: np.ndarray
    k: np.ndarray
    c: np.ndarray
    static_load: np.ndarray

    def __post_init__(self):
        for name in ("M", "C0", "K0", "W", "k", "c", "static_load"):
            object.__setattr__(self, name, np.asarray(getattr(self, name), dtype=float))
        M, W = self.M, self.W
        if M.ndim != 3 or M.shape[1] != M.shape[2]:
            raise ValueError(f"The field 'M' must have shape (B, n, n), got {M.shape}.")
        n = M.shape[1]
        for name in ("C0", "K0"):
            if getattr(self, name).shape[1:] != (n, n):
                raise ValueError(f"The field '{name}' must have shape (B, {n}, {n}), got {getattr(self, name).shape}.")
        if W.ndim != 3 or W.shape[2] != n:
            raise ValueError(f"The field 'W' must have shape (B, m, {n}), got {W.shape}.")
        m = W.shape[1]
        for name in ("k", "c", "static_load"):
            if getattr(self, name).ndim != 2 or getattr(self, name).shape[1] != m:
                raise ValueError(f"The field '{name}' must have shape (B, {m}), got {getattr(self, name).shape}.")
        if np.any(self.k <= 0) or np.any(self.c < 0) or np.any(self.static_load <= 0):
            raise ValueError("Tire stiffness and static load must be > 0 and damping >= 0.")

    @property
    def n(self) -> int:
        return self.M.shape[1]

    @property
    def m(self) -> int:
        return self.W.shape[1]

    @property
    def batch(self) -> int:
        return max(a.shape[0] for a in (self.M, self.C0, self.K0, self.W, self.k, self.c, self.static_load))


@dataclass(frozen=True, eq=False)
class ContactResponse:
    """Result of :func:`simulate` at the samples ``t_k = k / fs`` (right limits, see module notes).

    Attributes
    ----------
    acc : ndarray, shape (B, p, nt)
        ``outputs @ q''``.
    force : ndarray, shape (B, m, nt)
        Total tire force, N (compression positive, 0 when off).
    in_contact : ndarray of bool, shape (B, m, nt)
    off_fraction : ndarray, shape (B,)
        Share of samples where any contact is off.
    n_switches : ndarray of int, shape (B,)
        Contact changes (separations plus touchdowns, all contacts).
    q, qd : ndarray, shape (B, n, nt) or None
        Only with ``keep_states=True``.
    fs : float
    """

    acc: np.ndarray
    force: np.ndarray
    in_contact: np.ndarray
    off_fraction: np.ndarray
    n_switches: np.ndarray
    q: np.ndarray | None
    qd: np.ndarray | None
    fs: float


def from_halfcar(models: Sequence, static_loads=None) -> ContactModel:
    """A :class:`ContactModel` from half-car models (duck-typed: ``.M .C .K .b .T .params``).

    The tires are the rows 2, 3 of ``T`` (``x_wf``, ``x_wr``) with ``params.k_wf, c_wf, k_wr, c_wr``;
    their terms are removed from ``C`` and ``K`` to give ``C0, K0``. ``b`` must equal
    ``W^T [diag(c), diag(k)]``. Static loads: ``static_loads(params) -> (front, rear)`` if given, else the
    lever rule with ``G`` (body weight split over the wheelbase plus each wheel's weight).
    """
    if hasattr(models, "M"):
        models = [models]
    out = {k: [] for k in ("M", "C0", "K0", "W", "k", "c", "static_load")}
    for mdl in models:
        p = mdl.params
        W = np.asarray(mdl.T, dtype=float)[2:4]
        k = np.array([p.k_wf, p.k_wr], dtype=float)
        c = np.array([p.c_wf, p.c_wr], dtype=float)
        b = np.asarray(mdl.b, dtype=float)
        b_expected = W.T @ np.hstack([np.diag(c), np.diag(k)])
        if not np.allclose(b, b_expected, rtol=1e-12, atol=1e-12 * np.abs(b).max()):
            raise ValueError("The model's input matrix 'b' is not W^T [diag(c), diag(k)]: not a tire model.")
        K = np.asarray(mdl.K, dtype=float)
        C = np.asarray(mdl.C, dtype=float)
        K0 = K - W.T @ np.diag(k) @ W
        C0 = C - W.T @ np.diag(c) @ W
        K0[np.abs(K0) < 1e-12 * np.abs(K).max()] = 0.0
        C0[np.abs(C0) < 1e-12 * max(np.abs(C).max(), 1e-300)] = 0.0
        if static_loads is not None:
            P = np.asarray(static_loads(p), dtype=float)
        else:
            L = p.wheelbase_m
            lf = p.cog_behind_front_axle_m
            P = np.array([p.body_mass_kg * G * (L - lf) / L + p.front_wheel_mass_kg * G,
                          p.body_mass_kg * G * lf / L + p.rear_wheel_mass_kg * G])
        for key, val in zip(out, (mdl.M, C0, K0, W, k, c, P)):
            out[key].append(np.asarray(val, dtype=float))
    return ContactModel(**{key: np.stack(v) for key, v in out.items()})


class _System:
    """Per-run matrices of the augmented systems ``z' = F_sigma z`` for all configurations."""

    def __init__(self, model: ContactModel, B: int, h: float):
        n, m = model.n, model.m
        bc = lambda a: np.broadcast_to(a, (B,) + a.shape[1:])  # noqa: E731
        self.M, self.C0, self.K0, self.W = (bc(model.M), bc(model.C0), bc(model.K0), bc(model.W))
        self.k, self.c, self.P = bc(model.k), bc(model.c), bc(model.static_load)
        self.n, self.m, self.B, self.h = n, m, B, h
        self.N = N = 2 * n + 2 * m + 1
        self.d_static = self.P / self.k
        nc = 2 ** m
        self.configs = ((np.arange(nc)[:, None] >> np.arange(m)) & 1).astype(bool)  # (nc, m)
        Minv = np.linalg.inv(self.M)
        WT = np.swapaxes(self.W, 1, 2)  # (B, n, m)
        F = np.zeros((B, nc, N, N))
        for ci, sig in enumerate(self.configs):
            ks, cs = self.k * sig, self.c * sig  # (B, m)
            K = self.K0 + WT @ (ks[:, :, None] * self.W)
            C = self.C0 + WT @ (cs[:, :, None] * self.W)
            F[:, ci, :n, n:2 * n] = np.eye(n)
            F[:, ci, n:2 * n, :n] = -Minv @ K
            F[:, ci, n:2 * n, n:2 * n] = -Minv @ C
            F[:, ci, n:2 * n, 2 * n:2 * n + m] = Minv @ (WT * ks[:, None, :])
            F[:, ci, n:2 * n, 2 * n + m:2 * n + 2 * m] = Minv @ (WT * cs[:, None, :])
            F[:, ci, n:2 * n, N - 1] = -(Minv @ (WT @ (self.P * ~sig)[:, :, None]))[:, :, 0]
        F[:, :, 2 * n:2 * n + m, 2 * n + m:2 * n + 2 * m] = np.eye(m)
        self.F = F
        self.E = scipy.linalg.expm(F * h)  # (B, nc, N, N)
        self.on = nc - 1

    def g(self, z, idx):
        """Contact functions ``min(k d, k d + c d')`` and ``k d + c d'`` for augmented states z (S, N)."""
        n, m = self.n, self.m
        Wq = np.einsum("bmn,bn->bm", self.W[idx], z[:, :n])
        Wqd = np.einsum("bmn,bn->bm", self.W[idx], z[:, n:2 * n])
        d = self.d_static[idx] + z[:, 2 * n:2 * n + m] - Wq
        dd = z[:, 2 * n + m:2 * n + 2 * m] - Wqd
        kd = self.k[idx] * d
        f = kd + self.c[idx] * dd
        return np.minimum(kd, f), f, d, dd

    def g_and_slope(self, z, zdot, idx):
        n, m = self.n, self.m
        gmin, f, d, dd = self.g(z, idx)
        Wqdd = np.einsum("bmn,bn->bm", self.W[idx], zdot[:, n:2 * n])
        k, c = self.k[idx], self.c[idx]
        slope = np.where(c * dd >= 0, k * dd, k * dd - c * Wqdd)
        return gmin, slope


def _cidx(sig, m):
    return (sig.astype(np.int64) << np.arange(m)).sum(axis=1)


def _find_root(sysm, idx, ci, z0, tau0, w, sign0, h):
    """Earliest-located zero of g_w on (tau0, h) for runs idx starting at z0 (S, N) at tau0.

    ``sign0``: sign of g_w on the configuration's side (+1 on, -1 off); g_w(h) is on the other side.
    Safeguarded Newton on the bracket, falling back to regula falsi (a few times) and bisection.
    Returns tau and z(tau).
    """
    Fm = sysm.F[idx, ci]
    a = tau0.copy()
    b = np.full_like(tau0, h)
    zb = np.einsum("sij,sj->si", scipy.linalg.expm(Fm * (b - tau0)[:, None, None]), z0)
    gb = sysm.g(zb, idx)[0][:, w] * sign0  # <= 0: past the switch
    ga = np.maximum(sysm.g(z0, idx)[0][:, w] * sign0, 0.0)  # >= 0 up to rounding
    tau = np.where(ga - gb > 0, a + ga * (b - a) / (ga - gb), 0.5 * (a + b))
    active = np.ones(tau.shape, dtype=bool)
    falsi_count = np.zeros(tau.shape, dtype=np.int64)
    for _ in range(80):
        ii = np.flatnonzero(active)
        if ii.size == 0:
            break
        Phi = scipy.linalg.expm(Fm[ii] * (tau[ii] - tau0[ii])[:, None, None])
        zi = np.einsum("sij,sj->si", Phi, z0[ii])
        zdot = np.einsum("sij,sj->si", Fm[ii], zi)
        gi, si = sysm.g_and_slope(zi, zdot, idx[ii])
        gi, si = gi[:, w] * sign0[ii], si[:, w] * sign0[ii]
        pos = gi > 0
        a[ii] = np.where(pos, tau[ii], a[ii])
        ga[ii] = np.where(pos, gi, ga[ii])
        b[ii] = np.where(pos, b[ii], tau[ii])
        gb[ii] = np.where(pos, gb[ii], gi)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            newton = tau[ii] - gi / si
            falsi = a[ii] + ga[ii] * (b[ii] - a[ii]) / (ga[ii] - gb[ii])
        lo, hi = a[ii], b[ii]
        ok_n = np.isfinite(newton) & (newton > lo) & (newton < hi)
        # regula falsi only while the bracket is wide (it can stall on one side), else bisection
        ok_f = np.isfinite(falsi) & (falsi > lo) & (falsi < hi) & (falsi_count[ii] < 3)
        new = np.where(ok_n, newton, np.where(ok_f, falsi, 0.5 * (lo + hi)))
        falsi_count[ii] += ~ok_n & ok_f
        step = np.abs(new - tau[ii])
        tau[ii] = np.where(gi == 0, tau[ii], new)  # an exact zero is kept
        conv = (ok_n & (step < 1e-13 * h)) | (hi - lo < 1e-13 * h) | (gi == 0)
        active[ii[conv]] = False
    Phi = scipy.linalg.expm(Fm * (tau - tau0)[:, None, None])
    z = np.einsum("sij,sj->si", Phi, z0)
    return tau, z


class _Stepper:
    """Exact event-locating step over one sample interval, vectorised over a subset of runs."""

    def __init__(self, sysm: _System):
        self.s = sysm

    def sample(self, idx, x, r, rd):
        """Contact state (right limit) at a sample for runs idx with state x (S, 2n)."""
        S = idx.size
        z = np.empty((S, self.s.N))
        n, m = self.s.n, self.s.m
        z[:, :2 * n] = x
        z[:, 2 * n:2 * n + m] = r
        z[:, 2 * n + m:2 * n + 2 * m] = rd
        z[:, -1] = 1.0
        gmin, f, _, _ = self.s.g(z, idx)
        sig = gmin > 0
        return z, sig, np.where(sig, f, 0.0)

    def step(self, idx, z, sig):
        """Propagate z (S, N) over one step from configuration sig; returns z at the step's end,
        the configuration in force at the end (left limit), and the number of switches per run."""
        sysm, h, m = self.s, self.s.h, self.s.m
        sig = sig.copy()
        S = idx.size
        tau = np.zeros(S)
        zcur = z.copy()
        zend = np.empty_like(z)
        nsw = np.zeros(S, dtype=np.int64)
        guard = np.zeros((S, m), dtype=bool)
        pending = np.arange(S)
        seg = 0
        while pending.size:
            ii = pending
            ci = _cidx(sig[ii], m)
            if seg == 0:
                Phi = sysm.E[idx[ii], ci]
            else:
                Phi = scipy.linalg.expm(sysm.F[idx[ii], ci] * (h - tau[ii])[:, None, None])
            ze = np.einsum("sij,sj->si", Phi, zcur[ii])
            gend = sysm.g(ze, idx[ii])[0]
            mism = (gend > 0) != sig[ii]
            tiny = (h - tau[ii]) < 1e-9 * h
            mism &= ~(guard[ii] & tiny[:, None])
            if seg >= _MAX_SEGMENTS:
                mism[:] = False
            done = ~mism.any(axis=1)
            zend[ii[done]] = ze[done]
            pending = ii[~done]
            if pending.size == 0:
                break
            mm = mism[~done]
            best_tau = np.full(pending.size, np.inf)
            best_z = np.empty((pending.size, sysm.N))
            best_w = np.zeros(pending.size, dtype=np.int64)
            cip = _cidx(sig[pending], m)
            for w in range(m):
                jj = np.flatnonzero(mm[:, w])
                if jj.size == 0:
                    continue
                rows = pending[jj]
                sign0 = np.where(sig[rows, w], 1.0, -1.0)
                tw, zw = _find_root(sysm, idx[rows], cip[jj], zcur[rows], tau[rows], w, sign0, h)
                better = tw < best_tau[jj]
                sel = jj[better]
                best_tau[sel] = tw[better]
                best_z[sel] = zw[better]
                best_w[sel] = w
            tau[pending] = best_tau
            zcur[pending] = best_z
            guard[pending] = False
            guard[pending, best_w] = True
            sig[pending, best_w] = ~sig[pending, best_w]
            nsw[pending] += 1
            seg += 1
        return zend, sig, nsw


def simulate(model: ContactModel, r, fs: float, *, outputs=None, q0=None, qd0=None,
             keep_states: bool = False) -> ContactResponse:
    """Response of the unilateral-contact model to the sampled road ``r`` (FOH), exact per configuration.

    Parameters
    ----------
    model : ContactModel
    r : array_like, shape (B or 1, m, nt)
        Floor height under each contact at ``t_k = k / fs`` (the caller delays the rear input), m.
    fs : float
        Sample rate, Hz.
    outputs : array_like, shape (B or 1, p, n), optional
        Rows applied to ``q''`` (default: identity, all coordinates).
    q0, qd0 : array_like, shape (B or 1, n), optional
        Initial state (default 0: static equilibrium at rest).
    keep_states : bool
        Also return ``q, q'`` histories (small batches).

    Returns
    -------
    ContactResponse
    """
    if not (np.isfinite(fs) and fs > 0):
        raise ValueError(f"The parameter 'fs' must be a finite number > 0 Hz, got {fs!r}.")
    n, m = model.n, model.m
    r = np.asarray(r, dtype=float)
    if r.ndim != 3 or r.shape[1] != m or r.shape[2] < 2:
        raise ValueError(f"The parameter 'r' must have shape (B or 1, {m}, nt >= 2), got {r.shape}.")
    O = np.eye(n)[None] if outputs is None else np.asarray(outputs, dtype=float)
    if O.ndim == 2:
        O = O[None]
    if O.ndim != 3 or O.shape[2] != n:
        raise ValueError(f"The parameter 'outputs' must have shape (B or 1, p, {n}), got {O.shape}.")
    B = max(model.batch, r.shape[0], O.shape[0])
    for name, a in (("r", r), ("outputs", O)):
        if a.shape[0] not in (1, B):
            raise ValueError(f"The parameter '{name}' has batch size {a.shape[0]}, expected 1 or {B}.")
    nt = r.shape[2]
    p = O.shape[1]
    h = 1.0 / fs
    sysm = _System(model, B, h)
    N = sysm.N
    O = np.broadcast_to(O, (B, p, n))

    # Road padded by linear extrapolation of the last interval; slopes of each interval.
    rp = np.concatenate([r, r[:, :, -1:] + (r[:, :, -1:] - r[:, :, -2:-1]) * np.arange(1, 3)], axis=2)
    rdp = np.diff(rp, axis=2) * fs  # (Br, m, nt + 1): slope of [t_k, t_k+1]
    Br = r.shape[0]

    x = np.zeros((B, 2 * n))
    if q0 is not None:
        x[:, :n] = np.broadcast_to(np.asarray(q0, dtype=float), (B, n))
    if qd0 is not None:
        x[:, n:] = np.broadcast_to(np.asarray(qd0, dtype=float), (B, n))

    acc = np.empty((B, p, nt))
    force = np.empty((B, m, nt))
    contact = np.empty((B, m, nt), dtype=bool)
    qs = np.empty((B, n, nt)) if keep_states else None
    qds = np.empty((B, n, nt)) if keep_states else None
    nsw = np.zeros(B, dtype=np.int64)

    # All-on configuration in modal form.
    on = sysm.on
    F_on = sysm.F[:, on]
    A_on = F_on[:, :2 * n, :2 * n]
    lam, V = np.linalg.eig(A_on)
    if np.any(np.linalg.cond(V) > 1e10):
        raise ValueError("The all-contacts-on configuration is not diagonalisable (defective modes).")
    Vinv = np.linalg.inv(V)
    if np.all(np.abs(lam.imag) > 0):  # conjugate pairs: keep one of each, weight 2
        order = np.argsort(lam.imag, axis=1)[:, n:]
        weight = 2.0
    else:
        order = np.broadcast_to(np.arange(2 * n), (B, 2 * n))
        weight = 1.0
    ns = order.shape[1]
    lam_s = np.take_along_axis(lam, order, axis=1)
    V_s = np.take_along_axis(V, order[:, None, :], axis=2) * weight  # s = Re(V_s z)
    Vinv_s = np.take_along_axis(Vinv, order[:, :, None], axis=1)     # z = Vinv_s s
    phi = np.exp(lam_s * h)
    E_on = sysm.E[:, on]
    drv_r = Vinv_s @ E_on[:, :2 * n, 2 * n:2 * n + m]
    drv_rd = Vinv_s @ E_on[:, :2 * n, 2 * n + m:2 * n + 2 * m]
    drv_1 = (Vinv_s @ E_on[:, :2 * n, N - 1:])[:, :, 0]
    # Observation rows (real form on [Re z, Im z]): W q, W q', O q'' (minus the road terms).
    Wq = sysm.W @ V_s[:, :n]
    Wqd = sysm.W @ V_s[:, n:]
    Oacc = O @ (F_on[:, n:2 * n, :2 * n] @ V_s)
    rows = [Wq, Wqd, Oacc] + ([V_s[:, :n], V_s[:, n:]] if keep_states else [])
    Cobs = np.concatenate(rows, axis=1)
    Cobs_r = np.concatenate([Cobs.real, -Cobs.imag], axis=2)  # (B, nobs, 2 ns)
    Oacc_r = O @ F_on[:, n:2 * n, 2 * n:2 * n + m]
    Oacc_rd = O @ F_on[:, n:2 * n, 2 * n + m:2 * n + 2 * m]
    Oacc_1 = (O @ F_on[:, n:2 * n, N - 1:])[:, :, 0]

    stepper = _Stepper(sysm)
    ridx = np.arange(B)
    rsel = (lambda a, ii: a if Br == 1 else a[ii])  # noqa: E731
    # Runs with the exact stepper at the start: those not all-on at t = 0+.
    _, sig0, _ = stepper.sample(ridx, x, np.broadcast_to(rp[:, :, 0], (B, m)),
                                np.broadcast_to(rdp[:, :, 0], (B, m)))
    general = ~sig0.all(axis=1)
    sig_last = sig0.copy()
    z = (Vinv_s @ x[:, :, None].astype(complex))[:, :, 0]
    z[general] = 0.0
    L = _CHUNK
    Zbuf = np.empty((L + 1, B, ns), dtype=complex)
    for k0 in range(0, nt, L):
        Lc = min(L, nt - k0)
        Zbuf[0] = z
        rc = rp[:, :, k0:k0 + Lc + 1]
        rdc = rdp[:, :, k0:k0 + Lc + 1]
        drive = (drv_r @ rc[:, :, :Lc] + drv_rd @ rdc[:, :, :Lc] + drv_1[:, :, None]).transpose(2, 0, 1)
        drive = np.ascontiguousarray(drive)
        for j in range(Lc):
            np.multiply(phi, Zbuf[j], out=Zbuf[j + 1])
            np.add(Zbuf[j + 1], drive[j], out=Zbuf[j + 1])
        Zt = Zbuf[:Lc + 1].transpose(1, 2, 0)
        Zr = np.concatenate([Zt.real, Zt.imag], axis=1)  # (B, 2 ns, Lc + 1)
        Y = Cobs_r @ Zr
        d = sysm.d_static[:, :, None] + rc - Y[:, :m]
        dd_right = rdc - Y[:, m:2 * m]
        dd_left = rdp[:, :, k0 - 1:k0 + Lc] if k0 > 0 else np.concatenate(
            [rdp[:, :, :1], rdp[:, :, :Lc]], axis=2)
        dd_left = dd_left - Y[:, m:2 * m]
        kd = sysm.k[:, :, None] * d
        f_right = kd + sysm.c[:, :, None] * dd_right
        f_left = kd + sysm.c[:, :, None] * dd_left
        bad = (np.minimum(kd, np.minimum(f_right, f_left)) <= 0).any(axis=1)  # (B, Lc + 1)
        bad[:, 0] = False
        bad[general] = True
        first = np.where(bad.any(axis=1), bad.argmax(axis=1), Lc + 1)
        start = np.where(general, 0, first - 1)  # exact stepper from this sample (Lc: none)
        sl = slice(k0, k0 + Lc)
        acc[:, :, sl] = (Y[:, 2 * m:2 * m + p, :Lc] + Oacc_r @ rc[:, :, :Lc] + Oacc_rd @ rdc[:, :, :Lc]
                         + Oacc_1[:, :, None])
        force[:, :, sl] = f_right[:, :, :Lc]
        contact[:, :, sl] = True
        if keep_states:
            qs[:, :, sl] = Y[:, 2 * m + p:2 * m + p + n, :Lc]
            qds[:, :, sl] = Y[:, 2 * m + p + n:, :Lc]
        # Exact stepper for the runs that need it in this chunk.
        need = np.flatnonzero(start < Lc)
        if need.size:
            xs = x.copy()
            for j in range(int(start[need].min()), Lc):
                new = need[(start[need] == j) & ~general[need]]
                if new.size:  # leaving the speculative all-on solution at its last valid sample
                    xs[new] = (V_s[new] @ Zbuf[j, new][:, :, None])[:, :, 0].real
                    sig_last[new] = True
                ii = need[start[need] <= j]
                kk = k0 + j
                zz, sig, f = stepper.sample(ii, xs[ii], rsel(rp[:, :, kk], ii), rsel(rdp[:, :, kk], ii))
                nsw[ii] += (sig != sig_last[ii]).sum(axis=1)
                zdot = np.einsum("sij,sj->si", sysm.F[ii, _cidx(sig, m)], zz)
                acc[ii, :, kk] = np.einsum("spn,sn->sp", O[ii], zdot[:, n:2 * n])
                force[ii, :, kk] = f
                contact[ii, :, kk] = sig
                if keep_states:
                    qs[ii, :, kk] = xs[ii, :n]
                    qds[ii, :, kk] = xs[ii, n:]
                zend, sig_end, ns_i = stepper.step(ii, zz, sig)
                nsw[ii] += ns_i
                sig_last[ii] = sig_end
                xs[ii] = zend[:, :2 * n]
        # Chunk end: state for the next chunk.
        zn = Zbuf[Lc].copy()
        if need.size:
            x[need] = xs[need]
            kk = min(k0 + Lc, nt)
            _, sig_end, _ = stepper.sample(need, xs[need], rsel(rp[:, :, kk], need), rsel(rdp[:, :, kk], need))
            alls = sig_end.all(axis=1)
            general[need] = ~alls
            back = need[alls]
            nsw[need] += (sig_end != sig_last[need]).sum(axis=1)
            sig_last[need] = sig_end
            zn[back] = (Vinv_s[back] @ xs[back][:, :, None].astype(complex))[:, :, 0]
            zn[need[~alls]] = 0.0
        z = zn
    off = ~contact.all(axis=1)
    return ContactResponse(acc=acc, force=force, in_contact=contact, off_fraction=off.mean(axis=1),
                           n_switches=nsw, q=qs, qd=qds, fs=float(fs))
