"""The free decay of all-on runs on a flat floor, for :func:`forkride.ride.contact.simulate`.

On a flat floor (``r = r' = 0``) the all-on motion is ``s_j = phi^j s_0`` in modal coordinates
(:class:`forkride.ride.contact.chunk.Modal`), so ``k d`` and the candidate force of each contact are
their static values plus ``Re(sum_i C_i s_0,i phi_i^j)``, at most ``sum_i |C_i| |s_0,i|`` from them
(``|phi_i| < 1``). A run whose bound keeps both above zero (with a margin far above rounding) keeps every
contact on to the chunk's end: it needs no check, and its outputs are ``Re((C s_0) phi^j)`` in closed
form. Its forces are needed only for the histories, or where the bound does not keep them under the
largest force of the run's window so far. Its state at the chunk's end is formed exactly as
:func:`forkride.ride.contact.chunk.propagate_modal` forms it (``phi^j s_0``), so the trajectory is the
one of the checked path to the last bit.
"""

from __future__ import annotations

import numpy as np

from forkride.ride.contact.chunk import interleave, write_segment

MARGIN = 1e-9  # relative margin of the bounds over rounding


def free_runs(mod, idx, s0, st, fmax, win, k0, Lc, histories):
    """Which all-on runs (on a flat floor from their starts st) provably keep every contact on to the
    chunk's end, and which of those need their forces (histories, or not provably under ``fmax``)."""
    m = fmax.shape[1]
    b = (mod.Cabs[idx] @ np.abs(s0)[:, :, None])[:, :, 0]  # (S, 2m)
    P = mod.P[idx]
    safe = np.all(P - b > MARGIN * (P + b), axis=1)
    if histories:
        return safe, np.ones(idx.size, dtype=bool)
    bf, Pf, fm = b[:, m:], P[:, m:], fmax[idx]
    # s0 = 0: the force is exactly the static one
    below = ((bf == 0) & (Pf <= fm)) | (Pf + bf + MARGIN * (Pf + bf) <= fm)
    outside = (k0 + Lc <= win[idx, 0]) | (k0 + st >= win[idx, 1])
    return safe, ~(below.all(axis=1) | outside)


def free_group(a, idx, s0, s_start, need_f, k0, Lc, first_round):
    """Runs idx (all on, flat floor from their starts s0, proven by :func:`free_runs`) to the chunk's end.

    ``a`` holds the solver's arrays (see :func:`forkride.ride.contact.simulate`). Writes the outputs (and the
    forces where needed, the contact states, the state histories) and each run's state at the chunk's end; a
    run that needs no forces in a first round is marked in ``a.fskip`` (no force summary over this chunk);
    each run is marked in ``a.stay``: the bound holds at the chunk's end sample too (flat there,
    ``|phi| < 1``), so the run is on at the next chunk's start without a check.
    """
    mod, B, m, n = a.mod, a.B, a.m, a.n
    js = int(s0.min())
    rel, L = s0 - js, Lc - js
    # the whole batch at once (first round: every run's samples of the chunk are written by its group)
    whole = first_round and idx.size * 2 >= B
    if whole:
        s_all = np.zeros((B, mod.ns), dtype=complex)
        s_all[idx] = s_start
        P = mod.PP[:, :, :L]
        np.matmul(interleave(mod.Ca, s_all), P, out=a.acc[:, :, k0:k0 + L])
        if a.keep_states:
            xs = np.matmul(interleave(mod.V, s_all), P)
            a.qs[:, :, k0:k0 + L], a.qds[:, :, k0:k0 + L] = xs[:, :n], xs[:, n:]
        nf = np.flatnonzero(~need_f)
        a.fskip[idx[nf]] = True
        fi = np.flatnonzero(need_f)
        if fi.size:
            a.f_c[idx[fi]] = np.matmul(interleave(mod.Cf[idx[fi]], s_start[fi]), P[idx[fi]]) + mod.P[idx[fi], m:, None]
    else:
        if not rel.any():
            P = mod.PP[idx, :, :L]
        else:
            jj = np.maximum(np.arange(L)[None, :] - rel[:, None], 0)
            P = mod.PP[idx[:, None], :, jj].transpose(0, 2, 1)
        f = np.zeros((idx.size, m, L))
        fi = np.flatnonzero(need_f)
        if fi.size:
            f[fi] = np.matmul(interleave(mod.Cf[idx[fi]], s_start[fi]), P[fi]) + mod.P[idx[fi], m:, None]
        vals = [(a.acc, k0, np.matmul(interleave(mod.Ca[idx], s_start), P)), (a.f_c, 0, f)]
        if not first_round:
            vals.append((a.on_c, 0, np.ones((1, m, 1), dtype=bool)))
        if a.keep_states:
            xs = np.matmul(interleave(mod.V[idx], s_start), P)
            vals += [(a.qs, k0, xs[:, :n]), (a.qds, k0, xs[:, n:])]
        write_segment(vals, idx, rel, js, Lc, B)
    s_end = mod.phi_pow[L - rel, idx] * s_start  # as :func:`propagate_modal` forms it
    a.s_modal[idx] = s_end
    a.modal_ok[idx] = True
    a.x[idx] = mod.to_state(idx, s_end)
    a.st[idx] = Lc
    a.last[idx] = True
    a.stay[idx] = True
