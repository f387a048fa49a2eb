"""P(rank r), pairwise separability, tie groups and letters across suppliers from their paired Monte Carlo scores.

Every supplier's score is drawn ``D`` times (:func:`forkride.compare.robust.evaluate_supplier`); draw ``i``
of one supplier and draw ``i`` of another form a pair (each supplier has its own seeded stream, so a pair is
two independent draws, and a common cause in a future model would pair up the same way). Lower is better.

- ``pairwise_p_better[a][b]``: the share of the draws in which ``a`` scores lower than ``b``
  (:func:`pairwise_p_better`; equal scores count for neither).
- A pair is *separated* when one of the two is better in at least ``tie_probability`` of the draws.
- Tie groups (:func:`tie_partition`): a partition of the suppliers in median order, built greedily from
  the best: a group takes the next supplier in median order while that supplier is separated from none
  of the group's members; the first supplier separated from any member starts the next group. No group
  then holds a separated pair, every boundary between consecutive groups is backed by a separated pair
  (the first supplier of a group and a member of the group before it), and ties do not chain: a ~ b and
  b ~ c put c with a and b only if a ~ c as well.
- Tie letters (:func:`tie_letters`): the compact letter display of Piepho (2004) for the groups that
  overlap: suppliers that share a letter are not separated, every pair that is not separated shares a
  letter, and no letter is redundant (insert-and-absorb).

This module needs numpy only, so the comparison job does not load the simulation.

References
----------
Piepho, H.-P. (2004). An algorithm for a letter-based representation of all-pairwise comparisons.
Journal of Computational and Graphical Statistics 13(2), 456-466.
"""

from __future__ import annotations

import string

import numpy as np

#: The letters of :func:`tie_letters`, best first: one character each, so a supplier's letters read as
#: one word ("ab"); 100 letters, beyond the maximal sets of 30 suppliers in any field ranked by medians.
LETTERS = string.ascii_lowercase + string.ascii_uppercase + "αβγδεζηθικλμνξοπρστυφχψω" + "ΓΔΘΛΞΠΣΦΨΩ"


def _check_probability(tie_probability: float) -> None:
    if not 0.5 < tie_probability < 1:
        raise ValueError(f"The parameter 'tie_probability' must lie in (0.5, 1), got {tie_probability!r}.")


def pairwise_p_better(S: np.ndarray) -> np.ndarray:
    """P[i, j]: the share of the paired draws in which supplier ``i`` scores lower than ``j``.

    Parameters
    ----------
    S : ndarray, shape (N, D)
        Per-draw scores, one row per supplier; column ``d`` of every row is one paired draw.

    Returns
    -------
    ndarray, shape (N, N)
        ``P[i, j] + P[j, i] = 1`` less the share of equal scores; the diagonal is 0.

    Notes
    -----
    For two suppliers whose paired draws are bivariate normal (means mu_X, mu_Y, standard deviations
    s_X, s_Y, correlation rho) the expectation is the closed form
    P(X < Y) = Phi((mu_Y - mu_X) / sqrt(s_X^2 + s_Y^2 - 2 rho s_X s_Y)).
    """
    S = np.asarray(S, dtype=float)
    N, D = S.shape
    P = np.empty((N, N))
    for i in range(N):  # one row at a time: N x D memory, not N x N x D
        P[i] = np.count_nonzero(S[i][None, :] < S, axis=1) / D
    return P


def separated(P: np.ndarray, tie_probability: float) -> np.ndarray:
    """Boolean (N, N): the pairs in which one supplier is better in at least ``tie_probability`` of the draws."""
    _check_probability(tie_probability)
    sep = np.maximum(P, P.T) >= tie_probability
    np.fill_diagonal(sep, False)
    return sep


def tie_partition(sep: np.ndarray, order: list[int]) -> list[int]:
    """Group number (from 1) of each position of ``order``: greedy from the best (module docstring).

    Parameters
    ----------
    sep : ndarray of bool, shape (N, N)
        :func:`separated`.
    order : list of int
        Supplier indices best first (by median score).
    """
    groups, members, g = [], [], 1
    for i in order:
        if members and sep[i, members].any():
            g += 1
            members = []
        members.append(i)
        groups.append(g)
    return groups


def tie_letters(sep: np.ndarray, order: list[int]) -> dict[int, str]:
    """Compact letter display (Piepho 2004, insert-and-absorb): index -> its letters, ``"ab"``.

    Starting from one letter shared by all, each separated pair splits every letter that holds both of
    them into two, one without each; a letter whose set lies inside another's is absorbed. What remains are
    the maximal sets of suppliers no two of which are separated; they are lettered from the best (by
    the position in ``order`` of their best member, then of their worst).
    """
    N = len(order)
    if N == 0:
        return {}
    columns = [frozenset(order)]
    for a in range(N):
        for b in range(a + 1, N):
            i, j = order[a], order[b]
            if not sep[i, j]:
                continue
            split = [c for c in columns if i in c and j in c]
            if not split:
                continue
            kept = [c for c in columns if not (i in c and j in c)]
            for c in split:
                kept += [c - {i}, c - {j}]
            # absorb: drop duplicates and every set inside another
            kept = sorted(set(kept), key=len, reverse=True)
            columns = [c for n, c in enumerate(kept) if not any(c < d for d in kept[:n])]
    pos = {s: k for k, s in enumerate(order)}
    columns.sort(key=lambda c: (min(pos[s] for s in c), max(pos[s] for s in c), sorted(pos[s] for s in c)))
    if len(columns) > len(LETTERS):
        raise ValueError(f"tie_letters: {len(columns)} letters needed, more than the {len(LETTERS)} defined")
    return {s: "".join(LETTERS[k] for k, c in enumerate(columns) if s in c) for s in order}


def rank_statistics(scores: dict, tie_probability: float) -> dict:
    """P(rank r), pairwise separability, tie groups and letters from paired Monte Carlo draws of each score.

    Parameters
    ----------
    scores : dict
        supplier -> per-draw scores (lower is better), all of the same length D.
    tie_probability : float
        Share of the paired draws in which one supplier of a pair must be better for the pair to be
        separated (module docstring).

    Returns
    -------
    dict
        ``order`` (suppliers by median score, ties broken by id), ``rank_probabilities`` (supplier ->
        list, entry r-1 is P(rank r)), ``pairwise_p_better`` (a -> b -> P(a scores lower than b), b != a),
        ``tie_group`` (supplier -> group number, a partition numbered in rank order from 1,
        :func:`tie_partition`), ``tie_letters`` (supplier -> its letters, :func:`tie_letters`),
        ``indistinguishable`` (:func:`indistinguishable`) and
        ``p_better_than_next`` (supplier -> P(it beats the next in order), last: None).
    """
    _check_probability(tie_probability)
    ids = sorted(scores)
    if not ids:
        return {"order": [], "rank_probabilities": {}, "pairwise_p_better": {}, "tie_group": {},
                "tie_letters": {}, "indistinguishable": {}, "p_better_than_next": {}}
    S = np.array([np.asarray(scores[s], dtype=float) for s in ids])  # (N, D)
    N, D = S.shape
    med = np.median(S, axis=1)
    idx = sorted(range(N), key=lambda i: (round(float(med[i]), 12), ids[i]))
    order = [ids[i] for i in idx]
    # rank of each supplier in each draw; equal scores share the better rank by id order (stable sort)
    ranks = np.empty_like(S, dtype=int)
    ranks[np.argsort(S, axis=0, kind="stable"), np.arange(D)] = np.arange(N)[:, None]
    probs = {ids[i]: [float(np.mean(ranks[i] == r)) for r in range(N)] for i in range(N)}
    P = pairwise_p_better(S)
    sep = separated(P, tie_probability)
    groups = dict(zip(order, tie_partition(sep, idx)))
    letters = tie_letters(sep, idx)
    p_next = {ids[a]: float(P[a, b]) for a, b in zip(idx, idx[1:])}
    p_next[order[-1]] = None
    pairwise = {ids[i]: {ids[j]: float(P[i, j]) for j in range(N) if j != i} for i in range(N)}
    return {
        "order": order, "rank_probabilities": probs, "pairwise_p_better": pairwise,
        "tie_group": groups,
        "tie_letters": {ids[i]: letters[i] for i in idx},
        "indistinguishable": indistinguishable(pairwise, order, tie_probability),
        "p_better_than_next": p_next,
    }


def indistinguishable(pairwise: dict, order: list[str], tie_probability: float) -> dict:
    """supplier -> the suppliers not separated from it (``pairwise_p_better`` of :func:`rank_statistics`),
    in rank order: whom the draws cannot tell it apart from."""
    return {a: [b for b in order if b != a and max(pairwise[a][b], pairwise[b][a]) < tie_probability]
            for a in order}


def tie_groups(stats: dict) -> list[list[str]]:
    """The tie groups of :func:`rank_statistics` as lists of suppliers (sorted), best group first: a group
    is a set, the order inside it is what the ranking cannot tell."""
    g = stats["tie_group"]
    return [sorted(s for s in g if g[s] == k) for k in sorted(set(g.values()))]


def check_partition(stats: dict, tie_probability: float) -> list[str]:
    """What breaks the tie rule in ``stats`` (empty if nothing): a group holding a separated pair, a boundary
    between consecutive groups that no separated pair backs, groups not numbered from 1 in rank order."""
    P, g, order = stats["pairwise_p_better"], stats["tie_group"], stats["order"]

    def sep(a, b):
        return max(P[a][b], P[b][a]) >= tie_probability

    problems = []
    if [g[s] for s in order] != sorted(g[s] for s in order) or (order and g[order[0]] != 1):
        problems.append("groups are not numbered from 1 in rank order")
    groups = tie_groups(stats)
    for k, members in enumerate(groups, start=1):
        problems += [f"group {k} holds the separated pair {a}, {b}" for n, a in enumerate(members)
                     for b in members[n + 1:] if sep(a, b)]
        if k > 1 and not any(sep(a, b) for a in groups[k - 2] for b in members):
            problems.append(f"no separated pair backs the boundary between groups {k - 1} and {k}")
    return problems
