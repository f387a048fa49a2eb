"""Unilateral-contact solver against independent references: the linear solver, solve_ivp with events
written from the equations of motion, and the energy balance of a bouncing wheel."""

from pathlib import Path

import numpy as np
import pytest
import scipy.integrate
import scipy.optimize
import yaml

from forkride.ride import contact
from forkride.ride import halfcar, modal
from forkride.evaluate import iso2631
from forkride.ride import solvers

CFG = yaml.safe_load((Path(__file__).resolve().parents[1] / "config.yaml").read_text())
TIRES = CFG["reference_tires"]
G = halfcar.G
WHEEL = dict(m=58.1, k=2.05e6, c=2497.0, h0=0.25)


def truck(case="loaded", k_scale=1.0, c_scale=1.0):
    p = halfcar.params_from_config(CFG["vehicle"], case, TIRES["front"], TIRES["rear"])
    p = p.with_tires(k_wf=p.k_wf * k_scale, k_wr=p.k_wr * k_scale, c_wf=p.c_wf * c_scale, c_wr=p.c_wr * c_scale)
    return halfcar.four_dof(p)


def bar_road(t, t_front, delay, speed, height=0.0045, width=0.025, ramp=0.002):
    """Flat bar (trapezoid: ramps of ``ramp`` m, total width ``width``) under the front and rear wheel."""
    def one(tt):
        x = (tt - t_front) * speed
        return height * np.clip(np.minimum(x, width - x) / ramp, 0.0, 1.0)
    return np.vstack([one(t), one(t - delay)])


def right_slope(r, fs):
    """Slope of the interval [t_k, t_k+1] (last sample: slope of the last interval)."""
    rd = np.diff(r, axis=-1) * fs
    return np.concatenate([rd, rd[..., -1:]], axis=-1)


def ivp_reference(M, C0, K0, W, k, c, P, r, fs, q0, qd0, outputs):
    """solve_ivp (Radau, events) on M q'' + C0 q' + K0 q = W^T (F - P), unilateral Kelvin-Voigt tires.

    The FOH road is integrated interval by interval between the samples where its slope changes;
    each contact change is an event after which the integration restarts in the new configuration.
    Returns q'' rows ``outputs`` and tire forces at the samples (right limits) and the state.
    """
    n, m = M.shape[0], W.shape[0]
    nt = r.shape[1]
    t = np.arange(nt) / fs
    rd = right_slope(r, fs)
    Minv = np.linalg.inv(M)

    def road(tt, kseg):
        return r[:, kseg] + (tt - t[kseg]) * rd[:, kseg], rd[:, kseg]

    def forces(s, rr, rrd):
        d = P / k + rr - W @ s[:n]
        dd = rrd - W @ s[n:]
        return d, k * d + c * dd

    def rhs_cfg(sig, kseg):
        def f(tt, s):
            rr, rrd = road(tt, kseg)
            _, fc = forces(s, rr, rrd)
            F = np.where(sig, fc, 0.0)
            return np.concatenate([s[n:], Minv @ (W.T @ (F - P) - C0 @ s[n:] - K0 @ s[:n])])
        return f

    def state_rule(s, kseg, tt):
        rr, rrd = road(tt, kseg)
        d, fc = forces(s, rr, rrd)
        return (d > 0) & (fc > 0)

    breaks = list(np.flatnonzero(np.any(np.abs(np.diff(rd[:, :-1], axis=1)) > 0, axis=0)) + 1) + [nt - 1]
    s = np.concatenate([q0, qd0]).astype(float)
    S = np.empty((2 * n, nt))
    A = np.empty((outputs.shape[0], nt))
    Fo = np.empty((m, nt))
    ka = 0
    switches = 0
    sig = state_rule(s, 0, 0.0)
    for kb in breaks:
        ta, tb = t[ka], t[kb]
        if ka > 0:
            new = state_rule(s, ka, ta)
            switches += int((new != sig).sum())
            sig = new
        while True:
            events = []
            for w in range(m):
                def ev(tt, y, w=w):
                    rr, rrd = road(tt, ka)
                    d, fc = forces(y, rr, rrd)
                    return min(k[w] * d[w], fc[w])
                ev.terminal = True
                ev.direction = -1.0 if sig[w] else 1.0
                events.append(ev)
            sol = scipy.integrate.solve_ivp(rhs_cfg(sig.copy(), ka), (ta, tb), s, method="Radau", rtol=1e-10,
                                            atol=1e-14, events=events, dense_output=True)
            t_end = sol.t[-1]
            idx = np.flatnonzero((t >= ta) & (t < t_end) & (np.arange(nt) < kb))
            idx = idx[idx >= ka]
            if idx.size:
                Y = sol.sol(t[idx])
                S[:, idx] = Y
                for j, kk in enumerate(idx):
                    f = rhs_cfg(sig, ka)(t[kk], Y[:, j])
                    A[:, kk] = outputs @ f[n:]
                    rr, rrd = road(t[kk], ka)
                    Fo[:, kk] = np.where(sig, forces(Y[:, j], rr, rrd)[1], 0.0)
            s = sol.y[:, -1]
            if sol.status == 1:
                w = next(i for i, te in enumerate(sol.t_events) if te.size)
                sig = sig.copy()
                sig[w] = ~sig[w]
                switches += 1
                ta = t_end
                continue
            break
        ka = kb
    # last sample
    sig_last = state_rule(s, nt - 1, t[-1])
    f = rhs_cfg(sig_last, nt - 1)(t[-1], s)
    S[:, -1] = s
    A[:, -1] = outputs @ f[n:]
    Fo[:, -1] = np.where(sig_last, forces(s, r[:, -1], rd[:, -1])[1], 0.0)
    return {"acc": A, "force": Fo, "q": S[:n], "qd": S[n:], "switches": switches}


def metrics(a, fs):
    ev = iso2631.evaluate(a, fs)
    return np.array([ev["a_w_m_s2"], ev["vdv_m_s175"], np.max(np.abs(a))])


def seat_rows(p):
    d = p.seat_offset_m
    return np.array([[d, 1.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]])  # seat, body CoM


def wheel_model():
    w = WHEEL
    return contact.ContactModel(M=[[[w["m"]]]], C0=[[[0.0]]], K0=[[[0.0]]], W=[[[1.0]]], k=[[w["k"]]],
                                c=[[w["c"]]], static_load=[[w["m"] * G]])


def test_from_halfcar_rebuilds_the_linear_model():
    for mdl in (truck(), halfcar.rigid_mount(truck().params)):
        cm = contact.from_halfcar([mdl])
        W, k, c = cm.W[0], cm.k[0], cm.c[0]
        np.testing.assert_allclose(cm.K0[0] + W.T @ np.diag(k) @ W, mdl.K, rtol=1e-12, atol=1e-6)
        np.testing.assert_allclose(cm.C0[0] + W.T @ np.diag(c) @ W, mdl.C, rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(cm.static_load[0], halfcar.static_tire_loads_n(mdl.params), rtol=1e-14)


@pytest.mark.parametrize("rigid", [False, True])
def test_linear_limit_equals_from_rest_sampled(rigid):
    p = truck("unloaded").params
    mdl = halfcar.rigid_mount(p) if rigid else halfcar.four_dof(p)
    fs = 2000.0
    t = np.arange(6000) / fs
    delay = p.wheelbase_m / 0.92
    r = np.vstack([1e-3 * np.exp(-((t - 0.3) / 0.03) ** 2), 1e-3 * np.exp(-((t - 0.3 - delay) / 0.03) ** 2)])
    r[:, 0] = 0.0
    res = contact.simulate(contact.from_halfcar([mdl]), r[None], fs, outputs=mdl.T[None], keep_states=True)
    ref = solvers.from_rest_sampled(mdl, r, fs, hold="foh", rd=right_slope(r, fs))
    assert res.n_switches[0] == 0 and res.off_fraction[0] == 0.0 and res.in_contact.all()
    x = mdl.T @ res.q[0]
    assert np.abs(x - ref["x"]).max() <= 1e-9 * np.abs(ref["x"]).max()
    assert np.abs(res.acc[0] - ref["xdd"]).max() <= 1e-9 * np.abs(ref["xdd"]).max()
    dyn = res.force[0] - res.force[0, :, :1]
    tf = modal.outputs(p, ref["x"], ref["xd"], ref["xdd"], r, right_slope(r, fs))
    ref_f = np.vstack([tf["tire_force_front"], tf["tire_force_rear"]])
    assert np.abs(dyn - ref_f).max() <= 1e-9 * np.abs(ref_f).max()


def test_truck_over_a_bar_matches_solve_ivp_with_events():
    mdl = truck("loaded", k_scale=1.5, c_scale=0.6)
    p = mdl.params
    fs, speed = 2000.0, 0.9
    t = np.arange(int(3.0 * fs)) / fs
    r = bar_road(t, 0.3, p.wheelbase_m / speed, speed)
    cm = contact.from_halfcar([mdl])
    rows = seat_rows(p)
    res = contact.simulate(cm, r[None], fs, outputs=rows[None], keep_states=True)
    ref = ivp_reference(cm.M[0], cm.C0[0], cm.K0[0], cm.W[0], cm.k[0], cm.c[0], cm.static_load[0], r, fs,
                        np.zeros(4), np.zeros(4), rows)
    off_rear = ~res.in_contact[0, 1]
    assert off_rear.sum() > 10, "the rear wheel must lift off in this case"
    assert res.n_switches[0] == ref["switches"] >= 2
    np.testing.assert_array_equal(res.in_contact[0], ref["force"] > 0)
    for i in range(2):
        got, want = metrics(res.acc[0, i], fs), metrics(ref["acc"][i], fs)
        np.testing.assert_allclose(got, want, rtol=1e-3)
    np.testing.assert_allclose(res.q[0], ref["q"], rtol=0, atol=1e-4 * np.abs(ref["q"]).max())


def test_dropped_wheel_matches_solve_ivp_and_settles():
    w = WHEEL
    P = w["m"] * G
    fs, nt = 2000.0, 5000
    q0 = np.array([P / w["k"] + w["h0"]])
    res = contact.simulate(wheel_model(), np.zeros((1, 1, nt)), fs, q0=q0[None], keep_states=True)
    ref = ivp_reference(np.array([[w["m"]]]), np.zeros((1, 1)), np.zeros((1, 1)), np.ones((1, 1)),
                        np.array([w["k"]]), np.array([w["c"]]), np.array([P]), np.zeros((1, nt)), fs,
                        q0, np.zeros(1), np.ones((1, 1)))
    touchdowns = np.sum(np.diff(res.in_contact[0, 0].astype(int)) == 1)
    assert touchdowns >= 4
    assert res.n_switches[0] == ref["switches"]
    np.testing.assert_allclose(metrics(res.acc[0, 0], fs), metrics(ref["acc"][0], fs), rtol=1e-3)
    # settles at the static deflection (q = 0), in contact with the static load
    assert res.in_contact[0, 0, -200:].all()
    assert abs(res.q[0, 0, -1]) < 1e-3 * P / w["k"]
    np.testing.assert_allclose(res.force[0, 0, -1], P, rtol=1e-3)


def _contact_motion(u0, v0, tau):
    """Closed form in contact on a flat floor: m u'' + c u' + k u = 0 (u = q from static equilibrium)."""
    w = WHEEL
    a = w["c"] / (2 * w["m"])
    wn2 = w["k"] / w["m"]
    wd = np.sqrt(wn2 - a * a)
    e = np.exp(-a * tau)
    u = e * (u0 * np.cos(wd * tau) + (v0 + a * u0) / wd * np.sin(wd * tau))
    v = e * (v0 * np.cos(wd * tau) - (wn2 * u0 + a * v0) / wd * np.sin(wd * tau))
    return u, v


def test_energy_balance_of_the_free_bounce():
    """m g h0 = integral of c d'^2 in contact + the spring energy k d^2 / 2 still in the tire at each
    separation (the force falls to zero at d > 0 when the damper cancels the spring; a massless tire
    then relaxes at once) + the final kinetic, potential and elastic energy."""
    w = WHEEL
    m_, k_, c_, h0 = w["m"], w["k"], w["c"], w["h0"]
    P = m_ * G
    fs, nt = 2000.0, 5000
    h = 1.0 / fs
    q0 = P / k_ + h0
    res = contact.simulate(wheel_model(), np.zeros((1, 1, nt)), fs, q0=[[q0]], keep_states=True)
    q, v, on = res.q[0, 0], res.qd[0, 0], res.in_contact[0, 0]
    xg, wg = np.polynomial.legendre.leggauss(30)

    def dissipated(u0, v0, T):  # integral of c v^2 over [0, T] of the contact motion
        if T <= 0:
            return 0.0
        tau = 0.5 * T * (xg + 1)
        return 0.5 * T * np.sum(wg * c_ * _contact_motion(u0, v0, tau)[1] ** 2)

    def sep_force(u0, v0, tau):  # tire force k d + c d' with d = P/k - u
        u, vv = _contact_motion(u0, v0, tau)
        return k_ * (P / k_ - u) - c_ * vv

    D = 0.0
    released = 0.0
    separations = 0
    for kk in range(nt - 1):
        if on[kk]:
            T = h
            if not on[kk + 1]:
                T = scipy.optimize.brentq(lambda s: sep_force(q[kk], v[kk], s), 0.0, h, xtol=1e-18)
                d_sep = P / k_ - _contact_motion(q[kk], v[kk], T)[0]
                released += 0.5 * k_ * d_sep**2
                separations += 1
            D += dissipated(q[kk], v[kk], T)
        elif on[kk + 1]:  # touchdown in flight: q(s) = q_k + v_k s - g s^2 / 2 = P / k
            s = (v[kk] + np.sqrt(v[kk] ** 2 + 2 * G * (q[kk] - P / k_))) / G
            D += dissipated(P / k_, v[kk] - G * s, h - s)
    assert separations >= 4 and on[-1]
    d_end = P / k_ - q[-1]
    E_end = 0.5 * m_ * v[-1] ** 2 + m_ * G * (q[-1] - P / k_) + 0.5 * k_ * d_end**2
    assert abs(m_ * G * h0 - (D + released + E_end)) <= 1e-6 * m_ * G * h0
    assert D > 0.9 * m_ * G * h0


def test_batch_equals_runs_one_by_one_and_is_deterministic():
    fs, speed = 2000.0, 0.9
    models = [truck("loaded", k_scale=s, c_scale=cs) for s, cs in ((1.5, 0.6), (1.0, 1.0), (0.8, 1.3))]
    p = models[0].params
    t = np.arange(int(2.5 * fs)) / fs
    r = bar_road(t, 0.2, p.wheelbase_m / speed, speed)
    cm = contact.from_halfcar(models)
    rows = seat_rows(p)[None]
    batch = contact.simulate(cm, r[None], fs, outputs=rows)
    again = contact.simulate(cm, r[None], fs, outputs=rows)
    for name in ("acc", "force", "in_contact", "off_fraction", "n_switches"):
        np.testing.assert_array_equal(getattr(batch, name), getattr(again, name))
    assert batch.n_switches[0] > 0
    for i, mdl in enumerate(models):
        one = contact.simulate(contact.from_halfcar([mdl]), r[None], fs, outputs=rows)
        for name in ("acc", "force"):
            a, b = getattr(batch, name)[i], getattr(one, name)[0]
            assert np.abs(a - b).max() <= 1e-12 * np.abs(b).max()
        np.testing.assert_array_equal(batch.in_contact[i], one.in_contact[0])
        assert batch.n_switches[i] == one.n_switches[0]


def test_batch_over_a_table_of_floors_equals_runs_one_by_one():
    """Runs over different floors (a table of floors and a row per run, as the test track gives them)."""
    fs = 2000.0
    models = [truck("loaded", k_scale=s, c_scale=cs) for s, cs in ((1.5, 0.6), (1.0, 1.0), (0.8, 1.3), (1.2, 0.9))]
    p = models[0].params
    t = np.arange(int(2.5 * fs)) / fs
    floors = np.stack([bar_road(t, 0.2, p.wheelbase_m / 0.9, 0.9), bar_road(t, 0.5, p.wheelbase_m / 1.1, 1.1)])
    road = np.array([0, 1, 1, 0])
    rows = seat_rows(p)[None]
    window = np.array([[0, t.size], [1000, 4000], [0, 2000], [500, 4500]])
    batch = contact.simulate(contact.from_halfcar(models), floors, fs, road=road, outputs=rows, window=window)
    again = contact.simulate(contact.from_halfcar(models), floors[road], fs, outputs=rows, window=window)
    for i, mdl in enumerate(models):
        one = contact.simulate(contact.from_halfcar([mdl]), floors[road[i]][None], fs, outputs=rows)
        for res in (batch, again):
            assert np.abs(res.acc[i] - one.acc[0]).max() <= 1e-12 * np.abs(one.acc[0]).max()
            np.testing.assert_array_equal(res.in_contact[i], one.in_contact[0])
            assert res.n_switches[i] == one.n_switches[0]
            lo, hi = window[i]
            off = ~one.in_contact[0, :, lo:hi].all(axis=0)
            assert res.off_fraction[i] == pytest.approx(off.mean(), abs=1e-15)
            np.testing.assert_allclose(res.force_max[i], one.force[0, :, lo:hi].max(axis=1), rtol=1e-12)
    assert batch.n_switches.max() > 0 and batch.off_fraction.max() > 0
    short = contact.simulate(contact.from_halfcar(models), floors, fs, road=road, outputs=rows, window=window,
                             histories=False)
    assert short.force is None and short.in_contact is None
    np.testing.assert_array_equal(short.acc, batch.acc)
    np.testing.assert_array_equal(short.off_fraction, batch.off_fraction)


def test_runs_proven_in_contact_match_the_checked_path(monkeypatch):
    """All-on runs on a flat floor that the modal bound keeps in contact skip the check and get their outputs
    in closed form: the same trajectory, switches and contact states as the checked path, the same outputs
    to rounding, with and without histories."""
    from forkride.ride.contact import free, rounds

    fs, speed = 2000.0, 0.9
    models = [truck("loaded", k_scale=s, c_scale=cs) for s, cs in ((1.5, 0.6), (1.0, 1.0), (0.8, 1.3), (0.6, 1.5))]
    p = models[0].params
    t = np.arange(int(3.0 * fs)) / fs
    r = np.maximum(bar_road(t, 0.2, p.wheelbase_m / speed, speed), bar_road(t, 1.6, p.wheelbase_m / speed, speed))
    cm = contact.from_halfcar(models)
    rows = seat_rows(p)[None]
    window = np.array([[0, t.size], [1000, 5000], [0, 2000], [500, 5500]])
    calls = []
    free_group = rounds.free_group
    monkeypatch.setattr(rounds, "free_group", lambda a, idx, *args: calls.append(idx.size) or
                        free_group(a, idx, *args))
    fast = contact.simulate(cm, r[None], fs, outputs=rows, window=window, keep_states=True)
    short = contact.simulate(cm, r[None], fs, outputs=rows, window=window, histories=False)
    assert sum(calls) > 2 * len(models) * t.size / 100 / 3  # most of the flat chunks of every run
    monkeypatch.setattr(free, "MARGIN", np.inf)  # no run is proven: every one is checked
    calls.clear()
    checked = contact.simulate(cm, r[None], fs, outputs=rows, window=window, keep_states=True)
    assert not calls and checked.n_switches.max() > 0
    for res in (fast, short):
        np.testing.assert_array_equal(res.n_switches, checked.n_switches)
        np.testing.assert_array_equal(res.off_fraction, checked.off_fraction)
        np.testing.assert_allclose(res.force_max, checked.force_max, rtol=1e-13)
        scale = np.abs(checked.acc).max(axis=2, keepdims=True)
        assert np.abs(res.acc - checked.acc).max(axis=2, keepdims=True).max() <= 1e-12 * scale.min()
    np.testing.assert_array_equal(short.acc, fast.acc)
    np.testing.assert_array_equal(fast.in_contact, checked.in_contact)
    for name in ("q", "qd", "force"):
        a, b = getattr(fast, name), getattr(checked, name)
        assert np.abs(a - b).max() <= 1e-12 * np.abs(b).max()


@pytest.mark.parametrize("reps", [1, 20])  # one slice per run, or the masked write of many runs
def test_write_segment_broadcasts_values_constant_over_the_samples(reps):
    """Runs starting at different samples, values given per sample, per run, or one for all the runs."""
    from forkride.ride.contact.chunk import write_segment
    m, Lc, j0 = 2, 10, 2
    rel = np.tile([0, 3, 5], reps)
    S = rel.size
    B = S + 2
    idx = np.random.default_rng(0).permutation(B)[:S]
    vals = [np.arange(S * m * (Lc - j0), dtype=float).reshape(S, m, Lc - j0),  # per sample
            np.arange(S * m, dtype=float).reshape(S, m, 1),  # per run
            np.array([[[7.0], [8.0]]])]  # for all
    arrs = [np.full((B, m, Lc), -1.0) for _ in vals]
    write_segment([(arr, 0, v) for arr, v in zip(arrs, vals)], idx, rel, j0, Lc, B)
    for arr, v in zip(arrs, vals):
        for i, (b, r) in enumerate(zip(idx, rel)):
            want = np.broadcast_to(v[i if v.shape[0] > 1 else 0], (m, Lc - j0))[:, r:]
            np.testing.assert_array_equal(arr[b, :, j0 + r:], want)
            assert np.all(arr[b, :, :j0 + r] == -1.0)



def test_flat_floor_closed_form_equals_stepping(monkeypatch):
    """Runs off the floor (or with one tire off) on a flat stretch are propagated in closed form from the
    powers of their one-step transitions: the same switches and, to rounding, the same outputs as stepping
    the transition sample by sample."""
    from forkride.ride.contact import chunk, rounds

    fs, speed = 2000.0, 0.9
    models = [truck("loaded", k_scale=s, c_scale=cs) for s, cs in ((1.5, 0.6), (1.0, 1.0), (0.6, 1.5))]
    p = models[0].params
    t = np.arange(int(3.0 * fs)) / fs
    r = np.maximum(bar_road(t, 0.2, p.wheelbase_m / speed, speed), bar_road(t, 1.6, p.wheelbase_m / speed, speed))
    cm = contact.from_halfcar(models)
    rows = seat_rows(p)[None]
    calls = []
    flat = rounds.propagate_flat
    monkeypatch.setattr(rounds, "propagate_flat", lambda fp, idx, *args: calls.append(idx.size) or
                        flat(fp, idx, *args))
    closed = contact.simulate(cm, r[None], fs, outputs=rows, keep_states=True)
    assert len(calls) > 10

    def stepped(fp, idx, ci, st, x0, Lc, O_rows):
        U = np.zeros((1, Lc + 1, 2 * fp.sysm.m + 1))
        U[..., -1] = 1.0  # r = r' = 0
        return chunk.propagate_general(fp.sysm, idx, ci, st, x0, U, None, Lc, O_rows)

    monkeypatch.setattr(rounds, "propagate_flat", stepped)
    ref = contact.simulate(cm, r[None], fs, outputs=rows, keep_states=True)
    assert ref.n_switches.max() > 0
    np.testing.assert_array_equal(closed.n_switches, ref.n_switches)
    np.testing.assert_array_equal(closed.in_contact, ref.in_contact)
    for name in ("acc", "q", "qd", "force"):
        a, b = getattr(closed, name), getattr(ref, name)
        assert np.abs(a - b).max() <= 1e-9 * np.abs(b).max(), name
