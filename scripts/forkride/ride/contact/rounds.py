"""The rounds of one chunk of samples for :func:`forkride.ride.contact.simulate`.

In a round every pending run is propagated speculatively from its start sample to the chunk's end in
the configuration in force at its start (the all-on group in modal form, :func:`propagate_modal`, or
proven in contact by a bound and then in closed form, :mod:`forkride.ride.contact.free`; the others
with their one-step transitions, :func:`propagate_general`, or on a flat floor in closed form,
:func:`propagate_flat`); a run keeps its samples up to its first
violation, and the switches of all the runs of the round are located together (:func:`event_step`).
See :mod:`forkride.ride.contact.solver` for the model and the scheme.
"""

from __future__ import annotations

import numpy as np

from forkride.ride.contact.chunk import (first_violation, propagate_flat, propagate_general, propagate_modal,
                                         write_segment)
from forkride.ride.contact.events import config_index, event_step
from forkride.ride.contact.free import free_group, free_runs


def _config(a, idx, xs, u):
    """Configuration just after a sample: ``g = min(k d, k d + c d') > 0`` per contact, (S, m)."""
    H, n, m = a.sysm.H, a.n, a.m
    y = (H[idx, :, :2 * n] @ xs[:, :, None])[:, :, 0] + (H[idx, :, 2 * n:] @ u[:, :, None])[:, :, 0]
    return np.minimum(y[:, :m], y[:, m:]) > 0


def _u_at(a, U, idx, j):
    """Inputs of runs idx at chunk samples j, (S, 2m + 1)."""
    return U[0, j] if a.R == 1 else U[a.road[idx], j]


def initial_config(a, U0):
    """The configuration in force at the first sample (inputs ``U0``, (R, 1, 2m + 1))."""
    return _config(a, np.arange(a.B), a.x, _u_at(a, U0, np.arange(a.B), np.zeros(a.B, dtype=np.int64)))


def rounds(a, k0, Lc, U, rough, jumps, jump):
    """The chunk of samples k0..k0+Lc-1 for every run, in rounds; returns its forces and contact states.

    ``a`` holds the batch's model and arrays (see :func:`forkride.ride.contact.simulate`): its outputs and
    each run's state, configuration, modal state and switch count are updated in place. ``U`` (R, Lc + 1,
    2m + 1): the inputs ``[r, r' (right), 1]`` of the chunk's samples and the next; ``rough`` (R, Lc + 1):
    the floor is not flat from that sample to the chunk end; ``jump``, ``jumps``: the slope jumps (left
    minus right slope, (R, m, Lc + 1)) and where.
    """
    mod, sysm, B, m, n, p, R, road = a.mod, a.sysm, a.B, a.m, a.n, a.p, a.R, a.road
    acc, qs, qds, keep_states, histories = a.acc, a.qs, a.qds, a.keep_states, a.histories
    x, last, s_modal, modal_ok, stay, nsw, fmax, win = a.x, a.last, a.s_modal, a.modal_ok, a.stay, a.nsw, a.fmax, a.win
    f_c = np.empty((B, m, Lc))
    on_c = np.ones((B, m, Lc), dtype=bool)  # all on until a segment says otherwise
    first_round = True
    st = np.zeros(B, dtype=np.int64)
    fskip = np.zeros(B, dtype=bool)  # all on and forces under fmax over the whole chunk
    a.f_c, a.on_c, a.st, a.fskip = f_c, on_c, st, fskip
    pend = np.arange(B)
    while pend.size:
        if first_round and stay.any():  # runs kept on by the bound of the last chunk are on at its end
            sig = np.ones((B, m), dtype=bool)
            chk = np.flatnonzero(~stay)
            sig[chk] = _config(a, chk, x[chk], _u_at(a, U, chk, st[chk]))
            stay[:] = False
        else:
            sig = _config(a, pend, x[pend], _u_at(a, U, pend, st[pend]))
        nsw[pend] += (sig != last[pend]).sum(axis=1)
        allon = sig.all(axis=1)
        nxt, ev = [], []
        others = np.flatnonzero(~allon)
        if others.size:  # the other configurations: on a flat floor to the chunk end in closed form
            ro = rough[0, st[pend[others]]] if R == 1 else rough[road[pend[others]], st[pend[others]]]
            groups = ((True, False, np.flatnonzero(allon)), (False, True, others[~ro]), (False, False, others[ro]))
        else:
            groups = ((True, False, np.flatnonzero(allon)),)
        for on_grp, flat, grp in groups:
            if grp.size == 0:
                continue
            if on_grp:  # flat-floor runs first
                rg = rough[0, st[pend[grp]]] if R == 1 else rough[road[pend[grp]], st[pend[grp]]]
                grp = grp[np.argsort(rg, kind="stable")]
                nfl = int(np.count_nonzero(~rg))
            idx, sg, s0 = pend[grp], sig[grp], st[pend[grp]]
            if on_grp:
                fresh = ~modal_ok[idx] | (s0 > 0)
                s_start = s_modal[idx]
                if fresh.any():
                    s_start[fresh] = mod.to_modal(idx[fresh], x[idx[fresh]])
                if nfl:  # the flat runs that provably stay on: closed form, no check
                    safe, need_f = free_runs(mod, idx[:nfl], s_start[:nfl], s0[:nfl], fmax, win, k0, Lc,
                                             histories)
                    if safe.any():
                        fi = np.flatnonzero(safe)
                        free_group(a, idx[fi], s0[fi], s_start[fi], need_f[fi], k0, Lc, first_round)
                        keep = np.ones(idx.size, dtype=bool)
                        keep[fi] = False
                        if not keep.any():
                            continue
                        idx, sg, s0, s_start = idx[keep], sg[keep], s0[keep], s_start[keep]
                        nfl -= fi.size
            roads = None if R == 1 else road[idx]  # each run's floor (None: the one floor)
            if on_grp:
                j0, Y, state_at = propagate_modal(mod, idx, s0, s_start, U, roads, Lc, nfl)
                ci = np.full(idx.size, sysm.on)
            elif flat:
                ci = config_index(sg, m)
                j0, Y, state_at = propagate_flat(a.fp, idx, ci, s0, x[idx], Lc, keep_states)
            else:
                ci = config_index(sg, m)
                j0, Y, state_at = propagate_general(sysm, idx, ci, s0, x[idx], U, roads, Lc, keep_states)
            Lj = Lc + 1 - j0
            kd, fR = Y[:, :m], Y[:, m:2 * m]
            e, badL = first_violation(kd, fR, sg, on_grp, s0 - j0, jumps, jump, roads, j0, sysm.c[idx])
            # outputs at the samples of this segment (later segments overwrite from their start)
            vals = [(acc, k0, Y[:, 2 * m:2 * m + p, :Lj - 1]),
                    (f_c, 0, fR[:, :, :Lj - 1] if on_grp else np.where(sg[:, :, None], fR[:, :, :Lj - 1], 0.0))]
            if not (on_grp and first_round):  # (on_c starts all on)
                vals.append((on_c, 0, sg[:, :, None]))
            if keep_states:
                vals += [(qs, k0, Y[:, 2 * m + p:2 * m + p + n, :Lj - 1]), (qds, k0, Y[:, 2 * m + p + n:, :Lj - 1])]
            write_segment(vals, idx, s0 - j0, j0, Lc, B)
            # the state at each run's end of segment
            done = e == Lj
            left = ~done & badL[np.arange(idx.size), np.minimum(e, Lj - 1)]
            jend = np.where(done, Lj - 1, np.where(left, e - 1, e))
            if on_grp:
                s_end = state_at(jend)
                xe = mod.to_state(idx, s_end)
                s_modal[idx] = s_end
                modal_ok[idx] = done
            else:
                xe = state_at(jend)
                modal_ok[idx] = False
            x[idx] = xe
            last[idx] = sg
            st[idx] = np.where(done, Lc, j0 + e)
            nxt.append(idx[st[idx] < Lc])
            if left.any():  # a switch inside the step before e: located below, with the other group's
                li = np.flatnonzero(left)
                ev.append((idx[li], np.concatenate([xe[li], _u_at(a, U, idx[li], j0 + e[li] - 1)], axis=1), sg[li],
                           ci[li]))
        if ev:  # exact event location, all the runs of this round together
            gi, zz, sgi, cii = (np.concatenate(v) for v in zip(*ev)) if len(ev) > 1 else ev[0]
            zend, se, ns_i = event_step(sysm, gi, zz, sgi, sysm.trans(gi, cii), sysm.H[gi])
            x[gi] = zend[:, :2 * n]
            last[gi] = se
            nsw[gi] += ns_i
            modal_ok[gi] = False
        pend = np.concatenate(nxt) if nxt else np.zeros(0, dtype=np.int64)
        first_round = False
    return f_c, on_c
