"""Write the demo suppliers of raw_data/ from the drop-record synthesiser (seeded, reproducible).

    python scripts/make_demo_data.py                     # the demo suppliers into raw_data/
    python scripts/make_demo_data.py --out DIR --generated 50   # 50 extra generated suppliers (benchmarks)

Every supplier is fictional. ``tablone`` tested the paper's Table 1 tires; the others differ in
stiffness and damping, in export format (every supported one), sample rate, units, noise and
high-pass corner, in the number of repeat drops, and one tested only the front tire. Every tire can
only push. Two suppliers' tires are progressive (:data:`PROGRESSIVE`): their drops are written from the
stated law ``F = K d^n + C d^p d'`` by :func:`forkride.identify.drop_law.synthesise_law`.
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
from forkride.tirelaw import TireLaw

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


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="raw_data", type=Path)
    ap.add_argument("--generated", type=int, default=0, help="write this many generated suppliers instead")
    ap.add_argument("--seed", type=int, default=20261213)
    ap.add_argument("--config", type=Path, default=CONFIG, help="config whose reference_tires the tires scale")
    args = ap.parse_args(argv)
    reference_tires = yaml.safe_load(args.config.read_text(encoding="utf-8"))["reference_tires"]
    suppliers = generated_suppliers(args.generated, args.seed) if args.generated else DEMO
    for i, (sid, spec) in enumerate(sorted(suppliers.items())):
        write_supplier(args.out, sid, spec, seed=args.seed + i, reference_tires=reference_tires)


if __name__ == "__main__":
    main()
