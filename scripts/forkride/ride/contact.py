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
``z' = F_sigma z`` exactly, so ``z(t + tau) = expm(F_sigma tau) z(t)``: batched ``scipy.linalg.expm``
over runs and configurations for the full step; free flight, with a singular stiffness, needs
nothing special. For ``0 <= tau <= h`` the same exponential is evaluated as its Taylor series
``sum_j tau^j F^j / j!`` with precomputed terms (24 to 64 of them, accepted only if they reproduce
``expm(F h)`` to 1e-13; otherwise ``expm`` is called per evaluation). Inside a step, a switch is
found as a sign change of ``g_w`` between the step's ends, located by safeguarded Newton iterations
on that exact intra-step solution (``g_w`` is then a polynomial in tau; to ~1e-13 of the step), and
the rest of the step is propagated exactly in the new configuration.

Scheme: time is processed in chunks. For runs in the all-on configuration, the chunk is first
propagated speculatively with the all-on exact discretisation in modal coordinates (one complex
multiply-add per step, vectorised over runs; the all-on configuration must be diagonalisable).
The contact condition is then checked at every sample of the chunk (both one-sided limits of
``r'``); a run that violates it is stepped by the exact event-locating stepper from the sample
before the violation until the chunk's end, and stays with that stepper while any contact is off.
Switches are detected from the signs of ``g`` at the ends of each step: a contact that separates
and re-contacts (or the reverse) entirely within one sample interval is not seen.

Energy: the force falls to zero at separation while ``d > 0`` (the damper cancels the spring), so
the spring energy ``k d^2 / 2`` still in the tire at that instant leaves the model with it (the tire
is massless); touchdown at ``d = 0`` exchanges nothing. Over a bounce, the drop energy equals the
damper's ``integral of c d'^2`` plus these separation terms plus the final energy.

Cost: the Python loop runs per sample only while some run of the batch needs the exact stepper
(some contact off, or a switch in the current chunk); its cost per step is mostly fixed overhead,
so a batch whose runs lift off at different times pays it for most of the record.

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

from forkride.contracts import STANDARD_GRAVITY

G = STANDARD_GRAVITY  # m/s^2, for the static tire loads of :func:`from_halfcar`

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

    def __init__(self, model: ContactModel, B: int, h: float, O):
        n, m = model.n, model.m
        bc = lambda a: np.broadcast_to(a, (B,) + a.shape[1:])  # noqa: E731
        self.M, self.C0, self.K0, self.W = (bc(model.M), bc(model.C0), bc(model.K0), bc(model.W))
        self.k, self.c, self.P = bc(model.k), bc(model.c), bc(model.static_load)
        self.n, self.m, self.B, self.h = n, m, B, h
        self.N = N = 2 * n + 2 * m + 1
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
        # Observations of z: k d (m rows) and the candidate force k d + c d' (m rows).
        H = np.zeros((B, 2 * m, N))
        kW = self.k[:, :, None] * self.W
        cW = self.c[:, :, None] * self.W
        H[:, :m, :n] = -kW
        H[:, :m, 2 * n:2 * n + m] = self.k[:, :, None] * np.eye(m)
        H[:, :m, N - 1] = self.P
        H[:, m:] = H[:, :m]
        H[:, m:, n:2 * n] = -cW
        H[:, m:, 2 * n + m:2 * n + 2 * m] = self.c[:, :, None] * np.eye(m)
        self.H = H
        self.HF = np.einsum("bij,bcjk->bcik", H, F)  # time derivative of the observations
        self.OF = np.einsum("bpn,bcnk->bcpk", O, F[:, :, n:2 * n])  # outputs @ q''
        # Taylor polynomials of the intra-step solution for root finding: valid if they reproduce E.
        self.J = None
        for J in (24, 40, 64):
            T = np.broadcast_to(np.eye(N), F.shape).copy()
            for j in range(J, 0, -1):
                T = np.eye(N) + (F * (h / j)) @ T
            if np.all(np.abs(T - self.E).max(axis=(2, 3)) <= 1e-13 * np.abs(self.E).max(axis=(2, 3))):
                self.J = J
                break
        if self.J is not None:  # H F^j / j!: observations of the Taylor terms, (B, nc, J+1, 2m, N)
            HFj = np.empty((B, nc, self.J + 1, 2 * m, N))
            HFj[:, :, 0] = H[:, None]
            for j in range(1, self.J + 1):
                HFj[:, :, j] = (HFj[:, :, j - 1] @ F) / j
            self.HFj = HFj
            Fj = np.empty((B, nc, self.J + 1, N, N))  # F^j / j!
            Fj[:, :, 0] = np.eye(N)
            for j in range(1, self.J + 1):
                Fj[:, :, j] = (Fj[:, :, j - 1] @ F) / j
            self.Fj = Fj

    def propagate(self, idx, ci, z, s):
        """Exact ``expm(F_ci s) z`` for s in [0, h] (Taylor terms when validated, else expm)."""
        if self.J is None:
            return np.einsum("sij,sj->si", scipy.linalg.expm(self.F[idx, ci] * s[:, None, None]), z)
        return np.einsum("sjik,sk,sj->si", self.Fj[idx, ci], z, s[:, None] ** np.arange(self.J + 1))

    def obs(self, z, idx):
        """``(g, f)``: contact function ``min(k d, k d + c d')`` and candidate force, each (S, m)."""
        y = np.einsum("sij,sj->si", self.H[idx], z)
        m = self.m
        return np.minimum(y[:, :m], y[:, m:]), y[:, m:]


def _cidx(sig, m):
    return sig @ (1 << np.arange(m))


def _find_root(sysm, idx, ci, z0, tau0, w, sign0, h):
    """Zero of g_w on (tau0, h) for runs idx starting at z0 (S, N) at tau0, in configuration ci.

    ``sign0``: sign of g_w on the configuration's side (+1 on, -1 off); g_w(h) is on the other side.
    The exact intra-step solution is the Taylor series ``z(tau0 + s) = sum_j s^j F^j z0 / j!``
    (checked against ``expm(F h)`` when the model is set up, else ``expm`` per iterate); its
    observations are polynomials in s. Safeguarded Newton on the bracket, falling back to regula falsi
    (a few times) and bisection, to 1e-13 of the step. Returns tau and z(tau).
    """
    m = sysm.m
    S = idx.size
    if sysm.J is None:
        return _find_root_expm(sysm, idx, ci, z0, tau0, w, sign0, h)
    J = sysm.J
    Hw = sysm.HFj[idx, ci][:, :, [w, m + w]]  # (S, J+1, 2, N): k d, candidate force
    cf = np.einsum("sjin,sn->sij", Hw, z0) * sign0[:, None, None]  # (S, 2, J+1) polynomials in s
    dcf = cf[:, :, 1:] * np.arange(1, J + 1)

    powers = np.arange(J + 1)
    dcf = np.concatenate([dcf, np.zeros((S, 2, 1))], axis=2)
    both = np.concatenate([cf, dcf], axis=1)  # (S, 4, J+1): kd, f and their slopes
    r_ = np.arange(S)

    def gfun(s):
        v = np.einsum("sij,sj->si", both, s[:, None] ** powers)
        # sign0 = +1: g = min(kd, f); sign0 = -1: -g = max(-kd, -f)
        pick = np.where(sign0 > 0, v[:, 0] > v[:, 1], v[:, 0] < v[:, 1]).astype(np.int64)
        return v[r_, pick], v[r_, 2 + pick]

    a = np.zeros(S)
    b = h - tau0
    ga = np.maximum(gfun(a)[0], 0.0)
    gb = np.minimum(gfun(b)[0], 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(ga - gb > 0, a + ga * (b - a) / (ga - gb), 0.5 * (a + b))
    falsi_count = np.zeros(S, dtype=np.int64)
    active = np.ones(S, dtype=bool)
    for _ in range(100):
        gi, si = gfun(s)
        pos = gi > 0
        a = np.where(active & pos, s, a)
        ga = np.where(active & pos, gi, ga)
        b = np.where(active & ~pos, s, b)
        gb = np.where(active & ~pos, gi, gb)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            newton = s - gi / si
            falsi = a + ga * (b - a) / (ga - gb)
        ok_n = np.isfinite(newton) & (newton > a) & (newton < b)
        ok_f = np.isfinite(falsi) & (falsi > a) & (falsi < b) & (falsi_count < 3)
        new = np.where(ok_n, newton, np.where(ok_f, falsi, 0.5 * (a + b)))
        falsi_count += ~ok_n & ok_f
        conv = (ok_n & (np.abs(new - s) < 1e-13 * h)) | (b - a < 1e-13 * h) | (gi == 0)
        s = np.where(active & (gi != 0), new, s)
        active &= ~conv
        if not active.any():
            break
    return tau0 + s, sysm.propagate(idx, ci, z0, s)


def _find_root_expm(sysm, idx, ci, z0, tau0, w, sign0, h):
    """As :func:`_find_root`, evaluating the intra-step solution with ``expm`` (bisection)."""
    Fm = sysm.F[idx, ci]
    a = tau0.copy()
    b = np.full_like(tau0, h)
    for _ in range(45):  # bisection to ~3e-14 of the step
        mid = 0.5 * (a + b)
        zi = np.einsum("sij,sj->si", scipy.linalg.expm(Fm * (mid - tau0)[:, None, None]), z0)
        pos = sysm.obs(zi, idx)[0][:, w] * sign0 > 0
        a = np.where(pos, mid, a)
        b = np.where(pos, b, mid)
    tau = 0.5 * (a + b)
    return tau, np.einsum("sij,sj->si", scipy.linalg.expm(Fm * (tau - tau0)[:, None, None]), z0)


def _augment(x, r, rd):
    S = x.shape[0]
    return np.concatenate([x, np.broadcast_to(r, (S, r.shape[-1])), np.broadcast_to(rd, (S, rd.shape[-1])),
                           np.ones((S, 1))], axis=1)


def _step(sysm, idx, z, sig, Ecur, Hg):
    """Propagate z (S, N) over one step from configuration sig (S, m) with exact event location.

    ``Ecur = sysm.E[idx, configuration of sig]``, ``Hg = sysm.H[idx]`` (gathered by the caller).
    Returns z at the step's end, the configuration in force at its end (left limit) and the number of
    switches inside the step per run.
    """
    h, m = sysm.h, sysm.m
    zend = (Ecur @ z[:, :, None])[:, :, 0]
    y = np.einsum("sij,sj->si", Hg, zend)
    mism = (np.minimum(y[:, :m], y[:, m:]) > 0) != sig
    nsw = np.zeros(idx.size, dtype=np.int64)
    rows = np.flatnonzero(mism.any(axis=1))
    if rows.size == 0:
        return zend, sig, nsw
    sig = sig.copy()
    S = rows.size
    tau = np.zeros(S)
    zcur = z[rows].copy()
    sg = sig[rows].copy()
    mm = mism[rows]
    guard = np.zeros((S, m), dtype=bool)
    pend = np.arange(S)
    out = np.empty((S, sysm.N))
    for seg in range(_MAX_SEGMENTS + 1):
        if seg > 0:
            ii = pend
            cis = _cidx(sg[ii], m)
            ze = sysm.propagate(idx[rows[ii]], cis, zcur[ii], h - tau[ii])
            gend = sysm.obs(ze, idx[rows[ii]])[0]
            mcur = (gend > 0) != sg[ii]
            mcur &= ~(guard[ii] & ((h - tau[ii]) < 1e-9 * h)[:, None])
            if seg == _MAX_SEGMENTS:
                mcur[:] = False
            done = ~mcur.any(axis=1)
            out[ii[done]] = ze[done]
            pend = ii[~done]
            mm = mcur[~done]
            if pend.size == 0:
                break
        best_tau = np.full(pend.size, np.inf)
        best_z = np.empty((pend.size, sysm.N))
        best_w = np.zeros(pend.size, dtype=np.int64)
        cip = _cidx(sg[pend], m)
        for w in range(m):
            jj = np.flatnonzero(mm[:, w])
            if jj.size == 0:
                continue
            pr = pend[jj]
            sign0 = np.where(sg[pr, w], 1.0, -1.0)
            tw, zw = _find_root(sysm, idx[rows[pr]], cip[jj], zcur[pr], tau[pr], w, sign0, h)
            better = tw < best_tau[jj]
            sel = jj[better]
            best_tau[sel] = tw[better]
            best_z[sel] = zw[better]
            best_w[sel] = w
        tau[pend] = best_tau
        zcur[pend] = best_z
        guard[pend] = False
        guard[pend, best_w] = True
        sg[pend, best_w] = ~sg[pend, best_w]
        nsw[rows[pend]] += 1
    zend[rows] = out
    sig[rows] = sg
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
    O = np.broadcast_to(O, (B, p, n))
    sysm = _System(model, B, h, O)
    N = sysm.N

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
    # Road terms as one real GEMM per chunk: inputs u = [r, r', 1] (2m + 1 per sample).
    D = np.concatenate([drv_r, drv_rd, drv_1[:, :, None]], axis=2)  # (B, ns, 2m+1) complex
    D_gemm = np.ascontiguousarray(np.stack([D.real, D.imag], axis=-1).transpose(2, 0, 1, 3)).reshape(2 * m + 1, -1)
    Oin = np.concatenate([Oacc_r, Oacc_rd, Oacc_1[:, :, None]], axis=2)  # (B, p, 2m+1)
    O_gemm = np.ascontiguousarray(Oin.transpose(2, 0, 1)).reshape(2 * m + 1, -1)

    rsel = (lambda a, ii: a if Br == 1 else a[ii])  # noqa: E731
    ridx = np.arange(B)
    # Runs with the exact stepper at the start: those not all-on at t = 0+.
    sig0 = sysm.obs(_augment(x, rsel(rp[:, :, 0], ridx), rsel(rdp[:, :, 0], ridx)), ridx)[0] > 0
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
        if Br == 1:
            U = np.concatenate([rc[0, :, :Lc], rdc[0, :, :Lc], np.ones((1, Lc))], axis=0).T  # (Lc, 2m+1)
            drive = (U @ D_gemm).reshape(Lc, B, ns, 2).view(np.complex128)[..., 0]
            acc_road = (U @ O_gemm).reshape(Lc, B, p).transpose(1, 2, 0)
        else:
            U = np.concatenate([rc[:, :, :Lc], rdc[:, :, :Lc], np.ones((B, 1, Lc))], axis=1)  # (B, 2m+1, Lc)
            drive = np.ascontiguousarray(np.einsum("bik,bkj->jbi", D, U))
            acc_road = Oin @ U
        for j in range(Lc):  # speculative all-on propagation, modal: one multiply-add per step
            np.multiply(phi, Zbuf[j], out=Zbuf[j + 1])
            np.add(Zbuf[j + 1], drive[j], out=Zbuf[j + 1])
        Zt = Zbuf[:Lc + 1].transpose(1, 2, 0)
        Zr = np.concatenate([Zt.real, Zt.imag], axis=1)  # (B, 2 ns, Lc + 1)
        Y = Cobs_r @ Zr
        d = sysm.P[:, :, None] / sysm.k[:, :, None] + rc - Y[:, :m]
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
        acc[:, :, sl] = Y[:, 2 * m:2 * m + p, :Lc] + acc_road
        force[:, :, sl] = f_right[:, :, :Lc]
        contact[:, :, sl] = True
        if keep_states:
            qs[:, :, sl] = Y[:, 2 * m + p:2 * m + p + n, :Lc]
            qds[:, :, sl] = Y[:, 2 * m + p + n:, :Lc]
        zn = Zbuf[Lc].copy()
        need = np.flatnonzero(start < Lc)
        if need.size:
            # Exact event-locating stepper for these runs, from their start sample to the chunk end.
            st = start[need]
            S = need.size
            xs = x[need].copy()
            entering = ~general[need]
            sl_ = sig_last[need].copy()
            sl_[entering] = True
            buf_acc = np.empty((S, p, Lc))
            buf_f = np.empty((S, m, Lc))
            buf_c = np.empty((S, m, Lc), dtype=bool)
            buf_q = np.empty((S, 2 * n, Lc)) if keep_states else None
            nsw_l = np.zeros(S, dtype=np.int64)
            rl = rp[:, :, k0:k0 + Lc + 1] if Br == 1 else rp[need, :, k0:k0 + Lc + 1]
            rdl = rdp[:, :, k0:k0 + Lc + 1] if Br == 1 else rdp[need, :, k0:k0 + Lc + 1]
            act = np.zeros(0, dtype=np.int64)
            zz_all = np.empty((S, N))
            zz_all[:, -1] = 1.0
            for j in range(int(st.min()), Lc):
                new = np.flatnonzero(st == j)
                if new.size:
                    ent = new[entering[new]]
                    if ent.size:  # leave the speculative all-on solution at its last valid sample
                        b_ = need[ent]
                        xs[ent] = (V_s[b_] @ Zbuf[j, b_][:, :, None])[:, :, 0].real
                    act = np.flatnonzero(st <= j)
                    gidx = need[act]
                    Hg = sysm.H[gidx]
                    ci_cur = np.full(act.size, -1)
                    Ecur = np.empty((act.size, N, N))
                    OFcur = np.empty((act.size, p, N))
                    zz = zz_all[act]
                zz[:, :2 * n] = xs[act]
                zz[:, 2 * n:2 * n + m] = rl[act, :, j] if Br > 1 else rl[:, :, j]
                zz[:, 2 * n + m:2 * n + 2 * m] = rdl[act, :, j] if Br > 1 else rdl[:, :, j]
                y = np.einsum("sij,sj->si", Hg, zz)
                f = y[:, m:]
                sig = np.minimum(y[:, :m], f) > 0
                nsw_l[act] += (sig != sl_[act]).sum(axis=1)
                ci = _cidx(sig, m)
                chg = np.flatnonzero(ci != ci_cur)
                if chg.size:  # configuration changes: refresh the gathered matrices of those runs
                    Ecur[chg] = sysm.E[gidx[chg], ci[chg]]
                    OFcur[chg] = sysm.OF[gidx[chg], ci[chg]]
                    ci_cur = ci
                buf_acc[act, :, j] = (OFcur @ zz[:, :, None])[:, :, 0]
                buf_f[act, :, j] = np.where(sig, f, 0.0)
                buf_c[act, :, j] = sig
                if keep_states:
                    buf_q[act, :, j] = xs[act]
                zend, sig_e, ns_i = _step(sysm, gidx, zz, sig, Ecur, Hg)
                nsw_l[act] += ns_i
                sl_[act] = sig_e
                xs[act] = zend[:, :2 * n]
            # write back the samples each run spent with the exact stepper
            mask = np.arange(Lc)[None, :] >= st[:, None]  # (S, Lc)
            for arr, buf in ((acc, buf_acc), (force, buf_f), (contact, buf_c)):
                cur = arr[need, :, sl]
                arr[need, :, sl] = np.where(mask[:, None, :], buf, cur)
            if keep_states:
                qs[need, :, sl] = np.where(mask[:, None, :], buf_q[:, :n], qs[need, :, sl])
                qds[need, :, sl] = np.where(mask[:, None, :], buf_q[:, n:], qds[need, :, sl])
            # chunk end: back to the speculative all-on solution if every contact is on
            x[need] = xs
            kk = k0 + Lc
            sig_end = sysm.obs(_augment(xs, rsel(rp[:, :, kk], need), rsel(rdp[:, :, kk], need)), need)[0] > 0
            nsw_l += (sig_end != sl_).sum(axis=1)
            nsw[need] += nsw_l
            sig_last[need] = sig_end
            alls = sig_end.all(axis=1)
            general[need] = ~alls
            back = need[alls]
            zn[back] = (Vinv_s[back] @ xs[alls][:, :, None].astype(complex))[:, :, 0]
            zn[need[~alls]] = 0.0
        z = zn
    off = ~contact.all(axis=1)
    return ContactResponse(acc=acc, force=force, in_contact=contact, off_fraction=off.mean(axis=1),
                           n_switches=nsw, q=qs, qd=qds, fs=float(fs))
