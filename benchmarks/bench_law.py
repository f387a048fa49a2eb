"""The ranking model with progressive tires: its CPU against today's exact linear solver, and whether the
linearisation about the static point ranks tires as the full law does.

Run: ``python benchmarks/bench_law.py [--draws 50] [--repeat 2]`` (one core: OMP_NUM_THREADS=1 etc.
are set here). Prints the machine, then

1. CPU seconds of one supplier's Monte Carlo as the ranking runs it (config.yaml ``ranking``: every speed,
   both load cases, the nominal tires and ``--draws`` draws, in batches of
   :data:`forkride.compare.robust.CHUNK_RUNS`): today's exact solver
   (:func:`forkride.ride.contact.simulate_runs`, linear tires) and the integrator
   (:func:`forkride.ride.law.simulate_runs_law`, Hunt-Crossley tires ``n = p = 1.5`` with the same
   tangent stiffness and damping at the static loads), alternately ``--repeat`` times in this one process,
   with the ISO 2631-1 weighting and a_w of the ranking's evaluation, and their ratios;
2. the truth experiment: five suppliers whose drop tests (0.25 m, paper Table 1 wheel masses) give nearly
   the same secant stiffness and damping but whose laws differ (n 1.0 to 1.6, viscous, power or
   Hunt-Crossley damping). Their score (median seat a_w over the speeds and both load cases, nominal
   track, no draws, as :func:`forkride.compare.robust.evaluate_supplier`) with (a) the full law,
   (b) linear tires at each load case's tangent stiffness and damping, (c) linear tires at the drop's
   secant (the linear fit of a drop). Orders and scores side by side.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import time
from pathlib import Path

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402
import yaml  # noqa: E402

from forkride.compare.robust import CHUNK_RUNS  # noqa: E402
from forkride.evaluate.batch import BLOCK_RECORDS, apply_weighting_batch, windowed_metrics  # noqa: E402
from forkride.ride import contact, halfcar, track  # noqa: E402
from forkride.ride.law import simulate_runs_law, tangent_params  # noqa: E402
from forkride.study import Ranking  # noqa: E402
from forkride.tirelaw import TireLaw  # noqa: E402

HERE = Path(__file__).resolve().parent
CFG = yaml.safe_load((HERE.parent / "config.yaml").read_text())
TIRES = CFG["reference_tires"]
G = halfcar.G


def machine() -> str:
    u = platform.uname()
    return (f"{platform.processor() or u.machine} ({u.system} {u.release}, {u.machine}), {os.cpu_count()} CPUs, "
            f"Python {platform.python_version()}, numpy {np.__version__}")


def hunt_crossley_like(k, c, load, n=1.5):
    """Hunt-Crossley law ``K d^n + C d^n d'`` with tangent stiffness ``k`` and damping ``c`` at ``load``."""
    ds = n * load / k
    return TireLaw(K=load / ds**n, n=n, C=c / ds**n, p=n)


def scores(acc, window, fs):
    out = np.empty(acc.shape[0])
    for lo in range(0, acc.shape[0], BLOCK_RECORDS):
        sl = slice(lo, min(lo + BLOCK_RECORDS, acc.shape[0]))
        out[sl] = windowed_metrics(apply_weighting_batch(acc[sl], fs, "Wk"), fs, window[sl])["a_w_m_s2"]
    return out


def monte_carlo_runs(draws, rng):
    """One supplier's runs: (params, laws, speed), nominal tires then ``draws`` draws, per load case."""
    rk = Ranking.coerce(CFG["ranking"])
    runs = []
    for case in CFG["vehicle"]["load_cases"]:
        p0 = halfcar.params_from_config(CFG["vehicle"], case, TIRES["front"], TIRES["rear"])
        Pf, Pr = halfcar.static_tire_loads_n(p0)
        for i in range(draws + 1):
            f = np.ones(4) if i == 0 else np.exp(np.array([0.05, 0.05, 0.15, 0.15]) * rng.standard_normal(4))
            p = p0.with_tires(k_wf=p0.k_wf * f[0], k_wr=p0.k_wr * f[1], c_wf=p0.c_wf * f[2], c_wr=p0.c_wr * f[3])
            laws = (hunt_crossley_like(p.k_wf, p.c_wf, Pf), hunt_crossley_like(p.k_wr, p.c_wr, Pr))
            runs += [(p, laws, v) for v in rk.speeds_m_per_s]
    return runs, rk


def cost(draws: int, repeat: int):
    runs, rk = monte_carlo_runs(draws, np.random.default_rng(2631))
    spec = track.from_config(rk.track)
    radii = (TIRES["front"]["diameter_m"] / 2, TIRES["rear"]["diameter_m"] / 2)
    fs, L = rk.fs_hz, CFG["vehicle"]["wheelbase_m"]
    order = sorted(range(len(runs)), key=lambda n: (runs[n][2], n))  # slowest first, as the ranking batches
    batches = [[runs[n] for n in order[lo:lo + CHUNK_RUNS]] for lo in range(0, len(order), CHUNK_RUNS)]
    nts = [int(math.ceil(track.duration_s(spec, min(r[2] for r in b), L, radii) * fs)) + 1 for b in batches]
    buf = np.empty((min(CHUNK_RUNS, len(runs)), 2, max(nts)))
    cpu = {"exact linear": [], "law integrator": []}
    cpu_eval = {k: [] for k in cpu}
    aw = {}
    lift = {}
    for _ in range(repeat):
        for label in cpu:
            t_sim = t_all = 0.0
            a_all, l_all = [], []
            for b, nt in zip(batches, nts):
                c0 = time.process_time()
                params, laws, sp = [r[0] for r in b], [r[1] for r in b], [r[2] for r in b]
                out = buf[:len(b), :, :nt]
                if label == "exact linear":
                    res = contact.simulate_runs(params, spec, sp, fs, radii, nt=nt, out=out)
                else:
                    res = simulate_runs_law(params, laws, spec, sp, fs, radii, nt=nt, out=out)
                c1 = time.process_time()
                a_all.append(scores(res.seat_acc, res.window, fs))
                l_all.append(res.lift_off)
                t_sim += c1 - c0
                t_all += time.process_time() - c0
            cpu[label].append(t_sim)
            cpu_eval[label].append(t_all)
            aw[label], lift[label] = np.concatenate(a_all), np.concatenate(l_all)
    print(f"\n1. One supplier's Monte Carlo: {len(runs)} runs (2 load cases x {len(rk.speeds_m_per_s)} speeds x "
          f"({draws} draws + nominal)), {fs:g} Hz, batches of <= {CHUNK_RUNS}, samples {nts}; "
          f"runs with lift-off: {int(np.sum(lift['law integrator'] > 0))} (law), "
          f"{int(np.sum(lift['exact linear'] > 0))} (linear)")
    for label in cpu:
        print(f"  {label:15s}: solver CPU {' / '.join(f'{x:.2f}' for x in cpu[label])} s, with the a_w evaluation "
              f"{' / '.join(f'{x:.2f}' for x in cpu_eval[label])} s")
    r_sim = min(cpu["law integrator"]) / min(cpu["exact linear"])
    r_all = min(cpu_eval["law integrator"]) / min(cpu_eval["exact linear"])
    print(f"  ratio law / exact (best of {repeat}): solver {r_sim:.2f} x, solver + a_w evaluation {r_all:.2f} x")
    print(f"  seat a_w, Hunt-Crossley n = 1.5 vs linear tangent tires: median ratio "
          f"{np.median(aw['law integrator'] / aw['exact linear']):.4f}")


def drop_secant_law(k_sec, c_sec, mass, n, p, h0=0.25):
    """The law ``K d^n + C d^p d'`` whose drop from ``h0`` peaks at the deflection where its spring's secant
    ``F / d`` is ``k_sec`` (energy balance without damping: ``m g (h0 + d) = K d^(n+1) / (n+1)``), and
    whose damping at half that deflection is ``c_sec``."""
    a, b, c = k_sec / (n + 1), -mass * G, -mass * G * h0
    d = (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a)
    return TireLaw(K=k_sec * d ** (1 - n), n=n, C=c_sec / (d / 2) ** p, p=p), d


#: The truth experiment's suppliers: (name, n, p, secant factor, damping factor) on the reference tires.
SUPPLIERS = [("alpha", 1.0, 0.0, 1.00, 1.00), ("bravo", 1.15, 0.0, 0.99, 1.05),
             ("charlie", 1.3, 1.3, 1.02, 0.95), ("delta", 1.45, 0.5, 0.98, 1.00), ("echo", 1.6, 1.6, 1.01, 1.02)]


def truth():
    rk = Ranking.coerce(CFG["ranking"])
    spec = track.from_config(rk.track)
    radii = (TIRES["front"]["diameter_m"] / 2, TIRES["rear"]["diameter_m"] / 2)
    fs = rk.fs_hz
    speeds = list(rk.speeds_m_per_s)
    cases = list(CFG["vehicle"]["load_cases"])
    rows = []
    for name, n, p, kf, cf in SUPPLIERS:
        laws, secant, info = [], [], []
        for pos in ("front", "rear"):
            t = TIRES[pos]
            law, d = drop_secant_law(t["k_n_per_m"] * kf, t["c_n_s_per_m"] * cf, t["mass_kg"], n, p)
            laws.append(law)
            secant.append({**t, "k_n_per_m": t["k_n_per_m"] * kf, "c_n_s_per_m": t["c_n_s_per_m"] * cf})
        runs_law, runs_tan, runs_sec, tangent = [], [], [], {}
        for case in cases:
            p_sec = halfcar.params_from_config(CFG["vehicle"], case, secant[0], secant[1])
            p_tan = tangent_params(p_sec, laws[0], laws[1])
            tangent[case] = (p_tan.k_wf, p_tan.k_wr)
            runs_law += [p_tan] * len(speeds)
            runs_sec += [p_sec] * len(speeds)
        sp = speeds * len(cases)
        res = {
            "law": simulate_runs_law(runs_law, [tuple(laws)] * len(sp), spec, sp, fs, radii),
            "tangent": contact.simulate_runs(runs_law, spec, sp, fs, radii),
            "secant": contact.simulate_runs(runs_sec, spec, sp, fs, radii),
        }
        sc = {k: float(np.median(scores(v.seat_acc, v.window, fs))) for k, v in res.items()}
        lo = float(np.mean(res["law"].lift_off))
        rows.append((name, n, p, tangent, sc, lo))
    print("\n2. Truth experiment: drop secant about the paper's Table 1 tires (0.25 m drop), laws differ; score ="
          " median seat a_w over speeds and both load cases (nominal track, no draws), m/s^2")
    print(f"  {'supplier':8s} {'n':>4s} {'p':>4s}  {'k_t front unl/ld MN/m':>22s} {'k_t rear unl/ld':>16s}"
          f"  {'law':>7s} {'tangent':>7s} {'secant':>7s}  {'lift-off (law)':>14s}")
    for name, n, p, tg, sc, lo in rows:
        kt = "/".join(f"{tg[c][0] / 1e6:.2f}" for c in cases)
        kr = "/".join(f"{tg[c][1] / 1e6:.2f}" for c in cases)
        print(f"  {name:8s} {n:4.2f} {p:4.2f}  {kt:>22s} {kr:>16s}  {sc['law']:7.4f} {sc['tangent']:7.4f} "
              f"{sc['secant']:7.4f}  {lo:14.3f}")
    for key in ("law", "tangent", "secant"):
        order = sorted(rows, key=lambda r: r[4][key])
        print(f"  order by {key:8s}: " + " < ".join(f"{r[0]} ({r[4][key]:.4f})" for r in order))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--draws", type=int, default=50)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--skip-cost", action="store_true")
    args = ap.parse_args()
    print(f"machine: {machine()}")
    if not args.skip_cost:
        cost(args.draws, args.repeat)
    truth()


if __name__ == "__main__":
    main()
