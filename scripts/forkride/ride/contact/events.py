"""Per-run matrices of the contact configurations and the exact event-locating step.

Used by :func:`forkride.ride.contact.solver.simulate` (see that module for the model and the method): the
augmented system ``z' = F_sigma z`` of each configuration, its exact one-step transition
``expm(F_sigma h)``, Taylor terms of the intra-step solution (computed on first use, per run), the
root finder that locates a contact switch inside a step, and the step that applies it.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg


_MAX_SEGMENTS = 12  # switches allowed inside one step (further ones are deferred to the next step)
_TAYLOR_ORDERS = (8, 12, 16, 24, 32, 48, 64)  # terms of the intra-step series tried, fewest first


class System:
    """Per-run matrices of the augmented systems ``z' = F_sigma z`` for all configurations."""

    def __init__(self, model, B: int, h: float, O):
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
        self.on = nc - 1
        # One-step transitions expm(F h), (B, nc, N, N): all on for every run now, the others on first use
        # (:meth:`trans`; expm treats each matrix on its own).
        self.E = np.empty((B, nc, N, N))
        self.E[:, self.on] = scipy.linalg.expm(F[:, self.on] * h)
        self._have_E = np.zeros((B, nc), dtype=bool)
        self._have_E[:, self.on] = True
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
        self.OF = np.einsum("bpn,bcnk->bcpk", O, F[:, :, n:2 * n])  # outputs @ q''
        # Order of the Taylor series of the intra-step solution for each run and configuration, decided
        # on first use: 0 not yet, -1 none accepted (expm is used instead).
        self.taylor_order = np.zeros((B, nc), dtype=np.int8)

    def trans(self, idx, ci):
        """The one-step transitions ``expm(F h)`` of runs idx in configurations ci, (S, N, N)."""
        miss = ~self._have_E[idx, ci]
        if miss.any():
            bi, cj = idx[miss], ci[miss]
            self.E[bi, cj] = scipy.linalg.expm(self.F[bi, cj] * self.h)
            self._have_E[bi, cj] = True
        return self.E[idx, ci]

    def order(self, idx, ci):
        """Fewest terms of ``sum_j (F h)^j / j!`` (of :data:`_TAYLOR_ORDERS`) that reproduce ``expm(F h)``
        to 1e-13 (-1: none)."""
        got = self.taylor_order[idx, ci]
        new = got == 0
        if new.any():
            bi, cj = idx[new], ci[new]
            Fh = self.F[bi, cj] * self.h
            E = self.trans(bi, cj)
            tol = 1e-13 * np.abs(E).max(axis=(1, 2))
            got = np.full(bi.size, -1, dtype=np.int8)
            T = np.broadcast_to(np.eye(self.N), Fh.shape).copy()
            term = T.copy()
            for j in range(1, _TAYLOR_ORDERS[-1] + 1):
                term = term @ Fh / j
                T += term
                if j in _TAYLOR_ORDERS:
                    ok = (got < 0) & (np.abs(T - E).max(axis=(1, 2)) <= tol)
                    got[ok] = j
            self.taylor_order[bi, cj] = got
            got = self.taylor_order[idx, ci]
        return got.astype(np.int64)

    def propagate(self, idx, ci, z, s):
        """Exact ``expm(F_ci s) z`` for s in [0, h] (the Taylor series by Horner when accepted, else expm)."""
        J = self.order(idx, ci)
        ok = J > 0
        if ok.all():
            return self._horner(self.F[idx, ci], z, s, int(J.max()))
        out = np.empty_like(z)
        ex = ~ok
        out[ex] = np.einsum("sij,sj->si", scipy.linalg.expm(self.F[idx[ex], ci[ex]] * s[ex, None, None]), z[ex])
        if ok.any():
            out[ok] = self._horner(self.F[idx[ok], ci[ok]], z[ok], s[ok], int(J[ok].max()))
        return out

    @staticmethod
    def _horner(F, zt, s, J):
        """``sum_j s^j F^j zt / j!`` (J terms) by Horner: ``y <- zt + (s / j) F y``."""
        sj = s[:, None] / np.arange(1, J + 1)  # (S, J): s / j
        y, t = zt.copy(), np.empty_like(zt)
        yc, tc = y[:, :, None], t[:, :, None]  # column views for the batched products
        for j in range(J, 0, -1):
            np.matmul(F, yc, out=tc)
            np.multiply(sj[:, j - 1:j], t, out=t)
            np.add(zt, t, out=t)
            y, t, yc, tc = t, y, tc, yc
        return y

    def obs(self, z, idx):
        """``(g, f)``: contact function ``min(k d, k d + c d')`` and candidate force, each (S, m)."""
        y = np.matmul(self.H[idx], z[:, :, None])[:, :, 0]
        m = self.m
        return np.minimum(y[:, :m], y[:, m:]), y[:, m:]


def config_index(sig, m):
    return sig @ (1 << np.arange(m))


def _find_root(sysm, idx, ci, z0, tau0, w, sign0, h):
    """Zero of g_w on (tau0, h) for runs idx starting at z0 (S, N) at tau0, in configuration ci.

    ``sign0``: sign of g_w on the configuration's side (+1 on, -1 off); g_w(h) is on the other side.
    The exact intra-step solution is the Taylor series ``z(tau0 + s) = sum_j s^j F^j z0 / j!``
    (of the order :meth:`System.order` accepts, else ``expm`` per iterate); its
    observations are polynomials in s. Safeguarded Newton on the bracket, falling back to regula falsi
    (a few times) and bisection, to 1e-13 of the step. Returns tau and z(tau).
    """
    m = sysm.m
    S = idx.size
    Jr = sysm.order(idx, ci)
    ok = Jr > 0
    if not ok.all():
        tau, z = np.empty(S), np.empty_like(z0)
        ex = ~ok
        tau[ex], z[ex] = _find_root_expm(sysm, idx[ex], ci[ex], z0[ex], tau0[ex], w, sign0[ex], h)
        if ok.any():
            tau[ok], z[ok] = _find_root(sysm, idx[ok], ci[ok], z0[ok], tau0[ok], w, sign0[ok], h)
        return tau, z
    J = int(Jr.max())
    F = sysm.F[idx, ci]
    Vj = np.empty((S, J + 1, sysm.N))  # F^j z0 / j!: z(tau0 + s) = sum_j s^j Vj[j]
    Vj[:, 0] = z0
    col = Vj[:, :, :, None]  # column views for the batched products
    for j in range(1, J + 1):
        np.matmul(F, col[:, j - 1], out=col[:, j])
        np.divide(Vj[:, j], j, out=Vj[:, j])
    Hw = sysm.H[idx][:, [w, m + w]]  # (S, 2, N): k d, candidate force
    cf = np.einsum("sin,sjn->sij", Hw, Vj) * sign0[:, None, None]  # (S, 2, J+1) polynomials in s
    dcf = cf[:, :, 1:] * np.arange(1, J + 1)

    powers = np.arange(J + 1)
    dcf = np.concatenate([dcf, np.zeros((S, 2, 1))], axis=2)
    both = np.concatenate([cf, dcf], axis=1)  # (S, 4, J+1): kd, f and their slopes
    pos0 = sign0 > 0
    allpos, allneg = bool(pos0.all()), not pos0.any()

    def gfun(s):
        v = np.einsum("sij,sj->si", both, s[:, None] ** powers)
        # sign0 = +1: g = min(kd, f); sign0 = -1: -g = max(-kd, -f)
        if allpos:
            pick = v[:, 0] > v[:, 1]
        elif allneg:
            pick = v[:, 0] < v[:, 1]
        else:
            pick = np.where(pos0, v[:, 0] > v[:, 1], v[:, 0] < v[:, 1])
        return np.where(pick, v[:, 1], v[:, 0]), np.where(pick, v[:, 3], v[:, 2])

    a = np.zeros(S)
    b = h - tau0
    ga = np.maximum(gfun(a)[0], 0.0)
    gb = np.minimum(gfun(b)[0], 0.0)
    falsi_count = np.zeros(S, dtype=np.int64)
    active = np.ones(S, dtype=bool)
    tol = 1e-13 * h
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        s = np.where(ga - gb > 0, a + ga * (b - a) / (ga - gb), 0.5 * (a + b))
        for _ in range(100):
            gi, si = gfun(s)
            ap = active & (gi > 0)
            an = active ^ ap
            np.copyto(a, s, where=ap)
            np.copyto(ga, gi, where=ap)
            np.copyto(b, s, where=an)
            np.copyto(gb, gi, where=an)
            newton = s - gi / si
            falsi = a + ga * (b - a) / (ga - gb)
            # (a, b finite: the comparisons reject NaN and infinities)
            ok_n = (newton > a) & (newton < b)
            ok_f = (falsi > a) & (falsi < b) & (falsi_count < 3)
            new = np.where(ok_n, newton, np.where(ok_f, falsi, 0.5 * (a + b)))
            falsi_count += ok_f & ~ok_n
            conv = (ok_n & (np.abs(new - s) < tol)) | (b - a < tol) | (gi == 0)
            np.copyto(s, new, where=active & (gi != 0))
            active &= ~conv
            if not active.any():
                break
    return tau0 + s, np.einsum("sjn,sj->sn", Vj, s[:, None] ** powers)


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


def event_step(sysm, idx, z, sig, Ecur, Hg):
    """Propagate z (S, N) over one step from configuration sig (S, m) with exact event location.

    ``Ecur = sysm.trans(idx, configuration of sig)``, ``Hg = sysm.H[idx]`` (gathered by the caller).
    Returns z at the step's end, the configuration in force at its end (left limit) and the number of
    switches inside the step per run.
    """
    h, m = sysm.h, sysm.m
    zend = (Ecur @ z[:, :, None])[:, :, 0]
    y = np.matmul(Hg, zend[:, :, None])[:, :, 0]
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
            cis = config_index(sg[ii], m)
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
        cip = config_index(sg[pend], m)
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
