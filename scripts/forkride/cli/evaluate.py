"""``forkride evaluate``: ISO 2631-1 metrics of measured accelerations, one axis or three, and a day of tasks."""

from __future__ import annotations

import math

from forkride.cli.common import EXIT_PASS, dumps
from forkride.errors import InputError

#: ``forkride evaluate`` picks this column of the project's own ``*_timeseries.csv`` by default.
SEAT_COLUMN = "seat_acc_m_s2"


def _records(files, args):
    """(axis labels, records, note) of one task: one axis, or x, y, z."""
    from forkride.exports import readers

    if len(files) == 3:
        return list("xyz"), [readers.read(f, fs_hz=args.fs, units=args.units, channel=args.channel) for f in files], ""
    if len(files) != 1:
        raise InputError(" ".join(files) or "(no file)", "files", f"{len(files)} files given: give one, or three (x, y, z)")
    export = readers.open_export(files[0], fs_hz=args.fs, units=args.units)
    if args.axes:
        axes = [a.strip() for a in args.axes.split(",")]
        if len(axes) != 3:
            raise InputError(files[0], "--axes", f"needs three channels x,y,z, got {args.axes!r}")
        return list("xyz"), [export.record(a) for a in axes], ""
    if args.channel is None and len(export.candidates) > 1:
        if SEAT_COLUMN in export.candidates:
            return ["z"], [export.record(SEAT_COLUMN)], "the seat: default for this file"
        from forkride.evaluate.exposure import xyz_channels

        xyz = xyz_channels(export.candidates)
        if xyz:
            return list("xyz"), [export.record(c) for c in xyz], "channels named for x, y and z: tri-axial"
    rec = export.record(args.channel)
    return [("z" if args.weighting == "Wk" else "xy")], [rec], ""


def _task_arg(text: str) -> tuple[list[str], float]:
    name, sep, hours = text.rpartition(":")
    try:
        h = float(hours)
    except ValueError:
        h = float("nan")
    if not sep or not name or not (math.isfinite(h) and h > 0):
        raise InputError(text, "--task", "expected FILE:HOURS with hours > 0, e.g. seat.csv:2.5")
    return name.split("+"), h


def run_evaluate(args) -> tuple[int, str]:
    from forkride.evaluate import exposure, iso2631

    specs = ([(args.files, args.exposure_hours)] if args.files else []) + [_task_arg(t) for t in args.task]
    if not specs:
        raise InputError("(no file)", "files", "give an export to evaluate (FILE or --task FILE:HOURS)")
    tasks = []
    for files, hours in specs:
        axes, recs, note = _records(files, args)
        task = exposure.evaluate_axes(axes, recs, hours, args.weighting)
        task.update(files=list(files), note=note, channels={a: r.channel for a, r in zip(axes, recs)})
        tasks.append(task)
    if len(tasks) == 1 and len(tasks[0]["axes"]) == 1:  # one axis, one task: the flat record as before
        (r,) = tasks[0]["axes"].values()
        r["channel_note"] = tasks[0]["note"]
        if args.json:
            return EXIT_PASS, dumps({"schema": "forkride.cli.evaluate", **r})
        text = iso2631.format_text(r)
        chan = f"channel           {r['channel'] or '(unnamed)'}" + (f" ({tasks[0]['note']})" if tasks[0]["note"] else "")
        lines = text.splitlines()
        lines.insert(1 if lines and lines[0].startswith("file") else 0, chan)
        return EXIT_PASS, "\n".join(lines) + "\n"
    day = exposure.daily(tasks)
    if args.json:
        return EXIT_PASS, dumps({"schema": "forkride.cli.evaluate", "tasks": tasks, "day": day})
    lines = []
    for t in tasks:
        lines.append(f"task {' + '.join(t['files'])}: {t['exposure_hours']:g} h/day" + (f" ({t['note']})" if t["note"] else ""))
        lines.append(f"  {'axis':<4} {'channel':<18} {'weight':<6} {'k':>4} {'a_w':>8} {'k a_w':>8} {'VDV':>8} {'A(8)':>8}")
        for a, r in t["axes"].items():
            lines.append(f"  {a:<4} {r['channel'] or '-':<18} {r['weighting']:<6} {r['health_k']:4.1f} {r['a_w_m_s2']:8.4f} "
                         f"{r['k_a_w_m_s2']:8.4f} {r['vdv_m_s175']:8.4f} {r['a8_m_s2']:8.4f}")
        if "a_v_health_m_s2" in t:
            lines.append(f"  a_v {t['a_v_health_m_s2']:.4f} m/s^2 (k 1.4, 1.4, 1.0); {t['a_v_comfort_m_s2']:.4f} m/s^2 "
                         f"with k = 1: {' to '.join(dict.fromkeys([t['comfort_reactions'][0], t['comfort_reactions'][-1]]))}")
        lines.append(f"  dominant axis {t['dominant_axis']}, A(8) {t['a8_m_s2']:.4f} m/s^2")
    lines.append(f"day: {day['hours']:g} h, A(8) {day['a8_m_s2']:.4f} m/s^2 (axis {day['dominant_axis']}), "
                 f"{day['points']:.0f} exposure points (action value {day['action_points']:.0f}, "
                 f"limit value {day['limit_points']:.0f})")
    lines.append("above the EU limit value" if day["above_limit_value"] else
                 "above the EU action value" if day["above_action_value"] else "below the EU action value")
    return EXIT_PASS, "\n".join(lines) + "\n"
