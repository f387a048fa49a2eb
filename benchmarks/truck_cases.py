"""The off-model cases' truths for ``benchmarks/truck_off_model.py``: stated trucks, seats and tires ridden
through the demo's sensor chain, and the demo's rides re-exported as other tools write them.

The trucks and seats of the cases (:data:`MOVED_MOUNT`, :data:`MOVED_SEAT`, :data:`TWO_STAGE_SEAT`), the
demo's true tires (:func:`true_tires`), the six rides of ``make_demo_data.TRUCK_RIDES`` on a stated truck
(:func:`ride_truth`, the test-track truth :func:`forkride.truck.testtrack.simulate_test_ride` and the demo's
sensor chain), the other export layouts (:func:`reexport`) and the truth a calibration is compared with
(:func:`truth_of`).
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import scipy.signal
import yaml

from forkride.ride import halfcar, track
from forkride.tirelaw import TireLaw, linear
from forkride.truck import testtrack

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
