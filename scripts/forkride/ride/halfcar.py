"""The 4-DOF half-car of a solid-tired forklift (paper section 3, Eq. 8-15, Table 3).

Coordinates ``x = [theta, x_b, x_wf, x_wr]`` (paper Eq. 15): body pitch (rad, positive when the rear
rises: the body point at a distance ``l`` behind the centre of mass moves by ``x_b + l theta``, which is
the sign convention of Eq. 9), body vertical displacement at the centre of mass, front and rear wheel
vertical displacements (m, up positive), all measured from static equilibrium.

The paper does not give the body-to-axle (mount) stiffness and damping nor the wheelbase: they are
explicit parameters here. A forklift has no suspension, so the mounts are stiff; :func:`rigid_mount`
gives the limit of infinitely stiff mounts, in which each wheel moves with the body point above it.

What a built model gives (its first-order form, damped modes and physical outputs) is in
:mod:`forkride.ride.modal`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

import numpy as np

from forkride.contracts import STANDARD_GRAVITY

#: Standard gravity, m/s^2 (static tire loads only: the dynamics are about static equilibrium).
G = STANDARD_GRAVITY


@dataclass(frozen=True)
class HalfCarParams:
    """Parameters of the half-car (paper Table 2 symbols, Table 3 values), SI units.

    Attributes
    ----------
    body_mass_kg : float
        ``m_b``, truck body mass (Table 3: 3720 kg unloaded, 4850 kg with 1130 kg load).
    pitch_inertia_kg_m2 : float
        ``I``, body pitch moment of inertia about the centre of mass (Table 3).
    cog_behind_front_axle_m : float
        ``l_f``, centre of mass behind the front wheel centre (Table 3: 0.52 m / 0.18 m).
    wheelbase_m : float
        ``l_f + l_r``. Not in the paper; 1.354 m is implied by the 1.472 s rear delay at 0.92 m/s.
    front_wheel_mass_kg, rear_wheel_mass_kg : float
        ``m_wf``, ``m_wr``, wheel plus tire (Table 1).
    k_wf, c_wf, k_wr, c_wr : float
        Tire stiffness (N/m) and damping (N s/m), front and rear (Table 1).
    k_bf, k_br, c_bf, c_br : float
        Body-to-axle (mount) stiffness (N/m) and damping (N s/m). Not in the paper.
    seat_behind_front_axle_m : float
        Driver's seat reference point along the body, behind the front wheel centre. Not in the paper.
    seat_natural_frequency_hz, seat_damping_ratio, seat_mass_kg : float
        A suspension seat carrying its driver at the seat point (:func:`with_seat`), or none (0, the
        default: the seat point is a rigid point of the body, as in the paper). The body's mass and
        inertia are the whole truck's, seat and driver included.
    seat_cushion_frequency_hz, seat_cushion_damping_ratio, seat_driver_mass_fraction : float
        A seat of two stages: the driver (that share of ``seat_mass_kg``) on a cushion of this natural
        frequency and damping ratio, on the seat top that the suspension carries (:func:`with_seat`); 0,
        the default: one suspension carrying seat and driver as one mass.
    """

    body_mass_kg: float
    pitch_inertia_kg_m2: float
    cog_behind_front_axle_m: float
    wheelbase_m: float
    front_wheel_mass_kg: float
    rear_wheel_mass_kg: float
    k_wf: float
    c_wf: float
    k_wr: float
    c_wr: float
    k_bf: float
    k_br: float
    c_bf: float
    c_br: float
    seat_behind_front_axle_m: float
    seat_natural_frequency_hz: float = 0.0
    seat_damping_ratio: float = 0.0
    seat_mass_kg: float = 0.0
    seat_cushion_frequency_hz: float = 0.0
    seat_cushion_damping_ratio: float = 0.0
    seat_driver_mass_fraction: float = 0.0

    def __post_init__(self):
        for f in fields(self):
            v = getattr(self, f.name)
            if not isinstance(v, (int, float, np.floating, np.integer)) or not math.isfinite(v):
                raise ValueError(f"The parameter '{f.name}' must be a finite number, got {v!r}.")
        positive = ("body_mass_kg", "pitch_inertia_kg_m2", "wheelbase_m", "front_wheel_mass_kg",
                    "rear_wheel_mass_kg", "k_wf", "k_wr", "k_bf", "k_br")
        for name in positive:
            if getattr(self, name) <= 0:
                raise ValueError(f"The parameter '{name}' must be > 0, got {getattr(self, name)!r}.")
        for name in ("c_wf", "c_wr", "c_bf", "c_br", "seat_natural_frequency_hz", "seat_damping_ratio",
                     "seat_mass_kg", "seat_cushion_frequency_hz", "seat_cushion_damping_ratio"):
            if getattr(self, name) < 0:
                raise ValueError(f"The parameter '{name}' must be >= 0, got {getattr(self, name)!r}.")
        if not 0.0 <= self.seat_driver_mass_fraction < 1.0:
            raise ValueError(f"The parameter 'seat_driver_mass_fraction' must lie in [0, 1), "
                             f"got {self.seat_driver_mass_fraction!r}.")
        L = self.wheelbase_m
        if not 0.0 < self.cog_behind_front_axle_m < L:
            raise ValueError(
                f"The parameter 'cog_behind_front_axle_m' must lie inside the wheelbase, "
                f"0 < value < {L} m (wheelbase_m), got {self.cog_behind_front_axle_m!r}.")
        if not 0.0 <= self.seat_behind_front_axle_m <= L:
            raise ValueError(
                f"The parameter 'seat_behind_front_axle_m' must lie on the wheelbase, "
                f"0 <= value <= {L} m (wheelbase_m), got {self.seat_behind_front_axle_m!r}.")

    @property
    def has_seat(self) -> bool:
        """A suspension seat is on the body (else the seat point is a rigid point of the body)."""
        return self.seat_mass_kg > 0 and self.seat_natural_frequency_hz > 0

    @property
    def has_cushion(self) -> bool:
        """The seat has two stages: the driver on a cushion on the suspended seat top (:func:`with_seat`)."""
        return self.has_seat and self.seat_cushion_frequency_hz > 0 and self.seat_driver_mass_fraction > 0

    @property
    def l_f(self) -> float:
        """Centre of mass to front wheel centre, m."""
        return float(self.cog_behind_front_axle_m)

    @property
    def l_r(self) -> float:
        """Centre of mass to rear wheel centre, m."""
        return float(self.wheelbase_m - self.cog_behind_front_axle_m)

    @property
    def seat_offset_m(self) -> float:
        """Seat point behind the centre of mass, m (negative: ahead of it)."""
        return float(self.seat_behind_front_axle_m - self.cog_behind_front_axle_m)

    def with_tires(self, *, k_wf=None, c_wf=None, k_wr=None, c_wr=None) -> "HalfCarParams":
        """Copy with some tire constants replaced (parametric study)."""
        new = {k: v for k, v in dict(k_wf=k_wf, c_wf=c_wf, k_wr=k_wr, c_wr=c_wr).items() if v is not None}
        return replace(self, **new)


def params_from_config(vehicle, load_case: str, front: dict, rear: dict) -> HalfCarParams:
    """Build :class:`HalfCarParams` from the ``vehicle`` section of the study and two tires.

    Parameters
    ----------
    vehicle : forkride.study.Vehicle or mapping
        The study's ``vehicle`` section (a mapping as config.yaml holds it is read through
        :meth:`forkride.study.Vehicle.coerce`).
    load_case : str
        Key of ``vehicle.load_cases`` (e.g. ``"unloaded"``, ``"loaded"``).
    front, rear : dict
        Tires: ``k_n_per_m``, ``c_n_s_per_m``, ``mass_kg`` (wheel plus tire, paper Table 1).

    Returns
    -------
    HalfCarParams
    """
    from forkride.study import Vehicle

    vehicle = Vehicle.coerce(vehicle)
    if load_case not in vehicle.load_cases:
        raise ValueError(f"The parameter 'load_case' must be one of {vehicle.case_ids}, got {load_case!r}.")
    case, mount = vehicle.load_cases[load_case], vehicle.mount
    return HalfCarParams(
        body_mass_kg=case.body_mass_kg,
        pitch_inertia_kg_m2=case.pitch_inertia_kg_m2,
        cog_behind_front_axle_m=case.cog_behind_front_axle_m,
        wheelbase_m=vehicle.wheelbase_m,
        front_wheel_mass_kg=float(front["mass_kg"]),
        rear_wheel_mass_kg=float(rear["mass_kg"]),
        k_wf=float(front["k_n_per_m"]), c_wf=float(front["c_n_s_per_m"]),
        k_wr=float(rear["k_n_per_m"]), c_wr=float(rear["c_n_s_per_m"]),
        k_bf=mount.k_front_n_per_m, k_br=mount.k_rear_n_per_m,
        c_bf=mount.c_front_n_s_per_m, c_br=mount.c_rear_n_s_per_m,
        seat_behind_front_axle_m=vehicle.seat_behind_front_axle_m,
    )


def paper_matrices(p: HalfCarParams) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Mass, damping, stiffness and input matrices exactly as printed in paper Eq. 15.

    Returns
    -------
    M, C, K : ndarray, shape (4, 4)
    b : ndarray, shape (4, 4)
        Input matrix for ``u = [x_rf', x_rr', x_rf, x_rr]`` (Eq. 15), so that
        ``M x'' + C x' + K x = b u`` (Eq. 8-11).
    """
    lf, lr = p.l_f, p.l_r
    M = np.diag([p.pitch_inertia_kg_m2, p.body_mass_kg, p.front_wheel_mass_kg, p.rear_wheel_mass_kg])

    def _mat(bf, br, wf, wr):
        return np.array([
            [bf * lf**2 + br * lr**2, -bf * lf + br * lr, bf * lf, -br * lr],
            [-bf * lf + br * lr, bf + br, -bf, -br],
            [bf * lf, -bf, bf + wf, 0.0],
            [-br * lr, -br, 0.0, br + wr],
        ])

    C = _mat(p.c_bf, p.c_br, p.c_wf, p.c_wr)
    K = _mat(p.k_bf, p.k_br, p.k_wf, p.k_wr)
    b = np.array([
        [0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0],
        [p.c_wf, 0.0, p.k_wf, 0.0],
        [0.0, p.c_wr, 0.0, p.k_wr],
    ])
    return M, C, K, b


def paper_state_space(p: HalfCarParams) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """First-order form of paper Eq. 12-14.

    Returns
    -------
    A_bar, B_bar : ndarray, shape (8, 8)
        ``A_bar = [[C, M], [M, 0]]``, ``B_bar = [[K, 0], [0, -M]]`` (Eq. 12-13).
    A : ndarray, shape (8, 8)
        ``-A_bar^-1 B_bar`` (Eq. 14), state ``Y = [x, x']``.
    B : ndarray, shape (8, 4)
        ``A_bar^-1 [b; 0]`` (Eq. 14).
    """
    M, C, K, b = paper_matrices(p)
    Z = np.zeros((4, 4))
    A_bar = np.block([[C, M], [M, Z]])
    B_bar = np.block([[K, Z], [Z, -M]])
    A = -np.linalg.solve(A_bar, B_bar)
    B = np.linalg.solve(A_bar, np.vstack([b, Z]))
    return A_bar, B_bar, A, B


@dataclass(frozen=True, eq=False)
class Model:
    """A linear second-order model ``M q'' + C q' + K q = b [r'; r]`` with physical map ``x = T q``.

    Attributes
    ----------
    M, C, K : ndarray, shape (n, n)
    b : ndarray, shape (n, 4)
        Input matrix for ``[x_rf', x_rr', x_rf, x_rr]`` (paper Eq. 15 ordering).
    T : ndarray, shape (4, n)
        Maps generalised coordinates ``q`` to ``[theta, x_b, x_wf, x_wr]``.
    params : HalfCarParams
    rigid : bool
        True for the rigid-mount limit (n = 2), False for the paper's 4-DOF model (n = 4).
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    b: np.ndarray
    T: np.ndarray
    params: HalfCarParams
    rigid: bool
    seat: bool = False

    @property
    def n(self) -> int:
        return self.M.shape[0]


def four_dof(p: HalfCarParams) -> Model:
    """The paper's 4-DOF half-car (Eq. 8-15)."""
    M, C, K, b = paper_matrices(p)
    return Model(M, C, K, b, np.eye(4), p, False)


def rigid_mount(p: HalfCarParams) -> Model:
    """Limit of infinitely stiff body-to-axle mounts: a 2-DOF (pitch, bounce) rigid truck on its tires.

    Notes
    -----
    With ``k_bf, k_br -> inf`` the wheels follow the body: ``x_wf = x_b - l_f theta``,
    ``x_wr = x_b + l_r theta``, i.e. ``x = T q`` with ``q = [theta, x_b]``. The constrained model is
    ``T' M T q'' + T' C_t T q' + T' K_t T q = T' b u`` where ``C_t, K_t`` hold the tire terms only
    (the mount terms of Eq. 15 vanish on the constraint).
    """
    lf, lr = p.l_f, p.l_r
    T = np.array([[1.0, 0.0], [0.0, 1.0], [-lf, 1.0], [lr, 1.0]])
    M, _, _, b = paper_matrices(p)
    Ct = np.diag([0.0, 0.0, p.c_wf, p.c_wr])
    Kt = np.diag([0.0, 0.0, p.k_wf, p.k_wr])
    return Model(T.T @ M @ T, T.T @ Ct @ T, T.T @ Kt @ T, T.T @ b, T, p, True)


def build(p: HalfCarParams, rigid: bool = False) -> Model:
    """The 4-DOF model, or its rigid-mount limit when ``rigid``; with the seat (:func:`with_seat`) where
    ``p`` has one."""
    model = rigid_mount(p) if rigid else four_dof(p)
    return with_seat(model, p) if p.has_seat else model


def with_seat(model: Model, p: HalfCarParams) -> Model:
    """The model with a suspension seat carrying its driver as one more coordinate, the last (two, where the
    seat has a cushion stage: the seat top, then the driver).

    The seat is a mass ``m_s`` on a spring ``k_s = m_s w_n^2`` and a damper ``c_s = 2 zeta m_s w_n``
    standing on the body point ``y = x_b + e theta`` (``e``: the seat point behind the centre of mass).
    The configured body is the whole truck, seat and driver included: the seat's mass is taken out of
    the body at the seat point (``M_body - m_s y y^T``, the parallel-axis rule), so the static axle loads
    stay the configured lever rule's and a stiff seat gives back the truck without a seat. The seat's
    force acts back on the body's bounce and pitch.

    With a cushion (:attr:`HalfCarParams.has_cushion`), ``m_s`` splits into the seat top
    ``m_1 = (1 - mu) m_s`` on the suspension and the driver ``m_2 = mu m_s`` on the cushion's spring
    ``k_2 = m_2 w_2^2`` and damper ``c_2 = 2 zeta_2 m_2 w_2`` (``mu`` the driver's share); the suspension's
    ``w_n`` and ``zeta`` are those of the whole ``m_s`` with the cushion locked. The seat pad lies between
    the driver and the cushion: its acceleration is the driver's (the last coordinate).
    """
    n = model.n
    T = np.asarray(model.T, dtype=float)
    y = T[1] + p.seat_offset_m * T[0]  # the seat base in the generalised coordinates
    m = float(p.seat_mass_kg)
    w = 2 * math.pi * float(p.seat_natural_frequency_hz)
    k_s, c_s = m * w * w, 2 * float(p.seat_damping_ratio) * m * w
    extra = 2 if p.has_cushion else 1
    N = n + extra
    M = np.zeros((N, N))
    M[:n, :n] = model.M - m * np.outer(y, y)
    K = np.zeros((N, N))
    K[:n, :n] = model.K
    C = np.zeros((N, N))
    C[:n, :n] = model.C
    v = np.concatenate([-y, [1.0], np.zeros(extra - 1)])  # suspension: base to the seat top (or the seat)
    K += k_s * np.outer(v, v)
    C += c_s * np.outer(v, v)
    if extra == 1:
        M[n, n] = m
    else:
        mu = float(p.seat_driver_mass_fraction)
        m2 = mu * m
        w2 = 2 * math.pi * float(p.seat_cushion_frequency_hz)
        M[n, n], M[n + 1, n + 1] = m - m2, m2
        u = np.zeros(N)
        u[n], u[n + 1] = -1.0, 1.0  # cushion: seat top to driver
        K += m2 * w2 * w2 * np.outer(u, u)
        C += 2 * float(p.seat_cushion_damping_ratio) * m2 * w2 * np.outer(u, u)
    b = np.vstack([model.b, np.zeros((extra, model.b.shape[1]))])
    Tn = np.hstack([T, np.zeros((4, extra))])
    return Model(M, C, K, b, Tn, p, model.rigid, True)


def output_rows(model: Model, rows=("seat", "com")) -> np.ndarray:
    """Rows on the generalised coordinates whose second derivatives are the named accelerations:
    ``base`` the seat point of the body, ``pad`` the seat pad (the seat's mass), ``seat`` the pad where
    the model has a seat and the seat point otherwise (the evaluation point), ``com`` the body's centre
    of mass. Shape (len(rows), n)."""
    T = np.asarray(model.T, dtype=float)
    base = T[1] + model.params.seat_offset_m * T[0]
    pad = None
    if model.seat:
        pad = np.zeros(model.n)
        pad[-1] = 1.0
    out = []
    for r in rows:
        if r == "base":
            out.append(base)
        elif r == "com":
            out.append(T[1])
        elif r == "pad":
            if pad is None:
                raise ValueError("The output 'pad' needs a model with a seat (seat_mass_kg > 0).")
            out.append(pad)
        elif r == "seat":
            out.append(pad if pad is not None else base)
        else:
            raise ValueError(f"The output rows must be 'seat', 'base', 'pad' or 'com', got {r!r}.")
    return np.stack(out)


def static_tire_loads_n(p: HalfCarParams) -> tuple[float, float]:
    """Static front and rear tire loads (N): body weight split by the lever rule plus wheel weight."""
    return (static_tire_load_n(p.body_mass_kg, p.l_f, p.wheelbase_m, "front", p.front_wheel_mass_kg),
            static_tire_load_n(p.body_mass_kg, p.l_f, p.wheelbase_m, "rear", p.rear_wheel_mass_kg))


def static_tire_load_n(body_mass_kg, cog_behind_front_axle_m, wheelbase_m, position, wheel_mass_kg) -> float:
    """Static load of one tire (N): its axle's share of the body weight (lever rule) plus its wheel."""
    lf = float(cog_behind_front_axle_m)
    share = (wheelbase_m - lf) / wheelbase_m if position == "front" else lf / wheelbase_m
    return float(body_mass_kg * G * share + wheel_mass_kg * G)
