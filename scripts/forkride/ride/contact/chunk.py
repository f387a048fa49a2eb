"""Speculative propagation of a chunk of samples for :func:`forkride.ride.contact.simulate`.

The all-on configuration in modal form (:class:`Modal`), the propagation of a group of runs from their
start samples to the chunk's end in the all-on configuration (:func:`propagate_modal`) or in any other
(:func:`propagate_general`), and the writing of each segment's samples (:func:`write_segment`). See
:mod:`forkride.ride.contact.solver` for the model and the scheme.
"""

from __future__ import annotations

import numpy as np


CHUNK = 100  # samples per chunk of speculative propagation


class Modal:
    """The all-on configuration in modal form: ``x = Re(V s)``, ``s_{k+1} = phi s_k + D u_k``."""

    def __init__(self, sysm, O, keep_states):
        n, m, N, B = sysm.n, sysm.m, sysm.N, sysm.B
        on = sysm.on
        F_on, E_on = sysm.F[:, on], sysm.E[:, on]
        lam, V = np.linalg.eig(F_on[:, :2 * n, :2 * n])
        if np.any(np.linalg.cond(V) > 1e10):
            raise ValueError("The all-contacts-on configuration is not diagonalisable (defective modes).")
        Vinv = np.linalg.inv(V)
        if np.all(np.abs(lam.imag) > 0):  # conjugate pairs: keep one of each, weight 2
            order, weight = np.argsort(lam.imag, axis=1)[:, n:], 2.0
        else:
            order, weight = np.broadcast_to(np.arange(2 * n), (B, 2 * n)), 1.0
        self.ns = ns = order.shape[1]
        self.phi = np.exp(np.take_along_axis(lam, order, axis=1) * sysm.h)
        # phi^j for j = 0..CHUNK: on a flat floor the all-on motion is the free decay s_j = phi^j s_0
        # (static equilibrium is s = 0: the constant drive of this configuration is zero)
        self.phi_pow = np.cumprod(np.concatenate([np.ones((1, B, self.ns)), np.broadcast_to(
            self.phi, (CHUNK, B, self.ns))]), axis=0)
        self.V = np.take_along_axis(V, order[:, None, :], axis=2) * weight  # x = Re(V s)
        self.Vinv = np.take_along_axis(Vinv, order[:, :, None], axis=1)     # s = Vinv x
        D = self.Vinv @ E_on[:, :2 * n, 2 * n:]  # (B, ns, 2m+1) on u = [r, r', 1]
        self.D = np.stack([D.real, D.imag], axis=2).reshape(B, 2 * ns, 2 * m + 1)  # interleaved re, im
        # Observations: k d, the candidate force (right slope), outputs @ q'', optionally q and q'.
        k, c = sysm.k[:, :, None], sysm.c[:, :, None]
        Wq, Wqd = sysm.W @ self.V[:, :n], sysm.W @ self.V[:, n:]
        rows = [-k * Wq, -k * Wq - c * Wqd, O @ (F_on[:, n:2 * n, :2 * n] @ self.V)]
        if keep_states:
            rows.append(self.V)
        Cz = np.concatenate(rows, axis=1)
        self.Cz = np.stack([Cz.real, -Cz.imag], axis=3).reshape(B, Cz.shape[1], 2 * ns)  # on interleaved s
        self.Czc = Cz  # the same rows on s (complex), for the free decay in closed form
        # The free decay in closed form (:mod:`forkride.ride.contact.free`): rows of the outputs, of the
        # candidate force and of the state on s (complex); magnitudes of the k d and force rows; phi^j as
        # (B, 2 ns, CHUNK + 1), real parts over imaginary parts; the static k d and force (B, 2m).
        self.Ca = O @ (F_on[:, n:2 * n, :2 * n] @ self.V)
        self.Cf = -k * Wq - c * Wqd
        self.Cabs = np.abs(np.concatenate([-k * Wq, self.Cf], axis=1))
        pp = self.phi_pow.transpose(1, 2, 0)
        self.PP = np.ascontiguousarray(np.concatenate([pp.real, pp.imag], axis=1))
        self.P = sysm.H[:, :, -1]
        Hin = sysm.H[:, :, 2 * n:]
        Cu = [Hin, O @ F_on[:, n:2 * n, 2 * n:]]
        if keep_states:
            Cu.append(np.zeros((B, 2 * n, 2 * m + 1)))
        self.Cu = np.concatenate(Cu, axis=1)  # (B, nobs, 2m+1)

    def to_modal(self, idx, x):
        return (self.Vinv[idx] @ x[:, :, None].astype(complex))[:, :, 0]

    def to_state(self, idx, s):
        return (self.V[idx] @ s[:, :, None])[:, :, 0].real


def interleave(C, s0):
    """``Re((C s0) v) = [Re, -Im](C s0) @ [Re v; Im v]``: (S, r, ns) complex -> (S, r, 2 ns), to multiply
    the phi^j tables :attr:`Modal.PP`."""
    A = C * s0[:, None, :]
    return np.concatenate([A.real, -A.imag], axis=2)


def _inputs(U, rows, j0, j1):
    """Inputs ``u = [r, r', 1]`` at chunk samples j0..j1-1 on floor rows (None: the one floor)."""
    return U[:, j0:j1] if rows is None else U[rows, j0:j1]


def _apply(Cm, Uj, shared):
    """``Cm @ u`` per run and sample: Cm (S, r, q), Uj (S or 1, L, q) -> (S, r, L)."""
    if shared:
        S, rr, q = Cm.shape
        return (Cm.reshape(S * rr, q) @ Uj[0].T).reshape(S, rr, -1)
    return Cm @ Uj.transpose(0, 2, 1)


def _starts(st, j0):
    """Runs that start after j0, grouped by start: {sample: rows (ascending)}."""
    late = np.flatnonzero(st > j0)
    out = {}
    for i, s in zip(late.tolist(), st[late].tolist()):
        out.setdefault(s, []).append(i)
    return {s: np.array(rows) for s, rows in out.items()}


def propagate_modal(mod, idx, st, s0, U, roads, Lc, nfl):
    """Speculative all-on propagation of runs idx from their starts st to the chunk end (modal).

    The first ``nfl`` runs have a flat floor (r = r' = 0) from their start to the chunk end: their motion
    is the free decay ``s_j = phi^(j - start) s_start``, so their observations are
    ``Re((C s_start) phi^(j - start))`` in closed form; the others are stepped with their floor input.
    Returns the first sample j0, the observations Y (S, nobs, Lc + 1 - j0) from j0 and a function giving
    each run's modal state at the samples ``jend`` (relative to j0, at or after its start).
    """
    j0 = int(st.min())
    S, ns, Lj = idx.size, mod.ns, Lc + 1 - j0
    Y = np.empty((S, mod.Cz.shape[1], Lj))
    rel = st - j0
    if nfl:  # the free decay from each run's own start, then moved to it
        fi = idx[:nfl]
        Yf = np.matmul(interleave(mod.Czc[fi], s0[:nfl]), mod.PP[fi, :, :Lj])
        Yf += mod.Cu[fi, :, -1:]
        rf = rel[:nfl]
        if rf.any():
            Yf = np.take_along_axis(Yf, np.maximum(np.arange(Lj)[None, :] - rf[:, None], 0)[:, None, :], axis=2)
        Y[:nfl] = Yf
    Z = None
    if nfl < S:  # stepped with the floor input
        Z = np.empty((Lj, S - nfl, ns), dtype=complex)
        sr = s0[nfl:]
        Z[0] = sr
        Uj, Dn = _inputs(U, None if roads is None else roads[nfl:], j0, Lc), mod.D[idx[nfl:]]
        if roads is None:  # one floor for all runs: a single GEMM straight into the (L, S, ns) layout
            drive = (Uj[0] @ Dn.transpose(2, 0, 1).reshape(Dn.shape[2], -1)).reshape(Lc - j0, S - nfl, 2 * ns)
        else:
            drive = np.ascontiguousarray((Uj @ Dn.transpose(0, 2, 1)).transpose(1, 0, 2))
        drive = drive.view(np.complex128)  # (L, S - nfl, ns)
        rows_at = _starts(rel[nfl:], 0)
        phi = mod.phi[idx[nfl:]]
        Zl, Dl = list(Z), list(drive)  # the samples' views, made once
        mul, add, get = np.multiply, np.add, rows_at.get
        for j in range(Lc - j0):
            z = Zl[j + 1]
            mul(phi, Zl[j], out=z)
            add(z, Dl[j], out=z)
            rows = get(j + 1)
            if rows is not None:
                z[rows] = sr[rows]
        Y[nfl:] = mod.Cz[idx[nfl:]] @ Z.view(np.float64).transpose(1, 2, 0)
        Y[nfl:] += _apply(mod.Cu[idx[nfl:]], _inputs(U, None if roads is None else roads[nfl:], j0, Lc + 1),
                          roads is None)

    def state_at(jend):
        s = np.empty((S, ns), dtype=complex)
        if nfl:
            s[:nfl] = mod.phi_pow[jend[:nfl] - rel[:nfl], idx[:nfl]] * s0[:nfl]
        if Z is not None:
            s[nfl:] = Z[jend[nfl:], np.arange(S - nfl)]
        return s

    return j0, Y, state_at


def _observation_rows(sysm, idx, ci, O_rows):
    """Rows of the observations ``[k d, candidate force, outputs @ q'' (, q, q')]`` of runs idx in
    configurations ci on the state and on the inputs ``u = [r, r', 1]``: (S, nobs, 2n), (S, nobs, 2m + 1)."""
    n2, S = 2 * sysm.n, idx.size
    OF = sysm.OF[idx, ci]  # (S, p, N)
    Cx, Cu = [sysm.H[idx, :, :n2], OF[:, :, :n2]], [sysm.H[idx, :, n2:], OF[:, :, n2:]]
    if O_rows:  # the state itself
        Cx.append(np.broadcast_to(np.eye(n2), (S, n2, n2)))
        Cu.append(np.zeros((S, n2, 2 * sysm.m + 1)))
    return np.concatenate(Cx, axis=1), np.concatenate(Cu, axis=1)


def propagate_general(sysm, idx, ci, st, x0, U, roads, Lc, O_rows):
    """Speculative propagation of runs idx in their configurations ci from st to the chunk end.

    Returns the first sample j0, the observations Y (S, nobs, Lc + 1 - j0) from j0 and a function giving
    each run's state at the samples ``jend`` (relative to j0, at or after its start)."""
    n, m = sysm.n, sysm.m
    j0 = int(st.min())
    S = idx.size
    E = sysm.trans(idx, ci)  # (S, N, N)
    A = np.ascontiguousarray(E[:, :2 * n, :2 * n].transpose(1, 2, 0))  # (2n, 2n, S)
    if roads is None:  # one floor: a single GEMM straight into the (L, 2n, S) layout
        Eu = E[:, :2 * n, 2 * n:].transpose(2, 1, 0).reshape(2 * m + 1, 2 * n * S)
        drive = (U[0, j0:Lc] @ Eu).reshape(Lc - j0, 2 * n, S)
    else:
        drive = np.ascontiguousarray((E[:, :2 * n, 2 * n:] @ U[roads, j0:Lc].transpose(0, 2, 1)).transpose(2, 1, 0))
    X = np.empty((Lc + 1 - j0, 2 * n, S))
    X[0] = x0.T
    rows_at = _starts(st, j0)
    x0T = np.ascontiguousarray(x0)
    Xl, Dl = list(X), list(drive)  # the samples' views, made once
    add, get = np.add, rows_at.get
    for j in range(Lc - j0):
        x1 = Xl[j + 1]
        np.einsum("ijs,js->is", A, Xl[j], out=x1)
        add(x1, Dl[j], out=x1)
        rows = get(j0 + j + 1)
        if rows is not None:
            x1[:, rows] = x0T[rows].T
    Xs = np.ascontiguousarray(X.transpose(2, 0, 1)).transpose(0, 2, 1)  # (S, 2n, L + 1), BLAS-ready
    Cx, Cu = _observation_rows(sysm, idx, ci, O_rows)
    Y = Cx @ Xs + _apply(Cu, _inputs(U, roads, j0, Lc + 1), roads is None)
    return j0, Y, lambda jend: X[jend, :, np.arange(S)]


class FlatPowers:
    """Powers of the one-step transitions of the configurations other than all on, for flat floors.

    On a flat floor (``r = r' = 0``, so ``u = [0, .., 0, 1]``) a run in configuration ``sigma`` steps as
    ``x_{j+1} = A x_j + d`` with ``A``, ``d`` the state block and the constant column of ``expm(F_sigma h)``,
    so ``x_j = A^j x_0 + S_j`` with ``S_j = sum_{i<j} A^i d``: the propagation of a chunk is one product
    per run instead of a step per sample. ``T_j = [A^j, S_j]`` (the powers of ``[[A, d], [0, 1]]``,
    j = 0..CHUNK) are formed on first use per run and configuration (the table is allocated once; only
    the rows in use are touched).
    """

    def __init__(self, sysm):
        n2, nc = 2 * sysm.n, 2 ** sysm.m
        self.sysm = sysm
        self.T = np.empty((sysm.B, nc - 1, CHUNK + 1, n2, n2 + 1))
        self.have = np.zeros((sysm.B, nc - 1), dtype=bool)

    def fill(self, idx, ci):
        """Form the tables of runs idx in configurations ci (any not all on) where not yet formed."""
        miss = ~self.have[idx, ci]
        if not miss.any():
            return
        pairs = np.unique(np.stack([idx[miss], ci[miss]], axis=1), axis=0)
        bi, cj = pairs[:, 0], pairs[:, 1]
        n2 = 2 * self.sysm.n
        Ad = np.zeros((bi.size, n2 + 1, n2 + 1))  # [[A, d], [0, 1]]
        E = self.sysm.trans(bi, cj)
        Ad[:, :n2, :n2], Ad[:, :n2, n2], Ad[:, n2, n2] = E[:, :n2, :n2], E[:, :n2, -1], 1.0
        P = np.empty((CHUNK + 1, bi.size, n2 + 1, n2 + 1))
        P[0] = np.eye(n2 + 1)
        for j in range(1, CHUNK + 1):
            np.matmul(Ad, P[j - 1], out=P[j])
        self.T[bi, cj] = P[:, :, :n2].transpose(1, 0, 2, 3)
        self.have[bi, cj] = True


def propagate_flat(fp, idx, ci, st, x0, Lc, O_rows):
    """As :func:`propagate_general`, for runs on a flat floor from their starts st to the chunk end, in
    closed form from the powers of their transitions (:class:`FlatPowers`)."""
    sysm = fp.sysm
    n2 = 2 * sysm.n
    j0 = int(st.min())
    S, Lj = idx.size, Lc + 1 - j0
    fp.fill(idx, ci)
    rel = st - j0
    # from each run's own start (the tables' first Lj powers), then moved to it
    x1 = np.concatenate([x0, np.ones((S, 1))], axis=1)
    X = np.matmul(fp.T[idx, ci, :Lj].reshape(S, Lj * n2, n2 + 1), x1[:, :, None]).reshape(S, Lj, n2)
    Cx, Cu = _observation_rows(sysm, idx, ci, O_rows)
    Y = np.matmul(Cx, X.transpose(0, 2, 1))
    Y += Cu[:, :, -1:]  # u = [0, .., 0, 1]
    if rel.any():  # before a run's start: anything (its first sample)
        Y = np.take_along_axis(Y, np.maximum(np.arange(Lj)[None, :] - rel[:, None], 0)[:, None, :], axis=2)
    return j0, Y, lambda jend: X[np.arange(S), jend - rel]


def first_violation(kd, fR, sg, all_on, rel, jumps, jump, rows, j0, c):
    """First sample at which a group's configurations stop holding, relative to the propagation start.

    The configuration holds where ``g = min(k d, k d + c d') > 0`` exactly for the contacts that are on,
    at each sample's right limit (``r'`` of the next interval; not checked at the chunk's last sample)
    and left limit (``r'`` of the previous interval, which differs only where the slope jumps).

    Parameters
    ----------
    kd, fR : ndarray, shape (S, m, Lj)
        ``k d`` and the candidate force with the right slope, from the propagation start to the chunk end.
    sg : ndarray of bool, shape (S, m)
        Each run's configuration; ``all_on``: every run has every contact on.
    rel : ndarray of int, shape (S,)
        Each run's own start, relative (samples up to it are not checked).
    jumps, jump : ndarray, shapes (R, Lc + 1) and (R, m, Lc + 1)
        Where each floor's slope jumps in the chunk, and the jump (left minus right slope).
    rows, j0 : ndarray of int, shape (S,) or None, and int
        Each run's floor (None: one floor for all), and the chunk sample the propagation started at.
    c : ndarray, shape (S, m)
        Tire damping.

    Returns
    -------
    e : ndarray of int, shape (S,)
        First inconsistent sample (``Lj``: none).
    bad_left : ndarray of bool, shape (S, Lj)
        Inconsistent at the left limit (a switch inside the step before the sample).
    """
    if all_on:  # (min(kd, fR) <= 0 for finite values)
        bad_right = ((kd <= 0) | (fR <= 0)).any(axis=1)  # (S, Lj)
    else:
        bad_right = ((np.minimum(kd, fR) > 0) != sg[:, :, None]).any(axis=1)
    if rows is None:  # one floor: its jumps for every run
        cols = np.flatnonzero(jumps[0, j0:])
        ii = jj = cols
        if cols.size:
            ii, jj = np.repeat(np.arange(kd.shape[0]), cols.size), np.tile(cols, kd.shape[0])
            rows = np.zeros(kd.shape[0], dtype=np.int64)
    else:
        ii, jj = np.nonzero(jumps[rows, j0:])
    Lj = kd.shape[2]
    if ii.size:
        bad_left = bad_right.copy()
        fL = fR[ii, :, jj] + c[ii] * jump[rows[ii], :, j0 + jj]
        bad_left[ii, jj] = ((np.minimum(kd[ii, :, jj], fL) > 0) != sg[ii]).any(axis=1)
        bad_right[:, -1] = False
        bad = (bad_left | bad_right) & (np.arange(Lj)[None] > rel[:, None])
    else:  # no jump: both limits agree (the chunk's last sample counts by its left limit)
        bad_left = bad_right
        bad = bad_right & (np.arange(Lj)[None] > rel[:, None])
    return np.where(bad.any(axis=1), bad.argmax(axis=1), Lj), bad_left


def write_segment(vals, idx, rel, j0, Lc, B):
    """Write a segment's outputs (arrays with their sample offsets) for the runs idx from their starts.

    Each value is (S, r, samples) or broadcasts to it: (1, r, samples), or one sample (S or 1, r, 1) for all.
    """
    late = np.flatnonzero(rel > 0)
    if late.size == 0:  # every run of the group starts at j0
        whole = idx.size == B and bool(np.all(idx == np.arange(B)))
        for arr, off, v in vals:
            sl = slice(off + j0, off + Lc)
            if whole:
                arr[:, :, sl] = v
            else:
                arr[idx, :, sl] = v
    elif idx.size <= 48:  # a few runs: one slice each
        il, rl = idx.tolist(), rel.tolist()
        for arr, off, v in vals:
            a0, e = off + j0, off + Lc
            if v.shape[2] == 1:  # one value for all the samples (broadcast), per run or for all
                one = v.shape[0] == 1
                for i, (b_, rr) in enumerate(zip(il, rl)):
                    arr[b_, :, a0 + rr:e] = v[0 if one else i]
            else:
                for i, (b_, rr) in enumerate(zip(il, rl)):
                    arr[b_, :, a0 + rr:e] = v[i, :, rr:]
    else:
        keep = (np.arange(Lc - j0)[None, :] >= rel[:, None])[:, None, :]
        for arr, off, v in vals:
            sl = slice(off + j0, off + Lc)
            arr[idx, :, sl] = np.where(keep, v, arr[idx, :, sl])
