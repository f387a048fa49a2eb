"""The truck calibration on trucks and seats it was not built for: rides simulated from stated trucks, calibrated.

Run, from the repository, with the fit records of a run's tires in ``results/fits/`` (each supplier's
``front.json`` and ``rear.json``, as the workflow's fit rules write them)::

    python benchmarks/truck_off_model.py [--cases 1 2 3 4 5] [--fits results/fits] [--config config.yaml]
                                         [--seeds 20261213 1 2 3]

Each case writes a truck folder into a temporary folder, from a STATED truck and seat ridden by the
test-track truth (:func:`forkride.truck.testtrack.simulate_test_ride`, solve_ivp, the seat coupled, over the
configured ranking track on ``make_demo_data``'s smooth floor) at the demo's six load case and speed
combinations (``make_demo_data.TRUCK_RIDES``: true speeds a few % off nominal, unknown pre-rolls), through
the demo's sensor chain (``TRUCK_SENSOR``: engine tone, noise, AC coupling; the pad feels the tone through
the seat), and calibrates it by the pipeline's own stage (:func:`forkride.pipeline.stages.calibrate_truck`)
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
are the seed's, and with a seed other than the demo's (:data:`SEED`) every ride's true speed moves by up to
:data:`SEED_SPEED_REL` and its pre-roll by up to 0.3 s. Per case, each parameter's scatter over the seeds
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
import scipy.signal  # noqa: E402
import yaml  # noqa: E402

from forkride.pipeline.stages import calibrate_truck  # noqa: E402
from forkride.ride import halfcar, track  # noqa: E402
from forkride.study import Study  # noqa: E402
from forkride.tirelaw import TireLaw, linear  # noqa: E402
from forkride.truck import testtrack  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
#: The seed of make_demo_data's default run: the same floor, pre-rolls and sensor draws as the demo truck.
SEED = 20261213
G = 9.80665
#: With a seed other than :data:`SEED`, each ride's true speed moves by up to this much (uniform) and its
#: pre-roll by up to 0.3 s, beside the sensor's noise and the engine's phase, and the floor where it has one.
SEED_SPEED_REL = 0.01

MOVED_MOUNT = {"k_front_n_per_m": 3.5e7, "k_rear_n_per_m": 8.0e6, "c_front_n_s_per_m": 1.2e4,
               "c_rear_n_s_per_m": 9.0e3}
MOVED_SEAT = testtrack.SeatTruth(natural_frequency_hz=1.6, damping_ratio=0.40, mass_kg=90.0)
MOVED_SEAT_BEHIND_FRONT_AXLE_M = 0.85
PROGRESSIVE_TIRES = "softgrip"
TWO_STAGE_SEAT = testtrack.TwoStageSeatTruth(natural_frequency_hz=1.90, damping_ratio=0.30, frame_mass_kg=30.0,
                                             driver_mass_kg=45.0, cushion_frequency_hz=5.0,
                                             cushion_damping_ratio=0.15)


def demo_module():
    """``scripts/make_demo_data.py``, where the demo's truth is stated."""
    spec = importlib.util.spec_from_file_location("make_demo_data", ROOT / "scripts" / "make_demo_data.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def true_tires(config: dict, demo, supplier: str) -> tuple[tuple, tuple]:
    """``(laws, radii)`` of a demo supplier's true tires, as ``make_demo_data.write_supplier`` states them
    (linear, or ``PROGRESSIVE``)."""
    laws, radii = [], []
    for pos in ("front", "rear"):
        ref = config["reference_tires"][pos]
        kf, cf = demo.DEMO[supplier][2][pos]
        k0, c0 = float(ref["k_n_per_m"]) * kf, float(ref["c_n_s_per_m"]) * cf
        law = demo.PROGRESSIVE.get(supplier, {}).get(pos)
        if law is None:
            laws.append(linear(k0, c0))
        else:
            n, p = law
            laws.append(TireLaw(K=k0 * demo.D_REF_M ** (1.0 - n), n=n, C=c0 * demo.D_REF_M ** (-p), p=p))
        radii.append(float(ref["diameter_m"]) / 2)
    return tuple(laws), tuple(radii)


def ride_truth(config: dict, demo, *, mount: dict, seat, seat_x_m: float, laws, radii, seed: int = SEED,
               floor: bool = True) -> list:
    """The six rides of ``make_demo_data.TRUCK_RIDES`` on a stated truck, seat and tires, recorded through
    the demo's sensor chain (``make_demo_data.truck_truth`` with the truck, seat and tires as parameters)."""
    vehicle = {**config["vehicle"], "mount": mount, "seat_behind_front_axle_m": seat_x_m}
    spec = track.from_config(config["ranking"]["track"])
    floor = (testtrack.smooth_floor(*demo.TRUCK_FLOOR_SPAN_M, demo.TRUCK_FLOOR_GD_N0_M3, np.random.default_rng(seed))
             if floor else None)
    ref = config["reference_tires"]
    rides = []
    moved = np.random.default_rng([seed, 2631]) if seed != SEED else None
    for i, (name, case, v, rel, pre, fmt, fs, pad_first) in enumerate(demo.TRUCK_RIDES):
        if moved is not None:  # another seed: the driver held every ride's speed and start otherwise too
            rel, pre = rel * (1.0 + moved.uniform(-SEED_SPEED_REL, SEED_SPEED_REL)), pre + moved.uniform(-0.3, 0.3)
        params = halfcar.params_from_config(vehicle, case, ref["front"], ref["rear"])  # its tires play no part
        truth = testtrack.simulate_test_ride(params, laws, spec, v * rel, radii, seat=seat, fs_hz=fs, pre_roll_s=pre,
                                             run_out_s=demo.TRUCK_RUN_OUT_S, floor=floor)
        ride_rng = np.random.default_rng([seed, i])
        sensor = dict(demo.TRUCK_SENSOR)
        harm = np.asarray(sensor.pop("engine_harmonics"))
        phase = ride_rng.uniform(0.0, 2 * np.pi, harm.size)
        base = testtrack.sensor_chain(truth["seat_base"], fs, ride_rng, engine_harmonics=harm, engine_phase_rad=phase,
                                      **sensor)
        H = seat.transmissibility(sensor["engine_hz"] * np.arange(1, harm.size + 1))
        pad = testtrack.sensor_chain(truth["seat_pad"], fs, ride_rng, engine_harmonics=harm * np.abs(H),
                                     engine_phase_rad=phase + np.angle(H), **sensor)
        rides.append({"file": name, "load_case": case, "speed_m_per_s": v, "fmt": fmt, "fs_hz": fs,
                      "pad_first": pad_first, "by_number": pad_first, "seat_base": base, "seat_pad": pad})
    return rides


def _rows(*cols, fmt="%.7g") -> str:
    return "\n".join(",".join(fmt % x for x in row) for row in zip(*cols))


def reexport(root: Path, rides: list, *, tires: str, seat_x_m: float) -> None:
    """The rides as three other tools would export them (module docstring, case 4), and their truck.yaml."""
    root.mkdir(parents=True, exist_ok=True)
    entries = []
    for i, r in enumerate(rides):
        fs, base, pad = float(r["fs_hz"]), np.asarray(r["seat_base"]), np.asarray(r["seat_pad"])
        stem = Path(r["file"]).stem
        entry = {"load_case": r["load_case"], "speed_m_per_s": float(r["speed_m_per_s"])}
        kind = i % 3
        if kind == 0:  # comment header, time in ms, channels in g
            t_ms = np.arange(base.size) * 1e3 / fs
            text = ("# DAQ logger export\n# operator: test track\n# created by logger firmware 4.2\n"
                    "time [ms],Floor_Acc_Z [g],Pad_Acc_Z [g]\n" + _rows(t_ms, base / G, pad / G) + "\n")
            entry.update(file=f"{stem}_ms_g.csv", channels={"seat_base": "Floor_Acc_Z", "seat_pad": "Pad_Acc_Z"})
        elif kind == 1:  # resampled to 2 kHz, tab-separated, the rate only in the header
            up = 2000.0
            q = int(round(up / fs))
            b2, p2 = (scipy.signal.resample_poly(x, q, 1) for x in (base, pad))
            text = ("Recorder\tRide export\nSampling frequency: 2 kHz\nUnit: m/s^2\nSeatBase\tSeatPad\n"
                    + "\n".join(f"{a:.7g}\t{b:.7g}" for a, b in zip(b2, p2)) + "\n")
            entry.update(file=f"{stem}_2k.txt", channels={"seat_base": "SeatBase", "seat_pad": "SeatPad"})
        else:  # unnamed, unit-less columns, the pad first: truck.yaml gives the units and the channel numbers
            t = np.arange(base.size) / fs
            text = "t,ch1,ch2\n" + _rows(t, pad * 1e3, base * 1e3) + "\n"
            entry.update(file=f"{stem}_plain.csv", channels={"seat_base": 2, "seat_pad": 1}, units="mm/s^2")
        (root / entry["file"]).write_text(text, encoding="utf-8")
        entries.append({"file": entry.pop("file"), **entry})
    manifest = {"truck": "TCM 25 counterbalance truck, demo unit re-exported (fictional)", "tires": tires,
                "seat_behind_front_axle_m": float(seat_x_m), "rides": entries}
    (root / "truck.yaml").write_text(yaml.safe_dump(manifest, sort_keys=False), encoding="utf-8")


def calibrate(folder: Path, study: Study, fits_dir: Path, tires: str) -> dict:
    fits = [fits_dir / tires / f"{pos}.json" for pos in ("front", "rear")]
    for p in fits:
        if not p.is_file():
            raise SystemExit(f"{p}: file not found: the fit records of supplier '{tires}' are needed (run the "
                             "workflow's fit rules, or pass --fits)")
    return calibrate_truck(folder, [str(p) for p in fits], vehicle=study.vehicle, ranking=study.ranking,
                           max_file_bytes=study.max_file_bytes)


def truth_of(mount: dict, seat) -> dict:
    """The stated truth under calibration.json's parameter names (a seat of two stages: its cushion too)."""
    out = {"mount_k_front_n_per_m": mount["k_front_n_per_m"], "mount_k_rear_n_per_m": mount["k_rear_n_per_m"],
           "mount_c_front_n_s_per_m": mount["c_front_n_s_per_m"], "mount_c_rear_n_s_per_m": mount["c_rear_n_s_per_m"],
           "seat_natural_frequency_hz": seat.natural_frequency_hz, "seat_damping_ratio": seat.damping_ratio,
           "seat_suspended_mass_kg": seat.mass_kg}
    if hasattr(seat, "cushion_frequency_hz"):
        out.update(seat_cushion_frequency_hz=seat.cushion_frequency_hz, seat_cushion_damping_ratio=seat.cushion_damping_ratio,
                   seat_driver_mass_fraction=seat.driver_mass_kg / seat.mass_kg)
    return out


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
            mount, seat, seat_x = MOVED_MOUNT, MOVED_SEAT, MOVED_SEAT_BEHIND_FRONT_AXLE_M
        elif k == 2:
            tires = PROGRESSIVE_TIRES
        elif k == 3:
            seat = TWO_STAGE_SEAT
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
