"""The ranking of tires outside the law family against a truth ridden with their true force laws.

Run: ``python benchmarks/off_family_truth.py [--draws 100] [--noise 1.0] [--speeds 11]``. Three
suppliers on the paper's Table 1 wheels: ``cubic`` (both tires ``0.6 k d + 0.4 k d^3 / (10 mm)^2 + c d'``,
:func:`forkride.tirelaw.cubic_stiffening`), ``hertzlin`` (Hertz ``K d^1.5`` to 6 mm, then its tangent
line, :func:`forkride.tirelaw.hertz_then_linear`) and, as a control, ``power`` (a law of the family,
n 1.3, p 0.5). For each it

1. synthesises two drops per tire from the true law (0.25 and 0.24 m, 25.6 kHz, AC-coupled, noise,
   24-bit; as ``benchmarks/law_truth.py``) and runs the pipeline's stages on them: the manifest, the fit
   (law, lack of fit, operating points) and the ranking's Monte Carlo with ``--draws`` draws;
2. rides the true laws over the nominal test track at every speed and load case with the ``solve_ivp``
   reference (:func:`forkride.ride.law.reference.reference_run`, which takes any force law), ISO 2631-1
   Wk at the seat over each run's window: the true score is the median seat a_w;
3. for the control, also rides its true law with the ranking's own integrator: the truth harness must
   agree with it, or its verdict on the others means nothing;
4. prints per supplier the lack-of-fit statistic, the score's median and 90 % interval, the truth and
   whether the interval holds it.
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

from forkride.compare import robust  # noqa: E402
from forkride.evaluate.batch import apply_weighting_batch, windowed_metrics  # noqa: E402
from forkride.pipeline import stages  # noqa: E402
from forkride.pipeline.manifest import manifest_record  # noqa: E402
from forkride.ride import halfcar, track  # noqa: E402
from forkride.ride.law import reference  # noqa: E402
from forkride.study import Ranking, Vehicle  # noqa: E402
from forkride.tirelaw import TireLaw, cubic_stiffening, hertz_then_linear  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CFG = yaml.safe_load((ROOT / "config.yaml").read_text(encoding="utf-8"))
SCHEMA = ROOT / "workflow" / "schemas" / "supplier.schema.yaml"


def _module(name):
    spec = importlib.util.spec_from_file_location(name, Path(__file__).with_name(f"{name}.py"))
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


law_truth = _module("law_truth")
bench_law = _module("bench_law")


def laws_of(name: str) -> dict:
    out = {}
    for pos in ("front", "rear"):
        t = CFG["reference_tires"][pos]
        if name == "cubic":
            out[pos] = cubic_stiffening(t["k_n_per_m"], t["c_n_s_per_m"])
        elif name == "hertzlin":
            out[pos] = hertz_then_linear(t["k_n_per_m"], t["c_n_s_per_m"])
        else:
            out[pos], _ = bench_law.drop_secant_law(t["k_n_per_m"], t["c_n_s_per_m"], t["mass_kg"], 1.3, 0.5)
    return out


def true_score(laws: dict, ranking: Ranking, vehicle: Vehicle, speeds) -> tuple[float, list]:
    """Median seat a_w of the true laws over the nominal track, ridden by the solve_ivp reference."""
    spec = track.from_config(ranking.track)
    fs = ranking.fs_hz
    tires = {pos: {**CFG["reference_tires"][pos]} for pos in ("front", "rear")}
    radii = (tires["front"]["diameter_m"] / 2, tires["rear"]["diameter_m"] / 2)
    aws = []
    for case in vehicle.case_ids:
        params = halfcar.params_from_config(vehicle, case, tires["front"], tires["rear"])
        runs = track.build_runs(spec, speeds, fs, vehicle.wheelbase_m, radii)
        for b in range(len(speeds)):
            ref = reference.reference_run(params, (laws["front"], laws["rear"]), runs.r[runs.road[b]], fs)
            m = windowed_metrics(apply_weighting_batch(ref["acc"][:1], fs, "Wk"), fs, runs.window[b:b + 1])
            aws.append(float(m["a_w_m_s2"][0]))
    return float(np.median(aws)), aws


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--draws", type=int, default=100)
    ap.add_argument("--noise", type=float, default=1.0)
    ap.add_argument("--speeds", type=int, default=None, help="only the first N of config.yaml's speeds")
    args = ap.parse_args()
    print(f"machine: {platform.machine()} {platform.processor() or ''} {os.cpu_count()} CPUs, "
          f"Python {platform.python_version()}")
    speeds = list(CFG["ranking"]["speeds_m_per_s"])[:args.speeds]
    ranking = Ranking.coerce({**CFG["ranking"], "draws": args.draws, "speeds_m_per_s": speeds})
    vehicle = Vehicle.coerce(CFG["vehicle"])
    rows = {}
    with tempfile.TemporaryDirectory() as tmp:
        cwd = os.getcwd()
        os.chdir(tmp)
        try:
            for i, name in enumerate(("cubic", "hertzlin", "power")):
                laws = laws_of(name)
                law_truth.write_supplier(Path("raw_data") / name, name, laws, args.noise, 2000 + i)
                man = manifest_record(Path("raw_data") / name, SCHEMA, max_file_bytes=64 * 2**20)
                fits = {pos: stages.fit_position(man, pos, reference_tires=CFG["reference_tires"],
                                                 protocol=CFG["protocol"], max_file_bytes=64 * 2**20,
                                                 vehicle=CFG["vehicle"])[0] for pos in ("front", "rear")}
                rec = stages.robust_supplier(fits, name, vehicle=vehicle, ranking=ranking)
                t0 = time.process_time()
                truth, _ = true_score(laws, ranking, vehicle, speeds)
                row = {"fits": fits, "score": rec["score"], "truth": truth, "cpu_truth": time.process_time() - t0,
                       "sigma_k": {pos: rec["uncertainty"][pos]["sigma_k_rel"] for pos in fits}}
                if name == "power":  # the harness against the ranking's own integrator on a law of the family
                    zero = {pos: {"sigma_k_rel": 0.0, "sigma_c_rel": 0.0} for pos in ("front", "rear")}
                    own = robust.evaluate_supplier(name, law_truth.true_tire(laws["front"], "front"),
                                                   law_truth.true_tire(laws["rear"], "rear"), zero,
                                                   vehicle=vehicle, ranking={**CFG["ranking"], "draws": 1,
                                                                             "speeds_m_per_s": speeds})
                    row["own"] = float(np.median([v for c in own["cases"].values()
                                                  for v in c["nominal"]["a_w_seat_m_s2"]]))
                rows[name] = row
        finally:
            os.chdir(cwd)
    print(f"\nscore = median seat a_w over {len(speeds)} speeds and both load cases, m/s^2; ranking with "
          f"{args.draws} draws")
    print(f"{'supplier':9s} {'chi2 front/rear':>16s} {'fitted n/p front':>17s} {'sigma_k front/rear':>19s} "
          f"{'median':>7s} {'p05':>7s} {'p95':>7s} {'truth':>7s} {'inside':>6s}")
    inside_all = True
    for name, r in rows.items():
        s = r["score"]
        ev = {pos: r["fits"][pos]["law"]["evidence"] for pos in ("front", "rear")}
        chi2 = "/".join(f"{ev[pos]['reduced_chi_square']['law']:.2f}" for pos in ("front", "rear"))
        par = r["fits"]["front"]["law"]["parameters"]
        inside = s["p05_m_s2"] <= r["truth"] <= s["p95_m_s2"]
        inside_all &= inside
        print(f"{name:9s} {chi2:>16s} {par['n']:.2f}/{par['p']:.2f}{'':>8s} "
              f"{100 * r['sigma_k']['front']:8.1f}/{100 * r['sigma_k']['rear']:.1f} % "
              f"{s['median_m_s2']:7.4f} {s['p05_m_s2']:7.4f} {s['p95_m_s2']:7.4f} {r['truth']:7.4f} {str(inside):>6s}")
    ctl = rows["power"]
    print(f"control (a law of the family): true score by solve_ivp {ctl['truth']:.4f}, by the ranking's "
          f"integrator {ctl['own']:.4f} (relative difference {abs(ctl['own'] / ctl['truth'] - 1):.1e})")
    print(f"every true score inside its 90 % interval: {inside_all}; CPU of the truth rides "
          + ", ".join(f"{n} {r['cpu_truth']:.0f} s" for n, r in rows.items()))
    return 0 if inside_all else 1


if __name__ == "__main__":
    sys.exit(main())
