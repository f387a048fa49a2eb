"""Drop-test physics of a solid tire on its wheel and the drop-record synthesiser.

The wheel is a point mass ``m`` on a linear spring ``k`` and dashpot ``c`` (paper section 2, Fig. 1):
free flight (Eq. 1) alternates with contacts (Eq. 2) solved in closed form (Eq. 3). Two rules end a
contact:

- ``"push"`` (default, a tire that can only push, as the ranking model's tire): the contact ends where
  the tire force ``-(k x + c x')`` falls to zero, before the wheel is back at touch height; the wheel
  flies off from ``x_e = -c x'/k < 0`` and touches down again at ``x = 0`` with the speed
  ``sqrt(x'^2 + 2 g x_e)``;
- ``"paper"`` (the paper's Eq. 1-2): the contact lasts until the wheel centre returns to ``x = 0``,
  the tire pulling the wheel down (force ``-c x'``) just before.

The synthesiser passes that motion through what a piezoelectric accelerometer and its data logger do
(:mod:`forkride.identify.sensor`).

References
----------
.. [1] Riding comfort simulation and analysis of solid tire equipped forklift truck (seed paper),
   section 2, Eq. 1-7, Table 1.
.. [2] M. Nagurka, S. Huang, "A mass-spring-damper model of a bouncing ball", Int. J. Engng Ed. 22
   (2006) 393-401.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from forkride.contracts import STANDARD_GRAVITY, AccelerationRecord
from forkride.identify import sensor

#: Rebound speed below which the wheel is taken to be at rest, m/s. Flights of such rebounds last
#: 2 v / g < 0.2 ms, far below anything an accelerometer export resolves.
REST_SPEED_M_PER_S = 1e-3



def _check_tire(k_n_per_m, c_n_s_per_m, mass_kg):
    if not k_n_per_m > 0:
        raise ValueError("The parameter 'k_n_per_m' must be positive.")
    if not c_n_s_per_m >= 0:
        raise ValueError("The parameter 'c_n_s_per_m' cannot be negative.")
    if not mass_kg > 0:
        raise ValueError("The parameter 'mass_kg' must be positive.")
    zeta = c_n_s_per_m / (2.0 * np.sqrt(k_n_per_m * mass_kg))
    if zeta >= 1.0:
        raise ValueError(f"Damping ratio {zeta:.3g} >= 1: an overdamped tire does not bounce.")


def natural_frequency_hz(k_n_per_m, mass_kg):
    """Undamped natural frequency ``sqrt(k / m) / (2 pi)`` in Hz."""
    return float(np.sqrt(k_n_per_m / mass_kg) / (2.0 * np.pi))


def contact_state(tau_s, v0_m_per_s, k_n_per_m, c_n_s_per_m, mass_kg):
    """Position and velocity during a contact, paper Eq. 3 and its derivative.

    Parameters
    ----------
    tau_s : array_like
        Time since touchdown, s.
    v0_m_per_s : array_like
        Touchdown speed (positive, downward motion), m/s; broadcast against ``tau_s``.
    k_n_per_m, c_n_s_per_m, mass_kg : float
        Tire stiffness (N/m), damping (N s/m) and dropped mass (kg).

    Returns
    -------
    x, v : ndarray, or float for scalar ``tau_s`` and ``v0_m_per_s``
        Height of the wheel centre above first touch (m, negative in contact) and its velocity (m/s).

    Notes
    -----
    With ``sigma = c / 2m``, ``omega_d = sqrt(k/m - sigma^2)`` and ``delta = m g / k`` (Eq. 3)::

        x = exp(-sigma t) [delta cos(omega_d t) + (sigma delta - v0) / omega_d sin(omega_d t)] - delta

    Scalars (the root finders' thousands of calls in a fit) are evaluated with :mod:`math`, the same
    expressions without numpy's per-call overhead.
    """
    if isinstance(tau_s, (float, int)) and isinstance(v0_m_per_s, (float, int)):  # np.float64 too
        xp, tau, v0 = math, float(tau_s), float(v0_m_per_s)
    else:
        xp, tau, v0 = np, np.asarray(tau_s, dtype=float), np.asarray(v0_m_per_s, dtype=float)
    sigma = c_n_s_per_m / (2.0 * mass_kg)
    omega_d = xp.sqrt(k_n_per_m / mass_kg - sigma**2)
    delta = mass_kg * STANDARD_GRAVITY / k_n_per_m
    a_cos = delta
    b_sin = (sigma * delta - v0) / omega_d
    e = xp.exp(-sigma * tau)
    cs, sn = xp.cos(omega_d * tau), xp.sin(omega_d * tau)
    x = e * (a_cos * cs + b_sin * sn) - delta
    v = e * ((omega_d * b_sin - sigma * a_cos) * cs - (sigma * b_sin + omega_d * a_cos) * sn)
    return x, v


#: The end-of-contact rules (module docstring).
RULES = ("push", "paper")


def _end_function(x, v, k_n_per_m, c_n_s_per_m, rule):
    """Non-negative where a contact is over: ``k x + c x'`` (the force's negative) or ``x``."""
    if rule == "push":
        return k_n_per_m * x + c_n_s_per_m * v
    if rule == "paper":
        return x
    raise ValueError(f"The parameter 'rule' must be one of {RULES}, got {rule!r}.")


def contact_time(v0_m_per_s, k_n_per_m, c_n_s_per_m, mass_kg, rule="push"):
    """Duration of one contact: until the force falls to zero (``rule="push"``) or x returns to 0
    (``rule="paper"``).

    Parameters
    ----------
    v0_m_per_s : float
        Touchdown speed, m/s (>= 0).
    k_n_per_m, c_n_s_per_m, mass_kg : float
        Tire stiffness, damping and dropped mass.

    rule : {"push", "paper"}
        End-of-contact rule (module docstring).

    Returns
    -------
    float
        Contact time in s, or ``inf`` if the contact never ends (the wheel comes to rest).

    Notes
    -----
    Without gravity the paper's contact lasts ``pi / omega_d``, which Eq. 5-6 assume; with gravity the
    wheel oscillates about ``-m g / k`` and spends longer below ``x = 0``, more so at low speed. A tire
    that can only push lets the wheel go earlier, where ``k x + c x' = 0``.
    """
    _check_tire(k_n_per_m, c_n_s_per_m, mass_kg)
    sigma = c_n_s_per_m / (2.0 * mass_kg)
    omega_d = np.sqrt(k_n_per_m / mass_kg - sigma**2)
    # The first end, if any, happens within one damped period: later maxima are lower.
    tau = np.linspace(0.0, 2.0 * np.pi / omega_d, 257)[1:]
    x, v = contact_state(tau, v0_m_per_s, k_n_per_m, c_n_s_per_m, mass_kg)
    up = np.nonzero(_end_function(x, v, k_n_per_m, c_n_s_per_m, rule) >= 0.0)[0]
    if len(up) == 0:
        return float("inf")
    i = int(up[0])
    lo = tau[i - 1] if i > 0 else tau[0] * 1e-6
    if i == 0:
        return float(tau[0])

    def f(s):
        xs, vs = contact_state(s, v0_m_per_s, k_n_per_m, c_n_s_per_m, mass_kg)
        return float(_end_function(xs, vs, k_n_per_m, c_n_s_per_m, rule))

    from scipy.optimize import brentq
    return float(brentq(f, lo, tau[i], xtol=1e-13, rtol=1e-13))


def restitution(v0_m_per_s, k_n_per_m, c_n_s_per_m, mass_kg, rule="push"):
    """Coefficient of restitution ``|v1 / v0|`` of one contact, paper Eq. 4, with gravity.

    ``v1`` is the speed at the end of the contact (``rule`` as :func:`contact_time`). Returns 0 if the
    wheel does not leave the ground.
    """
    dt = contact_time(v0_m_per_s, k_n_per_m, c_n_s_per_m, mass_kg, rule)
    if not np.isfinite(dt) or v0_m_per_s <= 0:
        return 0.0
    _, v1 = contact_state(dt, v0_m_per_s, k_n_per_m, c_n_s_per_m, mass_kg)
    return float(abs(v1) / v0_m_per_s)


def flight_after(x_lift_m, v_lift_m_per_s):
    """Flight from lift-off at height ``x_e <= 0`` (above first touch, m) with upward speed ``v1``.

    Returns
    -------
    flight_time_s, v_next_m_per_s : float
        Time to the next touchdown at ``x = 0`` and the speed there: ``v_next = sqrt(v1^2 + 2 g x_e)``,
        ``t_f = (v1 + v_next) / g``. ``(inf, 0)`` if the wheel does not rise to touch height.
    """
    g = STANDARD_GRAVITY
    s = v_lift_m_per_s**2 + 2.0 * g * x_lift_m
    if not v_lift_m_per_s > 0 or s <= 0:
        return float("inf"), 0.0
    v_next = math.sqrt(s)
    return (v_lift_m_per_s + v_next) / g, v_next


def bounce_cycle(v0_m_per_s, k_n_per_m, c_n_s_per_m, mass_kg, rule="push"):
    """One contact and the flight after it, from a touchdown at ``v0`` (m/s).

    Returns
    -------
    dict
        ``contact_time_s``, ``v_lift_m_per_s`` (upward speed at the end of contact),
        ``x_lift_m`` (height there, <= 0), ``flight_time_s`` (to the next touchdown),
        ``v_next_m_per_s``; infinite times and zero speeds if the wheel comes to rest. A wheel whose
        lift-off speed is below ``2 c g / k`` would be caught again by the tire below touch height
        (the candidate force turns positive while still compressed): it is taken to be at rest.
    """
    dt = contact_time(v0_m_per_s, k_n_per_m, c_n_s_per_m, mass_kg, rule)
    rest = {"contact_time_s": float("inf"), "v_lift_m_per_s": 0.0, "x_lift_m": 0.0,
            "flight_time_s": float("inf"), "v_next_m_per_s": 0.0}
    if not np.isfinite(dt):
        return rest
    x1, v1 = (float(q) for q in contact_state(dt, v0_m_per_s, k_n_per_m, c_n_s_per_m, mass_kg))
    x1 = min(x1, 0.0) if rule == "push" else 0.0
    if rule == "push" and v1 <= 2.0 * c_n_s_per_m * STANDARD_GRAVITY / k_n_per_m:
        return {**rest, "contact_time_s": dt}
    tf, vn = flight_after(x1, v1)
    return {"contact_time_s": dt, "v_lift_m_per_s": v1, "x_lift_m": x1, "flight_time_s": tf,
            "v_next_m_per_s": vn}


def restitution_no_gravity(k_n_per_m, c_n_s_per_m, mass_kg):
    """Restitution without gravity, paper Eq. 5 with ``dT = pi / omega_d``.

    ``eps = exp(-pi zeta / sqrt(1 - zeta^2))``, ``zeta = c / (2 sqrt(k m))``.
    """
    _check_tire(k_n_per_m, c_n_s_per_m, mass_kg)
    zeta = c_n_s_per_m / (2.0 * np.sqrt(k_n_per_m * mass_kg))
    return float(np.exp(-np.pi * zeta / np.sqrt(1.0 - zeta**2)))


@dataclass(frozen=True)
class DropKinematics:
    """Event list of one drop: every contact's touchdown time and speed, duration and rebound.

    The last contact has ``contact_time_s = inf``: the wheel stays on the ground (at rest).
    ``x_lift`` is the height above first touch at each lift-off (0 under the paper's rule).
    """

    k: float
    c: float
    mass: float
    t_release: float
    t_touch: np.ndarray
    v_touch: np.ndarray
    contact_time_s: np.ndarray
    v_rebound: np.ndarray
    x_lift: np.ndarray | None = None
    rule: str = "push"

    @property
    def n_bounces(self) -> int:
        """Number of contacts the wheel leaves again (rebounds)."""
        return int(np.sum(np.isfinite(self.contact_time_s)))


def simulate_kinematics(k_n_per_m, c_n_s_per_m, mass_kg, drop_height_m, *, t_release_s=0.0,
                        max_impacts=10_000, rule="push"):
    """Flight and contact sequence of a tire released from rest (paper Eq. 1-3).

    Parameters
    ----------
    k_n_per_m, c_n_s_per_m, mass_kg : float
        Tire stiffness, damping and dropped mass.
    drop_height_m : float
        Height of the lowest point of the tire above the ground at release, m.
    t_release_s : float
        Time of release, s.
    max_impacts : int
        Safety bound on the number of contacts.
    rule : {"push", "paper"}
        End-of-contact rule (module docstring).

    Returns
    -------
    DropKinematics
    """
    _check_tire(k_n_per_m, c_n_s_per_m, mass_kg)
    if not drop_height_m > 0:
        raise ValueError("The parameter 'drop_height_m' must be positive.")
    g = STANDARD_GRAVITY
    t = t_release_s + np.sqrt(2.0 * drop_height_m / g)
    v = np.sqrt(2.0 * g * drop_height_m)
    tt, vt, dts, vr, xl = [], [], [], [], []
    for _ in range(max_impacts):
        tt.append(t)
        vt.append(v)
        cyc = bounce_cycle(v, k_n_per_m, c_n_s_per_m, mass_kg, rule) if v > REST_SPEED_M_PER_S else None
        if cyc is None or not np.isfinite(cyc["flight_time_s"]):
            # at rest: the last contact lasts for ever (a push-only lift-off too slow to reach touch
            # height is caught again at once: held on the ground)
            dts.append(np.inf)
            vr.append(0.0)
            xl.append(0.0)
            break
        dts.append(cyc["contact_time_s"])
        vr.append(cyc["v_lift_m_per_s"])
        xl.append(cyc["x_lift_m"])
        t = t + cyc["contact_time_s"] + cyc["flight_time_s"]
        v = cyc["v_next_m_per_s"]
    else:  # pragma: no cover - only for absurd parameters
        dts[-1] = np.inf
    return DropKinematics(float(k_n_per_m), float(c_n_s_per_m), float(mass_kg), float(t_release_s),
                          np.array(tt), np.array(vt), np.array(dts), np.array(vr), np.array(xl), rule)


def velocity(t_s, kin: DropKinematics):
    """Vertical velocity of the wheel centre at times ``t_s`` (m/s, up positive).

    Held at rest before release, free fall (Eq. 1) between contacts, Eq. 3 in contact.
    """
    t = np.asarray(t_s, dtype=float)
    g = STANDARD_GRAVITY
    out = np.zeros_like(t)
    i = np.searchsorted(kin.t_touch, t, side="right") - 1
    falling = (i < 0) & (t > kin.t_release)
    out[falling] = -g * (t[falling] - kin.t_release)
    ii = np.clip(i, 0, None)
    tau = t - kin.t_touch[ii]
    in_contact = (i >= 0) & (tau < kin.contact_time_s[ii])
    if np.any(in_contact):
        _, v = contact_state(tau[in_contact], kin.v_touch[ii[in_contact]], kin.k, kin.c, kin.mass)
        out[in_contact] = v
    flying = (i >= 0) & ~in_contact
    if np.any(flying):
        j = ii[flying]
        out[flying] = kin.v_rebound[j] - g * (tau[flying] - kin.contact_time_s[j])
    return out


def specific_force(t_s, kin: DropKinematics):
    """Specific force ``x'' + g`` the accelerometer senses at ``t_s``, m/s^2 (unsampled).

    ``g`` while held, 0 in free flight, ``-(c x' + k x) / m`` in contact (Eq. 2).
    """
    t = np.asarray(t_s, dtype=float)
    out = np.where(t < kin.t_release, STANDARD_GRAVITY, 0.0)
    i = np.searchsorted(kin.t_touch, t, side="right") - 1
    ii = np.clip(i, 0, None)
    tau = t - kin.t_touch[ii]
    in_contact = (i >= 0) & (tau < kin.contact_time_s[ii])
    x, v = contact_state(tau[in_contact], kin.v_touch[ii[in_contact]], kin.k, kin.c, kin.mass)
    out[in_contact] = -(kin.c * v + kin.k * x) / kin.mass
    return out


def sampled_specific_force(t_s, fs_hz, kin: DropKinematics):
    """Specific force of the drop ``kin`` averaged over each sample interval, m/s^2
    (:func:`forkride.identify.sensor.sampled_specific_force`)."""
    return sensor.sampled_specific_force(t_s, fs_hz, lambda tt: velocity(tt, kin))


def synthesise(k_n_per_m, c_n_s_per_m, mass_kg, drop_height_m, *, fs_hz=25600, duration_s=2.5,
               noise_rms=0.0, highpass_hz=0.7, units="m/s^2", pre_trigger_s=0.05, seed=0,
               source="synthetic", rule="push") -> AccelerationRecord:
    """Synthesise the accelerometer record of one drop test.

    Parameters
    ----------
    k_n_per_m, c_n_s_per_m, mass_kg : float
        Tire stiffness (N/m), damping (N s/m), dropped mass incl. wheel (kg); paper Table 1 gives
        2.053e6, 2497, 58.1 (front) and 1.570e6, 1661, 30.0 (rear).
    drop_height_m : float
        Lowest point of the tire above the ground at release, m (paper: 0.25).
    fs_hz : float
        Sample rate, Hz.
    duration_s : float
        Record length, s.
    noise_rms : float
        White measurement noise, m/s^2 r.m.s.
    highpass_hz : float or None
        Corner of the AC coupling (first order), Hz; None or 0 for DC coupling. B&K LAN-XI offers
        0.7 Hz among others (UNCONFIRMED default, see the domain notes).
    units : {"m/s^2", "g", "mm/s^2"}
        Unit the record claims to have been exported in (values stay in m/s^2).
    pre_trigger_s : float
        Time from the start of the record to the release, s.
    seed : int
        Seed of the noise generator.
    source : str
        Recorded as the record's source.
    rule : {"push", "paper"}
        End-of-contact rule (module docstring): a tire that can only push, or the paper's.

    Returns
    -------
    AccelerationRecord
        ``fmt = "synthetic"``; ``meta`` holds the true parameters.
    """
    if not fs_hz > 0 or not duration_s > 0:
        raise ValueError("The parameters 'fs_hz' and 'duration_s' must be positive.")
    kin = simulate_kinematics(k_n_per_m, c_n_s_per_m, mass_kg, drop_height_m, t_release_s=pre_trigger_s,
                              rule=rule)
    meta = {"k_n_per_m": repr(float(k_n_per_m)), "c_n_s_per_m": repr(float(c_n_s_per_m)),
            "mass_kg": repr(float(mass_kg)), "drop_height_m": repr(float(drop_height_m)),
            "highpass_hz": repr(highpass_hz), "noise_rms": repr(float(noise_rms)),
            "t_release_s": repr(float(pre_trigger_s)), "seed": str(seed), "contact_rule": rule}
    return sensor.record_from_velocity(lambda tt: velocity(tt, kin), fs_hz=fs_hz, duration_s=duration_s,
                                noise_rms=noise_rms, highpass_hz=highpass_hz, units=units, seed=seed,
                                source=source, meta=meta)
