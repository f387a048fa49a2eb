"""One ride of the test-track truth over the track, from rest, by ``solve_ivp`` with contact events.

The truck and its seat are :mod:`forkride.truck.testtrack.model`'s (``M q'' + C0 q' + K0 q = W^T (F - P)``);
the tires ride their laws: ``F_w = sigma_w f_w(d_w, d_w')``, ``d_w = d_s,w + r_w - x_w``, where ``f_w`` is
the tire's law before the push-only clip (``K d^n + C d^p d'`` of :class:`forkride.tirelaw.TireLaw`, or any
law with ``unclipped_force``, ``spring_force`` and ``static_deflection_m`` such as
:class:`forkride.tirelaw.SpringDashpot`), ``d_s,w`` its deflection under the static load ``P_w``, and the
contact state ``sigma`` flips where ``g = min(K sd^n, K sd^n + C |d|^p d')`` crosses zero
(``sd^n = sign(d) |d|^n``). The equations are integrated by ``scipy.integrate.solve_ivp`` (DOP853, tight
tolerances) with a terminal event at every contact switch.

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

import numpy as np
import scipy.integrate
import scipy.interpolate

from forkride.ride import halfcar, track
from forkride.tirelaw import TireLaw
from forkride.truck.testtrack.model import SeatTruth, coupled_model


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
