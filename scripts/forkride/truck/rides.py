"""The truck's rides placed against the model, and the ride model that runs them.

- :class:`RideModel` runs the half-car of a load case, on the tires of the truck folder's supplier (their
  identified laws, at the case's wheel loads), over the ranking's track, its seat on the body where known.
- :class:`Ride` is one measured ride at the model's rate; :func:`locate` estimates its true speed and places
  the model's run in the record (:mod:`forkride.truck.speed`), and leaves out a record that does not cover
  the bars or shows bars the track does not have (:mod:`forkride.truck.trackcheck`).
- :func:`ride_metrics` compares the measured and the model a_w of the rides under a truck and a seat.
- :func:`ride_summary` is what one ride shows by itself, without the tires (the command line's
  ``forkride ride``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from forkride.ride import seat as seat_mod, track
from forkride.truck.signals import BAND_HZ, resample, weighted_aw  # noqa: F401 (BAND_HZ: the docstrings)

#: The true speed is sought within this share of the nominal.
SPEED_SPAN_REL = 0.08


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

    def params(self, case: str, mounts: dict | None = None, tire_factors: dict | None = None) -> tuple:
        """The half-car of a load case (its seat point the seat base's, the seat on it where known) and its
        tire laws (or None). ``mounts`` may also hold ``seat_mass_kg``; ``tire_factors`` (``front_k``,
        ``front_c``, ``rear_k``, ``rear_c``) scale the tires' stiffness and damping as a draw of the
        ranking's Monte Carlo does (:func:`forkride.compare.robust.law_draw`)."""
        from forkride.compare.robust import _params

        if tire_factors:
            p, laws = _params(self.vehicle, case, self.front, self.rear,
                              {k: [float(v)] for k, v in tire_factors.items()}, 0)
        else:
            p, laws = _params(self.vehicle, case, self.front, self.rear, {}, None)
        p = replace(p, seat_behind_front_axle_m=self.seat_behind_front_axle_m)
        mounts = dict(mounts or {})
        m_s = float(mounts.pop("seat_mass_kg", self.seat_mass_kg))
        if self.seat is not None and m_s > 0:
            p = replace(p, **self.seat.halfcar_fields(), seat_mass_kg=m_s)
        if mounts:
            p = replace(p, **mounts)
        return p, laws

    def run(self, cases, speeds, mounts_list, nt: int, tire_factors: list | None = None):
        """Seat-base accelerations (B, nt), windows (B, 2), lift-off shares (B,) and, with a seat, the
        seat-pad accelerations (B, nt) (else None) of runs (case, speed, mounts) from rest; each run's tires
        scaled by its ``tire_factors`` where given (:meth:`params`)."""
        from forkride.ride import runs

        ps, laws = [], []
        for case, m, tf in zip(cases, mounts_list, tire_factors or [None] * len(cases)):
            p, lw = self.params(case, m, tf)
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


def off_range(measured, rng) -> float | None:
    """How far ``measured`` lies outside the model's range, relative to it (0 inside), or None."""
    if measured is None or not rng or not measured:
        return None
    lo, hi = rng
    return max(lo - measured, measured - hi, 0.0) / measured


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
