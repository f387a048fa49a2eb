"""Write the demo suppliers of raw_data/ and the demo truck/ (seeded, reproducible).

    python scripts/make_demo_data.py                     # the demo suppliers into raw_data/, the truck into truck/
    python scripts/make_demo_data.py --out DIR --generated 50   # 50 extra generated suppliers (benchmarks)

Every supplier is fictional. ``tablone`` tested the paper's Table 1 tires; the others differ in
stiffness and damping, in export format (every supported one), sample rate, units, noise and
high-pass corner, in the number of repeat drops, and one tested only the front tire. Every tire can
only push. Two suppliers' tires are progressive (:data:`PROGRESSIVE`): their drops are written from the
stated law ``F = K d^n + C d^p d'`` by :func:`forkride.identify.drop_law.synthesise_law`.

The demo truck (:func:`write_truck`): the configured truck (``vehicle`` of config.yaml: wheelbase, load
cases) as it was "measured", with the stated mounts (:data:`TRUCK_MOUNT`), suspension seat
(:data:`TRUCK_SEAT`) and seat point (:data:`TRUCK_SEAT_BEHIND_FRONT_AXLE_M`), on cushionline's true tires
(:data:`DEMO` factors times the reference tires), ridden by :func:`forkride.truck.testtrack.simulate_test_ride`
over the configured ranking track (``ranking.track``) on a smooth ISO 8608 floor, at true speeds a few %
off the nominal ones and after an unknown pre-roll (:data:`TRUCK_RIDES`, stated here and not in
truck.yaml), then through the sensor chain (:data:`TRUCK_SENSOR`): the engine's tone, noise, AC coupling.
"""

from __future__ import annotations

import argparse
import dataclasses
import shutil
from pathlib import Path

import numpy as np
import yaml

from forkride import exports
from forkride.identify import bounce, drop_law
from forkride.ride import halfcar, track
from forkride.tirelaw import TireLaw, linear
from forkride.truck import testtrack

#: The paper's Table 1 tires, from their one home: ``reference_tires`` of the repository's config.yaml.
CONFIG = Path(__file__).resolve().parents[1] / "config.yaml"

#: manufacturer, tire model, {position: (k factor, c factor)}, format, fs, units, noise, hp corner, drops
DEMO = {
    "tablone": ("Tablone Industrial Tyres", "TI-Classic",
                {"front": (1.0, 1.0), "rear": (1.0, 1.0)}, "csv", 25600, "m/s^2", 0.5, 0.7, 2),
    "duraroll": ("DuraRoll GmbH", "DR Solid Pro",
                 {"front": (1.35, 0.85), "rear": (1.3, 0.9)}, "pulse", 51200, "m/s^2", 1.0, 0.7, 1),
    "softgrip": ("SoftGrip Elastomers", "SG Comfort",
                 {"front": (0.7, 1.2), "rear": (0.75, 1.25)}, "uff58", 16384, "g", 0.8, 0.5, 2),
    "ironwheel": ("Ironwheel Trading Co.", "IW Budget",
                  {"front": (1.45, 0.6), "rear": (1.5, 0.65)}, "uff58b", 32768, "m/s^2", 1.5, 1.0, 2),
    "europneu": ("EuroPneu S.A.", "EP Ergo",
                 {"front": (0.85, 1.05)}, "csv-eu", 12800, "g", 0.6, 0.3, 3),
    "cushionline": ("Cushionline Ltd", "CL Tread",
                    {"front": (0.9, 0.95), "rear": (0.95, 1.0)}, "tsv-rate", 20000, "mm/s^2", 2.0, 0.7, 2),
}

#: Progressive tires: supplier -> position -> (n, p), with K and C such that the spring's secant
#: stiffness and the damping at D_REF_M are the DEMO factors times the reference tire's k and c.
PROGRESSIVE = {
    "softgrip": {"front": (1.45, 1.45), "rear": (1.45, 1.45)},  # Hunt-Crossley, near Hertz
    "europneu": {"front": (1.3, 0.5)},
}
D_REF_M = 0.010

EXT = {"csv": "csv", "csv-eu": "csv", "tsv-rate": "txt", "pulse": "txt", "uff58": "uff", "uff58b": "uff"}
DURATION_S = 1.4  # the bounces of a 0.25 m drop die out within about 1.2 s
DROP_HEIGHT_M = 0.25


def _write(path: Path, record, fmt: str, units: str) -> None:
    if fmt == "csv":
        exports.write_delimited(path, record, units=units)
    elif fmt == "csv-eu":
        exports.write_delimited(path, record, delimiter=";", decimal=",", units=units)
    elif fmt == "tsv-rate":
        exports.write_delimited(path, record, delimiter="\t", units=units, time_column=False)
    elif fmt == "pulse":
        exports.write_pulse(path, record, units=units)
    elif fmt == "uff58":
        exports.write_uff(path, record, binary=False, units=units)
    elif fmt == "uff58b":
        exports.write_uff(path, record, binary=True, units=units)
    else:
        raise ValueError(f"unknown demo format {fmt!r}")


def write_supplier(root: Path, sid: str, spec: tuple, seed: int, reference_tires: dict) -> None:
    manufacturer, model, positions, fmt, fs, units, noise, hp, drops = spec
    folder = root / sid
    if folder.exists():
        shutil.rmtree(folder)
    folder.mkdir(parents=True)
    rng = np.random.default_rng(seed)
    manifest = {"manufacturer": manufacturer,
                "notes": "Fictional demo supplier, synthesised by scripts/make_demo_data.py.",
                "positions": {}}
    for pos, (kf, cf) in positions.items():
        ref = reference_tires[pos]
        k0, c0, mass, diameter = (float(ref[k]) for k in ("k_n_per_m", "c_n_s_per_m", "mass_kg", "diameter_m"))
        files = []
        for i in range(drops):
            # repeat drops: same tire, small height scatter of a hand-released drop
            h = DROP_HEIGHT_M + float(rng.normal(0.0, 0.002))
            seed_i = int(rng.integers(2**31))
            law = PROGRESSIVE.get(sid, {}).get(pos)
            if law is None:
                rec = bounce.synthesise(k0 * kf, c0 * cf, mass, h, fs_hz=fs, duration_s=DURATION_S,
                                        noise_rms=noise, highpass_hz=hp, units=units, seed=seed_i)
            else:
                n, p = law
                tl = TireLaw(K=k0 * kf * D_REF_M ** (1.0 - n), n=n, C=c0 * cf * D_REF_M ** (-p), p=p)
                rec = drop_law.synthesise_law(tl, mass, h, fs_hz=fs, duration_s=DURATION_S, noise_rms=noise,
                                              highpass_hz=hp, units=units, seed=seed_i)
            name = f"{pos}_drop{i + 1}.{EXT[fmt]}"
            rec = dataclasses.replace(rec, source=name, channel=f"{pos} wheel Z")
            _write(folder / name, rec, fmt, units)
            files.append(name)
        manifest["positions"][pos] = {"model": model, "size": "7.00-12" if pos == "front" else "6.00-9",
                                      "diameter_m": diameter, "mass_kg": mass,
                                      "drop_height_m": DROP_HEIGHT_M, "files": files}
    (folder / "supplier.yaml").write_text(yaml.safe_dump(manifest, sort_keys=False), encoding="utf-8")


def generated_suppliers(n: int, seed: int) -> dict:
    """``n`` random suppliers for scale benchmarks (k x0.6-1.6, c x0.6-1.4, all formats)."""
    rng = np.random.default_rng(seed)
    fmts = list(EXT)
    out = {}
    for i in range(n):
        fac = {p: (float(rng.uniform(0.6, 1.6)), float(rng.uniform(0.6, 1.4))) for p in ("front", "rear")}
        out[f"gen-{i:03d}"] = (f"Generated supplier {i:03d}", f"G{i:03d}", fac, fmts[i % len(fmts)],
                               int(rng.choice([12800, 16384, 25600])), "m/s^2", 0.5, 0.7, 1)
    return out


#: The demo truck's mounts (body to axle), as measured; config.yaml's are effectively rigid guesses.
TRUCK_MOUNT = {"k_front_n_per_m": 2.0e7, "c_front_n_s_per_m": 2.0e4,
               "k_rear_n_per_m": 5.0e6, "c_rear_n_s_per_m": 5.0e3}
#: The demo truck's suspension seat carrying its driver: 1.90 Hz, damping ratio 0.30, 75 kg suspended.
TRUCK_SEAT = testtrack.SeatTruth(natural_frequency_hz=1.90, damping_ratio=0.30, mass_kg=75.0)
#: Where the seat base sits, behind the front axle, m (truck.yaml states it).
TRUCK_SEAT_BEHIND_FRONT_AXLE_M = 0.95
#: The raw_data supplier whose tires were on the truck.
TRUCK_TIRES = "cushionline"
#: The test track's floor under the bars: ISO 8608 Gd(n0) of a smooth factory floor, m^3.
TRUCK_FLOOR_GD_N0_M3 = 4e-6
#: Track positions the floor covers, m (the track's coordinates: the first bar at ranking.track.first_bar_m).
TRUCK_FLOOR_SPAN_M = (-6.0, 30.0)
#: Settling recorded after the rear tire leaves the last bar, s.
TRUCK_RUN_OUT_S = 8.0
#: The accelerometers on the running truck (forkride.truck.testtrack.sensor_chain).
TRUCK_SENSOR = {"ac_corner_hz": 0.5, "noise_rms_m_s2": 0.02, "engine_hz": 27.0, "engine_amp_m_s2": 0.3,
                "engine_harmonics": (1.0, 0.4)}
#: file, load case, nominal speed (m/s), true / nominal speed, pre-roll (s), format, rate (Hz),
#: pad channel written first and both channels named by number in truck.yaml
TRUCK_RIDES = (
    ("unloaded_080.csv", "unloaded", 0.80, 1.030, 1.6, "csv", 500.0, False),
    ("unloaded_095.csv", "unloaded", 0.95, 0.975, 2.4, "csv", 1000.0, False),
    ("unloaded_110.txt", "unloaded", 1.10, 1.020, 1.2, "pulse", 500.0, True),
    ("loaded_080.uff", "loaded", 0.80, 0.970, 2.8, "uff58", 500.0, False),
    ("loaded_095.uff", "loaded", 0.95, 1.035, 1.9, "uff58", 500.0, False),
    ("loaded_110.csv", "loaded", 1.10, 0.985, 2.2, "csv-eu", 500.0, False),
)


def truck_truth(config: dict, seed: int, *, rides=TRUCK_RIDES, run_out_s: float = TRUCK_RUN_OUT_S,
                tolerances: tuple = (1e-10, 1e-13)) -> list[dict]:
    """The demo truck's rides as simulated (true accelerations) and as recorded (through the sensor chain).

    ``rides``: a selection of :data:`TRUCK_RIDES` (each keeps its own noise draws); ``run_out_s``: the settling
    recorded after the rear tire leaves the last bar; ``tolerances``: the solver's ``(rtol, atol)``."""
    reference_tires = config["reference_tires"]
    vehicle = {**config["vehicle"], "mount": TRUCK_MOUNT, "seat_behind_front_axle_m": TRUCK_SEAT_BEHIND_FRONT_AXLE_M}
    tires = {}
    for pos, (kf, cf) in DEMO[TRUCK_TIRES][2].items():
        ref = reference_tires[pos]
        tires[pos] = {**ref, "k_n_per_m": ref["k_n_per_m"] * kf, "c_n_s_per_m": ref["c_n_s_per_m"] * cf}
    laws = tuple(linear(tires[pos]["k_n_per_m"], tires[pos]["c_n_s_per_m"]) for pos in ("front", "rear"))
    radii = (tires["front"]["diameter_m"] / 2, tires["rear"]["diameter_m"] / 2)
    spec = track.from_config(config["ranking"]["track"])
    rng = np.random.default_rng(seed)
    floor = testtrack.smooth_floor(*TRUCK_FLOOR_SPAN_M, TRUCK_FLOOR_GD_N0_M3, rng)  # one floor, every ride
    out = []
    for i, (name, case, v, rel, pre, fmt, fs, pad_first) in enumerate(TRUCK_RIDES):
        if (name, case, v, rel, pre, fmt, fs, pad_first) not in tuple(rides):
            continue
        params = halfcar.params_from_config(vehicle, case, tires["front"], tires["rear"])
        truth = testtrack.simulate_test_ride(params, laws, spec, v * rel, radii, seat=TRUCK_SEAT, fs_hz=fs,
                                             pre_roll_s=pre, run_out_s=run_out_s, floor=floor,
                                             rtol=tolerances[0], atol=tolerances[1])
        ride_rng = np.random.default_rng([seed, i])
        sensor = dict(TRUCK_SENSOR)
        harm = np.asarray(sensor.pop("engine_harmonics"))
        phase = ride_rng.uniform(0.0, 2 * np.pi, harm.size)
        base = testtrack.sensor_chain(truth["seat_base"], fs, ride_rng, engine_harmonics=harm,
                                      engine_phase_rad=phase, **sensor)
        # the engine shakes the body: the pad feels its tone through the seat
        H = TRUCK_SEAT.transmissibility(sensor["engine_hz"] * np.arange(1, harm.size + 1))
        pad = testtrack.sensor_chain(truth["seat_pad"], fs, ride_rng, engine_harmonics=harm * np.abs(H),
                                     engine_phase_rad=phase + np.angle(H), **sensor)
        out.append({"file": name, "load_case": case, "speed_m_per_s": v, "true_speed_m_per_s": v * rel,
                    "pre_roll_s": pre, "fmt": fmt, "fs_hz": fs, "pad_first": pad_first, "by_number": pad_first,
                    "seat_base": base, "seat_pad": pad, "truth": truth})
    return out


def write_truck(root: Path, config: dict, seed: int, **kwargs) -> list[dict]:
    """Write the demo truck folder (truck.yaml and its rides) into ``root``; returns the rides. ``kwargs``:
    those of :func:`truck_truth` (a selection of the rides, a shorter run-out, looser tolerances)."""
    if root.exists():
        shutil.rmtree(root)
    rides = truck_truth(config, seed, **kwargs)
    testtrack.write_truck_folder(root, rides, truck_name="TCM 25 counterbalance truck, demo unit (fictional)",
                                 tires=TRUCK_TIRES, seat_behind_front_axle_m=TRUCK_SEAT_BEHIND_FRONT_AXLE_M,
                                 seat_text="Mechanical suspension seat, driver 78 kg (fictional)",
                                 test_date="2026-10-20")
    return rides


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="raw_data", type=Path)
    ap.add_argument("--generated", type=int, default=0, help="write this many generated suppliers instead")
    ap.add_argument("--seed", type=int, default=20261213)
    ap.add_argument("--config", type=Path, default=CONFIG, help="config whose reference_tires the tires scale")
    ap.add_argument("--truck", type=Path, default=Path("truck"),
                    help="where the demo truck folder goes (not written with --generated)")
    args = ap.parse_args(argv)
    config = yaml.safe_load(args.config.read_text(encoding="utf-8"))
    reference_tires = config["reference_tires"]
    suppliers = generated_suppliers(args.generated, args.seed) if args.generated else DEMO
    for i, (sid, spec) in enumerate(sorted(suppliers.items())):
        write_supplier(args.out, sid, spec, seed=args.seed + i, reference_tires=reference_tires)
    if not args.generated:
        write_truck(args.truck, config, seed=args.seed)


if __name__ == "__main__":
    main()
