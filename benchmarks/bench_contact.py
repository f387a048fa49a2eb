"""Speed of the unilateral-contact solver on a batch of runs, against solve_ivp with events.

Run: ``python benchmarks/bench_contact.py [--runs 1000] [--ivp-cases 3]`` (one core: OMP_NUM_THREADS=1
etc. are set here). Prints the machine, then

1. wall and CPU time of one :func:`forkride.ride.contact.simulate` batch: 4-DOF loaded truck, 20 s at
   2 kHz, tire stiffness and damping drawn around the reference tires (seeded), a track of 10 flat
   bars (4.5 mm x 25 mm, 2 mm ramps) at 0.9 m/s, seat and body-CoM accelerations;
2. the time of the solve_ivp reference of ``tests/test_contact.py`` (Radau, rtol 1e-10, events) per
   case on a few of those runs, extrapolated to the batch, the ratio, and the agreement of a_w.

The batch is timed twice, as the ranking calls it (accelerations into a buffer, force and contact
summarised): first into freshly allocated memory (its first touch is part of the cost on some
virtual machines), then into the same buffer again; the ratio uses the second.

3. the nonlinear case: the same 1,000 half-cars with Hunt-Crossley tires (``n = p = 1.5``, the same tangent
   stiffness and damping at the static loads) over the same floor, integrated by
   :func:`forkride.ride.law.integrator.integrate` (the ranking's law integrator), its CPU beside the linear
   batch's, and the most and the least bouncing run against the solve_ivp reference
   :func:`forkride.ride.law.reference.reference_run` (a bouncing one also with the bars 0.1 % higher in the
   reference, the yardstick of its chaos).

Targets: <= 3 s on one core for 1,000 runs; >= 100 x faster than solve_ivp. ``--load-case`` and
``--bar-height`` change how many runs lift off (the loaded truck's light rear lifts off on 4.5 mm bars
for most tires; ``--bar-height 0.0005``: none does).
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import platform
import time
from pathlib import Path

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402
import yaml  # noqa: E402

from forkride.ride import contact
from forkride.ride import halfcar
from forkride.evaluate import iso2631  # noqa: E402

HERE = Path(__file__).resolve().parent
CFG = yaml.safe_load((HERE.parent / "config.yaml").read_text())


def _tests():
    spec = importlib.util.spec_from_file_location("contact_tests", HERE.parent / "tests" / "test_contact.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def track(t, delay, speed, n_bars=10, first_m=0.5, spacing_m=1.6, ramp=0.002, width=0.025, height=0.0045):
    """Floor under the front and rear wheel: ``n_bars`` trapezoidal flat bars."""
    def one(tt):
        x = tt * speed
        out = np.zeros_like(tt)
        for i in range(n_bars):
            xi = x - (first_m + i * spacing_m)
            out = np.maximum(out, height * np.clip(np.minimum(xi, width - xi) / ramp, 0.0, 1.0))
        return out
    return np.vstack([one(t), one(t - delay)])


def models(runs, seed=20261216, load_case="loaded"):
    tires = CFG["reference_tires"]
    p0 = halfcar.params_from_config(CFG["vehicle"], load_case, tires["front"], tires["rear"])
    rng = np.random.default_rng(seed)
    ks = rng.uniform(0.6, 1.6, size=(runs, 2))
    cs = rng.uniform(0.5, 1.5, size=(runs, 2))
    return [halfcar.four_dof(p0.with_tires(k_wf=p0.k_wf * a, k_wr=p0.k_wr * b, c_wf=p0.c_wf * c, c_wr=p0.c_wr * d))
            for (a, b), (c, d) in zip(ks, cs)], p0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=1000)
    ap.add_argument("--ivp-cases", type=int, default=3)
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--load-case", default="loaded", help="vehicle load case of config.yaml")
    ap.add_argument("--bar-height", type=float, default=0.0045, help="m")
    args = ap.parse_args()
    fs, speed = 2000.0, 0.9
    print(f"machine: {platform.platform()}, {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} CPUs, Python {platform.python_version()}, numpy {np.__version__}")
    mdls, p0 = models(args.runs, load_case=args.load_case)
    t = np.arange(int(round(args.duration * fs))) / fs
    r = track(t, p0.wheelbase_m / speed, speed, height=args.bar_height)
    d = p0.seat_offset_m
    rows = np.array([[[d, 1.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]]])
    cm = contact.from_halfcar(mdls)
    # as the ranking calls it: accelerations into a buffer, force and contact summarised over the window
    buf = np.empty((args.runs, 2, t.size))
    timings = []
    for label in ("fresh output memory", "output buffer reused"):
        t0, c0 = time.perf_counter(), time.process_time()
        res = contact.simulate(cm, r[None], fs, outputs=rows, histories=False, out=buf)
        timings.append((label, time.perf_counter() - t0, time.process_time() - c0))
    wall, cpu = timings[-1][1:]
    lifting = int(np.sum(res.off_fraction > 0))
    print(f"batch: {args.runs} runs x {t.size} samples (4-DOF, 8 states, {args.duration:g} s at {fs:g} Hz, "
          f"{args.load_case}, bars {args.bar_height * 1e3:g} mm), "
          f"{lifting} runs with a contact off (median off share of those "
          f"{np.median(res.off_fraction[res.off_fraction > 0]) if lifting else 0:.4f}, "
          f"max switches {res.n_switches.max()})")
    for label, w_, c_ in timings:
        print(f"  contact.simulate ({label}): wall {w_:.2f} s, CPU {c_:.2f} s ({w_ / args.runs * 1e3:.2f} ms per run)")

    tests = _tests()
    # a few cases, lifting ones first
    order = np.argsort(-res.off_fraction)[: args.ivp_cases]
    times, cpus = [], []
    for i in order:
        c_ = contact.from_halfcar([mdls[i]])
        t1, c1 = time.perf_counter(), time.process_time()
        ref = tests.ivp_reference(c_.M[0], c_.C0[0], c_.K0[0], c_.W[0], c_.k[0], c_.c[0], c_.static_load[0],
                                  r, fs, np.zeros(4), np.zeros(4), rows[0])
        times.append(time.perf_counter() - t1)
        cpus.append(time.process_time() - c1)
        aw = iso2631.evaluate(res.acc[i, 0], fs)["a_w_m_s2"]
        aw_ref = iso2631.evaluate(ref["acc"][0], fs)["a_w_m_s2"]
        print(f"  solve_ivp run {i}: wall {times[-1]:.2f} s, CPU {cpus[-1]:.2f} s, off share {res.off_fraction[i]:.4f}, "
              f"switches {res.n_switches[i]} (ref {ref['switches']}), seat a_w rel. difference "
              f"{abs(aw - aw_ref) / aw_ref:.2e}")
    nonlinear(mdls, r, fs, rows, cpu, res)
    if not times:
        return
    per_case, per_case_cpu = float(np.mean(times)), float(np.mean(cpus))
    print(f"  solve_ivp: wall {per_case:.2f} s, CPU {per_case_cpu:.2f} s per case -> "
          f"{per_case * args.runs:.0f} s wall, {per_case_cpu * args.runs:.0f} s CPU for {args.runs} runs (extrapolated)")
    print(f"  ratio: {per_case * args.runs / wall:.0f} x faster (wall), "
          f"{per_case_cpu * args.runs / cpu:.0f} x faster (CPU)")


def nonlinear(mdls, r, fs, rows, cpu_linear, res_linear):
    """The batch with Hunt-Crossley tires through the law integrator (same models, floor and outputs)."""
    from forkride.ride.law import integrator, reference
    from forkride.tirelaw import TireLaw

    def hc(k, c, load, n=1.5):
        ds = n * load / k
        return TireLaw(K=load / ds**n, n=n, C=c / ds**n, p=n)

    P = [halfcar.static_tire_loads_n(m.params) for m in mdls]
    laws = [(hc(m.params.k_wf, m.params.c_wf, Pf), hc(m.params.k_wr, m.params.c_wr, Pr)) for m, (Pf, Pr) in zip(mdls, P)]
    lawa = integrator.law_arrays(laws)
    Pa = np.array(P)
    ds = (Pa / lawa["K"]) ** (1.0 / lawa["n"])
    kt, ct = lawa["n"] * lawa["K"] * ds ** (lawa["n"] - 1), lawa["C"] * ds ** lawa["p"]
    lp = integrator.linear_parts(mdls[0], rows[0], np.median(kt, axis=0), np.median(ct, axis=0))
    B, nt = len(mdls), r.shape[1]
    rp = np.concatenate([r, r[:, -1:] + (r[:, -1:] - r[:, -2:-1])], axis=1)
    rd = np.diff(rp, axis=1) * fs
    rd = np.concatenate([rd, rd[:, -1:]], axis=1)
    acc = np.empty((B, 2, nt))
    t0, c0 = time.perf_counter(), time.process_time()
    fmax, n_off = integrator.integrate([(slice(0, B), lp)], lawa, ds, rp.T[:, None, :].copy(),
                                       rd.T[:, None, :].copy(), np.zeros(B, dtype=np.int64), fs, integrator.SUBSTEPS,
                                       acc, np.array([[0, nt]] * B))
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    print(f"nonlinear case (Hunt-Crossley n = p = 1.5, same tangents): law integrator wall {wall:.2f} s, CPU {cpu:.2f} s "
          f"({cpu / cpu_linear:.2f} x the linear batch's CPU), {int(np.sum(n_off > 0))} runs with a contact off")
    # the most bouncing run, and the one whose wheels stay on the floor longest (fewest off samples)
    for label, i in (("most lift-off", int(np.argmax(n_off))), ("least lift-off", int(np.argmin(n_off)))):
        t1 = time.process_time()
        ref = reference.reference_run(mdls[i].params, laws[i], r, fs)
        aw = iso2631.evaluate(acc[i, 0], fs)["a_w_m_s2"]
        aw_ref = iso2631.evaluate(ref["acc"][0], fs)["a_w_m_s2"]
        print(f"  solve_ivp (DOP853, rtol 1e-10, events) run {i} ({label}, {int(n_off[i])} samples off): CPU "
              f"{time.process_time() - t1:.2f} s, switches {ref['switches']}, seat a_w rel. difference "
              f"{abs(aw - aw_ref) / aw_ref:.2e}")
        if n_off[i] > 0:
            # the yardstick of a bouncing run: the reference itself with the floor 0.1 % higher
            ref2 = reference.reference_run(mdls[i].params, laws[i], r * 1.001, fs)
            aw2 = iso2631.evaluate(ref2["acc"][0], fs)["a_w_m_s2"]
            print(f"    solve_ivp with the bars 0.1 % higher: seat a_w moves by {abs(aw2 - aw_ref) / aw_ref:.2e} "
                  "(a bouncing run is chaotic: the ranking takes statistics over speeds and draws)")


if __name__ == "__main__":
    main()
