"""The three tire-identification methods, each from a segmented drop record.

- :func:`paper_method`: the seed paper's Eq. 5-7 from the contact time and the number of bounces;
- :func:`impacts_method`: restitution from successive flight times and per-impact contact times,
  matched to the exact contact model (gravity, end-of-contact rule x = 0) by robust least squares;
- :func:`waveform_method`: nonlinear least squares of the modelled sensor signal against the
  measured one over the first impacts, insensitive to the AC-coupled baseline.

All take and return SI units.
"""

from __future__ import annotations

import numpy as np

from forkride.contracts import STANDARD_GRAVITY
from forkride.identify import bounce, sensor

#: Two-sided 95 % normal quantile for the confidence intervals.
Z95 = 1.959963984540054
#: Impacts whose positive lobe is below this fraction of the first are left out of the fits:
#: their edges and flight times are too uncertain against noise and baseline.
MIN_PEAK_FRACTION = 0.10
#: Most impacts used by the waveform fit: the first ones carry nearly all the information.
WAVEFORM_MAX_IMPACTS = 6
#: Margins of the waveform windows around each contact, s.
WAVEFORM_MARGIN_S = 1.5e-3
#: Assumed relative uncertainty of the stated drop height (enters the first impact only).
DROP_HEIGHT_REL_SD = 0.04


def eq5_damping(eps, contact_time_s, mass_kg):
    """Damping from restitution and contact time, paper Eq. 5 solved for c: ``c = -2 m ln(eps) / dT``."""
    return float(-2.0 * mass_kg * np.log(eps) / contact_time_s)


def eq6_stiffness(eps, contact_time_s, mass_kg):
    """Stiffness, paper Eq. 6: ``k = m (pi / dT)^2 [1 + (ln eps / pi)^2]``."""
    return float(mass_kg * (np.pi / contact_time_s) ** 2 * (1.0 + (np.log(eps) / np.pi) ** 2))


def eq7_restitution(contact_time_s, n_bounces, drop_height_m):
    """Restitution from contact time and bounce count: paper Eq. 7 solved for eps.

    ``dT = eps^n sqrt(h0 / g (pi^2 + ln^2 eps))``; the right side grows monotonically from 0 to
    ``pi sqrt(h0 / g)`` on (0, 1), so the root is unique when it exists.

    Raises
    ------
    ValueError
        If no eps in (0, 1) satisfies Eq. 7 for these values.
    """
    n = float(n_bounces)

    def f(eps):
        return eps**n * np.sqrt(drop_height_m / STANDARD_GRAVITY * (np.pi**2 + np.log(eps) ** 2)) \
            - contact_time_s

    lo, hi = 1e-12, 1.0 - 1e-12
    if f(lo) * f(hi) > 0:
        raise ValueError(f"Eq. 7 has no solution for dT = {contact_time_s:.4g} s, n = {n_bounces}, "
                         f"h0 = {drop_height_m:.4g} m.")
    from scipy.optimize import brentq
    return float(brentq(f, lo, hi, xtol=1e-14))


def paper_method(impacts, mass_kg, drop_height_m):
    """The seed paper's identification (section 2, Eq. 5-7), as published.

    ``dT`` is the contact time of the first impact (the paper assumes all are equal; the first is
    the best resolved) and ``n`` the number of impacts found. Eq. 7 gives eps, Eq. 5 c, Eq. 6 k.
    """
    dt = impacts[0]["contact_time_s"]
    n = len(impacts)
    eps = eq7_restitution(dt, n, drop_height_m)
    # n is a count that depends on where the last, smallest bounce is still seen: show what one
    # bounce more or less does to the result
    spread = {}
    for nn in (n - 1, n + 1):
        try:
            e = eq7_restitution(dt, nn, drop_height_m) if nn >= 1 else float("nan")
        except ValueError:
            e = float("nan")
        spread[nn] = (eq6_stiffness(e, dt, mass_kg), eq5_damping(e, dt, mass_kg)) if np.isfinite(e) \
            else (float("nan"), float("nan"))
    return {"k": eq6_stiffness(eps, dt, mass_kg), "c": eq5_damping(eps, dt, mass_kg), "eps": eps,
            "contact_time_s": dt, "n_bounces": n,
            "k_n_minus_1": spread[n - 1][0], "k_n_plus_1": spread[n + 1][0],
            "c_n_minus_1": spread[n - 1][1], "c_n_plus_1": spread[n + 1][1],
            "assumptions": "Eq. 7: bouncing stops when the rebound height eps^2n h0 reaches m g / k"}


def _usable(impacts):
    """Indices of impacts with a measured rebound whose next touchdown is well resolved."""
    p0 = impacts[0]["peak_m_per_s2"]
    out = []
    for i, imp in enumerate(impacts[:-1]):
        if imp["flight_time_s"] is None or imp["flight_time_s"] <= 0:
            break
        if imp["peak_m_per_s2"] < MIN_PEAK_FRACTION * p0 or impacts[i + 1]["peak_m_per_s2"] < MIN_PEAK_FRACTION * p0:
            break
        out.append(i)
    return out


def impacts_method(impacts, mass_kg, drop_height_m, fs_hz):
    """Stiffness and damping from contact and flight times per impact, with the exact contact model.

    The tire can only push (:func:`forkride.identify.bounce.bounce_cycle`): each contact ends where the
    force falls to zero, the wheel lifts off slightly below touch height with speed ``v1`` and touches
    down again after the flight ``t_f = (v1 + v_next) / g``. The first touchdown speed is
    ``sqrt(2 g h0)``; each later one follows from the measured flight time before it,
    ``v_next = g t_f - v1``. One (k, c) is fitted to every impact's contact time and flight time by
    least squares with a soft-L1 loss, each residual scaled by its timing uncertainty (half a sample
    at each edge; the first flight also carries the drop height's uncertainty). ``eps`` reports the
    apparent restitution ``g t_f,i / 2 v_i``.
    """
    use = _usable(impacts)
    if not use:
        raise ValueError("no impact with a measured rebound")
    g = STANDARD_GRAVITY
    sig_t = np.sqrt(2.0) * 0.5 / fs_hz / np.sqrt(3.0)  # two edges, each uniform within one sample
    tf = np.array([impacts[i]["flight_time_s"] for i in use])
    dts = np.array([impacts[i]["contact_time_s"] for i in use])
    v_first = np.sqrt(2.0 * g * drop_height_m)
    s_tf = np.full(len(use), sig_t)
    s_tf[0] = np.hypot(sig_t, tf[0] * 0.5 * DROP_HEIGHT_REL_SD)
    # apparent restitution of each impact with the symmetric-flight speeds (start values, report)
    v_sym = np.concatenate([[v_first], 0.5 * g * tf[:-1]])
    eps = 0.5 * g * tf / v_sym
    e0 = float(np.clip(np.median(eps), 0.05, 0.98))
    k0 = eq6_stiffness(e0, dts[0], mass_kg)
    c0 = eq5_damping(e0, dts[0], mass_kg)

    def resid(p):
        k, c = np.exp(p)
        mt, mf = np.empty(len(use)), np.empty(len(use))
        v = v_first
        try:
            for j in range(len(use)):
                cyc = bounce.bounce_cycle(v, k, c, mass_kg)
                mt[j], mf[j] = cyc["contact_time_s"], cyc["flight_time_s"]
                v = max(g * tf[j] - cyc["v_lift_m_per_s"], 1e-3)
        except ValueError:  # overdamped trial point
            return np.full(2 * len(use), 1e3)
        mt = np.where(np.isfinite(mt), mt, 10.0 * dts)
        mf = np.where(np.isfinite(mf), mf, 0.0)
        return np.concatenate([(mt - dts) / sig_t, (mf - tf) / s_tf])

    from scipy.optimize import least_squares
    sol = least_squares(resid, np.log([k0, c0]), loss="soft_l1", f_scale=3.0, x_scale=1.0,
                        diff_step=1e-7, xtol=1e-12, ftol=1e-12)
    k, c = map(float, np.exp(sol.x))
    if c >= 2.0 * np.sqrt(k * mass_kg):
        # the residuals are a constant plateau where a trial tire is overdamped: a fit ending there
        # has run away from the impacts (a tire whose restitution and contact time follow no linear law)
        raise ValueError(f"the flight-time fit ran to an overdamped tire (k {k:.3g} N/m, c {c:.3g} N s/m)")
    return {"k": k, "c": c, "eps": float(np.median(eps)), "eps_per_impact": eps.tolist(),
            "contact_time_s": float(dts[0]), "contact_time_per_impact_s": dts.tolist(),
            "n_bounces": len(impacts), "n_used": len(use), "converged": bool(sol.success)}


# --------------------------------------------------------------------------------------------- #
# waveform


def _liftoff(v0, k, c, m):
    """Contact time of a tire that can only push (``k x + c x' = 0``) by Newton's method; NaN if none.

    Started from the paper rule's ``pi / omega_d`` less the lead ``c / k`` of the zero force over
    ``x = 0``; falls back on the bracketing root finder where Newton's step is not safe.
    """
    sigma = c / (2.0 * m)
    wd = np.sqrt(k / m - sigma**2)
    tau = np.pi / wd - c / k
    g = STANDARD_GRAVITY
    for _ in range(8):
        x, v = bounce.contact_state(tau, v0, k, c, m)
        h = k * x + c * v
        dh = k * v - c * g - c / m * h  # d/dt (k x + c x') with x'' = -h/m - g
        if not (v > 1e-9 * v0 and dh > 0):  # not rising through the zero force here
            return float(bounce.contact_time(v0, k, c, m))
        step = float(h / dh)
        tau -= step
        if abs(step) < 1e-12:
            break
    return float(tau)


def _single_contact_velocity(t, t0, v0, k, c, m):
    """Velocity around one contact: falling at ``v0`` into touchdown at ``t0``, flying off after."""
    g = STANDARD_GRAVITY
    tau = t - t0
    out = -v0 - g * tau
    dt = _liftoff(v0, k, c, m)
    inc = (tau >= 0) & (tau < dt) if np.isfinite(dt) else tau >= 0
    _, v = bounce.contact_state(tau[inc], v0, k, c, m)
    out[inc] = v
    if np.isfinite(dt):
        v1 = float(bounce.contact_state(dt, v0, k, c, m)[1])
        after = tau >= dt
        out[after] = v1 - g * (tau[after] - dt)
    return out


def unmodelled_highpass_bound_hz(highpass_hz):
    """Largest corner (Hz) the waveform fit may attribute to coupling it does not model.

    A nuisance term must not take up model error: bounded by what the record says of its sensor.
    With the AC-coupling corner read from the pre-trigger free fall, half a hertz plus half that
    corner (the free-fall estimate is good to a few per cent); without it (no free fall in the
    record, or DC coupling), 2 Hz, above the 0.5-1 Hz corners of the accelerometer chains in use.
    """
    if highpass_hz is None or not np.isfinite(highpass_hz):
        return 2.0
    return 0.5 + 0.5 * float(highpass_hz)


def fit_windows(record, impacts):
    """The windows the waveform fits use: one around each of the first strong impacts.

    Returns
    -------
    idx : list of int
        The impacts fitted (at most :data:`WAVEFORM_MAX_IMPACTS`, each at least
        :data:`MIN_PEAK_FRACTION` of the first).
    wins : list of tuple
        Per window ``(t, y, edges, tc, q0)``: sample times, measured values, sample edges, the
        window's centre time and an orthonormal basis of the baseline terms 1, t, t^2.
    """
    fs = float(record.fs)
    t_all = np.asarray(record.t, dtype=float)
    y_all = np.asarray(record.a, dtype=float)
    p0 = impacts[0]["peak_m_per_s2"]
    idx = [i for i in range(min(len(impacts) - 1, WAVEFORM_MAX_IMPACTS))
           if impacts[i]["peak_m_per_s2"] >= MIN_PEAK_FRACTION * p0]
    if not idx:
        raise ValueError("no impact strong enough for the waveform fit")
    margin = int(WAVEFORM_MARGIN_S * fs)
    wins = []
    for i in idx:
        lo = impacts[i]["i0"] - margin
        hi = impacts[i]["i1"] + margin
        if i > 0:
            lo = max(lo, (impacts[i - 1]["i1"] + impacts[i]["i0"]) // 2)
        if i + 1 < len(impacts):
            hi = min(hi, (impacts[i]["i1"] + impacts[i + 1]["i0"]) // 2)
        lo, hi = max(lo, 0), min(hi, len(y_all))
        t = t_all[lo:hi]
        edges = np.concatenate([t - 0.5 / fs, t[-1:] + 0.5 / fs])
        tc = 0.5 * (t[0] + t[-1])
        u = (t - tc) * fs * 1e-3
        # orthonormal basis of the fixed baseline terms 1, t, t^2, factored once per window
        q0 = np.linalg.qr(np.column_stack([np.ones_like(u), u, u * u]))[0]
        wins.append((t, y_all[lo:hi], edges, tc, q0))
    return idx, wins


def project_baseline(r, w, q0, bw_max):
    """Variable projection of one window's residual ``r = y - s``: the baseline terms of ``q0`` and
    the running integral ``w`` of the model with its coefficient clipped to ``+-bw_max`` (rad/s).
    ``r`` and ``w`` may hold one row per model (along the last axis: the window's samples).

    Returns the residual left and the coefficient of ``w`` (one per row).
    """
    r = r - (r @ q0) @ q0.T
    w0 = w - (w @ q0) @ q0.T
    ww = np.einsum("...i,...i->...", w0, w0)
    rw = np.einsum("...i,...i->...", w0, r)
    b_w = np.clip(np.divide(rw, ww, out=np.zeros_like(rw), where=ww > 0), -bw_max, bw_max)
    left = r - b_w[..., None] * w0
    return (left, float(b_w)) if np.ndim(b_w) == 0 else (left, b_w)


def waveform_method(record, impacts, mass_kg, k0, c0, v0_list, highpass_hz=None,
                    unmodelled_bound_hz=None):
    """Least-squares fit of the modelled sensor signal over the first impacts.

    Model per window around impact ``i``: the sample-averaged specific force of one contact
    (paper Eq. 2-3, ending where the force falls to zero: the tire can only push) with touchdown
    time ``t0_i`` and speed ``v_i`` free, shared k and c, passed through the first-order high-pass
    of the sensor chain (corner ``highpass_hz``, e.g. from the free fall; none if None or 0), plus
    ``b0 + b1 t + b2 t^2 + b3 W(t)`` with ``W`` the running integral of the modelled specific force.
    The linear terms (eliminated by variable projection) take the baseline the window inherits (a
    decaying exponential for a first-order coupling) and, to first order, any coupling the filter
    does not model: a high-pass of corner ``w_c`` subtracts ``w_c W`` from a pulse. ``-b3 / 2 pi``
    is thus the corner left unmodelled; it is bounded to ``+-unmodelled_bound_hz`` (default
    :func:`unmodelled_highpass_bound_hz` of ``highpass_hz``), so that it cannot absorb model error.

    Returns
    -------
    dict
        k, c, 95 % CIs (from the Jacobian at the solution) and the correlation of ln k and ln c
        (``kc_correlation``), eps and contact time of the first impact at its fitted speed, NRMSE
        (r.m.s. residual / range of the fitted samples), fitted touchdown times and speeds, high-pass
        estimate.
    """
    fs = float(record.fs)
    idx, wins = fit_windows(record, impacts)
    nw = len(wins)
    bw_max = 2.0 * np.pi * float(unmodelled_highpass_bound_hz(highpass_hz) if unmodelled_bound_hz is None
                                 else unmodelled_bound_hz)
    t0_init = np.array([impacts[i]["start_s"] for i in idx])
    v_init = np.array([v0_list[i] for i in idx])
    g = STANDARD_GRAVITY

    def model(p):
        k, c = np.exp(p[0]), np.exp(p[1])
        out = []
        for j, (t, y, edges, tc, q0) in enumerate(wins):
            t0 = t0_init[j] + p[2 + j] / fs
            v0 = v_init[j] * np.exp(p[2 + nw + j])
            ve = _single_contact_velocity(edges, t0, v0, k, c, mass_kg)
            s = np.diff(ve) * fs + g
            w = ve[1:] + g * (edges[1:] - tc)
            if highpass_hz:  # the window starts in flight (s = 0): a zero filter state is exact
                s = sensor.highpass(s, highpass_hz, fs)
            out.append(project_baseline(y - s, w, q0, bw_max))
        return out

    def resid(p):
        try:
            return np.concatenate([r for r, _ in model(p)])
        except (ValueError, FloatingPointError):
            return np.full(sum(len(win[0]) for win in wins), 1e6)

    x0 = np.concatenate([np.log([k0, c0]), np.zeros(nw), np.zeros(nw)])
    # Levenberg-Marquardt (MINPACK, QR-based): for a tall Jacobian of ~1e4 x 14 it is much
    # cheaper per iteration than the SVD of the trust-region solver
    from scipy.optimize import least_squares
    sol = least_squares(resid, x0, method="lm", x_scale="jac", diff_step=1e-4, xtol=1e-8, ftol=1e-12,
                        max_nfev=60 * len(x0))
    # diff_step 1e-4 rather than ~1e-8: the sampled model is only piecewise smooth in the
    # touchdown times (a kink wherever an edge crosses a sample boundary), and tiny steps let
    # the finite-difference Jacobian stall the solver short of the minimum. xtol 1e-8 (relative
    # change of the scaled parameters, about 1e-7 of k and c, far inside their CIs): at a minimum
    # on such a kink the steps shrink without the cost settling, and a tighter xtol made the
    # solver creep there to its evaluation limit (hundreds of evaluations for changes of a few
    # thousandths of the CI).
    parts = model(sol.x)
    r = np.concatenate([q for q, _ in parts])
    y_fit = np.concatenate([win[1] for win in wins])
    n_obs, n_par = len(r), len(sol.x) + 4 * nw
    s2 = float(r @ r) / max(1, n_obs - n_par)
    # Jacobian for the covariance by forward differences at the solution, with steps far above
    # rounding (1e-4 in log k, log c, log v; 1e-3 sample in touchdown time): the solver's last
    # Jacobian can hold a stale zero column when a touchdown sits on a sample edge.
    steps = np.concatenate([[1e-4, 1e-4], np.full(nw, 1e-3), np.full(nw, 1e-4)])
    jac = np.empty((len(r), len(sol.x)))
    for j, h in enumerate(steps):
        e = np.zeros(len(sol.x))
        e[j] = h
        jac[:, j] = (resid(sol.x + e) - r) / h
    try:
        cov = s2 * np.linalg.inv(jac.T @ jac)
        sd = np.sqrt(np.clip(np.diag(cov)[:2], 0.0, None))
        rho = float(np.clip(cov[0, 1] / (sd[0] * sd[1]), -1.0, 1.0)) if np.all(sd > 0) else 0.0
    except np.linalg.LinAlgError:
        sd = np.array([np.inf, np.inf])
        rho = 0.0
    k, c = map(float, np.exp(sol.x[:2]))
    t0_fit = t0_init + sol.x[2:2 + nw] / fs
    v_fit = v_init * np.exp(sol.x[2 + nw:])
    # the W coefficient is taken after the baseline terms are projected out: for a corner far
    # below 1 / window length this is still the unmodelled -w_c to first order
    hp_est = float(np.median([-b for _, b in parts]) / (2.0 * np.pi))
    try:
        eps = bounce.restitution(v_fit[0], k, c, mass_kg)
        dt = bounce.contact_time(v_fit[0], k, c, mass_kg)
    except ValueError:
        eps, dt = float("nan"), float("nan")
    return {"k": k, "c": c,
            "k_ci95": [k * float(np.exp(-Z95 * sd[0])), k * float(np.exp(Z95 * sd[0]))],
            "c_ci95": [c * float(np.exp(-Z95 * sd[1])), c * float(np.exp(Z95 * sd[1]))],
            "kc_correlation": rho,
            "eps": eps, "contact_time_s": dt, "n_bounces": len(impacts), "n_used": nw,
            "nrmse": float(np.sqrt(np.mean(r**2)) / (np.max(y_fit) - np.min(y_fit))),
            "residual_rms_m_per_s2": float(np.sqrt(np.mean(r**2))),
            "touchdown_s": t0_fit.tolist(), "impact_speed_m_per_s": v_fit.tolist(),
            "highpass_hz_modelled": float(highpass_hz or 0.0),
            "highpass_hz_unmodelled": hp_est, "highpass_hz_unmodelled_bound": bw_max / (2.0 * np.pi),
            "converged": bool(sol.success),
            "n_evaluations": int(sol.nfev)}
