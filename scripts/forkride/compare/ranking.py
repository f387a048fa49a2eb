"""P(rank r) and tie groups across suppliers from their paired Monte Carlo scores.

Tie rule: suppliers are ordered by their median score; a supplier joins the group of the one ranked just
above it unless that one has the lower score in at least ``tie_probability`` of the paired draws.
The scores come from :func:`forkride.compare.robust.evaluate_supplier`; this module needs numpy only,
so the comparison job does not load the simulation.
"""

from __future__ import annotations

import numpy as np


def rank_statistics(scores: dict, tie_probability: float) -> dict:
    """P(rank r) and tie groups from paired Monte Carlo draws of each supplier's score.

    Parameters
    ----------
    scores : dict
        supplier -> per-draw scores (lower is better), all of the same length D.
    tie_probability : float
        Probability (over the draws) with which the supplier ranked just above must be better for the
        next one to start a new group.

    Returns
    -------
    dict
        ``order`` (suppliers by median score, ties broken by id), ``rank_probabilities`` (supplier ->
        list, entry r-1 is P(rank r)), ``tie_group`` (supplier -> group number, groups numbered in rank
        order from 1), ``p_better_than_next`` (supplier -> P(it beats the next in order), last: None).
    """
    if not 0.5 < tie_probability < 1:
        raise ValueError(f"The parameter 'tie_probability' must lie in (0.5, 1), got {tie_probability!r}.")
    ids = sorted(scores)
    if not ids:
        return {"order": [], "rank_probabilities": {}, "tie_group": {}, "p_better_than_next": {}}
    S = np.array([np.asarray(scores[s], dtype=float) for s in ids])  # (N, D)
    N, D = S.shape
    med = np.median(S, axis=1)
    order = [ids[i] for i in sorted(range(N), key=lambda i: (round(float(med[i]), 12), ids[i]))]
    # rank of each supplier in each draw; equal scores share the better rank by id order (stable sort)
    ranks = np.empty_like(S, dtype=int)
    ranks[np.argsort(S, axis=0, kind="stable"), np.arange(D)] = np.arange(N)[:, None]
    probs = {ids[i]: [float(np.mean(ranks[i] == r)) for r in range(N)] for i in range(N)}
    group, p_next, g = {}, {}, 1
    for j, s in enumerate(order):
        if j > 0:
            prev = order[j - 1]
            p = float(np.mean(S[ids.index(prev)] < S[ids.index(s)]))
            p_next[prev] = p
            if p >= tie_probability:
                g += 1
        group[s] = g
    p_next[order[-1]] = None
    return {"order": order, "rank_probabilities": probs, "tie_group": group, "p_better_than_next": p_next}


def tie_groups(stats: dict) -> list[list[str]]:
    """The tie groups of :func:`rank_statistics` as lists of suppliers (sorted), best group first: a group
    is a set, the order inside it is what the ranking cannot tell."""
    g = stats["tie_group"]
    return [sorted(s for s in g if g[s] == k) for k in sorted(set(g.values()))]
