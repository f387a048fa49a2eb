"""Parametric study of the tires' influence (paper section 4, Figs 12-13) and k x c comfort maps.

The comfort map evaluates the exact periodic steady state harmonic by harmonic: for each design point
and harmonic the 4 x 4 complex system of Eq. 15 is solved in one batched ``np.linalg.solve``, and the
weighted r.m.s. follows from Parseval, ``a_w = sqrt(1/2 sum |W(f_n) A_n|^2)``, with no time series.
"""

from __future__ import annotations

import numpy as np

from forkride.evaluate.iso2631 import harmonic_a_w
from forkride.ride import halfcar, modal
from forkride.ride.solvers import harmonic_solve


def scaled_tires(p: halfcar.HalfCarParams, k_factor: float = 1.0, c_factor: float = 1.0):
    """Both tires' stiffness and/or damping scaled by one factor (paper section 4: "for both the front
    and the rear tires")."""
    return p.with_tires(k_wf=p.k_wf * k_factor, k_wr=p.k_wr * k_factor,
                        c_wf=p.c_wf * c_factor, c_wr=p.c_wr * c_factor)


def _condensed_body_solve(M, K0, C0, dK, dC, f, w, k, c):
    """Body amplitudes ``[theta, x_b]`` with the wheel coordinates condensed out exactly.

    ``Z = K0 + k dK - w^2 M + j w (C0 + c dC)``; coordinates 2.. (the wheels of the 4-DOF model) couple
    only to the body (their block of Eq. 15 is diagonal), so ``x_W = (f_W - Z_WB x_B) / diag(Z_WW)``
    and the 2 x 2 Schur complement is solved in closed form, elementwise over points and harmonics.
    Shapes: k, c (P, 1); w (N,); f (P, N, n). Returns (P, N, 2).
    """
    n = M.shape[0]
    iw = 1j * w

    def Z(i, j):
        z = K0[i, j] - w**2 * M[i, j] + iw * C0[i, j]
        if dK[i, j] == 0.0 and dC[i, j] == 0.0:
            return z  # entries the tires do not touch stay (N,): broadcast, not recomputed per point
        return z + k * dK[i, j] + iw * (c * dC[i, j])

    S = [[Z(a, b) for b in range(2)] for a in range(2)]
    g = [f[..., 0], f[..., 1]]
    for j in range(2, n):
        zjj = Z(j, j)
        zbj = [Z(0, j), Z(1, j)]
        zjb = [Z(j, 0), Z(j, 1)]
        for a in range(2):
            g[a] = g[a] - zbj[a] * f[..., j] / zjj
            for b in range(2):
                S[a][b] = S[a][b] - zbj[a] * zjb[b] / zjj
    det = S[0][0] * S[1][1] - S[0][1] * S[1][0]
    return np.stack([(g[0] * S[1][1] - S[0][1] * g[1]) / det, (S[0][0] * g[1] - S[1][0] * g[0]) / det], axis=-1)


def kc_map(p: halfcar.HalfCarParams, road, k_front_n_per_m, c_front_n_s_per_m,
           weighting: str = "Wk", rigid: bool = False, method: str = "condensed",
           chunk_points: int = 250) -> dict:
    """Seat a_w of the periodic steady state over a grid of tire stiffness and damping.

    Parameters
    ----------
    p : HalfCarParams
        The truck and its reference tires.
    road : HarmonicRoad
    k_front_n_per_m, c_front_n_s_per_m : array_like
        Grid axes: the *front* tire's stiffness and damping. The rear tire is scaled by the same
        factor (``k_wr = k * k_wr0 / k_wf0``, likewise c), as the paper's sweeps scale both tires.
    weighting : str
    rigid : bool
        Use the rigid-mount limit model.
    method : {"condensed", "solve"}
        ``"solve"``: one batched ``np.linalg.solve`` of the full n x n system of Eq. 15 per point and
        harmonic. ``"condensed"`` (default): the same equations with the wheel coordinates eliminated
        exactly and the 2 x 2 body system solved in closed form, elementwise; identical to rounding
        and several times faster (no per-matrix overhead).
    chunk_points : int
        Design points per batch (bounds memory: points x harmonics x a few complex arrays).

    Returns
    -------
    dict
        ``k_n_per_m`` (nk,), ``c_n_s_per_m`` (nc,), ``k_rear_n_per_m``, ``c_rear_n_s_per_m``,
        ``a_w_m_s2`` (nk, nc) seat weighted r.m.s., ``com_a_w_m_s2`` (nk, nc) at the centre of mass.
    """
    k = np.asarray(k_front_n_per_m, dtype=float).ravel()
    c = np.asarray(c_front_n_s_per_m, dtype=float).ravel()
    if k.size == 0 or np.any(~np.isfinite(k)) or np.any(k <= 0):
        raise ValueError("The parameter 'k_front_n_per_m' must hold finite stiffnesses > 0 N/m.")
    if c.size == 0 or np.any(~np.isfinite(c)) or np.any(c < 0):
        raise ValueError("The parameter 'c_front_n_s_per_m' must hold finite dampings >= 0 N s/m.")
    if method not in ("condensed", "solve"):
        raise ValueError(f"The parameter 'method' must be 'condensed' or 'solve', got {method!r}.")
    rk = p.k_wr / p.k_wf
    rc = p.c_wr / p.c_wf if p.c_wf > 0 else 1.0
    # The tires act on the wheel coordinates only: K = K_0 + T' diag(0, 0, k_wf, k_wr) T (Eq. 15), and
    # likewise C and b, so the batch is K_0 + k dK with K_0 the reference model minus its tire terms.
    ref = halfcar.build(p, rigid)
    T = ref.T
    Ef, Er = np.zeros((4, 4)), np.zeros((4, 4))
    Ef[2, 2] = Er[3, 3] = 1.0
    dKf, dKr = T.T @ Ef @ T, T.T @ Er @ T
    K0 = ref.K - (p.k_wf * dKf + p.k_wr * dKr)
    C0 = ref.C - (p.c_wf * dKf + p.c_wr * dKr)
    M = ref.M
    dK = dKf + rk * dKr
    dC = dKf + rc * dKr
    bk, bc = np.zeros((4, 4)), np.zeros((4, 4))  # columns: [r_f', r_r', r_f, r_r]
    bk[2, 2], bk[3, 3] = 1.0, rk
    bc[2, 0], bc[3, 1] = 1.0, rc
    db_k, db_c = T.T @ bk, T.T @ bc
    kk, cc = np.meshgrid(k, c, indexing="ij")
    kf, cf = kk.ravel(), cc.ravel()
    P = road.phasors()
    w = road.omegas
    U = np.concatenate([1j * w[:, None] * P, P], axis=-1)  # (N, 4)
    fk, fc = U @ db_k.T, U @ db_c.T  # (N, n) force per unit k and per unit c
    d = p.seat_offset_m
    seat = np.empty(kf.size)
    com = np.empty(kf.size)
    for s in range(0, kf.size, chunk_points):  # bounded memory; each chunk is one vectorised solve
        ks, cs = kf[s:s + chunk_points, None], cf[s:s + chunk_points, None]
        if method == "condensed":
            f = ks[..., None] * fk + cs[..., None] * fc
            X = _condensed_body_solve(M, K0, C0, dK, dC, f, w, ks, cs)  # (P, N, 2)
        else:
            Q = harmonic_solve(M, C0 + cs[..., None] * dC, K0 + ks[..., None] * dK,
                               ks[..., None] * db_k + cs[..., None] * db_c, w, P)
            X = Q[..., :2]
        # rows 0, 1 of T are [theta, x_b] in both models
        seat[s:s + chunk_points] = harmonic_a_w(-(w**2) * (X[..., 1] + d * X[..., 0]), w, weighting)
        com[s:s + chunk_points] = harmonic_a_w(-(w**2) * X[..., 1], w, weighting)
    return {
        "k_n_per_m": k, "c_n_s_per_m": c,
        "k_rear_n_per_m": k * rk, "c_rear_n_s_per_m": c * rc,
        "a_w_m_s2": seat.reshape(kk.shape), "com_a_w_m_s2": com.reshape(kk.shape),
        "a_w_axes": ["k_n_per_m", "c_n_s_per_m"], "weighting": weighting,
        "rear_scaling": "rear tire scaled with the front by the same factor (reference rear/front ratio)",
    }


def _sweep(p, rd, t, solver, factors, kind, rigid):
    """The sweep's time series ``{column: values}`` and its summary ``{column: [one value per factor]}``."""
    from forkride.ride import solvers

    cols = {"t_s": t}
    rows = []
    for fac in factors:  # three factors (paper Figs 12-13): one solve each
        q = scaled_tires(p, k_factor=fac if kind == "k" else 1.0, c_factor=fac if kind == "c" else 1.0)
        m = halfcar.build(q, rigid)
        if solver == "steady_state":
            sol = solvers.steady_state(m, rd, t)
            Q = sol["Q"]
        else:
            sol = solvers.from_rest_harmonic(m, rd, t)
            Q = harmonic_solve(m.M, m.C, m.K, m.b, rd.omegas, rd.phasors())
        out = modal.outputs(q, sol["x"], sol["xd"], sol["xdd"], sol["r"], sol["rd"])
        cols[f"com_acc_{kind}x{fac:g}_m_s2"] = out["body_com_acc"]
        rows.append({
            "factor": float(fac),
            "k_front_n_per_m": q.k_wf, "k_rear_n_per_m": q.k_wr,
            "c_front_n_s_per_m": q.c_wf, "c_rear_n_s_per_m": q.c_wr,
            "com_a_w_m_s2": float(harmonic_a_w(modal.point_harmonics(m, Q, rd.omegas, 0.0), rd.omegas)),
            "seat_a_w_m_s2": float(harmonic_a_w(modal.point_harmonics(m, Q, rd.omegas, q.seat_offset_m),
                                                rd.omegas)),
            "com_peak_abs_m_s2": float(np.max(np.abs(out["body_com_acc"]))),
        })
    return cols, {key: [r[key] for r in rows] for key in rows[0]} if rows else {}


def parametric_study(vehicle, front: dict, rear: dict, road, analysis, parametric,
                     load_case: str = "unloaded", tables: str = "pandas") -> dict:
    """The paper's tire stiffness and damping sweeps (section 4, Figs 12-13) and a k x c comfort map.

    Parameters
    ----------
    vehicle, road, analysis : forkride.study.Vehicle, Road, Analysis (or their config.yaml mappings)
        Sections of the study, as for :func:`forkride.ride.paper.simulate`.
    front, rear : dict
        The tires the sweeps start from.
    parametric : forkride.study.Parametric (or its mapping)
        ``stiffness_factors``, ``damping_factors``, ``map_points``, ``map_k_range_n_per_m``,
        ``map_c_range_n_s_per_m``.
    load_case : str
        The paper studies the unloaded truck.
    tables : {"pandas", "dict"}
        The sweeps and summaries as DataFrames, or as ``{column: values}`` dicts (the same columns, in
        the same order: what the workflow's job writes, without importing pandas).

    Returns
    -------
    dict
        ``stiffness_sweep``, ``damping_sweep``: tables of t_s and one body CoM acceleration column
        per factor (both tires scaled together); ``stiffness_summary``, ``damping_summary``: tables
        of factor, tire constants and steady-state a_w (CoM and seat) per factor; ``kc_map``: dict of
        ``k_n_per_m``, ``c_n_s_per_m`` (front tire axes; the rear tire scaled by the same factor),
        ``a_w_m_s2`` seat grid (nk, nc).
    """
    from forkride.ride import road as road_mod
    from forkride.study import Analysis, Parametric, Road

    if tables not in ("pandas", "dict"):
        raise ValueError(f"The parameter 'tables' must be 'pandas' or 'dict', got {tables!r}.")
    s, road, par = Analysis.coerce(analysis), Road.coerce(road), Parametric.coerce(parametric)
    p = halfcar.params_from_config(vehicle, load_case, front, rear)
    rd = road_mod.from_config(road, p.wheelbase_m, front, rear)
    t = np.arange(s.n) / s.fs_hz
    kf, cf = np.asarray(par.stiffness_factors), np.asarray(par.damping_factors)
    (klo, khi), (clo, chi), n = par.map_k_range_n_per_m, par.map_c_range_n_s_per_m, par.map_points
    ks, ksum = _sweep(p, rd, t, s.solver, kf, "k", s.rigid_mount)
    cs, csum = _sweep(p, rd, t, s.solver, cf, "c", s.rigid_mount)
    kc = kc_map(p, rd, np.linspace(klo, khi, n), np.linspace(clo, chi, n), rigid=s.rigid_mount)
    kc["load_case"] = load_case
    if tables == "pandas":
        import pandas as pd

        ks, ksum, cs, csum = (pd.DataFrame(x) for x in (ks, ksum, cs, csum))
    return {"stiffness_sweep": ks, "damping_sweep": cs, "stiffness_summary": ksum,
            "damping_summary": csum, "kc_map": kc}
