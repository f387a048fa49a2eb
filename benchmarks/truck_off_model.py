"""The truck calibration on trucks and seats it was not built for: rides simulated from stated trucks, calibrated.

Run, from the repository, with the fit records of a run's tires in ``results/fits/`` (each supplier's
``front.json`` and ``rear.json``, as the workflow's fit rules write them)::

    python benchmarks/truck_off_model.py [--cases 1 2 3 4 5] [--fits results/fits] [--config config.yaml]
                                         [--seeds 20261213 1 2 3]

Each case writes a truck folder into a temporary folder (its truths in ``benchmarks/truck_cases.py``), from a
STATED truck and seat ridden by the test-track truth (:func:`forkride.truck.testtrack.simulate_test_ride`,
solve_ivp, the seat coupled, over the configured ranking track on ``make_demo_data``'s smooth floor) at the
demo's six load case and speed combinations (``make_demo_data.TRUCK_RIDES``: true speeds a few % off nominal,
unknown pre-rolls), through the demo's sensor chain (``TRUCK_SENSOR``: engine tone, noise, AC coupling; the
pad feels the tone through the seat), and calibrates it by the pipeline's own stage (:func:`forkride.pipeline.stages.calibrate_truck`)
on the fit records of the tires that were on the truck. The cases:

1. **Moved truck**: mounts k 3.5e7 / 8e6 N/m, c 1.2e4 / 9e3 N s/m (front / rear); seat 1.6 Hz, 0.40, 90 kg
   at 0.85 m behind the front axle; cushionline's true tires (as the demo's).
2. **Another tire on the truck**: the demo truck and seat on softgrip's true tires, progressive
   (``make_demo_data.PROGRESSIVE``: ``F = K d^n + C d^p d'`` with the secant stiffness and damping at
   ``D_REF_M`` the ``DEMO`` factors times the reference tire's); truck.yaml's ``tires: softgrip``.
3. **A seat that is not one suspension**: the demo truck with a
   :class:`forkride.truck.testtrack.TwoStageSeatTruth` (the demo's 1.9 Hz, 0.30 suspension under a 30 kg
   seat top carrying a 45 kg driver on a 5 Hz, 0.15 cushion). Its suspension's frequency and damping are
   printed as the seat's truth: the calibration states them for the whole suspended mass with the cushion
   locked, as the truth does; where it fits two stages, the cushion's frequency, damping and the driver's
   share are compared too.
4. **Other export layouts**: the demo's own rides (``make_demo_data.truck_truth``), calibrated as the demo
   writes them and re-exported as other tools would write them: a CSV with a comment header, the time in
   ms and the channels in g; a tab-separated file resampled to 2 kHz with the rate only in the header; a
   CSV of unnamed, unit-less columns, the pad first, with truck.yaml giving ``units`` and the channels by
   number. Every parameter is compared with the demo layout's, in units of its std.

5. **Without the floor**: the demo's truck, seat and tires ridden without the demo's smooth floor (the sensor
   chain only), so that the model lacks nothing the rides hold but the integrator.

Printed per case: status, reason, flags and the seat fit's reduced chi-square; each parameter's calibrated
value, std, the truth and ``z = (value - truth) / std``, and ``z'``, the same with the std these rides call
for: the rides here are ridden on the very tires that were dropped, so the configured transfer from drop to
rolling tire (``ranking.uncertainty.transfer_*``), which the std holds (docs/truck.md), is taken out of its
tires' part; per ride the measured seat-pad a_w and the model's
and the leave-one-out prediction's error against it, and the model's range over speeds near the
estimated one by which the calibration judges a ride (%, seat base too). Then the CPU time per case
(simulation and calibration) and the machine. The exit status is 0: the script prints figures.

With ``--seeds``, every case is ridden once per seed: the sensor's noise, the engine's phase and the floor
are the seed's, and with a seed other than the demo's (``truck_cases.SEED``) every ride's true speed moves by up
to ``truck_cases.SEED_SPEED_REL`` and its pre-roll by up to 0.3 s. Per case, each parameter's scatter over the seeds
is printed against its mean stated std and its rides' part (``sd/rides``: about 1 where that part is honest),
with every seed's z.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import math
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

from forkride.pipeline.stages import calibrate_truck  # noqa: E402
from forkride.study import Study  # noqa: E402
from forkride.truck import testtrack  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("truck_cases", Path(__file__).with_name("truck_cases.py"))
cases = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cases)
SEED = cases.SEED
demo_module, true_tires, ride_truth, reexport, truth_of = (cases.demo_module, cases.true_tires, cases.ride_truth,
                                                           cases.reexport, cases.truth_of)


def calibrate(folder: Path, study: Study, fits_dir: Path, tires: str) -> dict:
    fits = [fits_dir / tires / f"{pos}.json" for pos in ("front", "rear")]
    for p in fits:
        if not p.is_file():
            raise SystemExit(f"{p}: file not found: the fit records of supplier '{tires}' are needed (run the "
                             "workflow's fit rules, or pass --fits)")
    return calibrate_truck(folder, [str(p) for p in fits], vehicle=study.vehicle, ranking=study.ranking,
                           max_file_bytes=study.max_file_bytes)


def _pct(model, measured):
    if model is None or measured is None:
        return "      -"
    return f"{100 * (model / measured - 1):+7.1f}"


def _span(rng, measured) -> str:
    """The model's range over speeds near the estimated one (the calibration judges a ride by it), % of measured."""
    if not rng or measured is None:
        return f"{'-':>13s}"
    return f"{100 * (rng[0] / measured - 1):+6.1f}..{100 * (rng[1] / measured - 1):+5.1f}"


def std_without_transfer(out: dict, name: str, transfer: tuple) -> float | None:
    """A parameter's std with the configured transfer (k, c: relative) taken out of its tires' part."""
    from forkride.truck.tirespread import tire_log_covariance

    p, ts = out["parameters"][name], out.get("tires_sensitivity") or {}
    G = (ts.get("log_response") or {}).get(name)
    if not p.get("std") or G is None:
        return p.get("std")
    v = p["value"]
    log_var = math.log1p((p["std"] / v) ** 2) - math.log1p(((p.get("std_tires") or 0.0) / v) ** 2)
    S = tire_log_covariance(ts["sigmas"])
    d = np.diag_indices(4)
    S[d] = np.maximum(S[d] - np.array([transfer[0], transfer[1]] * 2) ** 2, 0.0)
    G = np.asarray(G)
    return v * math.sqrt(math.expm1(max(log_var, 0.0) + float(G @ S @ G)))


def report(title: str, out: dict, truth: dict, cpu: dict, reference: dict | None = None,
           transfer: tuple = (0.0, 0.0)) -> dict:
    """Print one case; return its figures (z per parameter, per-ride errors)."""
    print(f"\n== {title}")
    print(f"status: {out['status']}" + (f"; reason: {out['reason']}" if out.get("reason") else ""))
    for line in out.get("problems", []) + out.get("flags", []):
        print(f"  note: {line}")
    sf = out.get("seat_fit") or {}
    if sf:
        print(f"seat fit: {sf.get('stages', 1)} stage(s), reduced chi-square {sf.get('chi2_reduced', float('nan')):.2f} "
              f"over {sf.get('points')} points in {sf.get('band_hz')} Hz, lack of fit {sf.get('lack_of_fit')}"
              + (f"; one suspension's {sf['one_stage_chi2_reduced']:.1f}" if sf.get("one_stage_chi2_reduced") else ""))
    head = f"{'parameter':28s} {'value':>12s} {'std':>11s} {'truth':>11s} {'z':>7s} {chr(122) + chr(39):>7s} {'identified':>10s}"
    if reference is not None:
        head += f" {'demo layout':>12s} {'diff/std':>9s}"
    print(head)
    zs, zs1, diffs = {}, {}, {}
    for name, p in out.get("parameters", {}).items():
        v, s, tr = p.get("value"), p.get("std"), truth.get(name)
        z = (v - tr) / s if (v is not None and s and tr is not None) else None
        s1 = std_without_transfer(out, name, transfer) if out.get("status") == "calibrated" else None
        z1 = (v - tr) / s1 if (v is not None and s1 and tr is not None) else None
        zs[name] = z
        zs1[name] = z1
        row = (f"{name:28s} {v:12.5g} {s if s is not None else float('nan'):11.3g} "
               f"{tr if tr is not None else float('nan'):11.4g} {z if z is not None else float('nan'):7.2f} "
               f"{z1 if z1 is not None else float('nan'):7.2f} {str(p.get('identified')):>10s}")
        if reference is not None:
            rp = reference["parameters"].get(name, {})
            d = (v - rp["value"]) / rp["std"] if rp.get("std") else None
            diffs[name] = d
            row += f" {rp.get('value', float('nan')):12.5g} {d if d is not None else float('nan'):9.3f}"
        print(row)
    print(f"{'ride':24s} {'meas base':>9s} {'model %':>7s} {'LOO %':>7s} {'range %':>13s} | {'meas pad':>8s} "
          f"{'model %':>7s} {'LOO %':>7s} {'range %':>13s}")
    rides = []
    for r in out.get("rides", []):
        mb, mp = r.get("measured_seat_base_aw_m_s2"), r.get("measured_seat_pad_aw_m_s2")
        row = {"file": r["file"], "base_model": r.get("model_seat_base_aw_m_s2"),
               "base_loo": r.get("predicted_seat_base_aw_m_s2"), "pad_model": r.get("model_seat_pad_aw_m_s2"),
               "pad_loo": r.get("predicted_seat_pad_aw_m_s2"), "base": mb, "pad": mp}
        rides.append(row)
        print(f"{r['file']:24s} {mb if mb is not None else float('nan'):9.3f} {_pct(row['base_model'], mb)} "
              f"{_pct(row['base_loo'], mb)} {_span(r.get('model_seat_base_aw_range_m_s2'), mb)} | "
              f"{mp if mp is not None else float('nan'):8.3f} {_pct(row['pad_model'], mp)} {_pct(row['pad_loo'], mp)} "
              f"{_span(r.get('model_seat_pad_aw_range_m_s2'), mp)}")
    print("CPU: " + ", ".join(f"{k} {v:.1f} s" for k, v in cpu.items()))
    return {"status": out["status"], "reason": out.get("reason", ""), "z": zs, "z_without_transfer": zs1,
            "diff_over_std": diffs,
            "rides": rides, "cpu_s": cpu, "chi2_reduced": sf.get("chi2_reduced"),
            "calibration": {k: v for k, v in out.items() if k != "series"}}


def _transfer(study: Study) -> tuple:
    u = study.ranking.uncertainty
    return (u.rel("transfer_k"), u.rel("transfer_c"))


def run_case(k: int, config: dict, study: Study, demo, fits_dir: Path, tmp: Path, seed: int = SEED) -> dict:
    seat_x = float(demo.TRUCK_SEAT_BEHIND_FRONT_AXLE_M)
    write = dict(truck_name="TCM 25 counterbalance truck, off-model case (fictional)", test_date="2026-12-23")
    cpu = {}
    if k in (1, 2, 3, 5):
        mount, seat, tires = dict(demo.TRUCK_MOUNT), demo.TRUCK_SEAT, demo.TRUCK_TIRES
        if k == 1:
            mount, seat, seat_x = cases.MOVED_MOUNT, cases.MOVED_SEAT, cases.MOVED_SEAT_BEHIND_FRONT_AXLE_M
        elif k == 2:
            tires = cases.PROGRESSIVE_TIRES
        elif k == 3:
            seat = cases.TWO_STAGE_SEAT
        laws, radii = true_tires(config, demo, tires)
        t0 = time.process_time()
        rides = ride_truth(config, demo, mount=mount, seat=seat, seat_x_m=seat_x, laws=laws, radii=radii, floor=k != 5,
                           seed=seed)
        folder = tmp / f"case{k}_{seed}"
        testtrack.write_truck_folder(folder, rides, tires=tires, seat_behind_front_axle_m=seat_x, **write)
        cpu["simulation"] = time.process_time() - t0
        t0 = time.process_time()
        out = calibrate(folder, study, fits_dir, tires)
        cpu["calibration"] = time.process_time() - t0
        title = {1: "1. moved truck (mounts, seat 1.6 Hz / 0.40 / 90 kg at 0.85 m; cushionline)",
                 2: f"2. another tire on the truck ({tires}, progressive; the demo truck and seat)",
                 3: "3. a seat that is not one suspension (the demo truck; 1.9 Hz / 0.30 suspension, 30 kg top, "
                    "45 kg driver on a 5 Hz / 0.15 cushion)",
                 5: "5. the demo truck and seat without the demo's floor (the sensor chain only)"}[k]
        return report(title, out, truth_of(mount, seat), cpu, transfer=_transfer(study))
    t0 = time.process_time()
    rides = demo.truck_truth(config, seed)
    demo_folder, other = tmp / f"case4_demo_{seed}", tmp / f"case4_other_{seed}"
    testtrack.write_truck_folder(demo_folder, rides, tires=demo.TRUCK_TIRES, seat_behind_front_axle_m=seat_x, **write)
    reexport(other, rides, tires=demo.TRUCK_TIRES, seat_x_m=seat_x)
    cpu["simulation"] = time.process_time() - t0
    t0 = time.process_time()
    ref = calibrate(demo_folder, study, fits_dir, demo.TRUCK_TIRES)
    cpu["calibration (demo layout)"] = time.process_time() - t0
    t0 = time.process_time()
    out = calibrate(other, study, fits_dir, demo.TRUCK_TIRES)
    cpu["calibration (other layouts)"] = time.process_time() - t0
    truth = truth_of(demo.TRUCK_MOUNT, demo.TRUCK_SEAT)
    report("4a. the demo's rides as the demo writes them (reference of 4b)", ref, truth, {}, transfer=_transfer(study))
    return report("4b. the demo's rides re-exported (ms + g + comment header; 2 kHz, rate in header; unnamed "
                  "columns, units and numbers in truck.yaml)", out, truth, cpu, reference=ref,
                  transfer=_transfer(study))


def scatter(k: int, runs: list, transfer: tuple) -> None:
    """Case ``k`` over its seeds: per parameter, the values' mean and sample standard deviation against the
    mean stated std (with and without the transfer) and its rides' part (the std without ``std_tires``:
    the seeds move the rides, not the tires' fits), and the z of every seed. Where the rides' part is
    honest, the values scatter by about it (``sd/rides`` about 1)."""
    done = [r for r in runs if r.get("status") == "calibrated"]
    print(f"\n== case {k} over {len(runs)} seeds: {len(done)} calibrated")
    if len(done) < 2:
        return
    print(f"{'parameter':28s} {'mean':>11s} {'sd(values)':>11s} {'mean std':>11s} {chr(122) + chr(39) + ' std':>11s} "
          f"{'rides std':>11s} {'sd/rides':>8s}  z per seed")
    for name in done[0]["calibration"]["parameters"]:
        vals = [r["calibration"]["parameters"][name]["value"] for r in done]
        stds = [r["calibration"]["parameters"][name]["std"] or float("nan") for r in done]
        s1 = [std_without_transfer(r["calibration"], name, transfer) or float("nan") for r in done]
        rides = [math.sqrt(max((r["calibration"]["parameters"][name]["std"] or 0.0) ** 2
                               - (r["calibration"]["parameters"][name].get("std_tires") or 0.0) ** 2, 0.0))
                 for r in done]
        sd = float(np.std(vals, ddof=1))
        zs = " ".join(f"{r['z'].get(name) if r['z'].get(name) is not None else float('nan'):5.1f}" for r in done)
        print(f"{name:28s} {np.mean(vals):11.4g} {sd:11.3g} {np.mean(stds):11.3g} {np.mean(s1):11.3g} "
              f"{np.mean(rides):11.3g} {sd / np.mean(rides) if np.mean(rides) else float('nan'):8.2f}  {zs}")


def _plain(x):
    """numpy values as JSON's (non-finite as null)."""
    x = np.asarray(x)
    if x.ndim:
        return [_plain(v) for v in x]
    v = x.item()
    return v if not isinstance(v, float) or math.isfinite(v) else None


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, nargs="+", default=[1, 2, 3, 4, 5], choices=[1, 2, 3, 4, 5])
    ap.add_argument("--fits", type=Path, default=ROOT / "results" / "fits", help="the fit records' folder")
    ap.add_argument("--config", type=Path, default=ROOT / "config.yaml")
    ap.add_argument("--json", type=Path, help="also write the figures to this file")
    ap.add_argument("--seeds", type=int, nargs="+", default=[SEED],
                    help="ride every case once per seed (sensor noise, engine phase, floor; with a seed other "
                         "than the demo's, true speeds and pre-rolls moved too) and print the parameters' scatter "
                         "over the seeds against their stated std")
    args = ap.parse_args(argv)
    config = yaml.safe_load(args.config.read_text(encoding="utf-8"))
    study = Study.from_config(config)
    demo = demo_module()
    print(f"machine: {platform.machine()} {platform.system()} {platform.release()}, {os.cpu_count()} CPUs, "
          f"Python {platform.python_version()}")
    results = {}
    with tempfile.TemporaryDirectory(prefix="truck_off_model_") as tmp:
        for k in args.cases:
            for seed in args.seeds:
                key = k if len(args.seeds) == 1 else f"{k}/{seed}"
                if len(args.seeds) > 1:
                    print(f"\n#### seed {seed}")
                try:
                    results[key] = run_case(k, config, study, demo, args.fits, Path(tmp), seed=seed)
                except Exception as exc:  # a crash is a finding: print it and go on with the next case
                    import traceback

                    print(f"\n== case {k}: CRASH {type(exc).__name__}: {exc}")
                    traceback.print_exc(file=sys.stdout)
                    results[key] = {"status": "crash", "reason": f"{type(exc).__name__}: {exc}"}
            if len(args.seeds) > 1:
                scatter(k, [results[f"{k}/{seed}"] for seed in args.seeds], transfer=_transfer(study))
    print("\nCPU per case: " + "; ".join(f"{k}: {sum(r.get('cpu_s', {}).values()):.0f} s" for k, r in results.items()))
    if args.json:
        args.json.write_text(json.dumps(results, indent=1, default=_plain), encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
