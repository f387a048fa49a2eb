"""Reference solution of the progressive-tire half-car by ``scipy.integrate.solve_ivp``, for checks.

The model of :mod:`forkride.ride.law.integrator`, written again from its equations of motion::

    M q'' + C0 q' + K0 q = W^T (F - P),   F_w = sigma_w (K_w d_w^n_w + C_w d_w^p_w d_w')

integrated with a high-order method at tight tolerances, interval by interval between the samples where
the floor's slope changes (first-order hold: the right-hand side is smooth inside each interval), and
with a terminal event at each contact switch, after which the integration restarts with the contact
state ``sigma`` flipped: a tire in contact leaves when ``g = min(K sd^n, K sd^n + C |d|^p d')`` falls to
zero, one off the floor touches when it rises through zero (``sd^n = sign(d) |d|^n``). Seconds per run:
for tests on a few short runs, not for the ranking.

A tire may also be any law with ``spring_force(d)`` (the elastic part, N, for ``d >= 0``),
``unclipped_force(d, d')`` (elastic plus dissipative before the push-only clip) and
``static_deflection_m(load)``: a tire outside the family ``K d^n + C d^p d'``, for truths the ranking
model cannot give.
"""

from __future__ import annotations

import numpy as np
import scipy.integrate

from forkride.ride import contact, halfcar
from forkride.tirelaw import TireLaw

__all__ = ["reference_run"]


def reference_run(params: halfcar.HalfCarParams, laws: tuple[TireLaw, TireLaw], r, fs: float, *,
                  rigid: bool = False, method: str = "DOP853", rtol: float = 1e-10, atol: float = 1e-13) -> dict:
    """One run of the progressive-tire half-car by ``solve_ivp`` with contact events.

    Parameters
    ----------
    params : HalfCarParams
        The truck (its tire constants play no part).
    laws : (TireLaw, TireLaw)
        Front and rear tire (or laws outside the family: module docstring).
    r : array_like, shape (2, nt)
        Floor height under the front and rear wheel at ``t_k = k / fs`` (first-order hold), m.
    fs : float
        Sample rate, Hz.
    rigid : bool
        Rigid-mount limit model.
    method, rtol, atol
        Passed to ``solve_ivp`` (atol on the state, m and m/s).

    Returns
    -------
    dict
        ``acc`` (2, nt): seat and centre-of-mass acceleration, m/s^2; ``force`` (2, nt): tire forces, N;
        both right limits at the samples; ``switches``: contact changes.
    """
    mdl = halfcar.build(params, rigid)
    cm = contact.from_halfcar([mdl])
    M, C0, K0, W, P = cm.M[0], cm.C0[0], cm.K0[0], cm.W[0], cm.static_load[0]
    Y = np.stack([mdl.T[1] + params.seat_offset_m * mdl.T[0], mdl.T[1]])
    family = all(isinstance(law, TireLaw) for law in laws)
    if family:
        K = np.array([laws[0].K, laws[1].K])
        nn = np.array([laws[0].n, laws[1].n])
        C = np.array([laws[0].C, laws[1].C])
        pp = np.array([laws[0].p, laws[1].p])
        ds = (P / K) ** (1.0 / nn)
    else:
        ds = np.array([float(law.static_deflection_m(w)) for law, w in zip(laws, P)])
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    r = np.asarray(r, dtype=float)
    nt = r.shape[1]
    t = np.arange(nt) / fs
    rd = np.diff(r, axis=1) * fs
    rd = np.concatenate([rd, rd[:, -1:]], axis=1)  # right slope; the last sample: the last interval's

    def kin(s, tt, kseg):
        d = ds + r[:, kseg] + (tt - t[kseg]) * rd[:, kseg] - W @ s[:n]
        return d, rd[:, kseg] - W @ s[n:]

    def law_force(d, dd):
        if not family:
            return np.array([float(law.unclipped_force(x, v)) for law, x, v in zip(laws, d, dd)])
        dp = np.maximum(d, 0.0)
        return K * dp**nn + C * dp**pp * dd

    def g_fun(d, dd):
        ad = np.abs(d)
        if not family:
            el = np.array([float(law.spring_force(x)) for law, x in zip(laws, ad)])
            diss = np.array([float(law.unclipped_force(x, v)) for law, x, v in zip(laws, ad, dd)]) - el
            sp = np.sign(d) * el
            return np.minimum(sp, sp + diss)
        sp = K * np.sign(d) * ad**nn
        return np.minimum(sp, sp + C * ad**pp * dd)

    def rhs(sig, kseg):
        def f(tt, s):
            d, dd = kin(s, tt, kseg)
            F = np.where(sig, law_force(d, dd), 0.0)
            return np.concatenate([s[n:], Minv @ (W.T @ (F - P) - C0 @ s[n:] - K0 @ s[:n])])
        return f

    def rule(s, tt, kseg):
        return g_fun(*kin(s, tt, kseg)) > 0

    breaks = list(np.flatnonzero(np.any(np.diff(rd[:, :-1], axis=1) != 0, axis=0)) + 1) + [nt - 1]
    s = np.zeros(2 * n)
    acc = np.empty((2, nt))
    force = np.empty((2, nt))
    switches = 0
    sig = rule(s, 0.0, 0)
    ka = 0

    def record(idx, states, sig, kseg):
        f = rhs(sig, kseg)
        for j, kk in enumerate(idx):
            acc[:, kk] = Y @ f(t[kk], states[:, j])[n:]
            d, dd = kin(states[:, j], t[kk], kseg)
            force[:, kk] = np.where(sig, np.maximum(law_force(d, dd), 0.0), 0.0)

    for kb in breaks:
        ta, tb = t[ka], t[kb]
        if ka > 0:
            new = rule(s, ta, ka)
            switches += int(np.count_nonzero(new != sig))
            sig = new
        while True:
            events = []
            for w in range(2):
                def ev(tt, y, w=w, kseg=ka):
                    return g_fun(*kin(y, tt, kseg))[w]
                ev.terminal = True
                ev.direction = -1.0 if sig[w] else 1.0
                events.append(ev)
            sol = scipy.integrate.solve_ivp(rhs(sig.copy(), ka), (ta, tb), s, method=method, rtol=rtol,
                                            atol=atol, events=events, dense_output=True)
            t_end = sol.t[-1]
            idx = np.flatnonzero((t >= ta) & (t < t_end))
            idx = idx[(idx >= ka) & (idx < kb)]
            if idx.size:
                record(idx, sol.sol(t[idx]), sig, ka)
            s = sol.y[:, -1]
            if sol.status == 1:
                w = next(i for i, te in enumerate(sol.t_events) if te.size)
                sig = sig.copy()
                sig[w] = ~sig[w]
                switches += 1
                ta = t_end
                continue
            break
        ka = kb
    record([nt - 1], s[:, None], rule(s, t[-1], nt - 1) if nt > 1 else sig, nt - 1)
    return {"acc": acc, "force": force, "switches": switches}
