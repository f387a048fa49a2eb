"""``forkride ride``: one measured ride of a truck folder, by itself (its true speed, its a_w, its seat)."""

from __future__ import annotations

from forkride.cli.common import EXIT_FLAGGED, EXIT_PASS, dumps, find
from forkride.errors import InputError


def run_ride(args) -> tuple[int, str]:
    """``forkride ride FOLDER FILE``: one ride of a truck folder fitted by itself."""
    import yaml

    from forkride.study import Study
    from forkride.truck import folder as truck, rides as truck_rides

    config = find(args.config, "config.yaml")
    try:
        study = Study.from_config(yaml.safe_load(config.read_text(encoding="utf-8")))
    except (OSError, yaml.YAMLError, ValueError, TypeError) as exc:
        raise InputError(str(config), "config", f"not a readable configuration ({type(exc).__name__})") from None
    data = truck.read_truck_folder(args.folder, load_cases=study.vehicle.case_ids,
                                   schema_path=find(None, "workflow", "schemas", "truck.schema.yaml"))
    ride = next((r for r in data.rides if r.file == args.file), None)
    if ride is None:
        left = [p for p in data.problems if f"/{args.file}:" in p or p.startswith(f"{args.file}:")]
        raise InputError(f"{args.folder}/{args.file}", "file",
                         left[0].split(": ", 1)[-1] if left else
                         f"not a ride of truck.yaml (rides: {', '.join(r.file for r in data.rides)})")
    try:
        ref = study.reference_tires
        out = truck_rides.ride_summary(ride, vehicle=study.vehicle, ranking=study.ranking,
                                     radii=(ref.front.diameter_m / 2, ref.rear.diameter_m / 2))
    except ValueError as exc:
        raise InputError(f"{args.folder}/{args.file}", "seat_base", str(exc)) from None
    status = EXIT_FLAGGED if (out["flags"] or not out["covers_run_out"] or (out["seat"] or {}).get("lack_of_fit")) \
        else EXIT_PASS
    if args.json:
        return status, dumps({"schema": "forkride.cli.ride", **out})
    lines = [f"{out['file']} ({out['load_case']}): speed {out['speed_m_per_s']:.3f} m/s nominal, "
             f"{out['speed_estimated_m_per_s']:.4f} m/s from the bar hits; first touch at {out['first_touch_s']:.3f} s",
             f"  seat base a_w {out['seat_base_aw_m_s2']:.3f} m/s^2 over {out['window_s'][0]:.2f}-{out['window_s'][1]:.2f} s"
             + ("" if out["covers_run_out"] else " (the record ends before the run-out)")]
    if out["seat_pad_aw_m_s2"] is not None:
        lines.append(f"  seat pad  a_w {out['seat_pad_aw_m_s2']:.3f} m/s^2 (SEAT {out['seat_pad_aw_m_s2'] / out['seat_base_aw_m_s2']:.2f})")
    if out["seat"]:
        s = out["seat"]
        lines.append(f"  seat: natural frequency {s['natural_frequency_hz']:.3f} +/- {s['natural_frequency_std_hz']:.3f} Hz, "
                     f"damping ratio {s['damping_ratio']:.3f} +/- {s['damping_ratio_std']:.3f}"
                     + (" (lack of fit: more than one suspension)" if s["lack_of_fit"] else ""))
    lines += [f"  flag: {f}" for f in out["flags"]]
    return status, "\n".join(lines) + "\n"
