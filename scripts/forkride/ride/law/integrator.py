"""The ranking model with progressive tires: the half-car on push-only tires of any contact law.

Model
-----
Coordinates, track, inputs and sample conventions are those of :mod:`forkride.ride.contact.solver` and
:mod:`forkride.ride.contact.runs`; only the tire differs. Each tire ``w`` follows a
:class:`forkride.tirelaw.TireLaw`::

    d_w  = d_s,w + r_w - x_w,            d_s,w = (P_w / K_w)^(1 / n_w)
    F_w  = max(0, K_w d_w^n_w + C_w d_w^p_w d_w')   if d_w > 0,   else 0
    M q'' + C0 q' + K0 q = W^T (F - P)

with ``P_w`` the static tire load (:func:`forkride.ride.halfcar.static_tire_loads_n`), ``x_w = W_w q``
the wheel centre, ``r_w`` the floor under it (first-order hold between samples) and ``M, C0, K0`` the
half-car without its tires (masses and the body-to-axle mounts). At ``q = 0`` on a flat floor every tire
sits at its static deflection and carries ``P_w``: static equilibrium from the law. A tire leaves the
floor where its force falls to zero and touches again where ``d_w > 0`` with a positive force.

Method
------
Where every law of every run is linear (``n = 1, p = 0``) :func:`simulate_runs_law` calls today's exact
piecewise-linear solver (:func:`forkride.ride.contact.simulate_runs`). Otherwise it integrates with the
exponential trapezoidal rule (ETD2, Cox & Matthews [1]_), vectorised over runs. With ``z = [q, q']``::

    z' = A0 z + B (F - P),       A0 = [[0, I], [-M^-1 K0, -M^-1 C0]],   B = [0; M^-1 W^T]

the linear part, the stiff mounts with their wheel-hop modes near 200-300 Hz included, is propagated
exactly over a substep ``h`` and the tire force is interpolated linearly in time over it::

    z*      = Phi z_j + G0 (F_j - P)                    (predictor, force held)
    z_{j+1} = z* + G1 (F(z*) - F_j)                     (corrector, force linear in time)
    Phi = e^{A0 h},   G0 = int_0^h e^{A0 (h - s)} ds B,   G1 = int_0^h e^{A0 (h - s)} (s / h) ds B

(one augmented matrix exponential per distinct half-car gives all three). Local error O(h^3) where the
force is smooth.

Contact switches: the force is not smooth where a tire touches or lifts off (a kink, or for ``p = 0`` a
jump to ``C d'`` at touchdown). A substep whose two ends differ in a tire's contact state takes, in place
of the linear interpolation, the equivalent linear force that keeps the substep's impulse and its first
moment (:mod:`forkride.ride.law.substep`), and the scheme stays second order through lift-off (measured
against solve_ivp: relative seat a_w error about 2e-3 at one substep per 1 ms sample, 5e-4 at two,
1.2e-4 at four, bouncing runs included). A tire that separates and touches again within one substep is
not seen.

Cost: about 25 small array operations per substep and run group, vectorised over the runs; the half-cars
without tires (one per load case) are stacked so that one batched product serves them all.

Outputs at the samples ``t_k = k / fs`` are right limits as in :mod:`forkride.ride.contact.solver`: the force at
``t_k`` uses the floor slope of ``[t_k, t_k+1]``.

References
----------
.. [1] S. M. Cox, P. C. Matthews, "Exponential time differencing for stiff systems", J. Comput. Phys.
   176 (2002) 430-455, Eq. (20)-(22) (ETD2RK).
.. [2] K. H. Hunt, F. R. E. Crossley, "Coefficient of restitution interpreted as damping in
   vibroimpact", J. Appl. Mech. 42 (1975) 440-445.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from forkride.ride import contact, halfcar, track
from forkride.ride.law.substep import _candidate, _Law, _pad, _substep_matrices, _switch_moments
from forkride.ride.response import TrackResponse
from forkride.tirelaw import TireLaw

__all__ = ["simulate_runs_law", "SUBSTEPS", "law_arrays", "linear_parts", "tangent_params"]

#: Substeps per sample interval of the integrator: at the ranking's 1 kHz one substep keeps the seat a_w
#: within about 1e-4 of solve_ivp on non-bouncing runs and 6e-4 on runs with lift-off
#: (tests/test_law.py); the error falls as 1/substeps^2.
SUBSTEPS = 1
#: Samples of outputs gathered before they are written to the (B, 2, nt) output.
_BLOCK = 256


def tangent_params(p: halfcar.HalfCarParams, front: TireLaw, rear: TireLaw) -> halfcar.HalfCarParams:
    """``p`` with the tires' tangent stiffness and damping at the static loads (``n W / d_s``, ``C d_s^p``).

    The linearisation of the laws about the static point: the linear tire that agrees with the law to
    first order in small motions about static equilibrium.
    """
    Pf, Pr = halfcar.static_tire_loads_n(p)
    return p.with_tires(k_wf=float(front.tangent_stiffness_n_per_m(Pf)), c_wf=float(front.tangent_damping_n_s_per_m(Pf)),
                        k_wr=float(rear.tangent_stiffness_n_per_m(Pr)), c_wr=float(rear.tangent_damping_n_s_per_m(Pr)))


def law_arrays(laws: Sequence) -> dict:
    """``K, n, C, p`` of (front, rear) laws per run as arrays of shape (B, 2)."""
    out = {k: np.empty((len(laws), 2)) for k in ("K", "n", "C", "p")}
    for b, pair in enumerate(laws):
        if len(pair) != 2 or not all(isinstance(law, TireLaw) for law in pair):
            raise ValueError(f"The parameter 'laws' must hold a (front, rear) pair of TireLaw per run; "
                             f"run {b} holds {pair!r}.")
        for w, law in enumerate(pair):
            for k in out:
                out[k][b, w] = getattr(law, k)
    return out


def linear_parts(model: halfcar.Model, outputs, k_ref=(0.0, 0.0), c_ref=(0.0, 0.0)) -> dict:
    """The linear part of one half-car: its mounts and masses plus reference tires ``k_ref, c_ref``.

    Returns ``A0`` (2n, 2n) (the module notes' ``A0`` with ``W^T diag(k_ref) W`` and
    ``W^T diag(c_ref) W`` added to ``K0`` and ``C0``), ``B`` (2n, 2), ``Wxv`` (2n, 4) giving
    ``[x_w, x_w']`` from ``z``, the rows ``Rz`` (p, 2n), ``RF`` (p, 2) giving ``outputs @ q''`` from ``z``
    and the input ``F - P + k_ref x_w + c_ref x_w'``, the static loads ``P`` and ``k_ref, c_ref``.
    """
    cm = contact.from_halfcar([model])
    M, C0, K0, W = cm.M[0], cm.C0[0], cm.K0[0], cm.W[0]
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    kr, cr = np.asarray(k_ref, dtype=float), np.asarray(c_ref, dtype=float)
    A0 = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ (K0 + W.T @ (kr[:, None] * W)),
                                                  -Minv @ (C0 + W.T @ (cr[:, None] * W))]])
    B = np.vstack([np.zeros((n, 2)), Minv @ W.T])
    Z = np.zeros((n, 2))
    Wxv = np.hstack([np.vstack([W.T, Z]), np.vstack([Z, W.T])])
    O = np.asarray(outputs, dtype=float)
    return {"A0": A0, "B": B, "Wxv": Wxv, "Rz": O @ A0[n:], "RF": O @ B[n:], "P": cm.static_load[0],
            "k_ref": kr, "c_ref": cr}


def integrate(groups, lawa, ds, r, rd, road, fs, substeps, acc, window, order=None):
    """The ETD2 integration of :func:`simulate_runs_law` (see the module notes).

    ``groups``: list of (slice of runs, :func:`linear_parts` dict); runs sorted so each group is a slice.
    The groups are stacked on a leading axis (padded to the largest with copies of their first run, and a
    half-car of fewer coordinates, one without a seat among seated ones, with states that stay zero), so
    that one batched product serves them all. ``r, rd``: floor and right slope per road row, (nt + 1, R, 2);
    ``road`` (B,) row per run. Writes ``acc`` (B, p, nt) (row ``order[i]`` holds sorted run ``i``); returns
    the largest force over the window (B, 2) and the off samples (B,).
    """
    B, p_out, nt = acc.shape
    h = 1.0 / (fs * substeps)
    G, Bm = len(groups), max(sl.stop - sl.start for sl, _ in groups)
    pick = np.array([[min(sl.start + i, sl.stop - 1) for i in range(Bm)] for sl, _ in groups])  # (G, Bm)
    N = max(lp["A0"].shape[0] for _, lp in groups)
    mats = {k: [] for k in ("PhiX", "G0X", "G1X", "RzT", "RFT")}
    for _, lp in groups:
        Phi, G0, G1 = _substep_matrices(lp["A0"], lp["B"], h)
        Wxv = lp["Wxv"]
        # [z, x_w, x_w'] after a substep from z and the force: the state and the wheels in one product
        mats["PhiX"].append(np.hstack([_pad(Phi.T, N, N), _pad(Phi.T @ Wxv, N, 4)]))
        mats["G0X"].append(np.hstack([_pad(G0.T, 2, N), G0.T @ Wxv]))
        mats["G1X"].append(np.hstack([_pad(G1.T, 2, N), G1.T @ Wxv]))
        mats["RzT"].append(_pad(lp["Rz"].T, N, lp["Rz"].shape[0]))
        mats["RFT"].append(lp["RF"].T)
    PhiX, G0X, G1X, RzT, RFT = (np.stack(mats[k]) for k in ("PhiX", "G0X", "G1X", "RzT", "RFT"))
    law = _Law(*(lawa[k][pick] for k in ("K", "n", "C", "p")))
    dsg = ds[pick]  # (G, Bm, 2)
    Pg = np.stack([np.broadcast_to(lp["P"], (Bm, 2)) for _, lp in groups])
    kref = np.stack([lp["k_ref"] for _, lp in groups])[:, None, :]  # (G, 1, 2)
    cref = np.stack([lp["c_ref"] for _, lp in groups])[:, None, :]

    def s_of(zx):  # the reference tires' force in the linear part, moved to the input: -P + k x_w + c x_w'
        out = zx[..., N:N + 2] * kref
        out += zx[..., N + 2:] * cref
        out -= Pg
        return out

    rows = road[pick]
    win = window[pick]
    z = np.zeros((G, Bm, N + 4))  # [z, x_w, x_w']
    F = law.force(dsg + r[0, rows], rd[0, rows].copy())
    S = s_of(z)
    buf = np.empty((_BLOCK, G, Bm, p_out))
    fbuf = np.empty((_BLOCK, G, Bm, 2))
    fmax = np.zeros((G, Bm, 2))
    n_off = np.zeros((G, Bm), dtype=np.int64)
    kk = np.arange(nt)
    taus = [(i + 1) / substeps for i in range(substeps)]
    for k0 in range(0, nt, _BLOCK):
        L = min(_BLOCK, nt - k0)
        rb = r[k0:k0 + L + 1][:, rows] + dsg  # d_s + r at the block's samples, (L + 1, G, Bm, 2)
        sb = rd[k0:k0 + L + 1][:, rows]
        for j in range(L):
            k = k0 + j
            buf[j] = z[..., :N] @ RzT + (F + S) @ RFT
            fbuf[j] = F
            if k == nt - 1:
                break
            ra, rb1, sd = rb[j], rb[j + 1], sb[j]
            on = F > 0
            for tau in taus:
                rend = rb1 if tau == 1.0 else ra + tau * (rb1 - ra)
                zs = z[..., :N] @ PhiX
                zs += (F + S) @ G0X
                d1, dd1 = rend - zs[..., N:N + 2], sd - zs[..., N + 2:]
                F1 = law.force(d1, dd1)
                on1 = F1 > 0
                S1 = s_of(zs)
                dF = F1 - F
                if np.not_equal(on1, on).any():
                    sw = on1 != on
                    gi, bi = np.nonzero(sw.any(axis=2))
                    rbeg = ra[gi, bi] + (tau - 1.0 / substeps) * (rb1[gi, bi] - ra[gi, bi])
                    d0, dd0 = rbeg - z[gi, bi, N:N + 2], sd[gi, bi] - z[gi, bi, N + 2:]
                    a_ = tuple(v if np.ndim(v) == 0 else v[gi, bi] for v in (law.K, law.n, law.C, law.p))
                    alpha, beta = _switch_moments(
                        d0, dd0, F[gi, bi], d1[gi, bi], dd1[gi, bi], F1[gi, bi], _candidate(d0, dd0, *a_),
                        _candidate(d1[gi, bi], dd1[gi, bi], *a_), on[gi, bi], a_[2], a_[3])
                    swi = sw[gi, bi]
                    corr = np.where(swi, alpha, F[gi, bi]) - F[gi, bi]
                    zs[gi, bi] += np.einsum("si,sij->sj", corr, G0X[gi])
                    dF[gi, bi] = np.where(swi, beta, dF[gi, bi])
                dF += S1
                dF -= S
                zs += dF @ G1X
                z = zs
                S = s_of(z)
                F = law.force(rend - z[..., N:N + 2], sd - z[..., N + 2:])
                on = F > 0
            # the right limit at the next sample: the slope of the next interval
            sd1 = sb[j + 1]
            if np.any(sd1 != sd):
                F = law.force(rb1 - z[..., N:N + 2], sd1 - z[..., N + 2:])
        kw = kk[k0:k0 + L]
        inside = (kw >= win[..., :1]) & (kw < win[..., 1:])  # (G, Bm, L)
        fb = fbuf[:L].transpose(1, 2, 3, 0)  # (G, Bm, 2, L)
        np.maximum(fmax, np.where(inside[:, :, None, :], fb, 0.0).max(axis=3), out=fmax)
        n_off += (inside & ~(fb > 0).all(axis=2)).sum(axis=2)
        for g, (sl, _) in enumerate(groups):
            cnt = sl.stop - sl.start
            dest = sl if order is None else order[sl]  # the runs' rows of acc
            acc[dest, :, k0:k0 + L] = buf[:L, g, :cnt].transpose(1, 2, 0)
    keep = np.concatenate([np.arange(sl.stop - sl.start) + g * Bm for g, (sl, _) in enumerate(groups)])
    return fmax.reshape(G * Bm, 2)[keep], n_off.reshape(G * Bm)[keep]


def simulate_runs_law(params: list, laws: Sequence, spec: track.TrackSpec, speeds, fs: float, radii, *,
                      rigid: bool = False, edges=None, floors=None, nt: int | None = None, out=None,
                      method: str = "auto", substeps: int = SUBSTEPS, rows=("seat", "com")) -> TrackResponse:
    """Runs over the track with tires of any :class:`~forkride.tirelaw.TireLaw`, one half-car per run.

    Parameters
    ----------
    params : list of HalfCarParams
        One per run: the body, mount and wheel masses, geometry and seat. Their tire constants
        ``k_wf, c_wf, k_wr, c_wr`` are used only where the laws are all linear (and are then replaced by
        the laws' ``K, C``); :func:`tangent_params` gives the laws' tangent values.
    laws : sequence of (TireLaw, TireLaw)
        Front and rear law per run.
    spec, speeds, fs, radii, rigid, edges, floors, nt, out, rows
        As :func:`forkride.ride.contact.simulate_runs`.
    method : {"auto", "integrate"}
        ``auto``: today's exact solver where every law is linear, else the integrator; ``integrate``:
        the integrator always (to check it against the exact solver).
    substeps : int
        Integrator substeps per sample interval (default :data:`SUBSTEPS`).

    Returns
    -------
    TrackResponse
        Seat and body accelerations (m/s^2), largest tire forces (N) and lift-off share over each run's
        window, as :func:`forkride.ride.contact.simulate_runs`.
    """
    if len(params) != len(speeds) or len(laws) != len(params):
        raise ValueError("The parameters 'params', 'laws' and 'speeds' must have one entry per run.")
    if method not in ("auto", "integrate"):
        raise ValueError(f"The parameter 'method' must be 'auto' or 'integrate', got {method!r}.")
    if int(substeps) != substeps or substeps < 1:
        raise ValueError(f"The parameter 'substeps' must be an integer >= 1, got {substeps!r}.")
    lawa = law_arrays(laws)
    if method == "auto" and np.all(lawa["n"] == 1.0) and np.all(lawa["p"] == 0.0):
        lin = [p.with_tires(k_wf=fl.K, c_wf=fl.C, k_wr=rl.K, c_wr=rl.C) for p, (fl, rl) in zip(params, laws)]
        return contact.simulate_runs(lin, spec, speeds, fs, radii, rigid=rigid, edges=edges, floors=floors, nt=nt,
                                     out=out, rows=rows)
    p0 = params[0]
    runs = track.build_runs(spec, speeds, fs, p0.wheelbase_m, radii, edges=edges, floors=floors, nt=nt)
    B, nt = len(params), runs.r.shape[2]
    acc = np.empty((B, 2, nt)) if out is None else out
    if acc.shape != (B, 2, nt):
        raise ValueError(f"The parameter 'out' must have shape {(B, 2, nt)}, got {acc.shape}.")
    # runs grouped by their half-car without tires (the tire constants of params play no part)
    keys, parts = [], {}
    for p in params:
        bare = p.with_tires(k_wf=1.0, c_wf=0.0, k_wr=1.0, c_wr=0.0)
        keys.append(bare)
        if bare not in parts:
            mdl = halfcar.build(bare, rigid)
            Y = halfcar.output_rows(mdl, rows)  # the evaluation point (seat), centre of mass
            parts[bare] = (mdl, Y)
    uniq = list(parts)
    gid = np.array([uniq.index(k) for k in keys])
    order = np.argsort(gid, kind="stable")
    lawo = {k: v[order] for k, v in lawa.items()}
    P = np.array([halfcar.static_tire_loads_n(keys[b]) for b in order])
    ds = (P / lawo["K"]) ** (1.0 / lawo["n"])
    kt = lawo["n"] * lawo["K"] * ds ** (lawo["n"] - 1.0)  # tangent stiffness and damping at the static loads
    ct = lawo["C"] * ds ** lawo["p"]
    groups, lo = [], 0
    for g, key in enumerate(uniq):
        sl = slice(lo, lo + int(np.count_nonzero(gid == g)))
        mdl, Y = parts[key]
        groups.append((sl, linear_parts(mdl, Y, np.median(kt[sl], axis=0), np.median(ct[sl], axis=0))))
        lo = sl.stop
    # floor rows padded by linear extrapolation, with the right slope of every interval, (nt + 1, R, 2)
    rr = runs.r
    rp = np.concatenate([rr, rr[:, :, -1:] + (rr[:, :, -1:] - rr[:, :, -2:-1])], axis=2)
    rdp = np.diff(rp, axis=2) * fs
    rdp = np.concatenate([rdp, rdp[:, :, -1:]], axis=2)
    fmax, n_off = integrate(groups, lawo, ds, np.ascontiguousarray(rp.transpose(2, 0, 1)),
                            np.ascontiguousarray(rdp.transpose(2, 0, 1)), runs.road[order], fs, int(substeps),
                            acc, runs.window[order], None if np.all(order == np.arange(B)) else order)
    inv = np.empty(B, dtype=np.int64)
    inv[order] = np.arange(B)
    span = np.maximum(runs.window[:, 1] - runs.window[:, 0], 1)
    return TrackResponse(seat_acc=acc[:, 0], com_acc=acc[:, 1], force_max=fmax[inv], lift_off=n_off[inv] / span,
                         window=runs.window, fs=float(fs), speeds=runs.speeds)
