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
   it with its uncertainty. The model's seat pad is that seat driven by the model's seat base.
4. **The mounts.** The four mount values (front and rear stiffness and damping, log scale) minimise the
   log band-energy differences (1/6-octave bands, :data:`FIT_BAND_HZ`) between the model's and the
   measured seat-base acceleration over every ride's window. Band energies do not depend on the phase
   of a wheel's chaotic bouncing, only on its statistics; a single run's are chaotic in the parameters
   where a wheel lifts off, so the fit is a local regression (:func:`_local_model`): runs in a box about
   the estimate, regressed on the parameters, each band weighted by its scatter about that plane (its
   chaos) and each ride by its own excess scatter, stepped to the plane's minimum. Starts: the best points
   of a grid of stiffnesses and then of dampings; of their ends, the one that fits the median ride best (an
   end that fits it as well, within a chi-square's scatter, adds its distance to the uncertainty, and a
   parameter on which it differs by more than its value is not identified). A
   parameter whose uncertainty exceeds its value, that is correlated beyond :data:`MAX_CORRELATION`
   with another, or that runs to its bound is not identified: it is kept at its configured value and
   the others fitted again.
5. **Validation.** Each ride is predicted by the truck and the seat fitted without it (leave one ride
   out). A ride whose seat-base a_w the fitted model misses by more than :data:`OUTLIER_FACTOR` times the
   others' median error (and by more than :data:`MAX_RIDE_ERROR_REL`) disagrees with the others: flagged
   and left out. A calibration whose rides the model still misses by more than
   :data:`MAX_RIDE_ERROR_REL`, or whose predictions miss by more than :data:`MAX_PREDICTION_ERROR_REL`,
   is refused with its reason, and the configured truck is used.

The parameters' covariance is the largest (by trace, log scale) of the Gauss-Newton one of the regression
(in its weights), scaled by the residual variance where that exceeds one, the sandwich with the rides as clusters (a ride's bands share its errors), and the
leave-one-out jackknife's: the rides' disagreement is part of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from fractions import Fraction

import numpy as np

from forkride.ride import seat as seat_mod, track

#: The band the ride model represents, Hz: a_w of model and record are compared after this band-pass.
BAND_HZ = (0.7, 20.0)
#: The band of the mount fit's band energies, Hz (the body's modes and their bar-passing lines).
FIT_BAND_HZ = (2.0, 20.0)
BANDS_PER_OCTAVE = 6
#: The true speed is sought within this share of the nominal.
SPEED_SPAN_REL = 0.08
#: Refusal and outlier limits.
MAX_RIDE_ERROR_REL = 0.10
MAX_PREDICTION_ERROR_REL = 0.20
OUTLIER_FACTOR = 3.0
MAX_CORRELATION = 0.95
#: log-scale standard uncertainty above which a parameter is not identified: a log-normal whose standard
#: deviation exceeds its mean (sqrt(exp(s^2) - 1) > 1)
MAX_LOG_STD = math.sqrt(math.log(2.0))
#: The start's grid: the residual (log band energy) beyond which its cost grows linearly, not quadratically
#: (soft L1): a band of a chaotic ride (a bouncing wheel) does not choose the start.
ROBUST_SCALE = 0.5
#: Bounds of the mount values (log fit), SI.
K_BOUNDS = (2.0e5, 1.0e9)
C_BOUNDS = (1.0e2, 1.0e6)

MOUNT_NAMES = ("mount_k_front_n_per_m", "mount_k_rear_n_per_m", "mount_c_front_n_s_per_m",
               "mount_c_rear_n_s_per_m")
MOUNT_FIELDS = ("k_bf", "k_br", "c_bf", "c_br")
#: The seat's suspended mass (the seat top and the driver's share on it), kg: its start and, where the
#: rides do not identify it, its value. Its load on the body moves the body's lightly damped modes.
SEAT_MASS_KG = 75.0
SEAT_MASS_BOUNDS = (5.0, 300.0)
FIELD_NAMES = {**dict(zip(MOUNT_FIELDS, MOUNT_NAMES)), "seat_mass_kg": "seat_suspended_mass_kg"}
CONFIG_FIELDS = ("k_front_n_per_m", "k_rear_n_per_m", "c_front_n_s_per_m", "c_rear_n_s_per_m")
SEAT_NAMES = ("seat_natural_frequency_hz", "seat_damping_ratio")
UNITS = {"seat_suspended_mass_kg": "kg", "mount_k_front_n_per_m": "N/m", "mount_k_rear_n_per_m": "N/m", "mount_c_front_n_s_per_m": "N s/m",
         "mount_c_rear_n_s_per_m": "N s/m", "seat_natural_frequency_hz": "Hz", "seat_damping_ratio": "1"}


# ---------------------------------------------------------------------------------------------------------
# signals


def resample(x, fs_in: float, fs_out: float) -> np.ndarray:
    """``x`` at ``fs_out`` (scipy.signal.resample_poly, its anti-aliasing filter)."""
    import scipy.signal

    if abs(fs_in - fs_out) < 1e-9 * fs_out:
        return np.asarray(x, dtype=float)
    q = Fraction(fs_out / fs_in).limit_denominator(1000)
    return scipy.signal.resample_poly(np.asarray(x, dtype=float), q.numerator, q.denominator, axis=-1)


def bandpass(x, fs: float, band=BAND_HZ) -> np.ndarray:
    """Zero-phase 4th-order Butterworth band-pass along the last axis."""
    import scipy.signal

    sos = scipy.signal.butter(4, band, "bandpass", fs=fs, output="sos")
    return scipy.signal.sosfiltfilt(sos, np.asarray(x, dtype=float), axis=-1)


def band_edges_hz(band=FIT_BAND_HZ, per_octave: int = BANDS_PER_OCTAVE) -> np.ndarray:
    n = int(round(per_octave * math.log2(band[1] / band[0])))
    return band[0] * 2.0 ** (np.arange(n + 1) / per_octave)


def band_energies(x, fs: float, window, edges) -> np.ndarray:
    """Energy of ``x`` (B, nt) over each record's window in the bands between ``edges``, (m/s^2)^2 s."""
    x = np.atleast_2d(x)
    out = np.empty((x.shape[0], len(edges) - 1))
    for b, (lo, hi) in enumerate(np.asarray(window).reshape(-1, 2).tolist()):
        seg = x[b, lo:hi] - x[b, lo:hi].mean()
        nfft = 1 << int(math.ceil(math.log2(max(seg.size, 2) * 4)))
        spec = np.abs(np.fft.rfft(seg, nfft)) ** 2 / fs
        f = np.fft.rfftfreq(nfft, 1.0 / fs)
        idx = np.searchsorted(f, edges)
        csum = np.concatenate([[0.0], np.cumsum(spec)])
        out[b] = (csum[idx[1:]] - csum[idx[:-1]]) * (f[1] - f[0])
    return out


def weighted_aw(x, fs: float, window) -> np.ndarray:
    """ISO 2631-1 a_w (Wk) of band-passed records over their windows."""
    from forkride.evaluate.batch import apply_weighting_batch, windowed_metrics

    return windowed_metrics(apply_weighting_batch(bandpass(x, fs), fs, "Wk"), fs, window)["a_w_m_s2"]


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
            p = replace(p, seat_natural_frequency_hz=self.seat.natural_frequency_hz,
                        seat_damping_ratio=self.seat.damping_ratio, seat_mass_kg=m_s)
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
# the fit


def _mounts_from(x, free, fixed) -> dict:
    vals = dict(fixed)
    for name, v in zip(free, np.exp(x)):
        vals[name] = float(v)
    return vals


class _Objective:
    """Log band-energy residuals of the rides for the free mount values (log scale)."""

    def __init__(self, rides, model, free, fixed):
        self.rides, self.model, self.free, self.fixed = rides, model, free, fixed
        self.edges = band_edges_hz()
        self.nt = max(r.nt for r in rides)
        win = np.array([r.window for r in rides])
        meas = np.stack([np.pad(r.aligned(r.base), (0, self.nt - r.nt)) for r in rides])
        self.window = win
        self.meas_e = np.log(band_energies(meas, model.fs, win, self.edges))
        self.evaluations = 0

    def __call__(self, x):
        res = self.model.run([r.load_case for r in self.rides], [r.speed for r in self.rides],
                             [_mounts_from(x, self.free, self.fixed)] * len(self.rides), self.nt)
        self.evaluations += 1
        e = np.log(np.maximum(band_energies(res.base, self.model.fs, self.window, self.edges), 1e-300))
        return (e - self.meas_e).ravel()


def _bounds(free):
    b = [SEAT_MASS_BOUNDS if n == "seat_mass_kg" else K_BOUNDS if n.startswith("k") else C_BOUNDS for n in free]
    return np.log([x[0] for x in b]), np.log([x[1] for x in b])


def fit_mounts(rides, model: RideModel, configured: dict, *, start: dict | None = None) -> dict:
    """The mount values that match the rides' seat-base band energies (module docstring, step 4).

    Returns ``{"values", "free", "log_cov" (free x free), "rss", "residuals" (weighted), "jac" (weighted),
    "x", "fixed", "local" (the last local model, :func:`_local_model`), "evaluations",
    "not_identified": {name: reason}}``.
    """
    free = [n for n in configured]
    not_identified = {}
    evaluations = 0
    x_start = dict(start or {})
    while True:
        fixed = {n: configured[n] for n in configured if n not in free}
        obj = _Objective(rides, model, free, fixed)
        if not free:
            r = obj(np.array([]))
            evaluations += obj.evaluations
            return {"values": dict(fixed), "free": [], "log_cov": np.zeros((0, 0)), "rss": float(r @ r),
                    "residuals": r, "jac": np.zeros((r.size, 0)), "x": np.zeros(0), "fixed": dict(fixed),
                    "local": None, "evaluations": evaluations, "not_identified": not_identified}
        lo, hi = _bounds(free)
        if x_start:
            starts = [np.array([math.log(x_start.get(n, configured[n])) for n in free])]
        else:
            starts = _grid_start(obj, free, configured)
        every = np.arange(len(rides))
        ends = []
        for x in starts:
            x, local, scale = _staged_fit(obj, np.clip(x, lo + 1e-6, hi - 1e-6), lo, hi)
            sw, _, _ = _weighted(local, x, every, None)
            typical = float(np.median(np.sum((obj(x).reshape(len(rides), -1) * sw) ** 2, axis=1)))
            ends.append((typical, x, local, scale))
        best_cost, x, local, scale = min(ends, key=lambda e: e[0])
        # ends that fit the median ride as well, within a chi-square's own scatter: the rides cannot choose
        # between them, so their spread is part of the uncertainty
        tol = math.sqrt(2.0 * (len(obj.edges) - 1))
        rivals = [e[1] for e in ends if e[1] is not x and e[0] <= best_cost + tol]
        evaluations += obj.evaluations
        sw, r, J = _weighted(local, x, every, scale)
        dof = max(r.size - len(free), 1)
        s2 = max(float(r @ r) / dof, 1.0)
        cov = np.linalg.pinv(J.T @ J) * s2 + sum((np.outer(e - x, e - x) for e in rivals), np.zeros((len(free),) * 2))
        std = np.sqrt(np.maximum(np.diag(cov), 0.0))
        drop = _rival_ends(free, x, rivals) or _unidentified(free, x, std, cov, lo, hi)
        if not drop:
            vals = _mounts_from(x, free, fixed)
            return {"values": vals, "free": free, "log_cov": cov, "rss": float(r @ r), "residuals": r, "jac": J,
                    "x": x, "fixed": fixed, "local": local, "ride_scale": scale, "evaluations": evaluations,
                    "not_identified": not_identified}
        name, reason = drop
        not_identified[name] = reason
        free.remove(name)
        if start:   # a refit from a given start goes on from where it ended; else from the grid again
            x_start = {n: float(v) for n, v in zip(free + [name], np.exp(x))}


#: The local fit's designs: half-widths (log scale) of the boxes about the current estimate, one stage each.
#: A bouncing wheel makes a single run's band energies chaotic in the truck's parameters, so no derivative
#: of one run means anything; a regression of the residuals over a box of runs gives the response the
#: rides' statistics follow, and its scatter the chaos.
DESIGN_HALF_WIDTHS = {"k": (0.15, 0.08), "c": (0.15, 0.08), "m": (0.15, 0.08)}
#: Designs of one stage at most, each about the last one's minimum, until that lies inside the design.
DESIGN_REPEATS = 2
#: Runs per design (a Latin hypercube, its centre added).
DESIGN_POINTS = 40
DESIGN_SEED = 2631
#: What a band's log energy holds besides the chaos: the record's noise, its floor, the AC coupling.
LOG_ENERGY_FLOOR = 0.05


#: The local fit's starts: the grid's best points of distinct dampings. Of their ends the one that fits the
#: median ride best is taken (the rides' chaos makes the cost of a single run rugged, and a grid's best
#: point can be one that bends the truck towards the one ride no truck meets: a truck is chosen by its
#: typical ride).
START_CANDIDATES = 3


def _staged_fit(obj, x, lo, hi):
    """The local designs' stages from ``x``: returns the end, its last local model and the rides' scales."""
    every = np.arange(len(obj.rides))
    scale = np.ones(len(obj.rides))
    designs = 0
    for stage in range(len(DESIGN_HALF_WIDTHS["k"])):
        half = np.array([DESIGN_HALF_WIDTHS[_kind(n)][stage] for n in obj.free])
        for _ in range(DESIGN_REPEATS):
            local = _local_model(obj, x, half, lo, hi, seed=DESIGN_SEED + designs)
            designs += 1
            for _ in range(RIDE_SCALE_ITERATIONS):
                x = _local_step(local, every, lo, hi, scale)
                scale = _ride_scale(local, x, every)
            if np.all(np.abs(x - local.centre) <= half):
                break   # the minimum lies inside the design: its regression holds there
    return x, local, scale


def _kind(name: str) -> str:
    return "m" if name == "seat_mass_kg" else name[0]


@dataclass(frozen=True)
class LocalModel:
    """The rides' log band-energy residuals about ``centre``: ``r(x) = r0 + jac (x - centre)``, with each
    residual's scatter about that plane (its variance ``var``, the chaos), per ride (rows) and band."""

    centre: np.ndarray    # (p,)
    r0: np.ndarray        # (rides, bands)
    jac: np.ndarray       # (rides, bands, p)
    var: np.ndarray       # (rides, bands)
    half: np.ndarray      # (p,) the design's half-widths


def _local_model(obj, centre, half, lo, hi, *, seed) -> LocalModel:
    """The residuals of :data:`DESIGN_POINTS` runs in a box of half-width ``half`` about ``centre`` (log
    scale, within the bounds), regressed on the parameters (ordinary least squares, scipy.linalg.lstsq)."""
    import scipy.linalg
    from scipy.stats import qmc

    p = centre.size
    u = qmc.LatinHypercube(d=p, seed=seed).random(DESIGN_POINTS - 1)
    X = np.vstack([centre, np.clip(centre + half * (2.0 * u - 1.0), lo, hi)])
    R = _design_residuals(obj, [_mounts_from(x, obj.free, obj.fixed) for x in X])   # (n, rides, bands)
    n, nr, nb = R.shape
    A = np.hstack([np.ones((n, 1)), X - centre])
    coef, *_ = scipy.linalg.lstsq(A, R.reshape(n, -1))
    scatter = R.reshape(n, -1) - A @ coef
    var = (scatter ** 2).sum(axis=0) / max(n - p - 1, 1)
    return LocalModel(centre=centre, r0=coef[0].reshape(nr, nb), jac=coef[1:].T.reshape(nr, nb, p),
                      var=var.reshape(nr, nb), half=half)


def _weighted(local: LocalModel, x, rows, scale=None):
    """Weights' square roots, weighted residuals and weighted Jacobian of the rides ``rows`` at ``x``; a ride's
    variances times its ``scale`` (:func:`_ride_scale`)."""
    rows = np.asarray(rows)
    var = local.var[rows] + LOG_ENERGY_FLOOR ** 2
    if scale is not None:
        var = var * np.asarray(scale)[rows, None]
    sw = 1.0 / np.sqrt(var)                                                             # (r, b)
    r = local.r0[rows] + local.jac[rows] @ (x - local.centre)
    return sw, (sw * r).ravel(), (sw[..., None] * local.jac[rows]).reshape(-1, local.centre.size)


#: Passes of the fit and the rides' variance scales on one local model.
RIDE_SCALE_ITERATIONS = 4


def _ride_scale(local: LocalModel, x, rows) -> np.ndarray:
    """Each ride's variance scale: its mean squared weighted residual at ``x`` (at least 1). A ride that the
    model misses by more than its chaos and the floor say (a floor that set off a bouncing wheel's landing,
    what the model does not hold) weighs in by its own scatter, not by the others'."""
    out = np.ones(local.r0.shape[0])
    _, r, _ = _weighted(local, x, rows)
    ms = (r.reshape(len(rows), -1) ** 2).mean(axis=1)
    out[np.asarray(rows)] = np.maximum(ms, 1.0)
    return out


def _local_step(local: LocalModel, rows, lo, hi, scale=None) -> np.ndarray:
    """The weighted least-squares minimum of the local model over the rides ``rows`` within the bounds and
    twice the design's box (scipy.optimize.lsq_linear)."""
    import scipy.optimize

    c = local.centre
    sw, r, J = _weighted(local, c, rows, scale)
    lo_s = np.maximum(lo, c - 2 * local.half) - c
    hi_s = np.minimum(hi, c + 2 * local.half) - c
    step = scipy.optimize.lsq_linear(J, -r, bounds=(lo_s, hi_s)).x
    return c + step


#: The start's grid of mount stiffnesses, N/m (per axle; 15 points, a factor 1.32 apart): the band energies
#: of lightly damped modes make the cost rugged, its basin about 25 % wide in a mount's stiffness.
GRID_K = tuple(float(x) for x in np.geomspace(2.0e6, 1.0e8, 15))
#: The dampings' grid, factors on the configured values.
GRID_C_FACTORS = (0.1, 0.3, 1.0, 3.0)
#: Runs simulated together in the grid (memory: two accelerations of each run's samples).
GRID_CHUNK = 600


def _design_residuals(obj, points) -> np.ndarray:
    """Every point's (a dict of parameter values) log band-energy residuals (points, rides, bands), its
    rides simulated in large batches."""
    rides, n = obj.rides, len(obj.rides)
    runs = [(g, i) for g in range(len(points)) for i in range(n)]
    out = np.zeros((len(points), n, len(obj.edges) - 1))
    for lo in range(0, len(runs), GRID_CHUNK):
        chunk = runs[lo:lo + GRID_CHUNK]
        res = obj.model.run([rides[i].load_case for _, i in chunk], [rides[i].speed for _, i in chunk],
                            [points[g] for g, _ in chunk], obj.nt)
        obj.evaluations += len(chunk) / n
        e = np.log(np.maximum(band_energies(res.base, obj.model.fs, obj.window[[i for _, i in chunk]], obj.edges),
                              1e-300))
        out[[g for g, _ in chunk], [i for _, i in chunk]] = e - obj.meas_e[[i for _, i in chunk]]
    return out


def _grid_costs(obj, points) -> np.ndarray:
    """The robust (soft L1) cost of every point of a grid."""
    r = _design_residuals(obj, points)
    return np.sum(2 * (np.sqrt(1 + (r / ROBUST_SCALE) ** 2) - 1), axis=(1, 2))


def _grid_start(obj, free, configured) -> list:
    """The fit's starts (log), best first, by grids in two stages (the cost of lightly damped modes' band
    energies is rugged, its basin about 25 % wide in a mount's stiffness, so a local fit needs a start inside
    it): the two mount stiffnesses over :data:`GRID_K`, the others at their configured values; then the two
    dampings over :data:`GRID_C_FACTORS` of their configured values jointly with the stiffnesses 13 % about
    the best (a damping moves the modes' best stiffness): its :data:`START_CANDIDATES` best points of
    distinct dampings."""
    best = dict(configured)

    def stage(axes):
        nonlocal best
        names = [k for k in axes if k in free]
        if not names:
            return [best]
        grids = np.meshgrid(*[axes[k] for k in names], indexing="ij")
        points = [{**best, **{k: float(g.flat[j]) for k, g in zip(names, grids)}} for j in range(grids[0].size)]
        order = np.argsort(_grid_costs(obj, points), kind="stable")
        best = points[int(order[0])]
        return [points[int(j)] for j in order]

    stage({"k_bf": GRID_K, "k_br": GRID_K})
    k = dict(best)
    ranked = stage({**{c: [configured[c] * f for f in GRID_C_FACTORS] for c in ("c_bf", "c_br")},
                    **{n: [k[n] * f for f in (0.87, 1.0, 1.15)] for n in ("k_bf", "k_br")}})
    starts, seen = [], set()
    for p in ranked:
        key = tuple(round(p[c], 6) for c in ("c_bf", "c_br") if c in free)
        if key not in seen:
            seen.add(key)
            starts.append(np.array([math.log(p[n]) for n in free]))
        if len(starts) == START_CANDIDATES:
            break
    return starts


def _rival_ends(free, x, rivals):
    """The first free parameter on which an end of another start, fitting the median ride as well, differs
    by more than :data:`MAX_LOG_STD` (log scale), with its reason (or None)."""
    for e in rivals:
        worst = int(np.argmax(np.abs(e - x)))
        if abs(e[worst] - x[worst]) > MAX_LOG_STD:
            a, b = sorted((math.exp(x[worst]), math.exp(e[worst])))
            return free[worst], (f"fits from two starts match the rides as well with {a:.3g} and {b:.3g}: "
                                 f"the rides do not identify it")
    return None


def _unidentified(free, x, std, cov, lo, hi):
    """The first free parameter the rides do not identify, with its reason (or None)."""
    for i, n in enumerate(free):
        if x[i] <= lo[i] + 1e-3 or x[i] >= hi[i] - 1e-3:
            return n, f"runs to its bound ({math.exp(x[i]):.3g}): the rides do not bound it"
    worst = int(np.argmax(std))
    if std[worst] > MAX_LOG_STD:
        rel = math.sqrt(math.expm1(min(float(std[worst]), 5.0) ** 2))
        return free[worst], (f"uncertainty {'over 1e5' if std[worst] >= 5.0 else f'{100 * rel:.0f}'} % of its value: "
                             f"the rides do not identify it")
    if len(free) > 1:
        corr = cov / np.outer(std, std)
        np.fill_diagonal(corr, 0.0)
        i, j = np.unravel_index(int(np.argmax(np.abs(corr))), corr.shape)
        if abs(corr[i, j]) > MAX_CORRELATION:
            k = i if std[i] >= std[j] else j
            other = free[j if k == i else i]
            return free[k], (f"correlation {corr[i, j]:+.3f} with {FIELD_NAMES[other]}: "
                             f"the rides identify only their combination")
    return None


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
    for r in rides:
        if r.problem:
            base["problems"].append(r.problem)
    rides = [r for r in rides if not r.problem]
    if len(rides) < 2:
        return refused(f"rides: {len(rides)} ride(s) cover the bars; the calibration needs at least two")
    fit = fit_mounts(rides, model, start)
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
        fit = fit_mounts(rides, model, start, start=fit["values"])
        metrics = ride_metrics(rides, model, fit["values"])

    # leave one ride out: the seat and the truck fitted without it predict it (the truck fitted again on the
    # other rides from the full fit, its free parameters the full fit's)
    loo, jack = [], []
    for i, r in enumerate(rides):
        rest = rides[:i] + rides[i + 1:]
        sf_i, _ = fit_seat_on(rest, start=seat_fit.model if seat_fit is not None else None)
        m_i = replace(model, seat=sf_i.model) if sf_i is not None else model
        x_i = _refit([j for j in range(len(rides)) if j != i], fit, _bounds(fit["free"]))
        vals_i = _mounts_from(x_i, fit["free"], fit["fixed"])
        loo.append(ride_metrics([r], m_i, vals_i)[0])
        jack.append(list(x_i))
    cov = _covariance(fit, jack, len(rides))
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
    params = _parameters(fit["values"], start, cov, fit["free"], fit["not_identified"], conf_seat, seat_fit)
    out = {**base, "parameters": params, "correlation": _correlation(params, fit["free"], cov, seat_fit),
           "evaluation_point": "seat_pad" if model.seat is not None else "seat_base",
           "seat_fit": None if seat_fit is None else {
               "chi2_reduced": seat_fit.chi2_reduced, "points": seat_fit.points, "band_hz": list(seat_fit.band_hz),
               "lack_of_fit": seat_fit.lack_of_fit},
           "fit": {"band_hz": list(FIT_BAND_HZ), "compare_band_hz": list(BAND_HZ),
                   "bands_per_octave": BANDS_PER_OCTAVE, "rss": fit["rss"], "residuals": int(fit["residuals"].size),
                   "evaluations": fit["evaluations"]},
           "limits": {"max_ride_error_rel": MAX_RIDE_ERROR_REL, "max_prediction_error_rel": MAX_PREDICTION_ERROR_REL}}
    if seat_fit is not None and seat_fit.lack_of_fit:
        out["flags"].append(f"seat_pad: the transmissibility departs from a single suspension (reduced chi-square "
                            f"{seat_fit.chi2_reduced:.1f} > {seat_mod.MAX_SEAT_CHI2}): its uncertainty is scaled")
    reason = _refusal(rows)
    out["status"] = "refused" if reason else "calibrated"
    out["reason"] = reason
    out["series"] = _series(rides, model, fit["values"])
    return out


def _refit(rows, fit, lo_hi) -> np.ndarray:
    """The full fit's free parameters (log) fitted again on the rides ``rows`` (indices), on the full fit's
    local model (its regression and its scatter), from its centre."""
    if not fit["free"] or fit.get("local") is None:
        return np.asarray(fit["x"])
    return _local_step(fit["local"], np.asarray(rows), *lo_hi, fit.get("ride_scale"))


def conf_seat_model(conf_seat):
    if conf_seat is None:
        return None
    return seat_mod.SeatModel(float(conf_seat.natural_frequency_hz), float(conf_seat.damping_ratio))


def _covariance(fit, jack, rides: int):
    """The free parameters' covariance (log scale): the largest (by trace) of the Gauss-Newton one (scaled by
    the residual variance), the rides-as-clusters sandwich (a ride's band residuals share its errors: its
    chaos, its floor, its speed), and the leave-one-out jackknife."""
    gn = fit["log_cov"]
    if not fit["free"]:
        return gn
    out = [gn]
    J, r = np.asarray(fit["jac"]), np.asarray(fit["residuals"])
    if rides >= 3 and J.shape[0] == r.size and r.size % rides == 0:
        nb = r.size // rides
        bread = np.linalg.pinv(J.T @ J)
        meat = sum(np.outer(J[i * nb:(i + 1) * nb].T @ r[i * nb:(i + 1) * nb], J[i * nb:(i + 1) * nb].T @ r[i * nb:(i + 1) * nb])
                   for i in range(rides))
        out.append(rides / (rides - 1) * bread @ meat @ bread)
    if len(jack) >= 3:
        Jk = np.asarray(jack)
        n = Jk.shape[0]
        out.append((n - 1) / n * (Jk - Jk.mean(axis=0)).T @ (Jk - Jk.mean(axis=0)))
    return max(out, key=np.trace)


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


def _parameters(values, conf, cov, free, not_identified, conf_seat, seat_fit=None) -> dict:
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
                     "identified": f in free, "note": not_identified.get(f, "" if f in free else "configured")}
    if seat_fit is not None:
        for name, v, s in zip(SEAT_NAMES, (seat_fit.model.natural_frequency_hz, seat_fit.model.damping_ratio),
                              seat_fit.std):
            c = None if conf_seat is None else float(conf_seat.natural_frequency_hz if name.endswith("hz")
                                                     else conf_seat.damping_ratio)
            out[name] = {"value": float(v), "std": float(s), "configured": c, "unit": UNITS[name],
                         "identified": True, "note": ""}
    elif conf_seat is not None:
        for name in SEAT_NAMES:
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
    if seat_fit is not None and all(s in names for s in SEAT_NAMES):
        a, b = names.index(SEAT_NAMES[0]), names.index(SEAT_NAMES[1])
        C[a, b] = C[b, a] = seat_fit.correlation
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
    """What one measured ride shows by itself: its true speed and first touch from the bar hits, its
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
    v, fs = float(est["speed_m_per_s"]), float(measured.fs_hz)
    edges = track.bar_edges(spec)
    t0 = float(est["first_touch_s"])
    t1 = t0 + (edges[-1] - edges[0] + spec.width_m + vehicle.wheelbase_m) / v + spec.run_out_s
    win = np.array([[int(t0 * fs), min(int(math.ceil(t1 * fs)), measured.seat_base.size)]])
    out = {"file": measured.file, "load_case": measured.load_case, "speed_m_per_s": measured.speed_m_per_s,
           "speed_estimated_m_per_s": v, "first_touch_s": t0, "hit_train_quality": est.get("quality"),
           "window_s": [win[0, 0] / fs, win[0, 1] / fs], "covers_run_out": bool(t1 * fs <= measured.seat_base.size),
           "seat_base_aw_m_s2": float(weighted_aw(measured.seat_base[None], fs, win)[0]),
           "seat_pad_aw_m_s2": None, "seat": None, "flags": list(measured.flags)}
    if measured.seat_pad is not None:
        out["seat_pad_aw_m_s2"] = float(weighted_aw(measured.seat_pad[None], fs, win)[0])
        try:
            sf = seat_mod.fit_seat(seat_mod.h1_estimate([measured.seat_base], [measured.seat_pad], fs))
            out["seat"] = {"natural_frequency_hz": sf.model.natural_frequency_hz, "natural_frequency_std_hz": sf.std[0],
                           "damping_ratio": sf.model.damping_ratio, "damping_ratio_std": sf.std[1],
                           "chi2_reduced": sf.chi2_reduced, "lack_of_fit": sf.lack_of_fit}
        except ValueError as exc:
            out["flags"].append(str(exc))
    return out
