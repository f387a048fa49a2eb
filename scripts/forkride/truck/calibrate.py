"""The truck as measured: the half-car's mounts and the driver's seat calibrated on test-track rides.

A ride of the truck folder (:mod:`forkride.truck.folder`) is the truck, on a supplier's tires, driven
over the ranking's track with a seat-base and (optionally) a seat-pad accelerometer. Per ride:

1. **Speed and alignment** (:mod:`forkride.truck.speed`), from the record alone: the bar hits of the
   front and the rear wheel, ``wheelbase / v`` apart and a pitch apart, give the true speed, and the
   first touch on the quiet pre-roll places the model's run (the ranking's: push-only tires riding
   their identified laws, from rest) in the record.
2. **Window and band.** The model's evaluation window (from the first bar to the run-out) in the
   record; a record that does not cover it is left out. Both the measured and the model accelerations
   pass through the same zero-phase band-pass of :data:`BAND_HZ` before any a_w is compared: what the
   model does not hold (the engine's firing tone and its harmonics above, sensor noise, the AC
   coupling's drift below) is not compared.
3. **The seat** (:mod:`forkride.ride.seat`): the H1 transmissibility from seat base to seat pad of all
   rides with a pad channel, pooled, and a suspension seat (natural frequency, damping ratio) fitted to
   it with its uncertainty, or a seat of two stages (the driver on a cushion) where the data shows one.
   The model's seat pad is that seat, coordinates of the half-car, driven by the model's body.
4. **The mounts** (:mod:`forkride.truck.mountfit`). The four mount values (front and rear stiffness and
   damping, log scale) and the seat's suspended mass minimise the log band-energy differences (1/6-octave bands, :data:`FIT_BAND_HZ`)
   between the model's and the measured seat-base acceleration over every ride's window. Band energies
   do not depend on the phase of a wheel's chaotic bouncing, only on its statistics; a single run's are
   chaotic in the parameters where a wheel lifts off, so the fit is a local regression: runs in a box
   about the estimate, regressed on the parameters, each band weighted by its scatter about that plane
   (its chaos) and each ride by its own excess scatter, stepped to the plane's minimum. Starts: the best
   points of a grid of stiffnesses and then of dampings; of their ends, the one whose regression fits every
   ride but the worst best (an end within a chi-square's scatter of it adds its distance to the
   uncertainty, and a parameter on which it differs by more than its value is not identified). A
   parameter whose uncertainty exceeds its value, that is correlated beyond
   :data:`forkride.truck.mountfit.MAX_CORRELATION` with another, or that runs to its bound is not
   identified: it is kept at its configured value and the others fitted again, unless the rides then fit
   worse by more than a chi-square's scatter (they reject the configured value: it stays fitted, with its
   uncertainty and a note).
5. **Validation.** Each ride is predicted by the truck and the seat fitted without it (leave one ride
   out). A ride whose seat-base a_w the fitted model misses by more than :data:`OUTLIER_FACTOR` times the
   others' median error (and by more than :data:`MAX_RIDE_ERROR_REL`) disagrees with the others: flagged
   and left out. A calibration whose rides the model still misses by more than
   :data:`MAX_RIDE_ERROR_REL`, or whose predictions miss by more than :data:`MAX_PREDICTION_ERROR_REL`,
   is refused with its reason, and the configured truck is used.

The parameters' covariance (:func:`forkride.truck.mountcov.covariance`, log scale) gives each parameter the
largest variance of four estimates, with the correlations of the largest by trace: the Gauss-Newton one of
the regression (in its weights), scaled by the residual variance where that exceeds one, the same with each
ride's chaos correlated across its bands (a bouncing wheel moves a ride's bands together), the sandwich with
the rides as clusters (a ride's bands share its errors), and the leave-one-out jackknife's: the rides'
disagreement is part of it. To it is added the part of the tires'
identification uncertainty (:mod:`forkride.truck.tirespread`): the mounts are in series with the tires the
rides were driven on.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from forkride.ride import seat as seat_mod, track
from forkride.truck import mountcov, mountfit, record, tirespread
from forkride.truck.parameters import CONFIG_FIELDS, MOUNT_FIELDS, SEAT_MASS_KG
from forkride.truck.rides import RideModel, locate, off_range, prepare_ride, ride_metrics
from forkride.truck.signals import BAND_HZ, BANDS_PER_OCTAVE, FIT_BAND_HZ

#: Refusal and outlier limits.
MAX_RIDE_ERROR_REL = 0.10
MAX_PREDICTION_ERROR_REL = 0.20
OUTLIER_FACTOR = 3.0


def fit_seat_on(rides, problems: list | None = None, start=None):
    """The seat fitted to the pooled transmissibility of the rides with a pad channel, and that estimate
    (None, None without a pad channel, or where the pads do not give a seat: its reason then joins
    ``problems``)."""
    with_pad = [r for r in rides if r.pad is not None]
    if not with_pad:
        return None, None
    try:
        est = seat_mod.h1_estimate([r.base for r in with_pad], [r.pad for r in with_pad], with_pad[0].fs)
        return seat_mod.fit_seat(est, start=start), est
    except ValueError as exc:
        if problems is not None:
            problems.append(f"seat_pad: {exc}")
        return None, None


# ---------------------------------------------------------------------------------------------------------
# the calibration


def tire_sigmas(fits: dict, ranking) -> dict:
    """The tires' uncertainty as the ranking draws them (:func:`forkride.compare.uncertainty.tire_uncertainty`)."""
    from forkride.compare.uncertainty import tire_uncertainty

    return {pos: tire_uncertainty(fits[pos], ranking.uncertainty) for pos in ("front", "rear")}


def configured_mounts(vehicle) -> dict:
    m = vehicle.mount
    return {f: float(getattr(m, c)) for f, c in zip(MOUNT_FIELDS, CONFIG_FIELDS)}


def calibrate(folder, fits: dict, *, vehicle, ranking, tires_problem: str = "") -> dict:
    """Calibrate the truck and its seat on the rides of a truck folder.

    Parameters
    ----------
    folder : forkride.truck.folder.TruckFolder
    fits : dict
        ``{"front": fit record, "rear": fit record}`` of the supplier whose tires were on the truck.
    vehicle, ranking : forkride.study.Vehicle, Ranking (or their config.yaml mappings)
    tires_problem : str
        Why the tires cannot be used (their supplier absent or rejected): the calibration is refused.

    Returns
    -------
    dict
        The calibration record (docs/outputs.md, ``results/truck/calibration.json``) and, under
        ``"series"``, the rides' time series and the seat's transmissibility for the report's figures.
    """
    from forkride.study import Ranking, Vehicle

    vehicle, ranking = Vehicle.coerce(vehicle), Ranking.coerce(ranking)
    conf = configured_mounts(vehicle)
    conf_seat = getattr(vehicle, "seat", None)
    base = {"truck": folder.truck, "tires": folder.tires, "test_date": folder.test_date, "seat": folder.seat,
            "problems": list(folder.problems), "flags": [], "rides": [], "series": {}}
    seat_x = (folder.seat_behind_front_axle_m if folder.seat_behind_front_axle_m is not None
              else vehicle.seat_behind_front_axle_m)
    base["seat_behind_front_axle_m"] = float(seat_x)

    def refused(reason):
        return {**base, "status": "refused", "reason": reason,
                "parameters": record.parameters(conf, conf, None, None, {}, conf_seat), "correlation": [],
                "evaluation_point": "seat_pad" if conf_seat is not None else "seat_base"}

    if tires_problem:
        return refused(tires_problem)
    missing = [p for p in ("front", "rear") if not (fits.get(p) or {}).get("tire")]
    if missing:
        return refused(f"tires: {folder.tires}: no identified {' and '.join(missing)} tire to ride the rides on")
    front, rear = fits["front"]["tire"], fits["rear"]["tire"]
    spec = track.from_config(ranking.track)
    model = RideModel(vehicle=vehicle, front=front, rear=rear, spec=spec, fs=float(ranking.fs_hz),
                      radii=(float(front["diameter_m"]) / 2, float(rear["diameter_m"]) / 2),
                      seat_behind_front_axle_m=float(seat_x))
    lo_v, hi_v = min(ranking.speeds_m_per_s), max(ranking.speeds_m_per_s)
    rides = []
    for m in folder.rides:
        if m.flags:
            base["problems"].extend(m.flags)
            continue
        if not (lo_v <= m.speed_m_per_s <= hi_v):
            base["problems"].append(f"{m.file}: speed_m_per_s: {m.speed_m_per_s} m/s lies outside the ranking's "
                                    f"speeds ({lo_v}-{hi_v} m/s): the ride is not used")
            continue
        rides.append(prepare_ride(m, model.fs))
    if not rides:
        return refused("rides: no ride can be used" + (f" ({'; '.join(base['problems'])})" if base["problems"] else ""))
    # the seat first: its transmissibility does not depend on the truck
    seat_fit, _ = fit_seat_on(rides, base["problems"])
    model.seat = seat_fit.model if seat_fit is not None else conf_seat_model(conf_seat)
    model.seat_mass_kg = SEAT_MASS_KG if model.seat is not None else 0.0
    start = dict(conf, **({"seat_mass_kg": SEAT_MASS_KG} if model.seat is not None else {}))
    locate(rides, {m.file: m for m in folder.rides}, model)
    left_out = [r.problem for r in rides if r.problem]
    base["problems"].extend(left_out)
    rides = [r for r in rides if not r.problem]
    if len(rides) < 2:
        why = f" (left out: {'; '.join(left_out)})" if left_out else ""
        return refused(f"rides: {len(rides)} ride(s) on the configured track's bars; the calibration needs at "
                       f"least two{why}")
    fit = mountfit.fit_mounts(rides, model, start)
    metrics = ride_metrics(rides, model, fit["values"])
    # a ride that disagrees with the others: flagged and left out, the rest fitted again
    errs = np.array([off_range(m["measured_seat_base_aw_m_s2"], m["model_seat_base_aw_range_m_s2"]) for m in metrics])
    worst = int(np.argmax(errs))
    others = np.delete(errs, worst)
    if (len(rides) >= 3 and errs[worst] > MAX_RIDE_ERROR_REL
            and errs[worst] > OUTLIER_FACTOR * max(float(np.median(others)), 1e-3)):
        r = rides[worst]
        base["flags"].append(
            f"{r.file}: seat_base: the ride disagrees with the others (model a_w {metrics[worst]['model_seat_base_aw_m_s2']:.3f} "
            f"against measured {metrics[worst]['measured_seat_base_aw_m_s2']:.3f} m/s^2, {100 * errs[worst]:.0f} % off; "
            f"the others' median {100 * float(np.median(others)):.1f} %): flagged and left out")
        rides.pop(worst)
        seat_fit, _ = fit_seat_on(rides)
        if seat_fit is not None:
            model.seat = seat_fit.model
        fit = mountfit.fit_mounts(rides, model, start, start=fit["values"])
        metrics = ride_metrics(rides, model, fit["values"])

    # leave one ride out: the seat and the truck fitted without it predict it (the truck fitted again on the
    # other rides from the full fit, its free parameters the full fit's)
    loo, jack = [], []
    for i, r in enumerate(rides):
        rest = rides[:i] + rides[i + 1:]
        sf_i, _ = fit_seat_on(rest, start=seat_fit.model if seat_fit is not None else None)
        m_i = replace(model, seat=sf_i.model) if sf_i is not None else model
        x_i = mountfit.refit([j for j in range(len(rides)) if j != i], fit, mountfit.bounds(fit["free"]))
        vals_i = mountfit.mounts_from(x_i, fit["free"], fit["fixed"])
        loo.append(ride_metrics([r], m_i, vals_i)[0])
        jack.append(list(x_i))
    cov_rides = mountcov.covariance(fit, jack, len(rides))
    # the tires' identification uncertainty, carried through the fit: the mounts are in series with them
    sigmas = tire_sigmas(fits, ranking)
    G, S = tirespread.sensitivity(mountfit.Objective(rides, model, fit["free"], fit["fixed"]), fit, sigmas)
    cov_tires = G @ S @ G.T
    cov = cov_rides + cov_tires
    rows = []
    for r, m, p in zip(rides, metrics, loo):
        rows.append({"file": r.file, "load_case": r.load_case, "speed_m_per_s": r.speed_nominal,
                     "speed_estimated_m_per_s": round(r.speed, 4), "lag_s": r.lag / model.fs,
                     "hit_train_quality": r.correlation, **m,
                     "predicted_seat_base_aw_m_s2": p["model_seat_base_aw_m_s2"],
                     "predicted_seat_pad_aw_m_s2": p["model_seat_pad_aw_m_s2"] if r.pad is not None else None,
                     "predicted_seat_pad_aw_range_m_s2": p["model_seat_pad_aw_range_m_s2"] if r.pad is not None else None})
        if r.pad is None:
            rows[-1]["model_seat_pad_aw_m_s2"] = None
    base["rides"] = rows
    params = record.parameters(fit["values"], start, cov, fit["free"], {**fit["not_identified"], **fit.get("weak", {})},
                               conf_seat, seat_fit, cov_tires=cov_tires, ranges=fit.get("ranges"),
                               slopes=fit.get("slopes"))
    out = {**base, "parameters": params, "correlation": record.correlation(params, fit["free"], cov, seat_fit),
           "tires_sensitivity": record.tires_sensitivity(folder.tires, sigmas, fit["free"], G),
           "evaluation_point": "seat_pad" if model.seat is not None else "seat_base",
           "seat_fit": None if seat_fit is None else {
               "chi2_reduced": seat_fit.chi2_reduced, "points": seat_fit.points, "band_hz": list(seat_fit.band_hz),
               "lack_of_fit": seat_fit.lack_of_fit, "stages": 2 if seat_fit.model.two_stage else 1,
               "one_stage_chi2_reduced": seat_fit.one_stage_chi2},
           "fit": {"band_hz": list(FIT_BAND_HZ), "compare_band_hz": list(BAND_HZ),
                   "bands_per_octave": BANDS_PER_OCTAVE, "rss": fit["rss"], "residuals": int(fit["residuals"].size),
                   "evaluations": fit["evaluations"]},
           "limits": {"max_ride_error_rel": MAX_RIDE_ERROR_REL, "max_prediction_error_rel": MAX_PREDICTION_ERROR_REL}}
    if seat_fit is not None and seat_fit.lack_of_fit:
        kind = "a seat of two stages" if seat_fit.model.two_stage else "a single suspension"
        out["flags"].append(f"seat_pad: the transmissibility departs from {kind} (reduced chi-square "
                            f"{seat_fit.chi2_reduced:.1f} > {seat_mod.MAX_SEAT_CHI2}): its uncertainty is scaled")
    reason = _refusal(rows)
    out["status"] = "refused" if reason else "calibrated"
    out["reason"] = reason
    out["series"] = record.series(rides, model, fit["values"])
    return out


def conf_seat_model(conf_seat):
    if conf_seat is None:
        return None
    return seat_mod.SeatModel(float(conf_seat.natural_frequency_hz), float(conf_seat.damping_ratio))


def _refusal(rows) -> str:
    bad = []
    for r in rows:
        for kind in ("seat_base", "seat_pad"):
            e = off_range(r[f"measured_{kind}_aw_m_s2"], r.get(f"model_{kind}_aw_range_m_s2"))
            if e is not None and e > MAX_RIDE_ERROR_REL:
                bad.append(f"{r['file']}: the model's {kind.replace('_', '-')} a_w "
                           f"({r[f'model_{kind}_aw_range_m_s2'][0]:.3f}-{r[f'model_{kind}_aw_range_m_s2'][1]:.3f} m/s^2 "
                           f"over speeds within 0.4 %) misses the measured {r[f'measured_{kind}_aw_m_s2']:.3f} by "
                           f"{100 * e:.0f} % (limit {100 * MAX_RIDE_ERROR_REL:.0f} %)")
        e = off_range(r["measured_seat_pad_aw_m_s2"], r.get("predicted_seat_pad_aw_range_m_s2"))
        if e is not None and e > MAX_PREDICTION_ERROR_REL:
            bad.append(f"{r['file']}: the leave-one-out seat-pad a_w {100 * e:.0f} % off the measured "
                       f"(limit {100 * MAX_PREDICTION_ERROR_REL:.0f} %)")
    return "; ".join(bad)
