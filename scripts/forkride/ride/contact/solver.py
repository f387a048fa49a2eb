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
over runs and configurations gives the exact one-step transition of each; free flight, with a
singular stiffness, needs nothing special. Inside a step the same exponential is evaluated as its
Taylor series ``sum_j tau^j F^j z / j!`` (8 to 64 terms, the fewest that reproduce ``expm(F h)`` to
1e-13 for that run and configuration, decided on first use; otherwise ``expm`` per evaluation). A
switch inside a step is found as a sign change of ``g_w`` between the step's ends and located by
safeguarded Newton iterations on that exact intra-step solution (``g_w`` is then a polynomial in
tau; to ~1e-13 of the step); the rest of the step is propagated exactly in the new configuration
(:mod:`forkride.ride.contact.events`; the chunks: :mod:`forkride.ride.contact.chunk`).

Scheme: time is processed in chunks of samples, each in rounds. In a round every pending run is
propagated speculatively from its start sample to the chunk's end in the configuration in force at
its start: the all-on configuration in modal coordinates (one complex multiply-add per step,
vectorised over runs, or the free decay in closed form on a flat floor; it must be diagonalisable),
the others with their exact one-step transition (on a flat floor in closed form from its powers,
formed once per run and configuration). The contact condition is then checked at every
sample (both one-sided limits of ``r'``). A run whose configuration holds to the chunk's end is
done; otherwise it keeps its samples up to the first violation, the switch is located inside that
step (or taken at the sample, where only the slope jumps), and the run starts the next round from
there. All the runs that switch in a round are located together (both groups,
:mod:`forkride.ride.contact.rounds`). Switches are detected from the signs of ``g`` at the ends of
each step: a contact that separates and re-contacts (or the reverse) entirely within one sample
interval is not seen. An all-on run on a flat floor whose modal amplitudes bound ``k d`` and the
candidate force above zero to the chunk's end needs no check: its outputs are taken in closed form
and its state is formed as the checked path forms it (:mod:`forkride.ride.contact.free`); it starts
the next chunk on without a check either.

Energy: the force falls to zero at separation while ``d > 0`` (the damper cancels the spring), so
the spring energy ``k d^2 / 2`` still in the tire at that instant leaves the model with it (the tire
is massless); touchdown at ``d = 0`` exchanges nothing. Over a bounce, the drop energy equals the
damper's ``integral of c d'^2`` plus these separation terms plus the final energy.

Cost: a chunk costs one pass per round over its remaining samples, and the rounds are as many as
the most switches any run has in it: a batch whose runs bounce often pays several passes per chunk
(the runs proven in contact cost one closed-form product per chunk).

Sample convention
-----------------
Acceleration, tire force and contact state at sample ``t_k`` are right limits ``t_k+``: they use
the road slope of the interval ``[t_k, t_k+1]`` (the last sample uses the slope of the last
interval) and the configuration in force just after ``t_k``. The state ``q, q'`` is continuous.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace
from typing import Sequence

import numpy as np

from forkride.contracts import STANDARD_GRAVITY
from forkride.ride.contact.chunk import CHUNK, FlatPowers, Modal
from forkride.ride.contact.events import System
from forkride.ride.contact.rounds import initial_config, rounds

G = STANDARD_GRAVITY  # m/s^2, for the static tire loads of :func:`from_halfcar`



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
    force : ndarray, shape (B, m, nt) or None
        Total tire force, N (compression positive, 0 when off); None with ``histories=False``.
    in_contact : ndarray of bool, shape (B, m, nt) or None
    off_fraction : ndarray, shape (B,)
        Share of the samples of each run's window where any contact is off.
    force_max : ndarray, shape (B, m)
        Largest tire force over each run's window, N.
    n_switches : ndarray of int, shape (B,)
        Contact changes (separations plus touchdowns, all contacts).
    q, qd : ndarray, shape (B, n, nt) or None
        Only with ``keep_states=True``.
    fs : float
    """

    acc: np.ndarray
    force: np.ndarray | None
    in_contact: np.ndarray | None
    off_fraction: np.ndarray
    force_max: np.ndarray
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



def simulate(model: ContactModel, r, fs: float, *, road=None, outputs=None, q0=None, qd0=None,
             keep_states: bool = False, window=None, histories: bool = True, out=None) -> ContactResponse:
    """Response of the unilateral-contact model to the sampled road ``r`` (FOH), exact per configuration.

    Parameters
    ----------
    model : ContactModel
    r : array_like, shape (R, m, nt)
        Floor height under each contact at ``t_k = k / fs`` (the caller delays the rear input), m.
        One row per run (R = B), one for all (R = 1), or a table of distinct floors with ``road``.
    fs : float
        Sample rate, Hz.
    road : array_like of int, shape (B,), optional
        Row of ``r`` under each run (runs that share a floor share its row).
    outputs : array_like, shape (B or 1, p, n), optional
        Rows applied to ``q''`` (default: identity, all coordinates).
    q0, qd0 : array_like, shape (B or 1, n), optional
        Initial state (default 0: static equilibrium at rest).
    keep_states : bool
        Also return ``q, q'`` histories (small batches).
    window : array_like of int, shape (B, 2), optional
        Start and end sample (end exclusive) of each run's window for ``off_fraction`` and ``force_max``
        (default: the whole record).
    histories : bool
        Return the force and contact histories (False: only their summaries over the window).
    out : ndarray, shape (B, p, nt), optional
        Array (or view) to hold ``acc``: lets a caller reuse one buffer over many batches.

    Returns
    -------
    ContactResponse
    """
    if not (np.isfinite(fs) and fs > 0):
        raise ValueError(f"The parameter 'fs' must be a finite number > 0 Hz, got {fs!r}.")
    n, m = model.n, model.m
    r = np.asarray(r, dtype=float)
    if r.ndim != 3 or r.shape[1] != m or r.shape[2] < 2:
        raise ValueError(f"The parameter 'r' must have shape (R, {m}, nt >= 2), got {r.shape}.")
    O = np.eye(n)[None] if outputs is None else np.asarray(outputs, dtype=float)
    if O.ndim == 2:
        O = O[None]
    if O.ndim != 3 or O.shape[2] != n:
        raise ValueError(f"The parameter 'outputs' must have shape (B or 1, p, {n}), got {O.shape}.")
    R, nt = r.shape[0], r.shape[2]
    if road is None:
        B = max(model.batch, R, O.shape[0])
        if R not in (1, B):
            raise ValueError(f"The parameter 'r' has batch size {R}, expected 1 or {B} (or give 'road').")
        road = np.zeros(B, dtype=np.int64) if R == 1 else np.arange(B)
    else:
        road = np.asarray(road, dtype=np.int64).ravel()
        B = road.size
        if model.batch not in (1, B) or np.any((road < 0) | (road >= R)):
            raise ValueError(f"The parameter 'road' must hold one row of 'r' (0..{R - 1}) per run of the model.")
    if O.shape[0] not in (1, B):
        raise ValueError(f"The parameter 'outputs' has batch size {O.shape[0]}, expected 1 or {B}.")
    win = np.array([[0, nt]] * B) if window is None else np.asarray(window, dtype=np.int64).reshape(B, 2)
    p = O.shape[1]
    O = np.broadcast_to(O, (B, p, n))
    sysm = System(model, B, 1.0 / fs, O)
    mod = Modal(sysm, O, keep_states)

    # Floor padded by linear extrapolation of the last interval; slope of each interval [t_k, t_k+1].
    rp = np.concatenate([r, r[:, :, -1:] + (r[:, :, -1:] - r[:, :, -2:-1]) * np.arange(1, 3)], axis=2)
    rdp = np.diff(rp, axis=2) * fs  # (R, m, nt + 1)

    x = np.zeros((B, 2 * n))
    if q0 is not None:
        x[:, :n] = np.broadcast_to(np.asarray(q0, dtype=float), (B, n))
    if qd0 is not None:
        x[:, n:] = np.broadcast_to(np.asarray(qd0, dtype=float), (B, n))

    acc = np.empty((B, p, nt)) if out is None else out
    if acc.shape != (B, p, nt):
        raise ValueError(f"The parameter 'out' must have shape {(B, p, nt)}, got {acc.shape}.")
    force = np.empty((B, m, nt)) if histories else None
    contact = np.empty((B, m, nt), dtype=bool) if histories else None
    qs = np.empty((B, n, nt)) if keep_states else None
    qds = np.empty((B, n, nt)) if keep_states else None
    nsw = np.zeros(B, dtype=np.int64)
    n_off = np.zeros(B, dtype=np.int64)
    fmax = np.zeros((B, m))
    # the batch's model, outputs and per-run state, for :func:`forkride.ride.contact.rounds.rounds`
    a = SimpleNamespace(sysm=sysm, mod=mod, fp=FlatPowers(sysm), B=B, m=m, n=n, p=p, R=R, road=road, acc=acc,
                        qs=qs, qds=qds, keep_states=keep_states, histories=histories, x=x, nsw=nsw, fmax=fmax, win=win,
                        s_modal=np.zeros((B, mod.ns), dtype=complex),  # modal state of the runs carried all on
                        modal_ok=np.zeros(B, dtype=bool),  # s_modal holds the state (carried across chunks)
                        stay=np.zeros(B, dtype=bool))  # all on at the chunk's end, proven by a bound
    a.last = initial_config(a, np.concatenate([rp[:, :, 0], rdp[:, :, 0], np.ones((R, 1))], axis=1)[:, None])
    L = CHUNK
    win_lo, win_hi = int(win[:, 0].max()), int(win[:, 1].min())  # chunks inside both need no window masks
    for k0 in range(0, nt, L):
        Lc = min(L, nt - k0)
        # inputs u_k = [r_k, r'_k (right), 1] of the chunk's samples k0..k0+Lc, (R, Lc + 1, 2m + 1)
        U = np.concatenate([rp[:, :, k0:k0 + Lc + 1], rdp[:, :, k0:k0 + Lc + 1], np.ones((R, 1, Lc + 1))],
                           axis=1).transpose(0, 2, 1)
        # floor not flat from sample j to the chunk end; slope jumps (left minus right slope) and where
        rough = np.flip(np.logical_or.accumulate(np.flip(np.abs(U[:, :, :2 * m]).max(axis=2) > 0, 1), 1), 1)
        jump = (rdp[:, :, k0 - 1:k0 + Lc] if k0 else np.concatenate([rdp[:, :, :1], rdp[:, :, :Lc]], axis=2)) \
            - rdp[:, :, k0:k0 + Lc + 1]  # (R, m, Lc + 1)
        jumps = np.any(jump != 0, axis=1)  # (R, Lc + 1)
        f_c, on_c = rounds(a, k0, Lc, U, rough, jumps, jump)
        # the chunk's summaries over each run's window, and its histories
        sel = np.flatnonzero(~a.fskip)
        if k0 >= win_lo and k0 + Lc <= win_hi:  # the chunk lies inside every run's window
            if sel.size == B:
                n_off += np.count_nonzero(~on_c.all(axis=1), axis=1)
                np.maximum(fmax, f_c.max(axis=2), out=fmax)
            elif sel.size:
                n_off[sel] += np.count_nonzero(~on_c[sel].all(axis=1), axis=1)
                fmax[sel] = np.maximum(fmax[sel], f_c[sel].max(axis=2))
        else:
            kk = k0 + np.arange(Lc)
            inside = (kk >= win[sel, :1]) & (kk < win[sel, 1:])  # (S, Lc)
            n_off[sel] += (inside & ~on_c[sel].all(axis=1)).sum(axis=1)
            fmax[sel] = np.maximum(fmax[sel], np.where(inside[:, None, :], f_c[sel], 0.0).max(axis=2))
        if histories:
            force[:, :, k0:k0 + Lc] = f_c
            contact[:, :, k0:k0 + Lc] = on_c
    span = np.maximum(win[:, 1] - win[:, 0], 1)
    return ContactResponse(acc=acc, force=force, in_contact=contact, off_fraction=n_off / span, force_max=fmax,
                           n_switches=nsw, q=qs, qd=qds, fs=float(fs))
