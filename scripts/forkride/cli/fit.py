"""``forkride fit``: a tire's stiffness and damping from its drop-test exports, with the pipeline's verdict."""

from __future__ import annotations

from pathlib import Path

from forkride.cli.common import EXIT_FLAGGED, EXIT_PASS, EXIT_REFUSED, dumps, error, find, load_config, with_units
from forkride.errors import InputError


def _save_plot(trace, path: Path, title: str, nrmse) -> None:
    from forkride.report import supplier_figures

    if path.suffix.lower() not in (".svg", ".png"):
        raise InputError(str(path), "--plot", f"unsupported figure type {path.suffix or '(none)'!r}; use .svg or .png")
    supplier_figures.bounce_overlay(trace, path, title=title, nrmse=nrmse)


def run_fit(args) -> tuple[int, str]:
    import pandas as pd

    from forkride import identify
    from forkride.identify.verdict import judge_file
    from forkride.pipeline.quality import fit_flags, tire_status
    from forkride.pipeline.stages import tire_law

    protocol, refs = load_config(find(args.config, "config.yaml"))
    position = args.position or min(("front", "rear"), key=lambda p: abs(refs.at(p).mass_kg - args.mass))
    records, drops, errors = [], [], []
    for f in args.files:
        # the record's verdict: the same function as the pipeline's fit stage
        rec, verdict = judge_file(f, args.mass, args.drop_height, protocol, fs_hz=args.fs, units=args.units,
                                  channel=args.channel)
        if verdict["status"] == "rejected":
            errors.append(verdict["reason"])
            continue
        records.append(rec)
        drops.append({"path": str(f), "fmt": rec.fmt, "channel": rec.channel, "fs_hz": rec.fs,
                      "unit_in_file": rec.unit_in_file, "verdict": verdict["status"], "flags": verdict["flags"],
                      "result": verdict["result"]})
    if errors:
        for reason in errors:
            error(reason)
        return EXIT_REFUSED, ""
    combined = identify.combine_drops([d["result"] for d in drops])
    rec_kc = combined["recommended"]
    tire = {"k_n_per_m": float(rec_kc["k"]), "c_n_s_per_m": float(rec_kc["c"]), "mass_kg": args.mass}
    spec = {"mass_kg": args.mass, "drop_height_m": args.drop_height}
    # the tire's checks as the fit stage makes them: its contact law too (no truck: no operating points)
    law, points, _ = tire_law(list(zip(records, drops)), spec, tire, None, position)
    flags = fit_flags(tire=tire, spec=spec, combined=combined, drops=drops, protocol=protocol,
                      reference_mass_kg=refs.at(position).mass_kg, law=law, operating_points=points)
    val = identify.validation_trace(records[0], args.mass, args.drop_height, tire["k_n_per_m"], tire["c_n_s_per_m"],
                                    analysis=drops[0]["result"])
    if args.plot:
        trace = pd.DataFrame({"t_s": val["t"], "measured_m_s2": val["measured"], "simulated_m_s2": val["simulated"]})
        _save_plot(trace, Path(args.plot), f"{Path(args.files[0]).name}: drop test", val["nrmse"])
    flagged = tire_status(flags) == "flagged"
    verdict = "FLAGGED" if flagged else "PASS"
    out = {"schema": "forkride.cli.fit", "verdict": verdict, "flags": flags, "position": position,
           "drops": [{k: v for k, v in d.items()} for d in drops],
           "combined": combined, "recommended": rec_kc, "tire": tire, "law_form": law["form"],
           "validation": {"path": drops[0]["path"], "nrmse": val["nrmse"]}}
    if args.json:
        text = dumps(with_units(out))
    else:
        from forkride.pipeline.quality import MODEL_NOTE_CODES

        parts = []
        for d in drops:
            parts.append(identify.format_text(d["result"]).rstrip("\n"))
            parts.append(f"channel   {d['channel'] or '(unnamed)'} ({d['fmt']}, unit in file {d['unit_in_file']})")
        if len(drops) > 1:
            parts.append(f"combined  {len(drops)} drops: k = {tire['k_n_per_m'] / 1e6:.4f} MN/m, "
                         f"c = {tire['c_n_s_per_m'] / 1e3:.4f} kN s/m ({rec_kc.get('method', '')})")
        parts.append(f"checks    protocol of the configuration, {position} reference wheel "
                     f"{refs.at(position).mass_kg:g} kg; contact law {law['form']}")
        parts.append(f"verdict   {verdict}")
        parts += [f"{'note' if fl['code'] in MODEL_NOTE_CODES else 'flag':<9} {fl['code']}: {fl['message']}"
                  for fl in flags]
        text = "\n".join(parts) + "\n"
    return (EXIT_FLAGGED if flagged else EXIT_PASS), text
