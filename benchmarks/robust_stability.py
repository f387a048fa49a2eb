"""Does the ranking's conclusion survive perturbations smaller than its stated uncertainty?

Runs the ranking model's Monte Carlo on the tire fits of a finished run (``results/fits``) for the
demo suppliers, once as identified and once with every tire's k scaled by 0.95 and by 1.05 (and,
with ``--more``, bar spacing x 0.95 and the speed range shifted by +0.03 m/s), and prints the
order, the tie groups, P(rank 1) and P(better than the next) of each variant.

    python benchmarks/robust_stability.py [--results results] [--draws 200] [--more]
"""

from __future__ import annotations

import argparse
import copy
import platform
import time
from pathlib import Path

import yaml

from forkride.compare.ranking import tie_groups
from forkride.pipeline.stages import rank_fit_folder

REPO = Path(__file__).resolve().parents[1]


def run(fits_dir: Path, cfg: dict, k_scale: float = 1.0) -> dict:
    return rank_fit_folder(fits_dir, vehicle=cfg["vehicle"], ranking=cfg["ranking"], k_scale=k_scale,
                           rigid=cfg["analysis"].get("rigid_mount", False))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default=str(REPO / "results"), help="results folder of a finished run")
    ap.add_argument("--draws", type=int, default=None, help="Monte Carlo draws (default: config.yaml)")
    ap.add_argument("--more", action="store_true", help="also bar spacing x 0.95 and speeds + 0.03 m/s")
    a = ap.parse_args()
    cfg = yaml.safe_load((REPO / "config.yaml").read_text())
    if a.draws:
        cfg["ranking"]["draws"] = a.draws
    print(f"machine: {platform.machine()} {platform.processor() or ''}, python {platform.python_version()}; "
          f"draws {cfg['ranking']['draws']}, speeds {len(cfg['ranking']['speeds_m_per_s'])}")
    variants = [("as identified", cfg, 1.0), ("k x 0.95", cfg, 0.95), ("k x 1.05", cfg, 1.05)]
    if a.more:
        c1 = copy.deepcopy(cfg)
        c1["ranking"]["track"]["spacing_m"] *= 0.95
        c2 = copy.deepcopy(cfg)
        c2["ranking"]["speeds_m_per_s"] = [v + 0.03 for v in cfg["ranking"]["speeds_m_per_s"]]
        variants += [("bar spacing x 0.95", c1, 1.0), ("speeds + 0.03 m/s", c2, 1.0)]
    results = {}
    for name, c, ks in variants:
        t0 = time.process_time()
        st = run(Path(a.results) / "fits", c, ks)
        groups = tie_groups(st)
        results[name] = groups
        p1 = {s: round(st["rank_probabilities"][s][0], 2) for s in st["order"]}
        pn = {s: round(p, 2) for s, p in st["p_better_than_next"].items() if p is not None}
        print(f"{name:22s} groups {groups}  P(rank 1) {p1}  P(better than the next) {pn}  "
              f"({time.process_time() - t0:.0f} s CPU)", flush=True)
    base = results["as identified"]
    # a group is a set: the order inside a tie group is what the ranking cannot tell
    print("tie groups unchanged by every perturbation:", all(g == base for g in results.values()))


if __name__ == "__main__":
    main()
