"""The robust ranking: tire uncertainty carried by a seeded Monte Carlo to seat a_w, ranks and ties.

For one supplier, :func:`evaluate_supplier` draws the four tire parameters (front and rear k and c)
from log-normal distributions about the identified values (for a progressive tire, its law's tangent
stiffness and damping at each load case's static wheel load, :func:`at_case`; the run then rides the
full law with those tangents, :func:`law_draw` and :mod:`forkride.ride.law`) with the relative
standard uncertainties and the k-c correlation of :mod:`forkride.compare.uncertainty`
(:func:`forkride.compare.uncertainty.draw_factors`), runs every draw at every speed over the finite test track in every load case
with the unilateral-contact half-car (:mod:`forkride.ride.runs`), and evaluates ISO 2631-1 a_w at
the seat over each run's window. A draw's score is the median of its seat a_w over the speeds and load
cases. Across suppliers, :func:`forkride.compare.ranking.rank_statistics` gives P(rank r) from the
draws and the tie groups.
"""

from __future__ import annotations

import numpy as np

from forkride.ride import halfcar, track
from forkride.evaluate.batch import BLOCK_RECORDS, apply_weighting_batch, windowed_metrics
from forkride.compare.truckdraws import TruckDraws, seat_of, with_seat
from forkride.compare.uncertainty import draw_factors, supplier_seed
from forkride.study import Ranking, Vehicle

#: Runs simulated together (bounds memory: the seat and body accelerations, 16 bytes per run and sample,
#: 0.24 GB at 1,000 runs of 15 s at 1 kHz, plus the solver's per-chunk arrays).
CHUNK_RUNS = 1000


def at_case(tire: dict, case: str) -> dict:
    """The tire as the load case's half-car takes it: a progressive tire's stiffness and damping are its
    law's tangents at the case's static wheel load (``operating_points``); a linear tire is itself."""
    op = (tire.get("operating_points") or {}).get(case)
    return tire if op is None else {**tire, "k_n_per_m": op["k_n_per_m"], "c_n_s_per_m": op["c_n_s_per_m"]}


def _params(vehicle: Vehicle, case: str, front: dict, rear: dict, f: dict, i: int | None, truck=None, seat=None):
    """The half-car of one run (load case, draw ``i`` or None for the identified tires) and, where a tire
    has a progressive law, the (front, rear) laws of the run (else None). ``truck``: a
    :class:`TruckDraws` (the calibrated truck and its draws), or None for the configured truck; ``seat``: the
    configured seat (:func:`seat_of`), coupled to the body where given."""
    def scaled(tire, pos):
        tire = at_case(tire, case)
        if i is None:
            return tire
        return {**tire, "k_n_per_m": tire["k_n_per_m"] * f[f"{pos}_k"][i],
                "c_n_s_per_m": tire["c_n_s_per_m"] * f[f"{pos}_c"][i]}
    p = halfcar.params_from_config(vehicle, case, scaled(front, "front"), scaled(rear, "rear"))
    if truck is not None:
        p = truck.apply(p, i, seat)
    elif seat is not None:
        p = with_seat(p, seat)
    if not (front.get("law") or rear.get("law")):
        return p, None
    return p, tuple(law_draw(tire, 1.0 if i is None else f[f"{pos}_k"][i], 1.0 if i is None else f[f"{pos}_c"][i])
                    for tire, pos in ((front, "front"), (rear, "rear")))


def scaled_tire(tire: dict, k_factor: float, c_factor: float = 1.0) -> dict:
    """The fit record's tire with its stiffness scaled by ``k_factor`` and its damping by ``c_factor``
    at every operating point: the linear k and c, the law's tangents (as :func:`law_draw`) and the
    operating points' tangents alike (stability checks, a supplier's tires moved as a whole)."""
    out = {**tire, "k_n_per_m": tire["k_n_per_m"] * k_factor, "c_n_s_per_m": tire["c_n_s_per_m"] * c_factor}
    if tire.get("law"):
        law = law_draw(tire, k_factor, c_factor)
        out["law"] = {**tire["law"], "K": law.K, "C": law.C}
    if tire.get("operating_points"):
        out["operating_points"] = {case: {**op, "k_n_per_m": op["k_n_per_m"] * k_factor,
                                          "c_n_s_per_m": op["c_n_s_per_m"] * c_factor}
                                   for case, op in tire["operating_points"].items()}
    return out


def law_draw(tire: dict, k_factor: float, c_factor: float):
    """The tire's contact law with its tangent stiffness and damping at every static load scaled by
    ``k_factor`` and ``c_factor`` (a draw of the Monte Carlo): ``K f^n`` and ``C g f^p``, since
    ``d_s = (W/K)^(1/n)`` gives ``k_t = n W / d_s`` proportional to ``K^(1/n)`` and ``c_t = C d_s^p``.
    A linear tire's law is its own k and c, scaled."""
    from forkride.tirelaw import TireLaw, linear

    law = tire.get("law")
    if not law:
        return linear(tire["k_n_per_m"] * k_factor, tire["c_n_s_per_m"] * c_factor)
    n, p = float(law["n"]), float(law["p"])
    return TireLaw(K=float(law["K"]) * k_factor**n, n=n, C=float(law["C"]) * c_factor * k_factor**p, p=p)


def _evaluate(params, spec, speeds, fs, radii, rigid, edges, floors, nt, detail, work, laws=None):
    """Metrics of a batch of runs: seat a_w and the lift-off share of every run; for the runs where
    ``detail`` is set also the seat VDV and largest weighted value, the body's a_w and the largest tire
    forces. ``work``: a dict holding the acceleration buffer reused from batch to batch. The seat's a_w is
    the evaluation point's: the seat pad where the half-car has a seat, else the seat point of the body."""
    from forkride.ride.runs import simulate_runs  # the contact solver (scipy.linalg): not for a ranking table

    B = len(params)
    buf = work.get("acc")
    if buf is None or buf.shape[0] < B or buf.shape[2] < nt:
        buf = work["acc"] = np.empty((max(B, CHUNK_RUNS), 2, nt))
    res = simulate_runs(params, spec, speeds, fs, radii, laws=laws, rigid=rigid, edges=edges, floors=floors, nt=nt,
                        out=buf[:B, :, :nt])
    seat = {k: np.empty(B) for k in ("a_w_m_s2", "vdv_m_s175", "max_abs_m_s2")}
    for lo in range(0, B, BLOCK_RECORDS):  # weighted records block by block: no batch-sized copies
        sl = slice(lo, min(lo + BLOCK_RECORDS, B))
        m = windowed_metrics(apply_weighting_batch(res.seat_acc[sl], fs, "Wk"), fs, res.window[sl])
        for k in seat:
            seat[k][sl] = m[k]
    out = [{"a_w_seat_m_s2": float(seat["a_w_m_s2"][n]), "lift_off_fraction": float(res.lift_off[n])}
           for n in range(B)]
    rows = np.flatnonzero(detail)
    if rows.size:
        com = windowed_metrics(apply_weighting_batch(res.com_acc[rows], fs, "Wk"), fs, res.window[rows])
        for i, n in enumerate(rows):
            out[n].update({"vdv_seat_m_s175": float(seat["vdv_m_s175"][n]),
                           "max_abs_seat_weighted_m_s2": float(seat["max_abs_m_s2"][n]),
                           "a_w_com_m_s2": float(com["a_w_m_s2"][i]),
                           "max_tire_force_front_n": float(res.force_max[n, 0]),
                           "max_tire_force_rear_n": float(res.force_max[n, 1])})
    return out


def _batches(runs, speeds, radii, spec, L, fs):
    """Runs in batches of at most :data:`CHUNK_RUNS`, each as long as its slowest run; slowest first, so the
    first batch is the longest and its buffer serves all the others."""
    order = sorted(range(len(runs)), key=lambda n: (speeds[runs[n][-1]], n))
    for lo in range(0, len(order), CHUNK_RUNS):
        chunk = [runs[n] for n in order[lo:lo + CHUNK_RUNS]]
        v_min = min(speeds[r[-1]] for r in chunk)
        yield chunk, int(np.ceil(track.duration_s(spec, v_min, L, radii) * fs)) + 1


def evaluate_supplier(supplier: str, front: dict, rear: dict, sigmas: dict, *, vehicle, ranking,
                      rigid: bool = False, truck: dict | None = None) -> dict:
    """Monte Carlo of one supplier's tires over the test track at every speed and load case.

    Parameters
    ----------
    supplier : str
    front, rear : dict
        Tires ``{"k_n_per_m", "c_n_s_per_m", "mass_kg", "diameter_m"}``.
    sigmas : dict
        ``{"front": {...}, "rear": {...}}`` from :func:`forkride.compare.uncertainty.tire_uncertainty`.
    vehicle : forkride.study.Vehicle (or its config.yaml mapping)
        The study's ``vehicle`` section.
    ranking : forkride.study.Ranking (or its mapping)
        The study's ``ranking`` section (``track``, ``speeds_m_per_s``, ``fs_hz``, ``draws``, ``seed``).
    truck : dict, optional
        The truck's calibration (``results/truck/calibration.json``). Where its status is
        ``calibrated`` the runs ride the calibrated mounts at the measured seat position, each draw a
        draw of the truck (:class:`TruckDraws`), and the seat a_w is the seat pad's; otherwise the
        configured truck, at the seat pad where ``vehicle.seat`` states a seat. Without either, the
        evaluation point is the seat base (the rigid point of the body), as in the paper.

    Returns
    -------
    dict
        ``speeds_m_per_s``; per load case ``nominal`` (the identified tires: metric lists per speed) and
        ``draws`` (``a_w_seat_m_s2``: draws x speeds, ``lift_off_fraction``: draws x speeds);
        ``score``: per-draw median seat a_w over speeds and load cases.
    """
    vehicle, ranking = Vehicle.coerce(vehicle), Ranking.coerce(ranking)
    spec = track.from_config(ranking.track)
    speeds = np.asarray(ranking.speeds_m_per_s, dtype=float)
    fs, D = ranking.fs_hz, ranking.draws
    rng = np.random.default_rng(supplier_seed(ranking.seed, supplier))
    f = draw_factors(sigmas, D, rng)
    calibrated = bool(truck) and truck.get("status") == "calibrated"
    truck_d = TruckDraws(truck, D, ranking.seed) if calibrated else None
    conf_seat = seat_of(vehicle)
    has_seat = conf_seat is not None or (truck_d is not None and "seat_natural_frequency_hz" in truck_d.nominal)
    radii = (float(front["diameter_m"]) / 2, float(rear["diameter_m"]) / 2)
    # per draw: its own track realisation (bar-spacing jitter) and floor, shared by its speeds and cases
    jitter = spec.spacing_jitter_rel > 0
    edges_d = [track.bar_edges(spec, rng) for _ in range(D)] if jitter else None
    floors_d = None
    L = vehicle.wheelbase_m
    if spec.floor != "none":
        x_max = track.bar_edges(spec)[-1] + spec.spacing_m * (1 + 3 * spec.spacing_jitter_rel) + L + 5.0
        floors_d = [track.iso8608_profile(x_max, spec.floor, rng) for _ in range(D)]
    nominal_edges = track.bar_edges(spec)
    case_ids = vehicle.case_ids
    # Every run of the supplier in one flat list, (case, draw or None for the identified tires, speed),
    # simulated in large batches: the solver's cost per time step is shared by the runs of a batch.
    runs = [(c, None, s) for c in case_ids for s in range(speeds.size)]
    runs += [(c, i, s) for c in case_ids for i in range(D) for s in range(speeds.size)]
    # With a seat or a calibrated truck, also the identified tires on the configured truck at the body's
    # seat point (the paper's evaluation): the ranking's other side, shown beside the one at the seat pad.
    # Its runs (draw "configured": nominal track, the first draw's floor) ride with the first batch, the
    # slowest runs, whose record is as long as theirs: they share the solver's passes over time.
    side = [(c, "configured", s) for c in case_ids for s in range(speeds.size)] if has_seat or calibrated else []
    params_of = {}
    results = {}
    work = {}
    for chunk, nt in _batches(runs, speeds, radii, spec, L, fs):
        chunk, side = chunk + side, []
        params, laws = [], []
        for c, i, _ in chunk:
            if (c, i) not in params_of:
                params_of[(c, i)] = (_params(vehicle, c, front, rear, f, None) if i == "configured" else
                                     _params(vehicle, c, front, rear, f, i, truck_d, conf_seat))
            params.append(params_of[(c, i)][0])
            laws.append(params_of[(c, i)][1])
        sp = speeds[[s for *_, s in chunk]]
        drawn = [isinstance(i, int) for _, i, _ in chunk]
        edges = [edges_d[i] if (jitter and d) else nominal_edges for (_, i, _), d in zip(chunk, drawn)]
        floors = None
        if floors_d is not None:
            floors = [floors_d[i if d else 0] for (_, i, _), d in zip(chunk, drawn)]
        m = _evaluate(params, spec, sp, fs, radii, rigid, edges, floors, nt,
                      np.array([i is None for _, i, _ in chunk]), work,
                      laws=None if laws[0] is None else laws)
        results.update(zip(chunk, m))
    configured = None
    if has_seat or calibrated:
        configured = {case: [results[(case, "configured", s)]["a_w_seat_m_s2"] for s in range(speeds.size)]
                      for case in case_ids}
    cases = {}
    for case in case_ids:
        nom = {k: [results[(case, None, s)][k] for s in range(speeds.size)] for k in results[(case, None, 0)]}
        aw = np.array([[results[(case, i, s)]["a_w_seat_m_s2"] for s in range(speeds.size)] for i in range(D)])
        lift = np.array([[results[(case, i, s)]["lift_off_fraction"] for s in range(speeds.size)]
                         for i in range(D)])
        per_draw = np.median(aw, axis=1)
        cases[case] = {
            "nominal": nom,
            "draws": {"a_w_seat_m_s2": aw.tolist(), "lift_off_fraction": lift.tolist()},
            "a_w_seat_median_m_s2": float(np.median(per_draw)),
            "a_w_seat_p05_m_s2": float(np.percentile(per_draw, 5)),
            "a_w_seat_p95_m_s2": float(np.percentile(per_draw, 95)),
            "lift_off_fraction": float(lift.mean()),
        }
    all_aw = np.concatenate([np.asarray(c["draws"]["a_w_seat_m_s2"]) for c in cases.values()], axis=1)
    score = np.median(all_aw, axis=1)
    return {
        "supplier": supplier, "speeds_m_per_s": [float(v) for v in speeds], "draws": D,
        "seed": ranking.seed, "fs_hz": fs, "geometry": spec.geometry, "floor": spec.floor,
        "track": {"bar_leading_edges_m": [float(x) for x in nominal_edges], "bar_height_m": spec.height_m,
                  "bar_width_m": spec.width_m, "run_out_s": spec.run_out_s,
                  "spacing_jitter_rel": spec.spacing_jitter_rel},
        "factors": {k: [float(x) for x in v] for k, v in f.items()},
        "evaluation_point": "seat_pad" if has_seat else "seat_base",
        "truck": "calibrated" if calibrated else "configured",
        "configured_truck": None if configured is None else {
            "evaluation_point": "seat_base", "a_w_seat_m_s2": configured,
            "score_m_s2": float(np.median(np.concatenate([configured[c] for c in case_ids])))},
        "cases": cases,
        "score": {"draws_m_s2": [float(x) for x in score], "median_m_s2": float(np.median(score)),
                  "p05_m_s2": float(np.percentile(score, 5)), "p95_m_s2": float(np.percentile(score, 95))},
    }


def robust_kc_map(front: dict, rear: dict, *, vehicle, ranking, k_range, c_range, points: int,
                  rigid: bool = False) -> dict:
    """Seat a_w of the ranking model over a grid of tire stiffness and damping (nominal track, no draws).

    As the paper's map (:func:`forkride.compare.parametric.kc_map`), the axes are the front tire's k and
    c and the rear tire is scaled by the same factors. Each point is the median of the seat a_w over the
    speeds and load cases, the ranking's score.

    Returns
    -------
    dict
        ``k_n_per_m`` (nk,), ``c_n_s_per_m`` (nc,), ``a_w`` (nk, nc) score, m/s^2, ``per_case``
        (case -> (nk, nc) median over speeds), ``lift_off_fraction`` (nk, nc) mean over runs.
    """
    vehicle, ranking = Vehicle.coerce(vehicle), Ranking.coerce(ranking)
    spec = track.from_config(ranking.track)
    speeds = np.asarray(ranking.speeds_m_per_s, dtype=float)
    fs = ranking.fs_hz
    k = np.linspace(float(k_range[0]), float(k_range[1]), points)
    c = np.linspace(float(c_range[0]), float(c_range[1]), points)
    rk = rear["k_n_per_m"] / front["k_n_per_m"]
    rc = rear["c_n_s_per_m"] / front["c_n_s_per_m"] if front["c_n_s_per_m"] > 0 else 1.0
    radii = (float(front["diameter_m"]) / 2, float(rear["diameter_m"]) / 2)
    L = vehicle.wheelbase_m
    edges = track.bar_edges(spec)
    case_ids = vehicle.case_ids
    runs = [(cs, i, j, s) for cs in case_ids for i in range(points) for j in range(points)
            for s in range(speeds.size)]
    per_case = {cs: np.empty((points, points, speeds.size)) for cs in case_ids}
    lift = np.zeros((points, points))
    work = {}
    for chunk, nt in _batches(runs, speeds, radii, spec, L, fs):
        params = [halfcar.params_from_config(
            vehicle, cs, {**front, "k_n_per_m": k[i], "c_n_s_per_m": c[j]},
            {**rear, "k_n_per_m": k[i] * rk, "c_n_s_per_m": c[j] * rc}) for cs, i, j, _ in chunk]
        m = _evaluate(params, spec, speeds[[s for *_, s in chunk]], fs, radii, rigid, [edges] * len(chunk),
                      None, nt, np.zeros(len(chunk), dtype=bool), work)
        for n, (cs, i, j, s) in enumerate(chunk):
            per_case[cs][i, j, s] = m[n]["a_w_seat_m_s2"]
            lift[i, j] += m[n]["lift_off_fraction"]
    allv = np.concatenate(list(per_case.values()), axis=2)
    return {"k_n_per_m": k.tolist(), "c_n_s_per_m": c.tolist(), "k_rear_n_per_m": (k * rk).tolist(),
            "c_rear_n_s_per_m": (c * rc).tolist(), "a_w": np.median(allv, axis=2).tolist(),
            "per_case": {cs: np.median(v, axis=2).tolist() for cs, v in per_case.items()},
            "lift_off_fraction": (lift / (speeds.size * len(per_case))).tolist(),
            "a_w_axes": ["k_n_per_m", "c_n_s_per_m"],
            "score": "median seat a_w over the speeds and load cases (nominal track, no draws)"}
