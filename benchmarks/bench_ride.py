"""Time the ride model's hot paths next to what a user would reach for instead.

1. A 20 s response from rest at 2 kHz (paper Eq. 16 input, 200 harmonics, unloaded truck):
   exact discretisation (matrix exponential, first-order hold, modal ``lfilter``) against
   ``scipy.signal.lsim`` (same hold) and ``scipy.integrate.solve_ivp`` (RK45, rtol 1e-8), each
   with its maximum error against the exact analytic solution (periodic part plus modal transient).
2. A 100 x 100 map of seat a_w over tire stiffness x damping: batched frequency-domain solve against
   lsim and solve_ivp per design point (a few points timed, the full map extrapolated).

Run: ``python benchmarks/bench_ride.py`` (numbers are measured in this run; ratios are what matter).
"""

from __future__ import annotations

import os

# The hot paths are many short products of small matrices; BLAS threads only add contention on a
# shared machine (the workflow pins one thread per job the same way).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import time  # noqa: E402
from pathlib import Path

import numpy as np  # noqa: E402
import scipy.integrate  # noqa: E402
import scipy.signal  # noqa: E402
import yaml  # noqa: E402

from forkride.ride import halfcar, modal
from forkride.evaluate import iso2631
from forkride.compare import parametric
from forkride.ride import road
from forkride.ride import solvers  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
CFG = yaml.safe_load((ROOT / "config.yaml").read_text())
TIRES = CFG["reference_tires"]


def best_of(fn, repeat=5):
    best = np.inf
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def xi_system(m):
    """``xi = [q, q' - M^-1 B_c r]``: displacement-only inputs, the form lsim needs."""
    Minv = np.linalg.inv(m.M)
    A, _ = modal.state_matrices(m)
    G = Minv @ m.b[:, :2]
    Bxi = np.vstack([G, Minv @ (m.b[:, 2:] - m.C @ G)])
    return A, Bxi, G


def body_acc_from_xi(m, A, Bxi, xi, r):
    return (A @ xi + Bxi @ r)[m.n + 1]


def ode_rhs(m, rd):
    """First-order right-hand side of M x'' + C x' + K x = b u(t) for the harmonic road (solve_ivp)."""
    n = m.n
    Minv = np.linalg.inv(m.M)
    w = rd.omegas
    P = rd.phasors()

    def rhs(tt, s):
        e = np.exp(1j * w * tt)
        rr = (P.T @ e).real + rd.mean_m
        rdot = ((1j * w[:, None] * P).T @ e).real
        return np.concatenate([s[n:], Minv @ (m.b @ np.concatenate([rdot, rr]) - m.C @ s[n:] - m.K @ s[:n])])

    return rhs


def response_from_rest(p, rd, fs=2000.0, duration=20.0):
    m = halfcar.four_dof(p)
    t = np.arange(int(round(duration * fs))) / fs
    exact = solvers.from_rest_harmonic(m, rd, t, rear_on_at_delay=False)
    ref = exact["xdd"][1]
    scale = np.abs(ref).max()
    r = exact["r"]

    t_ours, ours = best_of(lambda: solvers.from_rest_sampled(m, r, fs, hold="foh", rd=exact["rd"]), repeat=15)
    t_harm, _ = best_of(lambda: solvers.from_rest_harmonic(m, rd, t, rear_on_at_delay=False), repeat=2)

    A, Bxi, G = xi_system(m)
    sys = scipy.signal.StateSpace(A, Bxi, np.eye(2 * m.n), np.zeros((2 * m.n, 2)))
    t_lsim, (_, _, xl) = best_of(lambda: scipy.signal.lsim(sys, r.T, t, interp=True), repeat=2)
    lsim_acc = body_acc_from_xi(m, A, Bxi, xl.T, r)

    n = m.n
    rhs = ode_rhs(m, rd)

    r0 = (rd.phasors().sum(axis=0)).real + rd.mean_m
    s0 = np.concatenate([np.zeros(n), G @ r0])  # the switch-on step passes the damper impulse
    t0 = time.perf_counter()
    sol = scipy.integrate.solve_ivp(rhs, (0, t[-1]), s0, method="RK45", t_eval=t, rtol=1e-8, atol=1e-12)
    t_ivp = time.perf_counter() - t0
    ivp_acc = np.array([rhs(tt, s)[n + 1] for tt, s in zip(t, sol.y.T)])

    print(f"1. {duration:g} s from rest at {fs:g} Hz, Eq. 16 with {rd.harmonics} harmonics, unloaded, body CoM acc.")
    print(f"   {'method':44s} {'time':>10s} {'x ours':>8s} {'max err / max|a|':>17s}")
    rows = [
        ("exact discretisation, FOH, modal (ours)", t_ours, np.abs(ours["xdd"][1] - ref).max()),
        ("analytic harmonic + modal transient (ours)", t_harm, 0.0),
        ("scipy.signal.lsim (FOH)", t_lsim, np.abs(lsim_acc - ref).max()),
        ("solve_ivp RK45 rtol 1e-8", t_ivp, np.abs(ivp_acc - ref).max()),
    ]
    for name, tt, err in rows:
        print(f"   {name:44s} {tt * 1e3:8.1f} ms {tt / t_ours:8.1f} {err / scale:17.2e}")
    print(f"   ours vs lsim (same hold, same samples): {np.abs(ours['xdd'][1] - lsim_acc).max() / scale:.2e}"
          " -- the FOH error above is the sampled input's, not the solver's")
    ok = t_ours <= 0.020
    print(f"   target <= 20 ms: {'PASS' if ok else 'FAIL'} ({t_ours * 1e3:.1f} ms)")
    return ok


def map_a_w(p, rd, n=100):
    k = np.linspace(*CFG["parametric"]["map_k_range_n_per_m"], n)
    c = np.linspace(*CFG["parametric"]["map_c_range_n_s_per_m"], n)
    parametric.kc_map(p, rd, k[:2], c[:2])  # warm-up
    t_map, kc = best_of(lambda: parametric.kc_map(p, rd, k, c), repeat=3)
    t_solve, kc_solve = best_of(lambda: parametric.kc_map(p, rd, k, c, method="solve"), repeat=1)
    err_solve = np.abs(kc_solve["a_w_m_s2"] - kc["a_w_m_s2"]).max() / kc["a_w_m_s2"].max()

    fs, T, settle = 1000.0, 40.0, 20.0
    t = np.arange(int(T * fs)) / fs
    # interior points: at the lowest damping the from-rest transient outlasts any practical record
    idx = [(n // 2, n // 2), (n // 4, 3 * n // 4), (3 * n // 4, n // 4)]
    rk, rc = p.k_wr / p.k_wf, p.c_wr / p.c_wf
    errs = {"lsim": [], "ivp": []}
    times = {"lsim": 0.0, "ivp": 0.0}
    for count, (i, j) in enumerate(idx):
        q = p.with_tires(k_wf=k[i], k_wr=k[i] * rk, c_wf=c[j], c_wr=c[j] * rc)
        m = halfcar.four_dof(q)
        A, Bxi, G = xi_system(m)
        ss = solvers.steady_state(m, rd, t)
        r = ss["r"]
        sys = scipy.signal.StateSpace(A, Bxi, np.eye(2 * m.n), np.zeros((2 * m.n, 2)))
        t0 = time.perf_counter()
        _, _, xl = scipy.signal.lsim(sys, r.T, t, interp=True)
        acc = A @ xl.T + Bxi @ r
        seat = acc[m.n + 1] + q.seat_offset_m * acc[m.n]
        aw = iso2631.apply_weighting(seat, fs)
        a_lsim = np.sqrt(np.mean(aw[t > settle] ** 2))
        times["lsim"] += time.perf_counter() - t0
        n_ = m.n
        rhs = ode_rhs(m, rd)

        exact = kc["a_w_m_s2"][i, j]
        errs["lsim"].append(abs(a_lsim - exact) / exact)
        if count > 0:
            continue  # solve_ivp: one point is enough to show its cost
        t0 = time.perf_counter()
        s0 = np.concatenate([np.zeros(n_), G @ r[:, 0]])
        sol = scipy.integrate.solve_ivp(rhs, (0, t[-1]), s0, method="RK45", t_eval=t, rtol=1e-8, atol=1e-12)
        accs = np.array([rhs(tt, s)[n_:n_ + 2] for tt, s in zip(t, sol.y.T)]).T
        aw = iso2631.apply_weighting(accs[1] + q.seat_offset_m * accs[0], fs)
        a_ivp = np.sqrt(np.mean(aw[t > settle] ** 2))
        times["ivp"] += time.perf_counter() - t0
        errs["ivp"].append(abs(a_ivp - exact) / exact)
    npts = n * n
    print(f"2. {n} x {n} map of seat a_w (Wk) over tire k x c, unloaded, {rd.harmonics} harmonics")
    print(f"   {'method':44s} {'time':>10s} {'x ours':>8s} {'max rel err a_w':>17s}")
    print(f"   {'frequency domain, wheels condensed (ours)':44s} {t_map:8.2f} s  {1.0:8.1f} {'exact':>17s}")
    print(f"   {'frequency domain, batched linalg.solve':44s} {t_solve:8.2f} s  {t_solve / t_map:8.1f}"
          f" {err_solve:17.2e}")
    for key, name in (("lsim", "lsim from rest, 40 s, a_w of last 20 s"), ("ivp", "solve_ivp RK45, same")):
        pts = len(errs[key])
        full = times[key] / pts * npts
        print(f"   {name:44s} {full:8.0f} s  {full / t_map:8.0f} {max(errs[key]):17.2e}"
              f"   ({pts} point(s) timed, extrapolated)")
    ok = t_map <= 2.0
    print(f"   target <= 2 s: {'PASS' if ok else 'FAIL'} ({t_map:.2f} s)")
    return ok


def main() -> int:
    p = halfcar.params_from_config(CFG["vehicle"], "unloaded", TIRES["front"], TIRES["rear"])
    rd = road.eq16(int(CFG["road"]["harmonics"]))
    ok1 = response_from_rest(p, rd)
    ok2 = map_a_w(p, rd)
    return 0 if (ok1 and ok2) else 1


if __name__ == "__main__":
    raise SystemExit(main())
