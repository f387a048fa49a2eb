"""How many Monte Carlo draws does the ranking's conclusion need, and what would fewer cost?

The ranking jobs' own work grows with the draws: per supplier (draws + 1) x speeds x load cases runs of
the contact model. This script gives the figures for choosing ``ranking.draws``.

Default: reads the ranking records of a finished run (``results/robust/*.json``, made with the study's
draws D0) and, for each smaller D, takes ``--repeats`` seeded subsamples of D of every supplier's draws
(without replacement), ranks them with the study's tie rule and prints

- the share of subsamples whose tie groups (as sets: the order inside a group is what the ranking cannot
  tell) are those of all D0 draws,
- over the subsamples, the largest standard deviation of P(a supplier beats the next in the order),
- the binomial standard error of P(better) at the tie threshold, ``sqrt(p (1 - p) / D)``,
- the runs of one supplier's Monte Carlo, relative to D0 (its CPU scales with them).

Subsamples of one Monte Carlo share its draws, so they understate the spread of independent Monte Carlos
as D nears D0. ``--fresh D`` runs ``--seeds`` independent Monte Carlos of D draws on the run's fits
instead (:func:`forkride.pipeline.stages.rank_fit_folder`, the reference excluded as in the report) and
prints their tie groups and CPU time.

    python benchmarks/robust_draws.py [--results results] [--draws 32 64 100 150] [--repeats 400]
    python benchmarks/robust_draws.py --fresh 64 [--seeds 3]
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import time
from pathlib import Path

import numpy as np
import yaml

from forkride.compare.ranking import rank_statistics, tie_groups
from forkride.compare.table import ranked_scores

REPO = Path(__file__).resolve().parents[1]


def subsample(scores: dict, draws: int, repeats: int, tie_probability: float, rng) -> dict:
    """Tie-group agreement and the spread of P(better than next) over subsamples of ``draws`` draws."""
    full = rank_statistics(scores, tie_probability)
    ref = tie_groups(full)
    D0 = len(next(iter(scores.values())))
    same = 0
    p_next = {s: [] for s in full["order"][:-1]}
    for _ in range(repeats):
        sub = {s: np.asarray(v)[rng.choice(D0, draws, replace=False)] for s, v in scores.items()}
        st = rank_statistics(sub, tie_probability)
        same += tie_groups(st) == ref
        # P(s beats the supplier after it in the full order), on the subsample's draws
        for a, b in zip(full["order"], full["order"][1:]):
            p_next[a].append(float(np.mean(sub[a] < sub[b])))
    return {"same": same / repeats, "p_std": max(float(np.std(v)) for v in p_next.values()) if p_next else 0.0}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default=str(REPO / "results"), help="results folder of a finished run")
    ap.add_argument("--draws", type=int, nargs="+", default=[32, 64, 100, 150], help="draws to try")
    ap.add_argument("--repeats", type=int, default=400, help="subsamples per number of draws")
    ap.add_argument("--fresh", type=int, default=None, help="run independent Monte Carlos of this many draws")
    ap.add_argument("--seeds", type=int, default=3, help="independent Monte Carlos with --fresh")
    a = ap.parse_args()
    cfg = yaml.safe_load((REPO / "config.yaml").read_text(encoding="utf-8"))
    ranking = cfg["ranking"]
    tp = float(ranking["tie_probability"])
    print(f"machine: {platform.machine()} {platform.processor() or ''}, python {platform.python_version()}; "
          f"tie probability {tp}, speeds {len(ranking['speeds_m_per_s'])}")
    results = Path(a.results)
    if a.fresh:
        from forkride.pipeline.stages import rank_fit_folder

        for k in range(a.seeds):
            rk = {**ranking, "draws": a.fresh, "seed": int(ranking["seed"]) + 1 + k}
            t0 = time.process_time()
            st = rank_fit_folder(results / "fits", vehicle=cfg["vehicle"], ranking=rk,
                                 rigid=cfg["analysis"].get("rigid_mount", False))
            p = {s: (None if v is None else round(v, 3)) for s, v in st["p_better_than_next"].items()}
            print(f"{a.fresh} draws, seed {rk['seed']}: groups {tie_groups(st)}  P(better than next) {p}  "
                  f"({time.process_time() - t0:.0f} s CPU)")
        return
    robust = {}
    for f in sorted((results / "robust").glob("*.json")):
        rec = json.loads(f.read_text(encoding="utf-8"))
        robust[rec.get("supplier", f.stem)] = rec
    scores = ranked_scores(robust)
    if len(scores) < 2:
        raise SystemExit(f"{results / 'robust'}: fewer than two evaluated suppliers, nothing to rank")
    D0 = len(next(iter(scores.values())))
    full = rank_statistics(scores, tp)
    p = {s: (None if v is None else round(v, 3)) for s, v in full["p_better_than_next"].items()}
    print(f"all {D0} draws: groups {tie_groups(full)}  P(better than next) {p}")
    rng = np.random.default_rng(int(ranking["seed"]))
    print(f"{'draws':>6} {'same tie groups':>16} {'max std P(better)':>18} {'binomial se at tie':>19} "
          f"{'runs vs ' + str(D0):>10}")
    for D in sorted(d for d in a.draws if 2 <= d < D0):
        r = subsample(scores, D, a.repeats, tp, rng)
        se = math.sqrt(tp * (1 - tp) / D)
        print(f"{D:6d} {r['same']:16.3f} {r['p_std']:18.3f} {se:19.3f} {(D + 1) / (D0 + 1):10.2f}")
    print(f"{D0:6d} {'(the run)':>16} {'':>18} {math.sqrt(tp * (1 - tp) / D0):19.3f} {1.0:10.2f}")


if __name__ == "__main__":
    main()
