"""A test-track ride simulator: the truth the truck calibration is tested against, and the demo truck.

Independent of the ranking model (:mod:`forkride.ride.contact`, :mod:`forkride.ride.law`): the
half-car of :func:`forkride.ride.halfcar.paper_matrices` (paper Eq. 8-15) on tires that can only push and
ride their force laws, with a suspension seat as a fifth degree of freedom, integrated by
``scipy.integrate.solve_ivp`` (DOP853, tight tolerances) with a terminal event at every contact switch,
as :func:`forkride.ride.law.reference.reference_run` does. Seconds per ride: for truths and the demo.

Model
-----
Coordinates ``q = [theta, x_b, x_wf, x_wr, x_s]`` from static equilibrium (rad, m; up positive; the body
point ``e`` behind the centre of mass moves by ``x_b + e theta``, :mod:`forkride.ride.halfcar`)::

    M q'' + C0 q' + K0 q = W^T (F - P),   F_w = sigma_w f_w(d_w, d_w'),   d_w = d_s,w + r_w - x_w

``C0, K0`` hold the mounts and the seat, ``f_w`` is the tire's law before the push-only clip
(``K d^n + C d^p d'`` of :class:`forkride.tirelaw.TireLaw`, or any law with ``unclipped_force``,
``spring_force`` and ``static_deflection_m`` such as :class:`forkride.tirelaw.SpringDashpot`), ``d_s,w``
its deflection under the static load ``P_w``, and the contact state ``sigma`` flips where
``g = min(K sd^n, K sd^n + C |d|^p d')`` crosses zero (``sd^n = sign(d) |d|^n``).

The seat (:class:`SeatTruth`) is a mass ``m_s`` on a spring ``k_s = m_s w_n^2`` and a dashpot
``c_s = 2 zeta m_s w_n`` standing on the body at the seat point ``e = seat_behind_front_axle_m - l_f``
behind the centre of mass::

    m_s x_s'' = -f,   f = k_s (x_s - y) + c_s (x_s' - y'),   y = x_b + e theta

and ``f`` acts back on the body: ``+f`` on its bounce, ``+e f`` on its pitch (the truth is coupled).
A seat with a second mode (:class:`TwoStageSeatTruth`: the driver on the cushion of the seat's top) adds
a coordinate per mass; its suspension stands on the body at the same point, ``seat_pad`` is the driver's.

Mass and static loads: the configured load case (``body_mass_kg`` M, ``cog_behind_front_axle_m`` l_f,
``pitch_inertia_kg_m2`` I) is the whole sprung truck, seat and driver included, as a truck is weighed.
The seat's suspended mass is taken out of it at the seat point: the body's own mass matrix on
``[theta, x_b]`` is ``[[I - m_s e^2, -m_s e], [-m_s e, M - m_s]]``, a rigid body of mass ``M - m_s`` whose
centre of mass lies ``m_s e / (M - m_s)`` ahead of the configured one, its pitch inertia by the
parallel-axis theorem, so that the body with its seat locked is the configured truck. The static tire
loads are therefore the configured lever rule (:func:`forkride.ride.halfcar.static_tire_loads_n`): the
seat's weight reaches the axles through its spring at the seat point and, with the body's own weight,
makes up the configured axle loads. Gravity and the springs' static compression balance at equilibrium
and do not appear.

Floor and timing: the front wheel centre travels ``s = v t`` from its start, the rear one ``s - L``. The
bars lie as :func:`forkride.ride.track.bar_edges` places them; ``geometry: rolling`` is the wheel-centre
path of a rigid wheel (:func:`forkride.ride.road.wheel_centre_lift`), evaluated in closed form with its
slope, the integration broken where its slope or curvature jumps; ``geometry: point`` is what the
ranking model sees, a first-order hold of the bar heights at ``fs`` (a step becomes a ramp of one
sample). The front tire touches the first bar at ``t = pre_roll_s`` (rolling: the bar's leading corner,
``sqrt(2 R h - h^2)`` ahead of the wheel centre; point: the contact point at the leading edge). A
random floor ``(x, z)`` is given in the track's coordinates (those of ``bar_edges``); each ride sees it
relative to its height under the front wheel's start, faded in over the first
:data:`forkride.ride.track.FLOOR_FADE_M` of the travel (raised cosine) and level behind the start, so the
truck starts at rest in static equilibrium on a level floor; the rear wheel sees the front's profile a
wheelbase later. A ride ends ``run_out_s`` after the rear tire leaves the last bar.

Outputs at ``t_k = k / fs`` (right limits, as the ranking model's): ``seat_base = x_b'' + e theta''`` (the
body point at the seat, where a seat-base accelerometer sits), ``seat_pad = x_s''``, ``com = x_b''``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.integrate
import scipy.interpolate
import scipy.signal

from forkride.ride import halfcar, track
from forkride.tirelaw import TireLaw

__all__ = ["SeatTruth", "TwoStageSeatTruth", "CoupledModel", "coupled_model", "smooth_floor", "simulate_test_ride", "sensor_chain",
           "write_truck_folder", "CHANNEL_NAMES", "FORMATS"]

#: Channel names of the rides a truck folder holds (as the contract's example spells them).
CHANNEL_NAMES = {"seat_base": "floor Z", "seat_pad": "seat pad Z"}
#: Export formats :func:`write_truck_folder` writes, and each one's file extension.
FORMATS = {"csv": "csv", "csv-eu": "csv", "tsv-rate": "txt", "pulse": "txt", "uff58": "uff", "uff58b": "uff"}


@dataclass(frozen=True)
class SeatTruth:
    """A suspension seat carrying a driver, as a 1-DOF base-excited system.

    Attributes
    ----------
    natural_frequency_hz : float
        ``f_n = w_n / 2 pi`` of the suspended mass on its spring with the base held (e.g. 1.9 Hz).
    damping_ratio : float
        ``zeta`` (e.g. 0.30).
    mass_kg : float
        Suspended mass (seat top and the driver's share, e.g. 75 kg); its load acts back on the body.
    """

    natural_frequency_hz: float
    damping_ratio: float
    mass_kg: float

    def __post_init__(self):
        for name in ("natural_frequency_hz", "mass_kg"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float, np.floating, np.integer)) and math.isfinite(v) and v > 0):
                raise ValueError(f"The parameter '{name}' must be a finite number > 0, got {v!r}.")
        z = self.damping_ratio
        if not (isinstance(z, (int, float, np.floating, np.integer)) and math.isfinite(z) and z >= 0):
            raise ValueError(f"The parameter 'damping_ratio' must be a finite number >= 0, got {z!r}.")

    @property
    def stiffness_n_per_m(self) -> float:
        """``k_s = m_s w_n^2``, N/m."""
        return float(self.mass_kg * (2 * np.pi * self.natural_frequency_hz) ** 2)

    @property
    def damping_n_s_per_m(self) -> float:
        """``c_s = 2 zeta m_s w_n``, N s/m."""
        return float(2 * self.damping_ratio * self.mass_kg * 2 * np.pi * self.natural_frequency_hz)

    def transmissibility(self, f_hz) -> np.ndarray:
        """Seat pad over seat base, complex: ``(1 + 2 i zeta r) / (1 - r^2 + 2 i zeta r)``, ``r = f / f_n``."""
        r = np.asarray(f_hz, dtype=float) / self.natural_frequency_hz
        return (1 + 2j * self.damping_ratio * r) / (1 - r**2 + 2j * self.damping_ratio * r)

    @property
    def masses_kg(self) -> tuple[float, ...]:
        """The seat's masses, base upwards (:func:`coupled_model`): one."""
        return (float(self.mass_kg),)

    @property
    def elements(self) -> tuple[tuple[float, float, int, int], ...]:
        """``(stiffness N/m, damping N s/m, lower node, upper node)``: node 0 is the seat base, node ``i``
        the seat's mass ``i``."""
        return ((self.stiffness_n_per_m, self.damping_n_s_per_m, 0, 1),)

    #: The node (:attr:`elements`) whose acceleration the seat-pad accelerometer records.
    pad_node = 1


def _positive(obj, names) -> None:
    for name in names:
        v = getattr(obj, name)
        if not (isinstance(v, (int, float, np.floating, np.integer)) and math.isfinite(v) and v > 0):
            raise ValueError(f"The parameter '{name}' must be a finite number > 0, got {v!r}.")


@dataclass(frozen=True)
class TwoStageSeatTruth:
    """A suspension seat with a driver on its cushion: two modes, a 2-DOF base-excited system.

    The seat's top (frame and cushion, ``frame_mass_kg``) stands on the suspension's spring ``k_1`` and
    damper ``c_1`` at the seat base ``y``; the driver (``driver_mass_kg``, where the seat-pad accelerometer
    sits between driver and cushion) on the cushion's ``k_2``, ``c_2``::

        m_1 x_1'' = -k_1 (x_1 - y) - c_1 (x_1' - y') + k_2 (x_2 - x_1) + c_2 (x_2' - x_1')
        m_2 x_2'' = -k_2 (x_2 - x_1) - c_2 (x_2' - x_1')

    Each stage is stated as :class:`SeatTruth` states its suspension: the suspension by the frequency and
    damping ratio of the whole suspended mass ``m_1 + m_2`` on it with the cushion locked
    (``k_1 = (m_1 + m_2) w_1^2``, ``c_1 = 2 zeta_1 (m_1 + m_2) w_1``), the cushion by those of the driver on
    it with the seat top held (``k_2 = m_2 w_2^2``, ``c_2 = 2 zeta_2 m_2 w_2``). The same interface as
    :class:`SeatTruth` (:attr:`mass_kg` is the whole suspended mass, whose load acts back on the body;
    ``natural_frequency_hz`` and ``damping_ratio`` the suspension's), and the same coupling to the body.

    Attributes
    ----------
    natural_frequency_hz, damping_ratio : float
        The suspension's ``f_1`` and ``zeta_1`` (e.g. 1.9 Hz, 0.30).
    frame_mass_kg, driver_mass_kg : float
        ``m_1`` (seat top on the suspension) and ``m_2`` (the driver's share on the cushion).
    cushion_frequency_hz, cushion_damping_ratio : float
        The cushion's ``f_2`` and ``zeta_2`` (a seated driver on a foam cushion: about 4-6 Hz).
    """

    natural_frequency_hz: float
    damping_ratio: float
    frame_mass_kg: float
    driver_mass_kg: float
    cushion_frequency_hz: float
    cushion_damping_ratio: float

    def __post_init__(self):
        _positive(self, ("natural_frequency_hz", "frame_mass_kg", "driver_mass_kg", "cushion_frequency_hz"))
        for name in ("damping_ratio", "cushion_damping_ratio"):
            z = getattr(self, name)
            if not (isinstance(z, (int, float, np.floating, np.integer)) and math.isfinite(z) and z >= 0):
                raise ValueError(f"The parameter '{name}' must be a finite number >= 0, got {z!r}.")

    @property
    def mass_kg(self) -> float:
        """The whole suspended mass ``m_1 + m_2``, kg."""
        return float(self.frame_mass_kg + self.driver_mass_kg)

    @property
    def masses_kg(self) -> tuple[float, float]:
        return (float(self.frame_mass_kg), float(self.driver_mass_kg))

    @property
    def elements(self) -> tuple[tuple[float, float, int, int], ...]:
        """The suspension (base to seat top) and the cushion (seat top to driver), as :attr:`SeatTruth.elements`."""
        w1, w2 = 2 * np.pi * self.natural_frequency_hz, 2 * np.pi * self.cushion_frequency_hz
        m, m2 = self.mass_kg, float(self.driver_mass_kg)
        return ((m * w1**2, 2 * self.damping_ratio * m * w1, 0, 1),
                (m2 * w2**2, 2 * self.cushion_damping_ratio * m2 * w2, 1, 2))

    #: The driver: the seat pad lies between the driver and the cushion.
    pad_node = 2

    def transmissibility(self, f_hz) -> np.ndarray:
        """Seat pad (the driver) over seat base, complex, with the base held to its motion (closed form)::

            Z_i = k_i + i w c_i,   T_2 = Z_2 / (Z_2 - w^2 m_2)
            x_1 / y = Z_1 / (Z_1 - w^2 m_1 + Z_2 (1 - T_2)),   x_2 / y = T_2 x_1 / y
        """
        w = 2 * np.pi * np.asarray(f_hz, dtype=float)
        (k1, c1, _, _), (k2, c2, _, _) = self.elements
        m1, m2 = self.masses_kg
        z1, z2 = k1 + 1j * w * c1, k2 + 1j * w * c2
        t2 = z2 / (z2 - w**2 * m2)
        return t2 * z1 / (z1 - w**2 * m1 + z2 * (1 - t2))


@dataclass(frozen=True, eq=False)
class CoupledModel:
    """The half-car without its tires, with the seat if any (module docstring).

    Attributes
    ----------
    M, C0, K0 : ndarray, shape (n, n)
        ``n = 4`` plus one per mass of the seat (5 with a :class:`SeatTruth`), 4 without.
    W : ndarray, shape (2, n)
        ``x_w = W q``: the front and rear wheel centres.
    static_load : ndarray, shape (2,)
        Static front and rear tire loads, N.
    Y : ndarray, shape (2 or 3, n)
        ``q'' -> [seat base, centre of mass, (seat pad)]`` accelerations.
    """

    M: np.ndarray
    C0: np.ndarray
    K0: np.ndarray
    W: np.ndarray
    static_load: np.ndarray
    Y: np.ndarray


def coupled_model(params: halfcar.HalfCarParams, seat: SeatTruth | TwoStageSeatTruth | None) -> CoupledModel:
    """The matrices of the module docstring's model (the tire constants of ``params`` play no part); a seat
    of more than one mass (:class:`TwoStageSeatTruth`) adds one coordinate per mass, its elements (springs
    and dampers between its nodes) assembled as the 1-DOF seat's."""
    M4, C4, K4, _ = halfcar.paper_matrices(params)
    C0, K0 = C4.copy(), K4.copy()
    C0[2, 2], C0[3, 3] = params.c_bf, params.c_br  # the mounts' terms alone: the tires ride their laws
    K0[2, 2], K0[3, 3] = params.k_bf, params.k_br
    e = params.seat_offset_m
    if seat is None:
        M, Y = M4, np.array([[e, 1.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]])
    else:
        ms, masses = seat.mass_kg, seat.masses_kg
        n = 4 + len(masses)
        M = np.zeros((n, n))
        M[:4, :4] = M4
        M[:2, :2] -= ms * np.array([[e * e, e], [e, 1.0]])
        M[4:, 4:] = np.diag(masses)
        if np.any(np.linalg.eigvalsh(M[:2, :2]) <= 0):
            raise ValueError(f"The seat's suspended mass ({ms!r} kg at {e:.3g} m from the centre of mass) is "
                             f"more than the configured body (mass and pitch inertia) holds.")
        nodes = np.zeros((1 + len(masses), n))  # node 0 the seat base y = x_b + e theta, node i the mass i
        nodes[0, :2] = e, 1.0
        nodes[1:, 4:] = np.eye(len(masses))
        K0, C0 = np.pad(K0, (0, n - 4)), np.pad(C0, (0, n - 4))
        for k, c, lo, hi in seat.elements:
            a = nodes[hi] - nodes[lo]  # the element's extension, e.g. x_s - y
            K0 = K0 + k * np.outer(a, a)
            C0 = C0 + c * np.outer(a, a)
        Y = np.array([nodes[0], np.eye(n)[1], nodes[seat.pad_node]])
    n = M.shape[0]
    W = np.zeros((2, n))
    W[0, 2] = W[1, 3] = 1.0
    return CoupledModel(M, C0, K0, W, np.array(halfcar.static_tire_loads_n(params)), Y)


def smooth_floor(x_start_m: float, x_end_m: float, gd_n0_m3: float, rng: np.random.Generator, dx_m: float = 0.01):
    """A seeded ISO 8608 floor of ``Gd(n0) = gd_n0_m3`` over track positions ``[x_start_m, x_end_m]``.

    :func:`forkride.ride.track.iso8608_profile` (class A) scaled by ``sqrt(gd_n0_m3 / 16e-6)``: the same
    ``n^-2`` spectrum at another level (e.g. 4e-6 m^3, a smooth factory floor). Its first metre fades in.
    Returns ``(x, z)``, m.
    """
    if not (math.isfinite(gd_n0_m3) and gd_n0_m3 > 0):
        raise ValueError(f"The parameter 'gd_n0_m3' must be a finite number > 0, got {gd_n0_m3!r}.")
    if not x_end_m > x_start_m:
        raise ValueError(f"The parameter 'x_end_m' must exceed 'x_start_m' ({x_start_m!r}), got {x_end_m!r}.")
    x, z = track.iso8608_profile(x_end_m - x_start_m, "iso8608_a", rng, dx_m)
    return x + x_start_m, z * math.sqrt(gd_n0_m3 / track.ISO8608_GD_N0["iso8608_a"])


def _touch_m(spec: track.TrackSpec, radius_m: float) -> float:
    """How far ahead of a bar's leading edge the wheel centre is when the tire touches it, m."""
    h = spec.height_m
    return math.sqrt(2 * radius_m * h - h * h) if spec.geometry == "rolling" else 0.0


class _Floor:
    """The floor under the front and rear wheel as functions of time, piece by piece between the times
    where it is not smooth (module docstring). Each piece evaluates the branch in force at its middle, so
    the integrator sees a smooth right-hand side up to the piece's ends and the samples take right limits."""

    def __init__(self, spec, edges, v, radii, L, pre_roll_s, fs, floor, t_end):
        h, w = spec.height_m, spec.width_m
        self.rolling = spec.geometry == "rolling"
        self.touch = [_touch_m(spec, R) for R in radii]
        self.v, self.offset, self.radii, self.h, self.w = v, np.array([0.0, L]), radii, h, w
        self.x0 = edges[0] - self.touch[0] - v * pre_roll_s  # the front wheel centre's start on the track
        self.mids = np.asarray(edges, dtype=float) + w / 2
        self.hits = np.array([(edges - self.touch[i] - self.x0 + self.offset[i]) / v for i in range(2)])
        self.leave = (edges[-1] + w + self.touch[1] - self.x0 + L) / v
        br = [np.array([0.0, L / v])]
        if self.rolling:
            for i in range(2):
                for dx in (-w / 2 - self.touch[i], -w / 2, w / 2, w / 2 + self.touch[i]):
                    br.append((self.mids + dx - self.x0 + self.offset[i]) / v)
        else:
            self.tk = np.arange(int(math.ceil(t_end * fs)) + 2) / fs
            zk = np.stack([track.bar_height(self.x0 + v * self.tk - o, edges, spec) for o in self.offset])
            self.zk, self.slope = zk, np.diff(zk, axis=1) * fs
            br.append(self.tk[np.flatnonzero(np.any(np.diff(self.slope, axis=1) != 0, axis=0)) + 1])
        self.spline = None
        if floor is not None:
            fx, fz = (np.asarray(a, dtype=float) for a in floor)
            s_max = v * t_end + 1.0
            if fx.ndim != 1 or fx.shape != fz.shape or fx[0] > self.x0 or fx[-1] < self.x0 + s_max:
                raise ValueError(f"The parameter 'floor' must cover the track positions {self.x0:.4g} to "
                                 f"{self.x0 + s_max:.4g} m that the ride drives over.")
            self.ds = 0.005
            s = np.arange(0.0, s_max + self.ds, self.ds)
            z_track = scipy.interpolate.CubicSpline(fx, fz)
            fade = np.clip(s / track.FLOOR_FADE_M, 0.0, 1.0)
            self.spline = scipy.interpolate.CubicSpline(s, (z_track(self.x0 + s) - z_track(self.x0))
                                                        * (0.5 - 0.5 * np.cos(np.pi * fade)))
            self.dspline = self.spline.derivative()
            self.knots, self.coef = s, [tuple(float(c) for c in col) for col in self.spline.c.T]
            self.ncoef = len(self.coef)
            br.append((track.FLOOR_FADE_M + self.offset) / v)
        b = np.unique(np.concatenate(br))
        self.breaks = b[(b > 0) & (b < t_end)]

    def branch(self, tm: float) -> tuple:
        """The branch in force at time ``tm``: per wheel (bar or -1, side, on the bar's top), floor ahead."""
        out = []
        for i in range(2):
            s = self.v * tm - self.offset[i]
            if self.rolling:
                u = self.x0 + s - self.mids
                j = int(np.argmin(np.abs(u)))
                e = abs(u[j]) - self.w / 2
                out.append((j if e < self.touch[i] else -1, float(np.sign(u[j])), e <= 0))
            else:
                k = int(np.searchsorted(self.tk, tm, side="right") - 1)
                out.append((k, 0.0, False))
            out[-1] += (s > 0,)
        return tuple(out)

    def at_scalar(self, t: float, br) -> tuple[list, list]:
        """:meth:`at` for one time, in plain floats (the integrator's right-hand side calls it)."""
        r, rd = [0.0, 0.0], [0.0, 0.0]
        for i, (j, sgn, top, ahead) in enumerate(br):
            s = self.v * t - self.offset[i]
            if not self.rolling:
                r[i] = self.zk[i, j] + (t - self.tk[j]) * self.slope[i, j]
                rd[i] = self.slope[i, j]
            elif top:
                r[i] = self.h
            elif j >= 0:
                R = self.radii[i]
                e = sgn * (self.x0 + s - self.mids[j]) - self.w / 2
                root = math.sqrt(R * R - e * e)
                r[i] = self.h - R + root
                rd[i] = -self.v * sgn * e / root
            if ahead and self.spline is not None:
                k = min(max(int(s / self.ds), 0), self.ncoef - 1)
                u = s - self.knots[k]
                c0, c1, c2, c3 = self.coef[k]
                r[i] += ((c0 * u + c1) * u + c2) * u + c3
                rd[i] += self.v * ((3 * c0 * u + 2 * c1) * u + c2)
        return r, rd

    def at(self, t, br):
        """``r, r'`` under the front and rear wheel on branch ``br``, shape ``(2,) + t.shape``."""
        t = np.asarray(t, dtype=float)
        r = np.zeros((2,) + t.shape)
        rd = np.zeros((2,) + t.shape)
        for i, (j, sgn, top, ahead) in enumerate(br):
            s = self.v * t - self.offset[i]
            if not self.rolling:
                r[i] = self.zk[i, j] + (t - self.tk[j]) * self.slope[i, j]
                rd[i] = self.slope[i, j]
            elif top:
                r[i] = self.h
            elif j >= 0:  # on the bar's corner: the wheel centre turns about it
                R = self.radii[i]
                e = sgn * (self.x0 + s - self.mids[j]) - self.w / 2
                root = np.sqrt(R * R - e * e)
                r[i] = self.h - R + root
                rd[i] = -self.v * sgn * e / root
            if ahead and self.spline is not None:
                r[i] += self.spline(s)
                rd[i] += self.v * self.dspline(s)
        return r, rd


class _Laws:
    """Front and rear law: the elastic-plus-dissipative force before the clip, and the contact function."""

    def __init__(self, laws):
        self.laws = tuple(laws)
        self.family = all(isinstance(law, TireLaw) for law in self.laws)
        if self.family:
            self.K, self.n, self.C, self.p = (np.array([getattr(law, a) for law in self.laws]).reshape(2, 1)
                                              for a in ("K", "n", "C", "p"))
            self.plain = [tuple(float(getattr(law, a)) for a in ("K", "n", "C", "p")) for law in self.laws]

    def force1(self, w: int, d: float, dd: float) -> float:
        """:meth:`force` of tire ``w`` at one instant."""
        if not self.family:
            return float(self.laws[w].unclipped_force(d, dd))
        K, n, C, p = self.plain[w]
        dp = max(d, 0.0)
        return K * dp**n + C * dp**p * dd

    def g1(self, w: int, d: float, dd: float) -> float:
        """:meth:`g` of tire ``w`` at one instant."""
        ad = abs(d)
        sg = math.copysign(1.0, d) if d != 0 else 0.0
        if not self.family:
            el = float(self.laws[w].spring_force(ad))
            return min(sg * el, sg * el + float(self.laws[w].unclipped_force(ad, dd)) - el)
        K, n, C, p = self.plain[w]
        sp = K * sg * ad**n
        return min(sp, sp + C * ad**p * dd)

    def static_deflection(self, P):
        return np.array([float(law.static_deflection_m(w)) for law, w in zip(self.laws, P)])

    def force(self, d, dd):
        if not self.family:
            return np.array([[float(law.unclipped_force(x, v)) for x, v in zip(dw, ddw)]
                             for law, dw, ddw in zip(self.laws, d, dd)])
        dp = np.maximum(d, 0.0)
        return self.K * dp**self.n + self.C * dp**self.p * dd

    def g(self, d, dd):
        ad = np.abs(d)
        if not self.family:
            el = np.array([[float(law.spring_force(x)) for x in adw] for law, adw in zip(self.laws, ad)])
            sp = np.sign(d) * el
            return np.minimum(sp, sp + self.force(ad, dd) - el)
        sp = self.K * np.sign(d) * ad**self.n
        return np.minimum(sp, sp + self.C * ad**self.p * dd)


def simulate_test_ride(params: halfcar.HalfCarParams, laws, track_spec: track.TrackSpec, speed_m_per_s: float,
                       radii, *, seat: SeatTruth | None, fs_hz: float, pre_roll_s: float, run_out_s: float,
                       floor=None, edges=None, method: str = "DOP853", rtol: float = 1e-10,
                       atol: float = 1e-13) -> dict:
    """One ride over the test track from rest, by ``solve_ivp`` with contact events (module docstring).

    Parameters
    ----------
    params : HalfCarParams
        The truck, seat point included (its tire constants play no part).
    laws : (TireLaw, TireLaw)
        Front and rear tire (or laws outside the family, module docstring).
    track_spec : TrackSpec
        The track (``ranking.track``); its ``run_out_s`` and ``floor`` play no part.
    speed_m_per_s : float
        The true, constant speed.
    radii : (float, float)
        Front and rear wheel radii, m.
    seat : SeatTruth, TwoStageSeatTruth or None
        None: the seat is a rigid point of the body (``seat_pad`` is None).
    fs_hz : float
        Output rate, Hz (and the first-order hold's rate for ``geometry: point``).
    pre_roll_s : float
        Time from the start until the front tire touches the first bar, s (>= 0).
    run_out_s : float
        Time after the rear tire leaves the last bar, s (> 0).
    floor : (ndarray, ndarray), optional
        A random floor ``(x, z)`` in the track's coordinates (:func:`smooth_floor`), covering the ride.
    edges : ndarray, optional
        Leading edges of the bars, m (default :func:`forkride.ride.track.bar_edges` of ``track_spec``).
    method, rtol, atol
        Passed to ``solve_ivp`` (atol on the state, m and m/s).

    Returns
    -------
    dict
        ``t`` (nt,), s; ``seat_base``, ``seat_pad`` (or None), ``com`` (nt,): true vertical accelerations,
        m/s^2; ``in_contact`` (2, nt) bool, front and rear; ``lift_off``: whether a wheel left the floor;
        ``switches``: contact changes; ``bar_touch_s`` (2, bars): when each tire touches each bar;
        ``rear_leaves_s``: when the rear tire leaves the last bar; ``static_load_n`` (2,).
    """
    v = float(speed_m_per_s)
    for name, val, lo in (("speed_m_per_s", v, 0.0), ("fs_hz", fs_hz, 0.0), ("run_out_s", run_out_s, 0.0)):
        if not (math.isfinite(val) and val > lo):
            raise ValueError(f"The parameter '{name}' must be a finite number > 0, got {val!r}.")
    if not (math.isfinite(pre_roll_s) and pre_roll_s >= 0):
        raise ValueError(f"The parameter 'pre_roll_s' must be a finite number >= 0, got {pre_roll_s!r}.")
    mdl = coupled_model(params, seat)
    law = _Laws(laws)
    ds = law.static_deflection(mdl.static_load).reshape(2, 1)
    edges = track.bar_edges(track_spec) if edges is None else np.asarray(edges, dtype=float)
    L = params.wheelbase_m
    touch = [_touch_m(track_spec, R) for R in radii]
    leave = pre_roll_s + (edges[-1] + track_spec.width_m + touch[1] - edges[0] + touch[0] + L) / v
    nt = int(math.floor((leave + run_out_s) * fs_hz)) + 1
    t_out = np.arange(nt) / fs_hz
    T = t_out[-1]
    fl = _Floor(track_spec, edges, v, radii, L, pre_roll_s, fs_hz, floor, t_end=T)
    n = mdl.M.shape[0]
    Minv = np.linalg.inv(mdl.M)
    W, P = mdl.W, mdl.static_load.reshape(2, 1)

    def kin(s, tt, br):  # s (2n, k), tt (k,)
        r, rd = fl.at(tt, br)
        return ds + r - W @ s[:n], rd - W @ s[n:]

    def qdd(s, tt, br, sig):
        F = np.where(sig[:, None], law.force(*kin(s, tt, br)), 0.0)
        return Minv @ (W.T @ (F - P) - mdl.C0 @ s[n:] - mdl.K0 @ s[:n])

    P1, d1 = mdl.static_load.tolist(), ds[:, 0].tolist()
    MA = -Minv @ np.hstack([mdl.K0, mdl.C0])  # q'' = MA [q; q'] + Minv W^T (F - P)
    Mw = [np.ascontiguousarray(c) for c in (Minv @ W.T).T]
    iw = (2, 3)  # the wheels' coordinates: W picks them

    def kin1(tt, y, br):
        r, rd = fl.at_scalar(tt, br)
        return ([d1[w] + r[w] - float(y[iw[w]]) for w in range(2)],
                [rd[w] - float(y[n + iw[w]]) for w in range(2)])

    def rhs(br, sig):
        def f(tt, y):
            d, dd = kin1(tt, y, br)
            a = MA @ y
            for w in range(2):
                a += ((law.force1(w, d[w], dd[w]) if sig[w] else 0.0) - P1[w]) * Mw[w]
            return np.concatenate((y[n:], a))
        return f

    def rule(s, tt, br):
        d, dd = kin1(tt, s, br)
        return np.array([law.g1(w, d[w], dd[w]) > 0 for w in range(2)])

    acc = np.empty((mdl.Y.shape[0], nt))
    contact = np.empty((2, nt), dtype=bool)
    s = np.zeros(2 * n)
    switches = 0
    edges_t = np.concatenate([[0.0], fl.breaks, [T]])
    sig = None
    for ta, tb in zip(edges_t[:-1], edges_t[1:]):
        br = fl.branch(0.5 * (ta + tb))
        new = rule(s, ta, br)
        if sig is not None:
            switches += int(np.count_nonzero(new != sig))
        sig = new
        while True:
            events = []
            for w in range(2):
                def ev(tt, y, w=w, br=br):
                    d, dd = kin1(tt, y, br)
                    return law.g1(w, d[w], dd[w])
                ev.terminal = True
                ev.direction = -1.0 if sig[w] else 1.0
                events.append(ev)
            sol = scipy.integrate.solve_ivp(rhs(br, sig.copy()), (ta, tb), s, method=method, rtol=rtol,
                                            atol=atol, events=events, dense_output=True)
            if sol.status < 0:
                raise RuntimeError(f"solve_ivp failed at t = {sol.t[-1]:.6g} s: {sol.message}")
            t_end = sol.t[-1]
            last = tb == T and sol.status == 0
            idx = np.flatnonzero((t_out >= ta) & ((t_out < t_end) | (last & (t_out <= t_end))))
            if idx.size:
                y = sol.sol(t_out[idx])
                acc[:, idx] = mdl.Y @ qdd(y, t_out[idx], br, sig)
                contact[:, idx] = sig[:, None]
            s = sol.y[:, -1]
            if sol.status == 1:
                w = next(i for i, te in enumerate(sol.t_events) if te.size)
                sig = sig.copy()
                sig[w] = ~sig[w]
                switches += 1
                ta = t_end
                continue
            break
    return {"t": t_out, "seat_base": acc[0], "seat_pad": acc[2] if seat is not None else None, "com": acc[1],
            "in_contact": contact, "lift_off": bool(not contact.all()), "switches": switches,
            "bar_touch_s": fl.hits, "rear_leaves_s": float(fl.leave), "static_load_n": mdl.static_load.copy()}


def sensor_chain(acc, fs_hz: float, rng: np.random.Generator, *, ac_corner_hz: float | None = 0.5,
                 noise_rms_m_s2: float = 0.02, engine_hz: float = 27.0, engine_amp_m_s2: float = 0.3,
                 engine_harmonics=(1.0, 0.4), engine_phase_rad=None) -> np.ndarray:
    """What an accelerometer on a running truck records of the true acceleration ``acc``.

    The engine's tone and its harmonics (harmonic ``j`` at ``j engine_hz``, amplitude
    ``engine_amp_m_s2 * engine_harmonics[j - 1]``) and white noise of ``noise_rms_m_s2`` are added, then
    the sensor's first-order AC coupling (a 1st-order Butterworth high-pass at ``ac_corner_hz``,
    ``scipy.signal.butter`` / ``sosfilt``; None: DC coupled) acts on the sum. The engine ran and the
    sensor was on before the record started: the chain runs over a lead-in of ten time constants of the
    coupling on the truck at rest, which is then cut, so the record holds no switch-on transient.

    Parameters
    ----------
    acc : array_like, shape (nt,)
        True acceleration, m/s^2, at ``fs_hz``.
    fs_hz : float
    rng : numpy.random.Generator
        Draws the engine's phases (unless given), then the noise.
    engine_phase_rad : sequence of float, optional
        The harmonics' phases at the record's start (e.g. a tone passed through a seat, whose phase is
        the seat base's shifted by the seat's transmissibility).

    Returns
    -------
    ndarray, shape (nt,), float
    """
    acc = np.asarray(acc, dtype=float)
    if acc.ndim != 1 or not np.all(np.isfinite(acc)):
        raise ValueError("The parameter 'acc' must be a 1-D array of finite accelerations.")
    if not (math.isfinite(fs_hz) and fs_hz > 0):
        raise ValueError(f"The parameter 'fs_hz' must be a finite number > 0, got {fs_hz!r}.")
    if ac_corner_hz is not None and not (0 < ac_corner_hz < fs_hz / 2):
        raise ValueError(f"The parameter 'ac_corner_hz' must lie in (0, {fs_hz / 2:g}) Hz, got {ac_corner_hz!r}.")
    harm = np.asarray(engine_harmonics, dtype=float)
    if harm.size and (len(harm) * engine_hz >= fs_hz / 2 or not engine_hz > 0):
        raise ValueError(f"The engine's harmonics ({engine_hz!r} Hz x {len(harm)}) must lie below the "
                         f"Nyquist frequency {fs_hz / 2:g} Hz.")
    phase = (rng.uniform(0.0, 2 * np.pi, harm.size) if engine_phase_rad is None
             else np.asarray(engine_phase_rad, dtype=float))
    if phase.shape != harm.shape:
        raise ValueError(f"The parameter 'engine_phase_rad' must give one phase per harmonic ({harm.size}).")
    lead = int(math.ceil(10.0 / (2 * np.pi * ac_corner_hz) * fs_hz)) if ac_corner_hz else 0
    t = (np.arange(acc.size + lead) - lead) / fs_hz
    x = np.concatenate([np.zeros(lead), acc])
    for j, (amp, ph) in enumerate(zip(harm, phase), start=1):
        x += engine_amp_m_s2 * amp * np.sin(2 * np.pi * j * engine_hz * t + ph)
    x += noise_rms_m_s2 * rng.standard_normal(x.size)
    if ac_corner_hz:
        x = scipy.signal.sosfilt(scipy.signal.butter(1, ac_corner_hz, "highpass", fs=fs_hz, output="sos"), x)
    return x[lead:]


def write_truck_folder(root, rides, *, truck_name: str, tires: str, seat_behind_front_axle_m: float | None = None,
                       seat_text: str | None = None, fmt: str = "csv", test_date: str | None = None,
                       digits: int = 6) -> dict:
    """Write a truck folder (``truck.yaml`` and one export per ride) as issue 28's contract lays it out.

    Parameters
    ----------
    root : str or Path
        The folder (created; files of the same names are replaced).
    rides : sequence of mapping
        One per ride: ``file`` (name, with its extension), ``load_case``, ``speed_m_per_s`` (nominal),
        ``fs_hz``, ``seat_base`` (recorded, m/s^2) and optionally ``seat_pad`` (None or absent: no pad
        channel), ``fmt`` (overrides ``fmt``), ``pad_first`` (the pad's channel written first),
        ``by_number`` (truck.yaml names the channels by number), ``units`` (of the file, default m/s^2).
    truck_name, tires, seat_behind_front_axle_m, seat_text, test_date
        truck.yaml's ``truck``, ``tires`` (a raw_data supplier id), ``seat_behind_front_axle_m``, ``seat``
        and ``test_date`` (ISO 8601 text); None leaves an optional key out.
    fmt : str
        One of :data:`FORMATS`: comma-separated with a time column, ``csv-eu`` (semicolons, decimal
        comma), ``tsv-rate`` (tab-separated, the rate in the header), B&K PULSE, UFF 58 ASCII or binary.
    digits : int
        Significant digits of the text formats' values.

    Returns
    -------
    dict
        truck.yaml's content.
    """
    import yaml

    from forkride import exports
    from forkride.contracts import AccelerationRecord

    root = Path(root)
    root.mkdir(parents=True, exist_ok=True)
    entries = []
    for ride in rides:
        kind = ride.get("fmt", fmt)
        if kind not in FORMATS:
            raise ValueError(f"The parameter 'fmt' must be one of {sorted(FORMATS)}, got {kind!r}.")
        fs, units = float(ride["fs_hz"]), ride.get("units", "m/s^2")
        order = [k for k in ("seat_base", "seat_pad") if ride.get(k) is not None]
        if ride.get("pad_first"):
            order.reverse()
        t = np.arange(len(ride["seat_base"])) / fs
        recs = [AccelerationRecord(t=t, a=np.asarray(ride[k], dtype=float), fs=fs, fmt="synthetic",
                                   channel=CHANNEL_NAMES[k]) for k in order]
        path = root / ride["file"]
        title = "Test-track ride"
        if kind in ("csv", "csv-eu", "tsv-rate"):
            delim, dec = {"csv": (",", "."), "csv-eu": (";", ","), "tsv-rate": ("\t", ".")}[kind]
            head = [f"{title} export", f"Sample rate{delim}{f'{fs:.9g}'.replace('.', dec)} Hz"]
            exports.write_delimited(path, recs, delimiter=delim, decimal=dec, units=units, digits=digits,
                                    time_column=kind != "tsv-rate", header_lines=head)
        elif kind == "pulse":
            exports.write_pulse(path, recs, units=units, digits=digits, title=title)
        else:
            exports.write_uff(path, recs, binary=kind == "uff58b", units=units, title=title)
        channels = {k: (order.index(k) + 1 if ride.get("by_number") else CHANNEL_NAMES[k])
                    for k in ("seat_base", "seat_pad") if k in order}
        entries.append({"file": ride["file"], "load_case": ride["load_case"],
                        "speed_m_per_s": float(ride["speed_m_per_s"]), "channels": channels})
    manifest = {"truck": truck_name}
    if test_date is not None:
        manifest["test_date"] = str(test_date)
    manifest["tires"] = tires
    if seat_behind_front_axle_m is not None:
        manifest["seat_behind_front_axle_m"] = float(seat_behind_front_axle_m)
    if seat_text is not None:
        manifest["seat"] = seat_text
    manifest["rides"] = entries
    (root / "truck.yaml").write_text(yaml.safe_dump(manifest, sort_keys=False, allow_unicode=True), encoding="utf-8")
    return manifest
