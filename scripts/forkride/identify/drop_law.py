"""Drop test of a tire with any contact law (:class:`forkride.tirelaw.TireLaw`), and its record.

The wheel (mass ``m``) is released from rest with the tire's lowest point ``h0`` above the floor. In
contact its compression ``d`` (m, positive loaded) obeys ``m d'' = m g - F(d, d')`` with the push-only
law ``F = max(0, K d^n + C d^p d')``; in flight ``d'' = g``. A contact starts at ``d = 0`` (closing) and
ends where the force falls to zero; a slow lift-off may be caught again while ``d > 0`` (the candidate
force turning positive), the rule of the ranking model's tire. Integrated by
:func:`scipy.integrate.solve_ivp` (DOP853, tight tolerances) with events at every switch: an
integration independent of the fits' own fixed-step scheme, so that the fits can be tested against it.
"""

from __future__ import annotations

import numpy as np

from forkride.contracts import STANDARD_GRAVITY
from forkride.identify import bounce, sensor
from forkride.tirelaw import TireLaw

__all__ = ["simulate_drop", "synthesise_law"]

#: Rebound speed below which the wheel is taken to be at rest, m/s (as the linear synthesiser).
REST_SPEED_M_PER_S = bounce.REST_SPEED_M_PER_S
#: Lift-off speed below which the wheel is caught again before it gets clear, m/s: flights under
#: 4 ms, bounces far below 1 % of the first impact's.
SLOW_LIFT_M_PER_S = 0.02


class DropMotion:
    """Piecewise motion of one drop: ``velocity(t)`` (m/s, up positive) and its contact events.

    ``pieces``: ``(t_start, t_end, solution, d'_start)`` with the dense solution of ``[d, d']`` in
    contact, None in flight (``d'`` grows at ``g`` from ``d'_start``) or ``"rest"``.
    """

    def __init__(self, t_release, pieces, touchdowns, liftoffs, max_deflection):
        self.t_release = t_release
        self._pieces = pieces  # (t_start, t_end, dense solution of [d, d'] or None for free fall)
        self.t_touch = np.array([t for t, _ in touchdowns])
        self.v_touch = np.array([v for _, v in touchdowns])
        self.t_lift = np.array([t for t, _ in liftoffs])
        self.v_lift = np.array([v for _, v in liftoffs])
        self.max_deflection_m = np.array(max_deflection)

    def velocity(self, t_s):
        """Wheel-centre velocity (m/s, up positive) at ``t_s``: held at rest before the release."""
        t = np.asarray(t_s, dtype=float)
        out = np.zeros_like(t)
        for t0, t1, sol, d_dot0 in self._pieces:
            sel = (t >= t0) & (t < t1)
            if not np.any(sel) or isinstance(sol, str):  # at rest: 0
                continue
            out[sel] = -(sol(t[sel])[1] if sol is not None else d_dot0 + STANDARD_GRAVITY * (t[sel] - t0))
        return out


def simulate_drop(law: TireLaw, mass_kg: float, drop_height_m: float, *, t_release_s: float = 0.0,
                  t_end_s: float = 3.0, max_impacts: int = 200) -> DropMotion:
    """The motion of a dropped wheel on a tire of contact law ``law`` (module docstring).

    ``law`` may be any object with ``unclipped_force(d, d_dot)`` (the force before the push-only clip,
    N) and a stiffness scale ``K`` (a tire outside the law family, to test the identification on).

    Returns
    -------
    DropMotion
        Its ``velocity(t)``, touchdown times and speeds, lift-off times and speeds, and the largest
        compression of every contact.
    """
    from scipy.integrate import solve_ivp

    if not mass_kg > 0 or not drop_height_m > 0:
        raise ValueError("The parameters 'mass_kg' and 'drop_height_m' must be positive.")
    g, m = STANDARD_GRAVITY, float(mass_kg)
    t = t_release_s + np.sqrt(2.0 * drop_height_m / g)
    d, w = 0.0, float(np.sqrt(2.0 * g * drop_height_m))  # compression and its rate (closing positive)
    pieces = [(t_release_s, t, None, 0.0)]
    touch, lift, dmax = [], [], []

    def candidate(d, w):
        return float(law.unclipped_force(d, w))

    def rhs(_, y):  # in contact from d = 0 closing: a dashpot's force jumps at touchdown
        f = candidate(y[0], y[1]) if y[0] > 0 or (y[0] == 0 and y[1] > 0) else 0.0
        return [y[1], g - max(f, 0.0) / m]

    def ends(_, y):  # the candidate force (the contact's end), or the compression at touch height
        return min(candidate(y[0], y[1]), y[0] * law.K)
    ends.terminal, ends.direction = True, -1

    for _ in range(max_impacts):
        if t >= t_end_s or w <= REST_SPEED_M_PER_S:
            break
        touch.append((t, w))
        sol = solve_ivp(rhs, (t, t_end_s), [d, w], method="DOP853", events=ends, dense_output=True,
                        rtol=1e-11, atol=[1e-13, 1e-10], first_step=1e-7)
        dmax.append(float(np.max(sol.y[0])))
        if not sol.t_events[0].size:
            pieces.append((t, np.inf, sol.sol, 0.0))  # the contact lasts to the end of the record
            return DropMotion(t_release_s, pieces, touch, lift, dmax)
        t1 = float(sol.t_events[0][0])
        d, w = (float(q) for q in sol.y_events[0][0])
        pieces.append((t, t1, sol.sol, 0.0))
        lift.append((t1, -w))
        # flight: the wheel rises at -w from compression d >= 0 and touches down again at d = 0 with
        # the speed sqrt(w^2 - 2 g d); a lift-off too slow to get clear (below SLOW_LIFT_M_PER_S) is
        # caught again by the tire at once: the wheel is taken to be at rest
        s = w * w - 2.0 * g * max(d, 0.0)
        if s <= 0 or -w <= SLOW_LIFT_M_PER_S:
            pieces.append((t1, np.inf, "rest", 0.0))
            break
        v_next = float(np.sqrt(s))
        tf = (-w + v_next) / g
        pieces.append((t1, t1 + tf, None, w))
        t, d, w = t1 + tf, 0.0, v_next
    return DropMotion(t_release_s, pieces, touch, lift, dmax)


def synthesise_law(law: TireLaw, mass_kg: float, drop_height_m: float, *, fs_hz=25600, duration_s=1.4,
                   noise_rms=0.0, highpass_hz=0.7, units="m/s^2", pre_trigger_s=0.05, seed=0,
                   source="synthetic"):
    """The accelerometer record of a drop of a tire with contact law ``law``.

    The same sensor chain as :func:`forkride.identify.bounce.synthesise` (sample averaging, AC
    coupling, noise, 24-bit quantisation); ``meta`` holds the true law. After the last bounce the
    wheel is held at rest (the specific force is then ``g``, not modelled in detail).
    """
    motion = simulate_drop(law, mass_kg, drop_height_m, t_release_s=pre_trigger_s,
                           t_end_s=pre_trigger_s + duration_s + 1.0)

    def velocity(tt):
        return motion.velocity(tt)

    meta = {"law": repr(law.as_dict()), "mass_kg": repr(float(mass_kg)),
            "drop_height_m": repr(float(drop_height_m)), "highpass_hz": repr(highpass_hz),
            "noise_rms": repr(float(noise_rms)), "t_release_s": repr(float(pre_trigger_s)), "seed": str(seed),
            "contact_rule": "push"}
    return sensor.record_from_velocity(velocity, fs_hz=fs_hz, duration_s=duration_s, noise_rms=noise_rms,
                                       highpass_hz=highpass_hz, units=units, seed=seed, source=source,
                                       meta=meta)
