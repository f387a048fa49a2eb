"""The paper's ride model: one load case over the endless periodic bar train (section 3, Figs 8-11).

:func:`simulate` returns a :class:`Response` (time histories, the harmonic amplitudes, modes, tire
forces); :func:`forkride.evaluate.ride.evaluate` turns it into spectra and ISO 2631-1 metrics. One
harmonic solve and one modal analysis per case. The ranking uses its own model
(:mod:`forkride.ride.runs`); this one reproduces the paper's study.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from forkride.ride import halfcar, modal, solvers
from forkride.ride import road as road_mod
from forkride.study import Analysis, Road, Vehicle

START_FROM_REST = ("at rest at t = 0; front input on at t = 0 (centre of a bar, as Eq. 16's cosine series "
                   "puts it), rear input on at the rear delay; exact modal transient")
START_STEADY = "periodic steady state (no start transient), exact per harmonic"


@dataclass(frozen=True, eq=False)
class Response:
    """Response of the half-car to the periodic road: what the evaluation and the figures take.

    Attributes
    ----------
    params : HalfCarParams
    model : Model
    road : HarmonicRoad
    settings : forkride.study.Analysis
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
    settings: Analysis
    t: np.ndarray
    x: np.ndarray
    xd: np.ndarray
    xdd: np.ndarray
    r: np.ndarray
    rd: np.ndarray
    Q: np.ndarray

    @cached_property
    def outputs(self) -> dict:
        """:func:`forkride.ride.modal.outputs` of the response (accelerations, tire forces)."""
        return modal.outputs(self.params, self.x, self.xd, self.xdd, self.r, self.rd)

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
        return modal.point_harmonics(self.model, self.Q, self.road.omegas, offset_m)

    @cached_property
    def modes(self) -> list:
        return modal.modes(self.model)


def simulate(vehicle: Vehicle, load_case: str, front: dict, rear: dict, road: Road, analysis: Analysis) -> Response:
    """The half-car with two tires over the paper's obstacle track for one load case.

    Parameters
    ----------
    vehicle, road, analysis : forkride.study.Vehicle, Road, Analysis (or their config.yaml mappings)
        Sections of the study. ``analysis.solver``: ``"steady_state"`` (periodic, exact per harmonic) or
        ``"from_rest"`` (switched on at t = 0, rear at its delay; exact modal transient);
        ``analysis.rigid_mount`` uses the rigid-mount limit model.
    load_case : str
        Key of ``vehicle.load_cases``.
    front, rear : dict
        Tires ``{"k_n_per_m", "c_n_s_per_m", "mass_kg", "diameter_m"}``.
    """
    s, road = Analysis.coerce(analysis), Road.coerce(road)
    p = halfcar.params_from_config(vehicle, load_case, front, rear)
    model = halfcar.build(p, s.rigid_mount)
    rd = road_mod.from_config(road, p.wheelbase_m, front, rear)
    t = np.arange(s.n) / s.fs_hz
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
        "solver": s.solver, "duration_s": s.duration_s, "fs_hz": s.fs_hz,
        "start": START_FROM_REST if s.solver == "from_rest" else START_STEADY,
        "road_model": rd.model, "harmonics": rd.harmonics, "fundamental_hz": rd.omega / (2 * np.pi),
        "rear_delay_s": rd.delay_s, "rigid_mount": s.rigid_mount, "wheelbase_m": p.wheelbase_m,
        "seat_behind_front_axle_m": p.seat_behind_front_axle_m,
        "mount_k_front_n_per_m": p.k_bf, "mount_k_rear_n_per_m": p.k_br,
        "mount_c_front_n_s_per_m": p.c_bf, "mount_c_rear_n_s_per_m": p.c_br,
    }
