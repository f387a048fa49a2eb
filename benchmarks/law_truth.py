"""The ranking of progressive tires against a truth simulated with the true laws, end to end.

Run: ``python benchmarks/law_truth.py [--draws 100] [--noise 1.0]``. For the five suppliers of
``bench_law.py`` (drop secants about the paper's Table 1 tires, laws n 1.0-1.6 with viscous, power
or Hunt-Crossley damping) it

1. synthesises two drops per tire from the true law (solve_ivp with events,
   :func:`forkride.identify.drop_law.synthesise_law`; 0.25 and 0.24 m, 25.6 kHz, AC-coupled at 0.7 Hz,
   white noise, 24-bit), writes them as delimited exports with a supplier.yaml, and runs the pipeline's
   own stages on them: the manifest, the fit (:func:`forkride.pipeline.stages.fit_position`: law, selection,
   operating points) and the ranking's Monte Carlo (:func:`forkride.pipeline.stages.robust_supplier`,
   config.yaml's ranking with ``--draws`` draws);
2. simulates the truth: the score (median seat a_w over the speeds and load cases, nominal track) of the
   true laws with the same ranking model;
3. prints per supplier the identified law, the score's median and 90 % interval against the truth, and
   the checks of the issue: every true score inside its 90 % interval, and no pair ordered the wrong way
   where the truths differ by more than 10 %. Also the order a linear fit at drop-test load gives.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402
import yaml  # noqa: E402

from forkride import exports  # noqa: E402
from forkride.compare import robust  # noqa: E402
from forkride.identify import drop_law  # noqa: E402
from forkride.pipeline import stages  # noqa: E402
from forkride.pipeline.manifest import manifest_record  # noqa: E402
from forkride.study import Ranking  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CFG = yaml.safe_load((ROOT / "config.yaml").read_text(encoding="utf-8"))
SCHEMA = ROOT / "workflow" / "schemas" / "supplier.schema.yaml"
_spec = importlib.util.spec_from_file_location("bench_law", Path(__file__).with_name("bench_law.py"))
bench_law = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(bench_law)


def write_supplier(folder: Path, name: str, laws: dict, noise: float, seed: int) -> None:
    folder.mkdir(parents=True)
    rng = np.random.default_rng(seed)
    positions = {}
    for pos, law in laws.items():
        t = CFG["reference_tires"][pos]
        files = []
        for i, h in enumerate((0.25, 0.24)):
            rec = drop_law.synthesise_law(law, t["mass_kg"], h, fs_hz=25600, noise_rms=noise, highpass_hz=0.7,
                                          seed=int(rng.integers(2**31)))
            fname = f"{pos}_drop{i + 1}.csv"
            exports.write_delimited(folder / fname, rec, units="m/s^2")
            files.append(fname)
        positions[pos] = {"model": f"{name} {pos}", "size": t["model"], "diameter_m": t["diameter_m"],
                          "mass_kg": t["mass_kg"], "drop_height_m": 0.25, "files": files}
    (folder / "supplier.yaml").write_text(yaml.safe_dump({"manufacturer": name, "positions": positions},
                                                         sort_keys=False), encoding="utf-8")


def true_tire(law, pos) -> dict:
    from forkride.ride.halfcar import static_tire_load_n
    from forkride.study import Vehicle

    t = CFG["reference_tires"][pos]
    veh = Vehicle.coerce(CFG["vehicle"])
    ops = {}
    for cid, case in veh.load_cases.items():
        w = static_tire_load_n(case.body_mass_kg, case.cog_behind_front_axle_m, veh.wheelbase_m, pos, t["mass_kg"])
        ops[cid] = {"k_n_per_m": float(law.tangent_stiffness_n_per_m(w)),
                    "c_n_s_per_m": float(law.tangent_damping_n_s_per_m(w))}
    return {"k_n_per_m": ops["unloaded"]["k_n_per_m"], "c_n_s_per_m": ops["unloaded"]["c_n_s_per_m"],
            "mass_kg": t["mass_kg"], "diameter_m": t["diameter_m"], "law": law.as_dict(),
            "operating_points": ops}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--draws", type=int, default=100)
    ap.add_argument("--noise", type=float, default=1.0)
    args = ap.parse_args()
    print(f"machine: {platform.machine()} {platform.processor() or ''} {os.cpu_count()} CPUs, "
          f"Python {platform.python_version()}")
    ranking = {**CFG["ranking"], "draws": args.draws}
    zero = {pos: {"sigma_k_rel": 0.0, "sigma_c_rel": 0.0} for pos in ("front", "rear")}
    rows = {}
    with tempfile.TemporaryDirectory() as tmp:
        cwd = os.getcwd()
        os.chdir(tmp)
        try:
            for i, (name, n, p, kf, cf) in enumerate(bench_law.SUPPLIERS):
                laws = {}
                for pos in ("front", "rear"):
                    t = CFG["reference_tires"][pos]
                    laws[pos], _ = bench_law.drop_secant_law(t["k_n_per_m"] * kf, t["c_n_s_per_m"] * cf,
                                                                  t["mass_kg"], n, p)
                write_supplier(Path("raw_data") / name, name, laws, args.noise, 1000 + i)
                t0 = time.process_time()
                man = manifest_record(Path("raw_data") / name, SCHEMA, max_file_bytes=64 * 2**20)
                fits = {pos: stages.fit_position(man, pos, reference_tires=CFG["reference_tires"],
                                                 protocol=CFG["protocol"], max_file_bytes=64 * 2**20,
                                                 vehicle=CFG["vehicle"])[0] for pos in ("front", "rear")}
                t1 = time.process_time()
                rec = stages.robust_supplier(fits, name, vehicle=CFG["vehicle"], ranking=ranking)
                t2 = time.process_time()
                truth = robust.evaluate_supplier(name, true_tire(laws["front"], "front"), true_tire(laws["rear"], "rear"),
                                                 zero, vehicle=CFG["vehicle"], ranking={**ranking, "draws": 1})
                nominal = [v for c in truth["cases"].values() for v in c["nominal"]["a_w_seat_m_s2"]]
                secant = {pos: {**CFG["reference_tires"][pos], "k_n_per_m": fits[pos]["tire"]["k_n_per_m"],
                                "c_n_s_per_m": fits[pos]["tire"]["c_n_s_per_m"]} for pos in ("front", "rear")}
                lin = robust.evaluate_supplier(name, secant["front"], secant["rear"], zero, vehicle=CFG["vehicle"],
                                               ranking={**ranking, "draws": 1})
                lin_nom = [v for c in lin["cases"].values() for v in c["nominal"]["a_w_seat_m_s2"]]
                rows[name] = {"n": n, "p": p, "fit": {pos: fits[pos]["law"] for pos in fits},
                              "score": rec["score"], "truth": float(np.median(nominal)),
                              "linear": float(np.median(lin_nom)), "cpu_fit": t1 - t0, "cpu_rank": t2 - t1}
        finally:
            os.chdir(cwd)
    print(f"\nscore = median seat a_w over speeds and load cases, m/s^2; ranking with {args.draws} draws")
    print(f"{'supplier':8s} {'true n/p':>10s} {'fitted front n/p':>17s} {'fitted rear n/p':>16s} "
          f"{'median':>7s} {'p05':>7s} {'p95':>7s} {'truth':>7s} {'inside':>6s} {'lin@drop':>8s} "
          f"{'CPU fit/rank s':>14s}")
    inside_all = True
    for name, r in rows.items():
        s = r["score"]
        inside = s["p05_m_s2"] <= r["truth"] <= s["p95_m_s2"]
        inside_all &= inside
        fl = "/".join(f"{r['fit'][pos]['parameters'][k]:.2f}" for pos in ("front",) for k in ("n", "p"))
        rl = "/".join(f"{r['fit'][pos]['parameters'][k]:.2f}" for pos in ("rear",) for k in ("n", "p"))
        print(f"{name:8s} {r['n']:.2f}/{r['p']:.2f}  {fl:>17s} {rl:>16s} {s['median_m_s2']:7.4f} "
              f"{s['p05_m_s2']:7.4f} {s['p95_m_s2']:7.4f} {r['truth']:7.4f} {str(inside):>6s} {r['linear']:8.4f} "
              f"{r['cpu_fit']:6.1f}/{r['cpu_rank']:6.1f}")
    names = list(rows)
    wrong, wrong_lin = [], []
    for a in range(len(names)):
        for b in range(a + 1, len(names)):
            x, y = rows[names[a]], rows[names[b]]
            if abs(x["truth"] / y["truth"] - 1) <= 0.10:
                continue
            if np.sign(x["score"]["median_m_s2"] - y["score"]["median_m_s2"]) != np.sign(x["truth"] - y["truth"]):
                wrong.append((names[a], names[b]))
            if np.sign(x["linear"] - y["linear"]) != np.sign(x["truth"] - y["truth"]):
                wrong_lin.append((names[a], names[b]))
    print("order by truth   : " + " < ".join(sorted(names, key=lambda k: rows[k]["truth"])))
    print("order by ranking : " + " < ".join(sorted(names, key=lambda k: rows[k]["score"]["median_m_s2"])))
    print("order by linear fit at drop-test load: " + " < ".join(sorted(names, key=lambda k: rows[k]["linear"])))
    print(f"every true score inside its 90 % interval: {inside_all}")
    print(f"pairs with truths > 10 % apart ordered wrong: ranking {wrong or 'none'}; "
          f"linear at drop-test load {wrong_lin or 'none'}")
    return 0 if inside_all and not wrong else 1


if __name__ == "__main__":
    sys.exit(main())
