"""The paper's ride model: one load case over the endless periodic bar train (section 3, Figs 8-11).

:func:`simulate` returns a :class:`Response` (time histories, the harmonic amplitudes, modes, tire
forces); :func:`forkride.evaluate.ride.evaluate` turns it into spectra and ISO 2631-1 metrics. One
harmonic solve and one modal analysis per case. The ranking uses its own model
(:mod:`forkride.ride.track_ride`); this one reproduces the paper's study.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from forkride.ride import halfcar, solvers
from forkride.ride import road as road_mod

SOLVERS = ("steady_state", "from_rest")
START_FROM_REST = ("at rest at t = 0; front input on at t = 0 (centre of a bar, as Eq. 16's cosine series "
                   "puts it), rear input on at the rear delay; exact modal transient")
START_STEADY = "periodic steady state (no start transient), exact per harmonic"


@dataclass(frozen=True)
class Settings:
    """The ``analysis`` config section, checked (defaults live in the config schema only)."""

    fs: float
    duration: float
    solver: str
    comfort_band: tuple
    peak_band: tuple
    exposure_h: float
    rigid: bool

    @property
    def n(self) -> int:
        return int(round(self.duration * self.fs))

    @classmethod
    def from_config(cls, analysis: dict) -> "Settings":
        fs, T, solver = float(analysis["fs_hz"]), float(analysis["duration_s"]), analysis["solver"]
        if not (math.isfinite(fs) and fs > 0):
            raise ValueError(f"The parameter 'analysis.fs_hz' must be a finite number > 0 Hz, got {fs!r}.")
        if not (math.isfinite(T) and T > 0):
            raise ValueError(f"The parameter 'analysis.duration_s' must be a finite number > 0 s, got {T!r}.")
        if solver not in SOLVERS:
            raise ValueError(f"The parameter 'analysis.solver' must be one of {list(SOLVERS)}, got {solver!r}.")
        s = cls(fs, T, solver, tuple(float(v) for v in analysis["comfort_band_hz"]),
                tuple(float(v) for v in analysis["peak_band_hz"]), float(analysis["daily_exposure_h"]),
                bool(analysis["rigid_mount"]))
        if s.n < 2:
            raise ValueError(f"The parameters 'analysis.duration_s' x 'analysis.fs_hz' must give >= 2 samples, "
                             f"got {s.n}.")
        return s


def check_road(road: dict) -> None:
    v = road.get("speed_m_per_s", 1.0)
    if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
        raise ValueError(f"The parameter 'road.speed_m_per_s' must be a finite number > 0 m/s, got {v!r}.")


@dataclass(frozen=True, eq=False)
class Response:
    """Response of the half-car to the periodic road: what the evaluation and the figures take.

    Attributes
    ----------
    params : HalfCarParams
    model : Model
    road : HarmonicRoad
    settings : Settings
    t : ndarray (nt,)
    x, xd, xdd : ndarray (4, nt)
        ``[theta, x_b, x_wf, x_wr]`` and derivatives.
    r, rd : ndarray (2, nt)
        Road input under the front and rear wheel and its rate.
    Q : ndarray (N, n)
        Complex amplitudes of the periodic steady state per harmonic (generalised coordinates).
    """

    params: halfcar.HalfCarParams
    model: halfcar.Model
    road: road_mod.HarmonicRoad
    settings: Settings
    t: np.ndarray
    x: np.ndarray
    xd: np.ndarray
    xdd: np.ndarray
    r: np.ndarray
    rd: np.ndarray
    Q: np.ndarray

    @cached_property
    def outputs(self) -> dict:
        """:func:`forkride.ride.halfcar.outputs` of the response (accelerations, tire forces)."""
        return halfcar.outputs(self.params, self.x, self.xd, self.xdd, self.r, self.rd)

    @property
    def seat_acc(self) -> np.ndarray:
        return self.outputs["seat_acc"]

    @property
    def com_acc(self) -> np.ndarray:
        return self.outputs["body_com_acc"]

    @cached_property
    def tire_forces_n(self) -> tuple[np.ndarray, np.ndarray]:
        """Total front and rear tire forces (static plus dynamic, compression positive), N."""
        f0, r0 = halfcar.static_tire_loads_n(self.params)
        return f0 + self.outputs["tire_force_front"], r0 + self.outputs["tire_force_rear"]

    @property
    def line_frequencies_hz(self) -> np.ndarray:
        return self.road.omegas / (2 * np.pi)

    def line_accelerations(self, offset_m: float) -> np.ndarray:
        """Complex steady-state acceleration amplitudes per harmonic of the body point ``offset_m``
        behind the centre of mass."""
        return halfcar.point_harmonics(self.model, self.Q, self.road.omegas, offset_m)

    @cached_property
    def modes(self) -> list:
        return halfcar.modes(self.model)


def simulate(vehicle: dict, load_case: str, front: dict, rear: dict, road: dict, analysis: dict) -> Response:
    """The half-car with two tires over the paper's obstacle track for one load case.

    Parameters
    ----------
    vehicle, road, analysis : dict
        Config sections. ``analysis.solver``: ``"steady_state"`` (periodic, exact per harmonic) or
        ``"from_rest"`` (switched on at t = 0, rear at its delay; exact modal transient);
        ``analysis.rigid_mount`` uses the rigid-mount limit model.
    load_case : str
        Key of ``vehicle["load_cases"]``.
    front, rear : dict
        Tires ``{"k_n_per_m", "c_n_s_per_m", "mass_kg", "diameter_m"}``.
    """
    s = Settings.from_config(analysis)
    check_road(road)
    p = halfcar.params_from_config(vehicle, load_case, front, rear)
    model = halfcar.build(p, s.rigid)
    rd = road_mod.from_config(road, p.wheelbase_m, front, rear)
    t = np.arange(s.n) / s.fs
    if s.solver == "steady_state":
        sol = solvers.steady_state(model, rd, t)
        Q = sol["Q"]
    else:
        sol = solvers.from_rest_harmonic(model, rd, t)
        Q = solvers.harmonic_solve(model.M, model.C, model.K, model.b, rd.omegas, rd.phasors())
    return Response(p, model, rd, s, t, sol["x"], sol["xd"], sol["xdd"], sol["r"], sol["rd"], Q)


def choices(resp: Response) -> dict:
    """The modelling choices behind a response, as recorded in the ride JSON."""
    s, p, rd = resp.settings, resp.params, resp.road
    return {
        "solver": s.solver, "duration_s": s.duration, "fs_hz": s.fs,
        "start": START_FROM_REST if s.solver == "from_rest" else START_STEADY,
        "road_model": rd.model, "harmonics": rd.harmonics, "fundamental_hz": rd.omega / (2 * np.pi),
        "rear_delay_s": rd.delay_s, "rigid_mount": s.rigid, "wheelbase_m": p.wheelbase_m,
        "seat_behind_front_axle_m": p.seat_behind_front_axle_m,
        "mount_k_front_n_per_m": p.k_bf, "mount_k_rear_n_per_m": p.k_br,
        "mount_c_front_n_s_per_m": p.c_bf, "mount_c_rear_n_s_per_m": p.c_br,
    }
