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

The parameters' covariance (:func:`forkride.truck.mountfit.covariance`) is the largest (by trace, log
scale) of the Gauss-Newton one of the regression (in its weights), scaled by the residual variance where
that exceeds one, the sandwich with the rides as clusters (a ride's bands share its errors), and the
leave-one-out jackknife's: the rides' disagreement is part of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from forkride.ride import seat as seat_mod, track
from forkride.truck import mountfit
from forkride.truck.parameters import (CONFIG_FIELDS, FIELD_NAMES, MOUNT_FIELDS, MOUNT_NAMES,  # noqa: F401
                                       SEAT_MASS_BOUNDS, SEAT_MASS_KG, SEAT_NAMES, UNITS)
from forkride.truck.signals import BAND_HZ, BANDS_PER_OCTAVE, FIT_BAND_HZ, bandpass, resample, weighted_aw

#: The true speed is sought within this share of the nominal.
SPEED_SPAN_REL = 0.08
#: Refusal and outlier limits.
MAX_RIDE_ERROR_REL = 0.10
MAX_PREDICTION_ERROR_REL = 0.20
OUTLIER_FACTOR = 3.0


# ---------------------------------------------------------------------------------------------------------
# the ride model


@dataclass
class RideModel:
    """What the ride model needs besides the truck's parameters: the tires as the load cases take them,
    the track, the rate and the wheels' radii."""

    vehicle: object          # forkride.study.Vehicle
    front: dict              # the tires' fit records' "tire"
    rear: dict
    spec: track.TrackSpec
    fs: float
    radii: tuple
    seat_behind_front_axle_m: float
    seat: seat_mod.SeatModel | None = None
    seat_mass_kg: float = 0.0

    def params(self, case: str, mounts: dict | None = None) -> tuple:
        """The half-car of a load case (its seat point the seat base's, the seat on it where known) and its
        tire laws (or None). ``mounts`` may also hold ``seat_mass_kg``."""
        from forkride.compare.robust import _params

        p, laws = _params(self.vehicle, case, self.front, self.rear, {}, None)
        p = replace(p, seat_behind_front_axle_m=self.seat_behind_front_axle_m)
        mounts = dict(mounts or {})
        m_s = float(mounts.pop("seat_mass_kg", self.seat_mass_kg))
        if self.seat is not None and m_s > 0:
            p = replace(p, **self.seat.halfcar_fields(), seat_mass_kg=m_s)
        if mounts:
            p = replace(p, **mounts)
        return p, laws

    def run(self, cases, speeds, mounts_list, nt: int):
        """Seat-base accelerations (B, nt), windows (B, 2), lift-off shares (B,) and, with a seat, the
        seat-pad accelerations (B, nt) (else None) of runs (case, speed, mounts) from rest."""
        from forkride.ride import runs

        ps, laws = [], []
        for case, m in zip(cases, mounts_list):
            p, lw = self.params(case, m)
            ps.append(p)
            laws.append(lw)
        law_arg = None if all(lw is None for lw in laws) else [
            lw if lw is not None else _linear_laws(p) for lw, p in zip(laws, ps)]
        seat = ps[0].has_seat
        res = runs.simulate_runs(ps, self.spec, np.asarray(speeds, dtype=float), self.fs, self.radii,
                                 laws=law_arg, nt=nt, rows=("base", "pad" if seat else "com"))
        return ModelRuns(base=res.seat_acc.copy(), pad=res.com_acc.copy() if seat else None,
                         window=res.window.copy(), lift_off=res.lift_off.copy())


@dataclass(frozen=True)
class ModelRuns:
    """Seat-base and (with a seat) seat-pad accelerations (B, nt), windows (B, 2) and lift-off shares."""

    base: np.ndarray
    pad: np.ndarray | None
    window: np.ndarray
    lift_off: np.ndarray


def _linear_laws(p):
    from forkride.tirelaw import linear

    return (linear(p.k_wf, p.c_wf), linear(p.k_wr, p.c_wr))


# ---------------------------------------------------------------------------------------------------------
# rides


@dataclass
class Ride:
    """One measured ride placed against the model."""

    file: str
    load_case: str
    speed_nominal: float
    base: np.ndarray               # measured, at the model's rate
    pad: np.ndarray | None
    fs: float
    speed: float = float("nan")    # estimated
    lag: int = 0                   # record sample of the model's sample 0
    correlation: float = float("nan")
    nt: int = 0                    # model samples
    window: tuple = (0, 0)         # the model's evaluation window, model samples
    problem: str = ""

    def aligned(self, x) -> np.ndarray:
        """The record ``x`` on the model's time axis (zeros where the record does not reach)."""
        out = np.zeros(self.nt)
        lo, hi = max(0, -self.lag), min(self.nt, x.size - self.lag)
        if hi > lo:
            out[lo:hi] = x[lo + self.lag:hi + self.lag]
        return out


def prepare_ride(measured, fs_model: float) -> Ride:
    """A :class:`forkride.truck.folder.MeasuredRide` at the model's rate."""
    base = resample(measured.seat_base, measured.fs_hz, fs_model)
    pad = None if measured.seat_pad is None else resample(measured.seat_pad, measured.fs_hz, fs_model)
    return Ride(file=measured.file, load_case=measured.load_case, speed_nominal=float(measured.speed_m_per_s),
                base=base, pad=pad, fs=fs_model)


def run_samples(model: RideModel, speed: float) -> int:
    return int(math.ceil(track.duration_s(model.spec, speed, model.vehicle.wheelbase_m, model.radii) * model.fs)) + 1


def model_touch_s(model: RideModel, speed: float) -> float:
    """When the front tire first touches the first bar in the model's run (its floor input starts to rise), s."""
    runs = track.build_runs(model.spec, [speed], model.fs, model.vehicle.wheelbase_m, model.radii)
    k = int(np.argmax(runs.r[runs.road[0], 0] > 0))
    # the touch lies between samples k - 1 and k: the input rises linearly from there (first-order hold)
    return (k - 1) / model.fs + (1.0 / model.fs) * 0.5


def locate(rides: list, measured: dict, model: RideModel) -> None:
    """Each ride's speed and its place on the model's time axis (in place), from the record alone: the bar
    hits of the front and the rear wheel (:func:`forkride.truck.speed.estimate_speed`: the hit train of the
    track's bars at ``wheelbase / v`` and ``pitch / v``, the first touch on the quiet pre-roll). A record
    that shows no bar train near the nominal speed, shows bars the track does not have
    (:func:`forkride.truck.trackcheck.other_track`), or does not cover the window, gets its ``problem``."""
    from forkride.truck.speed import estimate_speed
    from forkride.truck.trackcheck import other_track

    for r in rides:
        m = measured[r.file]
        r.problem = ""
        try:
            est = estimate_speed(m.seat_base, m.fs_hz, spec=model.spec, wheelbase_m=model.vehicle.wheelbase_m,
                                 radii=model.radii, speed_nominal_m_per_s=m.speed_m_per_s, span_rel=SPEED_SPAN_REL)
        except ValueError as exc:
            r.problem = f"{r.file}: seat_base: {exc}"
            continue
        other = other_track(m.seat_base, m.fs_hz, est, spec=model.spec, wheelbase_m=model.vehicle.wheelbase_m,
                            radii=model.radii, speed_nominal_m_per_s=m.speed_m_per_s, span_rel=SPEED_SPAN_REL)
        if other:
            r.problem = f"{r.file}: seat_base: {other}"
            continue
        r.speed = float(est["speed_m_per_s"])
        r.correlation = float(est.get("quality", float("nan")))
        r.lag = int(round((float(est["first_touch_s"]) - model_touch_s(model, r.speed)) * model.fs))
        r.nt = run_samples(model, r.speed)
        runs = track.build_runs(model.spec, [r.speed], model.fs, model.vehicle.wheelbase_m, model.radii, nt=r.nt)
        r.window = (int(runs.window[0, 0]), int(min(runs.window[0, 1], r.nt)))
        if r.lag + r.window[0] < 0:
            r.problem = (f"{r.file}: seat_base: the record starts {(-(r.lag + r.window[0])) / model.fs:.2f} s after "
                         f"the front wheel met the first bar: it does not cover the bars")
        elif r.lag + r.window[1] > r.base.size:
            r.problem = (f"{r.file}: seat_base: the record ends {(r.lag + r.window[1] - r.base.size) / model.fs:.2f} s "
                         f"before the truck settled after the last bar: it does not cover the run-out")


# ---------------------------------------------------------------------------------------------------------
# metrics of the rides under a truck and a seat


#: Speeds about each ride's estimated one at which the model is also run (relative): the spread of a
#: bouncing ride's a_w over so small a change is its chaos, within which a measured a_w is met.
CHAOS_SPEEDS_REL = (-0.004, -0.002, 0.002, 0.004)


def ride_metrics(rides, model: RideModel, mounts: dict) -> list[dict]:
    """Measured and model a_w (seat base, seat pad) of each ride over its window, after :data:`BAND_HZ`, and
    the model's range over speeds within :data:`CHAOS_SPEEDS_REL` of the estimated one (a wheel that bounces
    makes a single run chaotic: only that range says what the model holds)."""
    nt = max(run_samples(model, r.speed * (1 + min(CHAOS_SPEEDS_REL))) for r in rides)
    rel = (0.0,) + CHAOS_SPEEDS_REL
    runs = [(i, f) for i in range(len(rides)) for f in rel]
    res = model.run([rides[i].load_case for i, _ in runs], [rides[i].speed * (1 + f) for i, f in runs],
                    [mounts] * len(runs), nt)
    out = []
    for n, r in enumerate(rides):
        rows = [j for j, (i, _) in enumerate(runs) if i == n]
        win = np.array([r.window])
        wins = np.array([[r.window[0], min(res.window[j, 1], nt)] for j in rows])
        base = weighted_aw(res.base[rows], model.fs, wins)
        row = {"measured_seat_base_aw_m_s2": float(weighted_aw(r.aligned(r.base)[None], model.fs, win)[0]),
               "model_seat_base_aw_m_s2": float(base[0]),
               "model_seat_base_aw_range_m_s2": [float(base.min()), float(base.max())],
               "measured_seat_pad_aw_m_s2": None, "model_seat_pad_aw_m_s2": None, "model_seat_pad_aw_range_m_s2": None,
               "lift_off_fraction": float(res.lift_off[rows[0]])}
        if res.pad is not None:
            pad = weighted_aw(res.pad[rows], model.fs, wins)
            row["model_seat_pad_aw_m_s2"] = float(pad[0])
            row["model_seat_pad_aw_range_m_s2"] = [float(pad.min()), float(pad.max())]
        if r.pad is not None:
            row["measured_seat_pad_aw_m_s2"] = float(weighted_aw(r.aligned(r.pad)[None], model.fs, win)[0])
        out.append(row)
    return out


def _off_range(measured, rng) -> float | None:
    """How far ``measured`` lies outside the model's range, relative to it (0 inside), or None."""
    if measured is None or not rng or not measured:
        return None
    lo, hi = rng
    return max(lo - measured, measured - hi, 0.0) / measured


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
                "parameters": _parameters(conf, conf, None, None, {}, conf_seat), "correlation": [],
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
    errs = np.array([_off_range(m["measured_seat_base_aw_m_s2"], m["model_seat_base_aw_range_m_s2"]) for m in metrics])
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
    cov = mountfit.covariance(fit, jack, len(rides))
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
    params = _parameters(fit["values"], start, cov, fit["free"], {**fit["not_identified"], **fit.get("weak", {})},
                         conf_seat, seat_fit)
    out = {**base, "parameters": params, "correlation": _correlation(params, fit["free"], cov, seat_fit),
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
    out["series"] = _series(rides, model, fit["values"])
    return out


def conf_seat_model(conf_seat):
    if conf_seat is None:
        return None
    return seat_mod.SeatModel(float(conf_seat.natural_frequency_hz), float(conf_seat.damping_ratio))


def _refusal(rows) -> str:
    bad = []
    for r in rows:
        for kind in ("seat_base", "seat_pad"):
            e = _off_range(r[f"measured_{kind}_aw_m_s2"], r.get(f"model_{kind}_aw_range_m_s2"))
            if e is not None and e > MAX_RIDE_ERROR_REL:
                bad.append(f"{r['file']}: the model's {kind.replace('_', '-')} a_w "
                           f"({r[f'model_{kind}_aw_range_m_s2'][0]:.3f}-{r[f'model_{kind}_aw_range_m_s2'][1]:.3f} m/s^2 "
                           f"over speeds within 0.4 %) misses the measured {r[f'measured_{kind}_aw_m_s2']:.3f} by "
                           f"{100 * e:.0f} % (limit {100 * MAX_RIDE_ERROR_REL:.0f} %)")
        e = _off_range(r["measured_seat_pad_aw_m_s2"], r.get("predicted_seat_pad_aw_range_m_s2"))
        if e is not None and e > MAX_PREDICTION_ERROR_REL:
            bad.append(f"{r['file']}: the leave-one-out seat-pad a_w {100 * e:.0f} % off the measured "
                       f"(limit {100 * MAX_PREDICTION_ERROR_REL:.0f} %)")
    return "; ".join(bad)


def _parameters(values, conf, cov, free, notes, conf_seat, seat_fit=None) -> dict:
    """The record's parameters; ``notes`` each mount parameter's reason where the rides do not identify it
    (held at its configured value) or identify it only weakly (fitted, its configured value rejected)."""
    out = {}
    free = free or []
    for f in values:
        name = FIELD_NAMES[f]
        v = float(values[f])
        std = None
        if cov is not None and f in free:
            i = free.index(f)
            s = math.sqrt(max(cov[i, i], 0.0))
            std = v * math.sqrt(math.expm1(min(s, 5.0) ** 2))
        out[name] = {"value": v, "std": std, "configured": float(conf[f]), "unit": UNITS[name],
                     "identified": f in free, "note": notes.get(f, "" if f in free else "configured")}
    if seat_fit is not None:
        for field, v, s in zip(seat_fit.names, seat_fit.values(), seat_fit.std):
            name = f"seat_{field}"
            c = None if conf_seat is None or name not in SEAT_NAMES[:2] else float(
                conf_seat.natural_frequency_hz if name.endswith("hz") else conf_seat.damping_ratio)
            out[name] = {"value": float(v), "std": float(s), "configured": c, "unit": UNITS[name],
                         "identified": True, "note": ""}
    elif conf_seat is not None:
        for name in SEAT_NAMES[:2]:
            c = float(conf_seat.natural_frequency_hz if name.endswith("hz") else conf_seat.damping_ratio)
            out[name] = {"value": c, "std": None, "configured": c, "unit": UNITS[name], "identified": False,
                         "note": "configured (vehicle.seat): no seat-pad channel"}
    return out


def _correlation(params, free, cov, seat_fit) -> list:
    names = list(params)
    n = len(names)
    C = np.eye(n)
    fields = {v: k for k, v in FIELD_NAMES.items()}
    if cov is not None and len(free) > 1:
        std = np.sqrt(np.maximum(np.diag(cov), 1e-300))
        corr = cov / np.outer(std, std)
        for a, na in enumerate(names):
            for b, nb in enumerate(names):
                fa, fb = fields.get(na), fields.get(nb)
                if fa in free and fb in free:
                    C[a, b] = corr[free.index(fa), free.index(fb)]
    if seat_fit is not None:
        at = [names.index(f"seat_{n}") for n in seat_fit.names]
        cov = np.asarray(seat_fit.covariance) if seat_fit.covariance is not None else None
        if cov is None:
            C[at[0], at[1]] = C[at[1], at[0]] = seat_fit.correlation
        else:
            std = np.sqrt(np.maximum(np.diag(cov), 1e-300))
            C[np.ix_(at, at)] = np.clip(cov / np.outer(std, std), -1.0, 1.0)
            C[at, at] = 1.0
    return [[round(float(x), 6) for x in row] for row in C]


def _series(rides, model, mounts) -> dict:
    """Time series (decimated to 200 Hz) of every ride over its window and the seat's transmissibility."""
    nt = max(r.nt for r in rides)
    res = model.run([r.load_case for r in rides], [r.speed for r in rides], [mounts] * len(rides), nt)
    step = max(int(round(model.fs / 200.0)), 1)
    out = {"rides": []}
    for n, r in enumerate(rides):
        lo, hi = r.window
        lo = max(lo - int(0.5 * model.fs), 0)
        mb = bandpass(res.base[n, :r.nt], model.fs)
        item = {"file": r.file, "load_case": r.load_case, "t0_s": lo / model.fs, "dt_s": step / model.fs,
                "measured_seat_base": bandpass(r.aligned(r.base), model.fs)[lo:hi:step].tolist(),
                "model_seat_base": mb[lo:hi:step].tolist()}
        if res.pad is not None:
            item["model_seat_pad"] = bandpass(res.pad[n, :r.nt], model.fs)[lo:hi:step].tolist()
        if r.pad is not None:
            item["measured_seat_pad"] = bandpass(r.aligned(r.pad), model.fs)[lo:hi:step].tolist()
        out["rides"].append(item)
    with_pad = [r for r in rides if r.pad is not None]
    if with_pad:
        est = seat_mod.h1_estimate([r.base for r in with_pad], [r.pad for r in with_pad], model.fs)
        keep = est["f_hz"] <= 20.0
        out["transmissibility"] = {"f_hz": est["f_hz"][keep].tolist(), "magnitude": np.abs(est["H"][keep]).tolist(),
                                   "phase_deg": np.degrees(np.angle(est["H"][keep])).tolist(),
                                   "coherence": est["coherence"][keep].tolist()}
    return out


# ---------------------------------------------------------------------------------------------------------
# one ride, without the tires (the command line's ``forkride ride``)


def ride_summary(measured, *, vehicle, ranking, radii=(0.320, 0.255)) -> dict:
    """What one measured ride shows by itself: its true speed and first touch from the bar hits (a flag where
    the record shows bars the configured track does not have, :func:`forkride.truck.trackcheck.other_track`), its
    seat-base and seat-pad a_w over the track's window (first touch to the run-out after the rear wheel
    left the last bar, after :data:`BAND_HZ`), and the seat fitted to this ride's transmissibility.

    ``radii``: the front and rear wheels' radii, m, for the bar geometry (default: the paper's Table 1
    wheels; the first touch moves by under a millisecond with another solid tire's radius).

    Raises ValueError (one line) where the record shows no bar train near its nominal speed.
    """
    from forkride.study import Ranking, Vehicle
    from forkride.truck.speed import estimate_speed

    vehicle, ranking = Vehicle.coerce(vehicle), Ranking.coerce(ranking)
    spec = track.from_config(ranking.track)
    est = estimate_speed(measured.seat_base, measured.fs_hz, spec=spec, wheelbase_m=vehicle.wheelbase_m,
                         radii=tuple(radii), speed_nominal_m_per_s=measured.speed_m_per_s, span_rel=SPEED_SPAN_REL)
    from forkride.truck.trackcheck import other_track

    v, fs = float(est["speed_m_per_s"]), float(measured.fs_hz)
    other = other_track(measured.seat_base, fs, est, spec=spec, wheelbase_m=vehicle.wheelbase_m, radii=tuple(radii),
                        speed_nominal_m_per_s=measured.speed_m_per_s, span_rel=SPEED_SPAN_REL)
    edges = track.bar_edges(spec)
    t0 = float(est["first_touch_s"])
    t1 = t0 + (edges[-1] - edges[0] + spec.width_m + vehicle.wheelbase_m) / v + spec.run_out_s
    win = np.array([[int(t0 * fs), min(int(math.ceil(t1 * fs)), measured.seat_base.size)]])
    out = {"file": measured.file, "load_case": measured.load_case, "speed_m_per_s": measured.speed_m_per_s,
           "speed_estimated_m_per_s": v, "first_touch_s": t0, "hit_train_quality": est.get("quality"),
           "window_s": [win[0, 0] / fs, win[0, 1] / fs], "covers_run_out": bool(t1 * fs <= measured.seat_base.size),
           "seat_base_aw_m_s2": float(weighted_aw(measured.seat_base[None], fs, win)[0]),
           "seat_pad_aw_m_s2": None, "seat": None,
           "flags": list(measured.flags) + ([f"{measured.file}: seat_base: {other}"] if other else [])}
    if measured.seat_pad is not None:
        out["seat_pad_aw_m_s2"] = float(weighted_aw(measured.seat_pad[None], fs, win)[0])
        try:
            sf = seat_mod.fit_seat(seat_mod.h1_estimate([measured.seat_base], [measured.seat_pad], fs))
            out["seat"] = {"natural_frequency_hz": sf.model.natural_frequency_hz, "natural_frequency_std_hz": sf.std[0],
                           "damping_ratio": sf.model.damping_ratio, "damping_ratio_std": sf.std[1],
                           "chi2_reduced": sf.chi2_reduced, "lack_of_fit": sf.lack_of_fit,
                           "stages": 2 if sf.model.two_stage else 1}
            if sf.model.two_stage:
                for name, v, s in list(zip(sf.names, sf.values(), sf.std))[2:]:
                    out["seat"][name] = v
                    out["seat"][f"{name}_std"] = s
        except ValueError as exc:
            out["flags"].append(str(exc))
    return out
