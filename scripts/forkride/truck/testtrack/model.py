"""The test-track truth's truck and seat: the half-car with a suspension seat coupled, without its tires.

Coordinates ``q = [theta, x_b, x_wf, x_wr, x_s]`` from static equilibrium (rad, m; up positive; the body
point ``e`` behind the centre of mass moves by ``x_b + e theta``, :mod:`forkride.ride.halfcar`)::

    M q'' + C0 q' + K0 q = W^T (F - P),   F_w = sigma_w f_w(d_w, d_w'),   d_w = d_s,w + r_w - x_w

``C0, K0`` hold the mounts and the seat, ``W`` picks the wheel centres, ``P`` the static tire loads; the
tire forces ``F`` and the floor ``r`` are the ride's (:mod:`forkride.truck.testtrack.ride`).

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
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from forkride.ride import halfcar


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
