"""A finite obstacle test track driven at constant speed from rest: the ranking model's road input.

The paper's Eq. 16 is an endless, perfectly periodic bar train: all its energy sits on lines
``n v / spacing`` and the result depends on where a line meets a lightly damped body mode. A test track
in the manner of EN 13059 is finite instead: a flat run-in, a stated number of flat bars at stated
positions, a flat run-out. The truck starts at rest in static equilibrium on the flat and runs at
constant speed; the rear wheel meets each obstacle ``wheelbase / speed`` after the front one. Its
response is a transient whose spectrum is continuous, evaluated over a window that covers the passage
and the settling.

Contact geometry (:data:`GEOMETRIES`):

- ``"point"``: the tire follows the bar's rectangular profile at one point (the paper's Eq. 16 view);
- ``"rolling"``: the wheel-centre path of a rigid wheel of the tire's radius rolling over the bar
  (:func:`forkride.ride.road.wheel_centre_lift`). A 25 mm bar is far shorter than a loaded solid tire's
  contact patch (about 170 mm), so the tire envelops it instead of following a step at a point; the
  rolling rigid wheel is the simplest such envelope.

An ISO 8608 random floor (classes A and B, :func:`iso8608_profile`) can be added under the bars; the rear
wheel sees the front wheel's profile delayed by the wheelbase.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

GEOMETRIES = ("point", "rolling")
FLOORS = ("none", "iso8608_a", "iso8608_b")
#: ISO 8608 geometric-mean displacement PSD at n0 = 0.1 cycle/m, m^3 (classes A and B).
ISO8608_GD_N0 = {"iso8608_a": 16e-6, "iso8608_b": 64e-6}
ISO8608_N0 = 0.1
#: Spatial frequency band of the generated floor, cycle/m (ISO 8608's 0.011-2.83 band).
ISO8608_BAND = (0.011, 2.83)
#: Length over which a random floor fades in from the flat start, m.
FLOOR_FADE_M = 1.0


@dataclass(frozen=True)
class TrackSpec:
    """The test track.

    Attributes
    ----------
    bars : int
        Number of flat bars.
    first_bar_m : float
        Flat run-in: distance from the front wheel's start to the first bar's leading edge, m.
    spacing_m : float
        Nominal pitch of the bars, m.
    height_m, width_m : float
        Bar thickness and length along the track, m.
    spacing_jitter_rel : float
        Standard deviation of each gap between bars relative to the pitch (seeded; 0: exact pitch).
    run_out_s : float
        Settling time evaluated after the rear wheel leaves the last bar, s.
    geometry : str
        One of :data:`GEOMETRIES`.
    floor : str
        One of :data:`FLOORS`.
    """

    bars: int
    first_bar_m: float
    spacing_m: float
    height_m: float
    width_m: float
    spacing_jitter_rel: float = 0.0
    run_out_s: float = 3.0
    geometry: str = "rolling"
    floor: str = "none"

    def __post_init__(self):
        if int(self.bars) != self.bars or self.bars < 1:
            raise ValueError(f"The parameter 'bars' must be an integer >= 1, got {self.bars!r}.")
        for name in ("first_bar_m", "spacing_m", "height_m", "width_m", "run_out_s"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"The parameter '{name}' must be a finite number > 0, got {v!r}.")
        if not (math.isfinite(self.spacing_jitter_rel) and 0 <= self.spacing_jitter_rel < 0.5):
            raise ValueError(f"The parameter 'spacing_jitter_rel' must lie in [0, 0.5), "
                             f"got {self.spacing_jitter_rel!r}.")
        if self.width_m >= self.spacing_m:
            raise ValueError(f"The parameter 'width_m' must be < 'spacing_m' ({self.spacing_m} m), "
                             f"got {self.width_m!r}.")
        if self.geometry not in GEOMETRIES:
            raise ValueError(f"The parameter 'geometry' must be one of {list(GEOMETRIES)}, got {self.geometry!r}.")
        if self.floor not in FLOORS:
            raise ValueError(f"The parameter 'floor' must be one of {list(FLOORS)}, got {self.floor!r}.")


def from_config(track) -> TrackSpec:
    """:class:`TrackSpec` from the study's ``ranking.track`` section (:class:`forkride.study.Track`, or its
    config.yaml mapping)."""
    from forkride.study import Track

    track = Track.coerce(track)
    return TrackSpec(bars=track.bars, first_bar_m=track.first_bar_m, spacing_m=track.spacing_m,
                     height_m=track.bar_height_m, width_m=track.bar_width_m,
                     spacing_jitter_rel=track.spacing_jitter_rel, run_out_s=track.run_out_s,
                     geometry=track.geometry, floor=track.floor)


def bar_edges(spec: TrackSpec, rng: np.random.Generator | None = None) -> np.ndarray:
    """Leading-edge positions of the bars, m from the front wheel's start.

    With ``spacing_jitter_rel > 0`` each gap is drawn from a normal distribution about the pitch
    (truncated so that bars never touch); ``rng`` is then required.
    """
    gaps = np.full(spec.bars - 1, spec.spacing_m)
    if spec.spacing_jitter_rel > 0 and spec.bars > 1:
        if rng is None:
            raise ValueError("The parameter 'rng' is required when 'spacing_jitter_rel' > 0.")
        gaps = spec.spacing_m * (1.0 + spec.spacing_jitter_rel * rng.standard_normal(spec.bars - 1))
        gaps = np.maximum(gaps, spec.width_m * 1.5)
    return spec.first_bar_m + np.concatenate([[0.0], np.cumsum(gaps)])


def bar_height(x, edges, spec: TrackSpec, radius_m: float | None = None) -> np.ndarray:
    """Floor input under a wheel whose contact (or centre, ``rolling``) is at positions ``x`` (m)."""
    x = np.asarray(x, dtype=float)
    z = np.zeros_like(x)
    if spec.geometry == "point":
        for e in edges:
            z[(x >= e) & (x < e + spec.width_m)] = spec.height_m
        return z
    from forkride.ride.road import wheel_centre_lift

    if radius_m is None:
        raise ValueError("The 'rolling' geometry needs the wheel radius.")
    reach = spec.width_m / 2 + radius_m
    for e in edges:
        mid = e + spec.width_m / 2
        near = np.abs(x - mid) < reach
        if np.any(near):
            z[near] = np.maximum(z[near], wheel_centre_lift(x[near] - mid, radius_m, spec.height_m,
                                                            spec.width_m))
    return z


def lift_half_length_m(spec: TrackSpec, radius_m: float) -> float:
    """Half the length over which a bar lifts the wheel: half the bar for a point contact."""
    if spec.geometry == "point":
        return spec.width_m / 2
    h = spec.height_m
    return spec.width_m / 2 + math.sqrt(max(2 * radius_m * h - h * h, 0.0))


def iso8608_profile(x_max_m: float, floor: str, rng: np.random.Generator, dx_m: float = 0.01):
    """A seeded ISO 8608 random floor on a grid, by the sum of cosines at uniformly spaced wavenumbers.

    ``Gd(n) = Gd(n0) (n / n0)^-2`` over :data:`ISO8608_BAND`, random phases; faded in over
    :data:`FLOOR_FADE_M` from x = 0 so the truck starts on a level floor. Returns ``(x, z)``.
    """
    if floor not in ISO8608_GD_N0:
        raise ValueError(f"The parameter 'floor' must be one of {sorted(ISO8608_GD_N0)}, got {floor!r}.")
    x = np.arange(0.0, x_max_m + dx_m, dx_m)
    n_lo, n_hi = ISO8608_BAND
    dn = 1.0 / max(x_max_m, 1.0 / n_lo)
    n = np.arange(n_lo, n_hi, dn)
    amp = np.sqrt(2.0 * ISO8608_GD_N0[floor] * (n / ISO8608_N0) ** -2 * dn)
    phase = rng.uniform(0.0, 2 * np.pi, n.size)
    z = np.zeros_like(x)
    for i in range(n.size):  # a few hundred wavenumbers, vectorised over the grid
        z += amp[i] * np.cos(2 * np.pi * n[i] * x + phase[i])
    fade = np.clip(x / FLOOR_FADE_M, 0.0, 1.0)
    z = (z - z[0]) * (0.5 - 0.5 * np.cos(np.pi * fade))
    return x, z


@dataclass(frozen=True)
class TrackRun:
    """The inputs of one batch of runs over the track.

    Attributes
    ----------
    r : ndarray, shape (R, 2, nt)
        The distinct floor inputs under the front and rear tire, m (runs at one speed over one track
        share theirs).
    road : ndarray of int, shape (B,)
        Row of ``r`` that each run drives over.
    fs : float
        Sample rate, Hz.
    window : ndarray, shape (B, 2)
        Start and end sample (end exclusive) of each run's evaluation window.
    speeds : ndarray, shape (B,)
        Speed of each run, m/s.
    """

    r: np.ndarray
    road: np.ndarray
    fs: float
    window: np.ndarray
    speeds: np.ndarray


def duration_s(spec: TrackSpec, speed: float, wheelbase_m: float, radii) -> float:
    """Time from the start until the end of the evaluation window, at nominal bar positions."""
    last = spec.first_bar_m + (spec.bars - 1) * spec.spacing_m * (1 + 3 * spec.spacing_jitter_rel)
    reach = max(lift_half_length_m(spec, r) for r in radii)
    return (last + spec.width_m / 2 + reach + wheelbase_m) / speed + spec.run_out_s


def samples(spec: TrackSpec, speeds, fs: float, wheelbase_m: float, radii) -> int:
    """Samples per run that hold the slowest run's window (:func:`duration_s`) at ``fs``."""
    return int(math.ceil(max(duration_s(spec, v, wheelbase_m, radii) for v in speeds) * fs)) + 1


def build_runs(spec: TrackSpec, speeds, fs: float, wheelbase_m: float, radii, edges=None,
               floors=None, nt: int | None = None) -> TrackRun:
    """Front and rear floor inputs for runs at ``speeds`` (one per run).

    Parameters
    ----------
    speeds : array_like, shape (B,)
    radii : (float, float)
        Front and rear wheel radii, m (used by the ``rolling`` geometry and the window).
    edges : list of ndarray, optional
        Bar leading edges per run (default: the nominal track for every run).
    floors : list of (x, z), optional
        A random floor per run (:func:`iso8608_profile`), added under the bars.
    nt : int, optional
        Samples per run (default: enough for the slowest run's window).
    """
    speeds = np.asarray(speeds, dtype=float).ravel()
    if speeds.size == 0 or np.any(~np.isfinite(speeds)) or np.any(speeds <= 0):
        raise ValueError("The parameter 'speeds' must hold finite speeds > 0 m/s.")
    B = speeds.size
    if edges is None:
        edges = [bar_edges(spec)] * B
    reach = max(lift_half_length_m(spec, r) for r in radii)
    if nt is None:
        nt = samples(spec, speeds, fs, wheelbase_m, radii)
    t = np.arange(nt) / fs
    rows = []
    road = np.zeros(B, dtype=np.int64)
    window = np.zeros((B, 2), dtype=np.int64)
    cache = {}  # runs that share a speed and a track (no jitter, no floor) share their input
    for b in range(B):
        v = speeds[b]
        has_floor = floors is not None and floors[b] is not None
        key = None if has_floor else (float(v), id(edges[b]))
        if key is not None and key in cache:
            road[b] = cache[key]
        else:
            z2 = np.empty((2, nt))
            for w, offset in enumerate((0.0, wheelbase_m)):
                x = v * t - offset
                z = bar_height(x, edges[b], spec, radii[w])
                if has_floor:
                    fx, fz = floors[b]
                    z = z + np.interp(x, fx, fz, left=0.0, right=0.0)
                z2[w] = z
            road[b] = len(rows)
            rows.append(z2)
            if key is not None:
                cache[key] = road[b]
        start = max((edges[b][0] - reach) / v, 0.0)
        end = (edges[b][-1] + spec.width_m / 2 + reach + wheelbase_m) / v + spec.run_out_s
        window[b] = (int(math.floor(start * fs)), min(int(math.ceil(end * fs)) + 1, nt))
    return TrackRun(r=np.stack(rows), road=road, fs=float(fs), window=window, speeds=speeds)
