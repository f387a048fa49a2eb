"""The ranking on the calibrated truck against the truth: the demo suppliers ridden on the true truck and seat.

Run, from the repository after a run of the workflow on the demo (``python scripts/make_demo_data.py``, then
``snakemake --cores 1``)::

    python benchmarks/truck_truth.py [RUN_DIR] [--config CONFIG]

``RUN_DIR`` (default ``.``) is the folder of the run: it holds ``results/comparison.json`` and
``results/truck/calibration.json``; ``CONFIG`` (default ``RUN_DIR/config.yaml``) the run's study, whose
``reference_tires`` the demo tires scale and whose ``vehicle`` and ``ranking`` the run used.

The truth is what ``scripts/make_demo_data.py`` states: the demo truck's mounts (``TRUCK_MOUNT``), its
suspension seat carrying the driver (``TRUCK_SEAT``: 1.90 Hz, damping ratio 0.30, 75 kg) at the seat point
``TRUCK_SEAT_BEHIND_FRONT_AXLE_M``, and every demo supplier's true tires (``DEMO`` factors on the
reference tires, ``PROGRESSIVE`` laws). A supplier's true score is the ranking's score of a draw (the
median of the seat-pad a_w over the ranking's speeds and load cases, nominal track;
:mod:`forkride.compare.robust`) with its true tire laws on the true truck, by the ranking's own model
(:func:`forkride.compare.robust._params` for the half-car of a run, :func:`forkride.compare.truckdraws.with_seat`
for the seat coupled to the body, :func:`forkride.compare.robust._evaluate` for
:func:`forkride.ride.runs.simulate_runs` and the ISO 2631-1 a_w); no draws. It differs from the ranking
only in the tires and the truck. A position a supplier did not test (europneu's rear) is the reference tire
in the ranking and in the truth alike.

It prints the machine, the truth against the calibration (the truck's parameters), then per supplier the
true score, the ranking's median and 90 % interval (``scores`` of comparison.json) and the median's error,
and the three checks of issue 28: every true score inside its 90 % interval; no pair ordered the wrong way
where the truths differ by more than 10 %; every median within 10 % of the truth. The same for the ranking
on the configured truck at the body's seat point (``truck_comparison.configured`` of comparison.json: the
identified tires' scores, no interval), to show what the calibration changes. Then the CPU and wall time.
The exit status is 0: the script prints figures; :func:`benchmark` returns them and the checks.
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import platform
import sys
import time
from pathlib import Path

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(var, "1")

import numpy as np  # noqa: E402
import yaml  # noqa: E402

from forkride.compare import robust, truckdraws  # noqa: E402
from forkride.errors import InputError  # noqa: E402
from forkride.ride import halfcar, track  # noqa: E402
from forkride.ride.seat import SeatModel  # noqa: E402
from forkride.study import Ranking, Vehicle  # noqa: E402
from forkride.tirelaw import TireLaw  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
#: Truths more than this far apart must be ordered as the truth orders them; a median this close is right.
TOLERANCE_REL = 0.10
#: The reference row of comparison.json (the paper's Table 1 tires, not ranked).
REFERENCE = "_reference"


def demo_module():
    """``scripts/make_demo_data.py``, where the demo's truth is stated."""
    spec = importlib.util.spec_from_file_location("make_demo_data", ROOT / "scripts" / "make_demo_data.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def true_truck(config: dict, demo=None) -> tuple[dict, SeatModel, float]:
    """The demo truck as stated: ``(vehicle mapping, seat, seat's suspended mass kg)``.

    The vehicle is config.yaml's (wheelbase, load cases) with the stated mounts and seat point, as
    ``make_demo_data.truck_truth`` builds the truck it rides."""
    demo = demo or demo_module()
    vehicle = {**config["vehicle"], "mount": dict(demo.TRUCK_MOUNT),
               "seat_behind_front_axle_m": float(demo.TRUCK_SEAT_BEHIND_FRONT_AXLE_M), "seat": None}
    s = demo.TRUCK_SEAT
    return vehicle, SeatModel(float(s.natural_frequency_hz), float(s.damping_ratio)), float(s.mass_kg)


def law_tire(ref: dict, law: TireLaw, vehicle, position: str) -> dict:
    """A tire record as the ranking takes it (a fit record's ``tire``) for the contact law ``law``: its
    tangent stiffness and damping at every load case's static wheel load (``operating_points``)."""
    vehicle = Vehicle.coerce(vehicle)
    ops = {}
    for cid, case in vehicle.load_cases.items():
        w = halfcar.static_tire_load_n(case.body_mass_kg, case.cog_behind_front_axle_m, vehicle.wheelbase_m,
                                       position, float(ref["mass_kg"]))
        ops[cid] = {"k_n_per_m": float(law.tangent_stiffness_n_per_m(w)),
                    "c_n_s_per_m": float(law.tangent_damping_n_s_per_m(w))}
    first = ops[vehicle.case_ids[0]]
    return {**ref, "k_n_per_m": first["k_n_per_m"], "c_n_s_per_m": first["c_n_s_per_m"],
            "law": {"K": float(law.K), "n": float(law.n), "C": float(law.C), "p": float(law.p)},
            "operating_points": ops}


def true_tires(config: dict, demo=None) -> dict:
    """``{supplier: {"front": tire, "rear": tire}}``: every demo supplier's true tires (``DEMO`` factors on
    config.yaml's ``reference_tires``; the ``PROGRESSIVE`` laws as ``write_supplier`` states them), and the
    reference tires under :data:`REFERENCE`. A position a supplier did not test is the reference tire, as
    the ranking stands it in."""
    demo = demo or demo_module()
    refs = {pos: {k: v for k, v in config["reference_tires"][pos].items() if k != "model"}
            for pos in ("front", "rear")}
    out = {REFERENCE: {pos: dict(refs[pos]) for pos in refs}}
    for sid, spec in demo.DEMO.items():
        tires = {}
        for pos, ref in refs.items():
            if pos not in spec[2]:
                tires[pos] = dict(ref)
                continue
            kf, cf = spec[2][pos]
            k0, c0 = float(ref["k_n_per_m"]) * kf, float(ref["c_n_s_per_m"]) * cf
            law = demo.PROGRESSIVE.get(sid, {}).get(pos)
            if law is None:
                tires[pos] = {**ref, "k_n_per_m": k0, "c_n_s_per_m": c0}
            else:
                n, p = law
                d = demo.D_REF_M
                tires[pos] = law_tire(ref, TireLaw(K=k0 * d ** (1.0 - n), n=n, C=c0 * d ** (-p), p=p),
                                      config["vehicle"], pos)
        out[sid] = tires
    return out


def truth_score(front: dict, rear: dict, *, vehicle, ranking, seat: SeatModel | None = None,
                seat_mass_kg: float | None = None, rigid: bool = False) -> dict:
    """The ranking's score of the tires ``front``, ``rear`` on the truck ``vehicle`` with the seat ``seat``.

    Every load case of ``vehicle`` at every speed of ``ranking`` over its nominal track, by the ranking's
    model: the half-car of :func:`forkride.compare.robust._params` (the tires at the case's operating
    point, their laws where they have one), the seat coupled to the body at the vehicle's seat point
    (:func:`forkride.compare.truckdraws.with_seat`, suspended mass ``seat_mass_kg``), the runs and their a_w
    by :func:`forkride.compare.robust._evaluate`. Without a seat the a_w is the body's seat point's.

    Returns
    -------
    dict
        ``a_w_seat_m_s2``: load case -> a_w per speed, m/s^2; ``score_m_s2``: their median (the score of a
        draw in :mod:`forkride.compare.robust`); ``evaluation_point``.
    """
    vehicle, ranking = Vehicle.coerce(vehicle), Ranking.coerce(ranking)
    spec = track.from_config(ranking.track)
    speeds = np.asarray(ranking.speeds_m_per_s, dtype=float)
    fs = ranking.fs_hz
    radii = (float(front["diameter_m"]) / 2, float(rear["diameter_m"]) / 2)
    edges = track.bar_edges(spec)
    runs = [(case, s) for case in vehicle.case_ids for s in range(speeds.size)]
    params_of = {}
    for case in vehicle.case_ids:
        p, laws = robust._params(vehicle, case, front, rear, {}, None)
        params_of[case] = (p if seat is None else truckdraws.with_seat(p, seat, seat_mass_kg), laws)
    aw = {}
    work = {}
    for chunk, nt in robust._batches(runs, speeds, radii, spec, vehicle.wheelbase_m, fs):
        params = [params_of[case][0] for case, _ in chunk]
        laws = [params_of[case][1] for case, _ in chunk]
        m = robust._evaluate(params, spec, speeds[[s for _, s in chunk]], fs, radii, rigid, [edges] * len(chunk),
                             None, nt, np.zeros(len(chunk), dtype=bool), work,
                             laws=None if laws[0] is None else laws)
        aw.update({run: r["a_w_seat_m_s2"] for run, r in zip(chunk, m)})
    per_case = {case: [float(aw[(case, s)]) for s in range(speeds.size)] for case in vehicle.case_ids}
    return {"a_w_seat_m_s2": per_case,
            "score_m_s2": float(np.median(np.concatenate([per_case[c] for c in vehicle.case_ids]))),
            "evaluation_point": "seat_base" if seat is None else "seat_pad"}


#: Perturbations of the true truck for the truth's own range: every speed 1 % off, both mount dampings 3 %
#: off (the calibration's uncertainty of a mount damping is 7-14 % on the demo).
PERTURBATIONS = (("speeds x 0.99", "speed", 0.99), ("speeds x 1.01", "speed", 1.01),
                 ("mount dampings x 0.97", "damping", 0.97), ("mount dampings x 1.03", "damping", 1.03))


def _perturbed(vehicle: dict, ranking: dict):
    """``(name, vehicle, ranking)`` of each of :data:`PERTURBATIONS`."""
    for name, kind, f in PERTURBATIONS:
        if kind == "speed":
            yield name, vehicle, {**ranking, "speeds_m_per_s": [v * f for v in ranking["speeds_m_per_s"]]}
        else:
            m = dict(vehicle["mount"])
            m["c_front_n_s_per_m"] *= f
            m["c_rear_n_s_per_m"] *= f
            yield name, {**vehicle, "mount": m}, ranking


def checks(truth: dict, median: dict, p05: dict | None = None, p95: dict | None = None,
           tolerance_rel: float = TOLERANCE_REL, truth_range: dict | None = None) -> dict:
    """Issue 28's checks of a ranking (``median``, and its 90 % interval ``p05``-``p95`` where given)
    against the true scores ``truth`` (supplier -> m/s^2; the suppliers of ``median``).

    Returns
    -------
    dict
        ``error_rel`` (supplier -> median / truth - 1), ``inside`` (supplier -> bool, or None without an
        interval), ``all_inside`` (None without an interval), ``wrong_pairs`` ([a, b]: the truths more than
        ``tolerance_rel`` apart, a better than b in truth, the ranking's median the other way), ``all_within``
        (every ``|error_rel| <= tolerance_rel``), ``truth_order``, ``ranking_order``; with ``truth_range``
        (supplier -> (low, high): the truth under :data:`PERTURBATIONS`) also ``within_or_in_range``
        (supplier -> the median within ``tolerance_rel`` of the truth, or inside the truth's own range) and
        ``all_within_or_in_range``.
    """
    names = sorted(median)
    err = {s: float(median[s] / truth[s] - 1.0) for s in names}
    inside = {s: (None if p05 is None else bool(p05[s] <= truth[s] <= p95[s])) for s in names}
    truth_order = sorted(names, key=lambda s: (truth[s], s))
    wrong = [[a, b] for i, a in enumerate(truth_order) for b in truth_order[i + 1:]
             if truth[b] / truth[a] - 1.0 > tolerance_rel and not median[a] < median[b]]
    extra = {}
    if truth_range is not None:
        ok = {s: bool(abs(err[s]) <= tolerance_rel or truth_range[s][0] <= median[s] <= truth_range[s][1])
              for s in names}
        extra = {"within_or_in_range": ok, "all_within_or_in_range": all(ok.values())}
    return {**extra, "error_rel": err, "inside": inside, "all_inside": None if p05 is None else all(inside.values()),
            "wrong_pairs": wrong, "all_within": all(abs(e) <= tolerance_rel for e in err.values()),
            "truth_order": truth_order, "ranking_order": sorted(names, key=lambda s: (median[s], s))}


def _read_json(path: Path, field: str) -> dict:
    if not path.is_file():
        raise InputError(path, field, "file not found: run the workflow on the demo first (snakemake --cores 1)")
    return json.loads(path.read_text(encoding="utf-8"))


def benchmark(run_dir=".", config=None) -> dict:
    """The truth against the run's ranking: figures and checks (what :func:`main` prints).

    Parameters
    ----------
    run_dir : path
        The run's folder (``results/comparison.json``, ``results/truck/calibration.json``).
    config : path or dict, optional
        The run's study (default ``run_dir/config.yaml``, else the repository's).

    Returns
    -------
    dict
        ``truth`` (supplier -> true score), ``scores`` (comparison.json's), ``calibrated`` (:func:`checks` of
        the ranking), ``configured`` (:func:`checks` of the configured truck's scores, or None),
        ``truck`` and ``evaluation_point`` of comparison.json, ``calibration`` (status, reason,
        parameters against the truth), ``cpu_s``, ``wall_s``.
    """
    t0, w0 = time.process_time(), time.perf_counter()
    run_dir = Path(run_dir)
    if config is None:
        config = run_dir / "config.yaml" if (run_dir / "config.yaml").is_file() else ROOT / "config.yaml"
    if not isinstance(config, dict):
        config = yaml.safe_load(Path(config).read_text(encoding="utf-8"))
    comp_path = run_dir / "results" / "comparison.json"
    comp = _read_json(comp_path, "scores")
    cal = _read_json(run_dir / "results" / "truck" / "calibration.json", "parameters")
    ranking = Ranking.coerce(config["ranking"])
    demo = demo_module()
    tires = true_tires(config, demo)
    suppliers = [s for s in comp.get("suppliers") or [] if s in (comp.get("scores") or {})]  # ranked ones
    unknown = [s for s in suppliers if s not in tires]
    if unknown:
        raise InputError(comp_path, "suppliers", f"not demo suppliers of scripts/make_demo_data.py: {unknown}")
    for s in suppliers:  # the run must have ridden the ranking of this config
        rec_path = run_dir / "results" / "robust" / f"{s}.json"
        if rec_path.is_file():
            rec = json.loads(rec_path.read_text(encoding="utf-8"))
            if rec.get("speeds_m_per_s") != [float(v) for v in ranking.speeds_m_per_s]:
                raise InputError(rec_path, "speeds_m_per_s", f"{rec.get('speeds_m_per_s')} are not the "
                                 f"config's ranking.speeds_m_per_s {list(ranking.speeds_m_per_s)}")
    vehicle, seat, seat_mass = true_truck(config, demo)
    rigid = bool((config.get("analysis") or {}).get("rigid_mount", False))
    rows = [s for s in suppliers + [REFERENCE] if s in comp["scores"]]
    truth = {s: truth_score(tires[s]["front"], tires[s]["rear"], vehicle=vehicle, ranking=ranking, seat=seat,
                            seat_mass_kg=seat_mass, rigid=rigid)["score_m_s2"] for s in rows}
    # the truth's own range: the true truck under perturbations far below the calibration's uncertainty
    # and a real driver's speed (a score whose wheels bounce is chaotic in them)
    spread = {s: [truth[s]] for s in rows}
    for name, veh, rk in _perturbed(vehicle, config["ranking"]):
        for s in rows:
            spread[s].append(truth_score(tires[s]["front"], tires[s]["rear"], vehicle=veh, ranking=rk, seat=seat,
                                         seat_mass_kg=seat_mass, rigid=rigid)["score_m_s2"])
    truth_range = {s: (min(v), max(v)) for s, v in spread.items()}
    sc = comp["scores"]
    med = {s: float(sc[s]["median_m_s2"]) for s in suppliers}
    calibrated = checks({s: truth[s] for s in suppliers}, med, {s: float(sc[s]["p05_m_s2"]) for s in suppliers},
                        {s: float(sc[s]["p95_m_s2"]) for s in suppliers}, truth_range=truth_range)
    tc = comp.get("truck_comparison") or {}
    configured = None
    if tc.get("configured"):
        configured = {"scores": {s: float(v) for s, v in tc["configured"].items()},
                      "used_scores": {s: float(v) for s, v in (tc.get("used") or {}).items()},
                      **checks({s: truth[s] for s in suppliers}, {s: float(tc["configured"][s]) for s in suppliers})}
    true_par = {"mount_k_front_n_per_m": demo.TRUCK_MOUNT["k_front_n_per_m"],
                "mount_k_rear_n_per_m": demo.TRUCK_MOUNT["k_rear_n_per_m"],
                "mount_c_front_n_s_per_m": demo.TRUCK_MOUNT["c_front_n_s_per_m"],
                "mount_c_rear_n_s_per_m": demo.TRUCK_MOUNT["c_rear_n_s_per_m"],
                "seat_natural_frequency_hz": seat.natural_frequency_hz, "seat_damping_ratio": seat.damping_ratio,
                "seat_suspended_mass_kg": seat_mass}
    params = {n: {"true": true_par.get(n), "value": p.get("value"), "std": p.get("std"),
                  "configured": p.get("configured"), "unit": p.get("unit", "")}
              for n, p in (cal.get("parameters") or {}).items()}
    return {"truth": truth, "truth_range": truth_range, "scores": {s: sc[s] for s in rows}, "suppliers": suppliers,
            "truck": comp.get("truck"), "evaluation_point": comp.get("evaluation_point"),
            "calibration": {"status": cal.get("status"), "reason": cal.get("reason", ""), "parameters": params,
                            "seat_behind_front_axle_m": cal.get("seat_behind_front_axle_m"),
                            "true_seat_behind_front_axle_m": vehicle["seat_behind_front_axle_m"]},
            "calibrated": calibrated, "configured": configured,
            "cpu_s": time.process_time() - t0, "wall_s": time.perf_counter() - w0}


def _pct(x: float) -> str:
    return f"{100 * x:+6.1f} %"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir", nargs="?", default=".", help="the run's folder (holds results/), default .")
    ap.add_argument("--config", default=None, help="the run's config.yaml (default RUN_DIR/config.yaml)")
    args = ap.parse_args(argv)
    print(f"machine: {platform.platform()}, {platform.machine()} {platform.processor() or ''} "
          f"{os.cpu_count()} CPUs, Python {platform.python_version()}")
    try:
        r = benchmark(args.run_dir, args.config)
    except InputError as e:
        print(f"error: {e}")
        return 0
    cal = r["calibration"]
    print(f"\nruns folder: {Path(args.run_dir).resolve().name}; comparison.json: truck {r['truck']}, "
          f"evaluation point {r['evaluation_point']}; calibration {cal['status']}"
          + (f" ({cal['reason']})" if cal["reason"] else ""))
    print(f"{'truck parameter':28s} {'true':>11s} {'calibrated':>11s} {'std':>10s} {'(cal-true)/std':>15s} "
          f"{'configured':>11s}")
    for n, p in cal["parameters"].items():
        z = "" if not (p["true"] and p["std"]) else f"{(p['value'] - p['true']) / p['std']:+.1f}"
        conf = "none" if p["configured"] is None else f"{p['configured']:11.4g}"
        true = "-" if p["true"] is None else f"{p['true']:11.4g}"
        print(f"{n:28s} {true:>11s} {p['value']:11.4g} {p['std'] or 0:10.3g} {z:>15s} {conf:>11s}")
    print(f"{'seat_behind_front_axle_m':28s} {cal['true_seat_behind_front_axle_m']:11.4g} "
          f"{cal['seat_behind_front_axle_m'] or float('nan'):11.4g}")
    c = r["calibrated"]
    print("\nscore = median seat-pad a_w over the speeds and load cases, m/s^2; truth: the true tires on the true "
          "truck and seat;\nmedian, p05, p95: the ranking's draws (comparison.json scores); nominal: the identified "
          "tires on the calibrated truck, no draws;\nconfigured: the identified tires on the configured truck at the "
          "body's seat point (truck_comparison)")
    print(f"{'supplier':12s} {'truth':>7s} {'median':>7s} {'p05':>7s} {'p95':>7s} {'inside':>6s} {'error':>8s}"
          + (f" {'nominal':>7s} {'error':>8s}   {'configured':>10s} {'error':>8s}" if r["configured"] else ""))
    for s in r["suppliers"] + ([REFERENCE] if REFERENCE in r["scores"] else []):
        sc, t = r["scores"][s], r["truth"][s]
        inside = sc["p05_m_s2"] <= t <= sc["p95_m_s2"]
        line = (f"{s:12s} {t:7.4f} {sc['median_m_s2']:7.4f} {sc['p05_m_s2']:7.4f} {sc['p95_m_s2']:7.4f} "
                f"{str(inside):>6s} {_pct(sc['median_m_s2'] / t - 1)}")
        if r["configured"] and s in r["configured"]["scores"]:
            u, v = r["configured"]["used_scores"].get(s, float("nan")), r["configured"]["scores"][s]
            line += f" {u:7.4f} {_pct(u / t - 1)}   {v:10.4f} {_pct(v / t - 1)}"
        print(line + ("   (not ranked)" if s == REFERENCE else ""))
    print(f"\norder by truth   : {' < '.join(c['truth_order'])}")
    print(f"order by ranking : {' < '.join(c['ranking_order'])}")
    print("calibrated truck, at the seat pad (comparison.json scores):")
    print(f"  every true score inside its 90 % interval: {c['all_inside']}")
    print(f"  pairs with truths > 10 % apart ordered wrong: {c['wrong_pairs'] or 'none'}")
    print(f"  every median within 10 % of the truth: {c['all_within']} "
          f"(largest error {_pct(max(c['error_rel'].values(), key=abs))})")
    print("  the truth's own range (the true truck with " + ", ".join(n for n, *_ in PERTURBATIONS) + "):")
    for s in r["suppliers"]:
        lo, hi = r["truth_range"][s]
        print(f"    {s:12s} {lo:7.4f}-{hi:7.4f} ({_pct(lo / r['truth'][s] - 1)} to {_pct(hi / r['truth'][s] - 1)}); "
              f"median within 10 % or inside it: {c['within_or_in_range'][s]}")
    print(f"  every median within 10 % of the truth or inside the truth's own range: {c['all_within_or_in_range']}")
    if r["configured"]:
        k = r["configured"]
        print(f"configured truck, at the body's seat point (truck_comparison.configured, no interval): "
              f"order {' < '.join(k['ranking_order'])}")
        print("  every true score inside its 90 % interval: - (no interval)")
        print(f"  pairs with truths > 10 % apart ordered wrong: {k['wrong_pairs'] or 'none'}")
        print(f"  every median within 10 % of the truth: {k['all_within']} "
              f"(largest error {_pct(max(k['error_rel'].values(), key=abs))})")
    print(f"\nCPU {r['cpu_s']:.1f} s, wall {r['wall_s']:.1f} s (the truth: {len(r['truth'])} tire sets x "
          f"the ranking's speeds and load cases)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
