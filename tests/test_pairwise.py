"""Pairwise separability, tie groups without chaining and the compact letter display (compare/ranking.py).

Checked against the closed form of P(X < Y) for normal draws, a hand-worked chain, a brute-force
enumeration of the maximal sets of mutually inseparable suppliers, and the neighbour rule of earlier
versions on a field with clear gaps.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.stats import norm

from forkride.compare import ranking


def _letter_sets(letters: dict) -> set[frozenset]:
    chars = {c for v in letters.values() for c in v}
    return {frozenset(s for s, v in letters.items() if c in v) for c in chars}


def _maximal_inseparable_sets(ids, sep) -> set[frozenset]:
    """Every maximal set of suppliers no two of which are separated, by enumeration (small fields only)."""
    ok = [frozenset(c) for n in range(1, len(ids) + 1) for c in itertools.combinations(ids, n)
          if not any(sep(a, b) for a, b in itertools.combinations(c, 2))]
    return {c for c in ok if not any(c < d for d in ok)}


def test_pairwise_probabilities_match_the_closed_form_for_correlated_normal_draws():
    """Three suppliers with jointly normal paired draws: P(X < Y) = Phi((mu_Y - mu_X) / sqrt(s_X^2 + s_Y^2
    - 2 rho s_X s_Y)), within four binomial standard errors."""
    mu = np.array([2.0, 2.1, 2.5])
    sd = np.array([0.10, 0.15, 0.20])
    rho = np.array([[1.0, 0.6, 0.0], [0.6, 1.0, -0.3], [0.0, -0.3, 1.0]])
    D = 40_000
    rng = np.random.default_rng(20040601)
    draws = rng.multivariate_normal(mu, rho * np.outer(sd, sd), size=D).T
    ids = ["x", "y", "z"]
    st = ranking.rank_statistics(dict(zip(ids, draws)), 0.8)
    P = st["pairwise_p_better"]
    for i, j in itertools.permutations(range(3), 2):
        expect = norm.cdf((mu[j] - mu[i]) / np.sqrt(sd[i] ** 2 + sd[j] ** 2 - 2 * rho[i, j] * sd[i] * sd[j]))
        assert P[ids[i]][ids[j]] == pytest.approx(expect, abs=4 * np.sqrt(expect * (1 - expect) / D) + 1e-9)
        assert P[ids[i]][ids[j]] + P[ids[j]][ids[i]] == pytest.approx(1.0)  # continuous draws: no equal scores
    # the correlation matters: x-y at rho 0.6 is separated (Phi(0.1 / 0.12) = 0.80), at rho 0 it would not be
    assert P["x"]["y"] >= 0.79 and norm.cdf(0.1 / np.hypot(0.10, 0.15)) < 0.72
    assert st["p_better_than_next"] == {"x": P["x"]["y"], "y": P["y"]["z"], "z": None}


def test_a_chain_does_not_hold_a_group_together_hand_worked():
    """a ~ b and b ~ c (each better in 7 of 10 draws), a separated from c (10 of 10).

    Worked by hand: a = 0 in every draw; b = 1 in draws 1-7, -0.2 in draws 8-10 (a lower in 7 of 10);
    c = 3 except 0.5 in draws 4-6 (b lower in draws 1-3, 7-10: 7 of 10; a lower in all 10). Medians 0, 1, 3.
    At tie_probability 0.8 the neighbour rule chained all three into one group. Greedy from the best, b
    joins a (0.7 < 0.8); c is separated from a, so it starts group 2. Piepho's letters: one letter for all,
    split by the separated pair (a, c) into {a, b} (letter a, holding the best) and {b, c} (letter b).
    """
    scores = {"a": [0.0] * 10,
              "b": [1.0] * 7 + [-0.2] * 3,
              "c": [3.0, 3.0, 3.0, 0.5, 0.5, 0.5, 3.0, 3.0, 3.0, 3.0]}
    st = ranking.rank_statistics(scores, 0.8)
    assert st["order"] == ["a", "b", "c"]
    P = st["pairwise_p_better"]
    assert (P["a"]["b"], P["b"]["c"], P["a"]["c"]) == (0.7, 0.7, 1.0)
    assert (P["b"]["a"], P["c"]["b"], P["c"]["a"]) == pytest.approx((0.3, 0.3, 0.0))
    assert st["tie_group"] == {"a": 1, "b": 1, "c": 2}
    assert st["tie_letters"] == {"a": "a", "b": "ab", "c": "b"}
    assert st["indistinguishable"] == {"a": ["b"], "b": ["a", "c"], "c": ["b"]}
    assert ranking.check_partition(st, 0.8) == []
    # the neighbour rule's single group breaks the rule, and check_partition says so
    assert ranking.check_partition({**st, "tie_group": {"a": 1, "b": 1, "c": 1}}, 0.8) == [
        "group 1 holds the separated pair a, c"]
    assert ranking.check_partition({**st, "tie_group": {"a": 1, "b": 2, "c": 3}}, 0.8) == [
        "no separated pair backs the boundary between groups 1 and 2",
        "no separated pair backs the boundary between groups 2 and 3"]
    # at 0.65 every pair is separated: three groups, one letter each
    st = ranking.rank_statistics(scores, 0.65)
    assert st["tie_group"] == {"a": 1, "b": 2, "c": 3} and st["tie_letters"] == {"a": "a", "b": "b", "c": "c"}


def _neighbour_rule_groups(scores: dict, order: list[str], t: float) -> dict:
    """The tie rule of earlier versions: a supplier joins the group of the one ranked just above it unless
    that one scores lower in at least ``t`` of the paired draws."""
    g, out = 1, {}
    for j, s in enumerate(order):
        if j and np.mean(np.asarray(scores[order[j - 1]]) < np.asarray(scores[s])) >= t:
            g += 1
        out[s] = g
    return out


def test_six_suppliers_with_clear_gaps_keep_the_groups_of_the_neighbour_rule():
    rng = np.random.default_rng(6)
    D = 200
    means = {"s1": 1.00, "s2": 1.02, "s3": 1.60, "s4": 2.40, "s5": 2.41, "s6": 2.43}
    scores = {s: m + 0.05 * rng.standard_normal(D) for s, m in means.items()}
    st = ranking.rank_statistics(scores, 0.8)
    assert st["order"] == list(means)
    assert st["tie_group"] == _neighbour_rule_groups(scores, st["order"], 0.8)
    assert ranking.tie_groups(st) == [["s1", "s2"], ["s3"], ["s4", "s5", "s6"]]
    assert st["tie_letters"] == {"s1": "a", "s2": "a", "s3": "b", "s4": "c", "s5": "c", "s6": "c"}


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_letters_are_the_maximal_inseparable_sets_and_groups_never_hold_a_separated_pair(seed):
    """A dense field of eight (medians 0.03 apart, spread 0.05): the letters against a brute-force
    enumeration, the partition against the rule."""
    rng = np.random.default_rng(seed)
    D = 300
    scores = {f"s{i}": 1 + 0.03 * i + 0.05 * rng.standard_normal(D) for i in range(8)}
    t = 0.8
    st = ranking.rank_statistics(scores, t)
    P = st["pairwise_p_better"]

    def sep(a, b):
        return max(P[a][b], P[b][a]) >= t

    assert _letter_sets(st["tie_letters"]) == _maximal_inseparable_sets(sorted(scores), sep)
    assert ranking.check_partition(st, t) == []
    assert len(set(st["tie_group"].values())) >= 2  # the chain s0 ~ s1 ~ ... ~ s7 is cut
    assert st["tie_letters"][st["order"][0]].startswith("a")
    for a, b in itertools.combinations(st["order"], 2):
        assert (not sep(a, b)) == bool(set(st["tie_letters"][a]) & set(st["tie_letters"][b]))


def test_thirty_suppliers_disjoint_intervals_never_share_a_group():
    """The field of issue 30 in miniature: thirty suppliers evenly spread. A pair whose 90 % intervals are
    disjoint is better in at least 90 % of the draws (union bound), so it never shares a group."""
    rng = np.random.default_rng(30)
    D = 200
    scores = {f"g{i:02d}": (1.75 + 0.04 * i) * np.exp(0.05 * rng.standard_normal(D)) for i in range(30)}
    st = ranking.rank_statistics(scores, 0.8)
    assert ranking.check_partition(st, 0.8) == []
    lo = {s: np.percentile(v, 5) for s, v in scores.items()}
    hi = {s: np.percentile(v, 95) for s, v in scores.items()}
    g = st["tie_group"]
    for a, b in itertools.combinations(scores, 2):
        if hi[a] < lo[b] or hi[b] < lo[a]:
            assert g[a] != g[b], (a, b)
    assert _neighbour_rule_groups(scores, st["order"], 0.8) == dict.fromkeys(st["order"], 1)  # the chained rule
    assert len(set(g.values())) >= 5


def test_tie_probability_outside_the_open_interval_is_refused():
    with pytest.raises(ValueError, match="'tie_probability' must lie in"):
        ranking.rank_statistics({"a": [1.0], "b": [2.0]}, 0.5)


def test_verdicts_say_whom_the_draws_cannot_tell_apart_not_the_neighbours():
    """The hand-worked chain: A's verdict names B only, B's names A and C, C's says that B sits in group 1."""
    from forkride import compare

    scores = {"a": [0.0] * 10, "b": [1.0] * 7 + [-0.2] * 3,
              "c": [3.0, 3.0, 3.0, 0.5, 0.5, 0.5, 3.0, 3.0, 3.0, 3.0]}
    st = ranking.rank_statistics(scores, 0.8)
    rows = [{**dict.fromkeys(compare.COLUMNS), "supplier": s, "manufacturer": s.upper(), "case": "loaded",
             "reason": "", "front_source": "fitted", "rear_source": "fitted"} for s in scores]
    v = compare.verdicts(rows, st, {}, tie_probability=0.8)
    assert v["a"].startswith("A ranks 1 of 3 (P(rank 1) = 0.70); indistinguishable from B (tie group 1, letters a).")
    assert "indistinguishable from A, C (tie group 1, letters ab)" in v["b"]
    assert "Of these, C (group 2) sits in another tie group" in v["b"]
    assert "indistinguishable from B (tie group 2, letters b)" in v["c"]
    assert "It scores lower than B in 70% of the paired draws (two suppliers are told apart at 80%)." in v["a"]
    # a ~ c is 100 %: far from the threshold, not named as close
    assert "Close to the threshold" not in v["a"]
