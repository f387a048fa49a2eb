"""The calibration record's parts: its parameters with their uncertainties, their correlation, and the
rides' time series and the seat's transmissibility for the report's figures (docs/outputs.md)."""

from __future__ import annotations

import math

import numpy as np

from forkride.ride import seat as seat_mod
from forkride.truck.parameters import FIELD_NAMES, SEAT_NAMES, UNITS
from forkride.truck.signals import bandpass


def parameters(values, conf, cov, free, notes, conf_seat, seat_fit=None, cov_tires=None, ranges=None,
               slopes=None) -> dict:
    """The record's parameters; ``notes`` each mount parameter's reason where the rides do not identify it
    (held at its configured value) or identify it only weakly (fitted, its configured value rejected).
    ``cov`` is the free parameters' whole covariance (log scale), ``cov_tires`` the tires' part of it
    (:mod:`forkride.truck.tirespread`): a fitted parameter's ``std_tires`` is the standard uncertainty that
    part alone gives. ``ranges`` holds, for a parameter the rides do not identify, the range they allow
    (:func:`forkride.truck.mountfit.fit_mounts`): the record's ``range``, which the ranking draws it over;
    ``slopes`` each fitted parameter's log response to it (the fit's ``slopes``): the record's
    ``log_response``, by the fitted parameters' record names, with which the ranking draws them."""
    out = {}
    free = free or []
    for f in values:
        name = FIELD_NAMES[f]
        v = float(values[f])
        std = std_tires = None
        if cov is not None and f in free:
            i = free.index(f)
            std = _std(v, cov[i, i])
            std_tires = _std(v, cov_tires[i, i]) if cov_tires is not None else None
        note = notes.get(f, "" if f in free else "configured")
        if not note and std_tires is not None and std > v:
            note = (f"the rides identify it on the tires' identified laws ({_rel(v, cov[i, i] - cov_tires[i, i])} "
                    f"uncertain), the tires' own uncertainty (in series) makes it {_rel(v, cov[i, i])}")
        span = (ranges or {}).get(f) if f not in free else None
        extra = {}
        if span is not None:
            follow = {g: [float(b) for b in bs] for g, bs in ((slopes or {}).get(f) or {}).items()}
            note = f"{note}; the ranking draws it log-uniform over {span[0]:.3g}-{span[1]:.3g}"
            moved = [f"{FIELD_NAMES[g]} (log slopes {b[0]:+.2f} below, {b[1]:+.2f} above)"
                     for g, b in follow.items() if max(abs(b[0]), abs(b[1])) >= 0.1]
            if moved:
                note = f"{note}, with {', '.join(moved)} following it"
            extra = {"range": [float(span[0]), float(span[1])],
                     "log_response": {FIELD_NAMES[g]: b for g, b in follow.items()}}
        out[name] = {"value": v, "std": std, "std_tires": std_tires, "configured": float(conf[f]),
                     "unit": UNITS[name], "identified": f in free, "note": note, **extra}
    if seat_fit is not None:
        for field, v, s in zip(seat_fit.names, seat_fit.values(), seat_fit.std):
            name = f"seat_{field}"
            c = None if conf_seat is None or name not in SEAT_NAMES[:2] else float(
                conf_seat.natural_frequency_hz if name.endswith("hz") else conf_seat.damping_ratio)
            out[name] = {"value": float(v), "std": float(s), "std_tires": 0.0, "configured": c,
                         "unit": UNITS[name], "identified": True, "note": ""}
    elif conf_seat is not None:
        for name in SEAT_NAMES[:2]:
            c = float(conf_seat.natural_frequency_hz if name.endswith("hz") else conf_seat.damping_ratio)
            out[name] = {"value": c, "std": None, "std_tires": None, "configured": c, "unit": UNITS[name],
                         "identified": False,
                         "note": "configured (vehicle.seat): no seat-pad channel"}
    # in the order the record's file lists them (its keys sorted): the correlation follows this order
    return dict(sorted(out.items()))


def tires_sensitivity(supplier: str, sigmas: dict, free, G) -> dict:
    """The record's ``tires_sensitivity``: the supplier whose tires were on the truck, their uncertainty as
    the ranking draws them, and each fitted parameter's log response to their log factors (``G`` of
    :func:`forkride.truck.tirespread.sensitivity`, in the order of ``factors``). The ranking draws the truck
    with that response to the same supplier's draws (:class:`forkride.compare.truckdraws.TruckDraws`)."""
    from forkride.truck.tirespread import FACTORS

    return {"supplier": supplier, "factors": list(FACTORS),
            "sigmas": {pos: {k: float(sigmas[pos].get(k) or 0.0) for k in ("sigma_k_rel", "sigma_c_rel", "correlation")}
                       for pos in ("front", "rear")},
            "log_response": {FIELD_NAMES[f]: [float(x) for x in G[i]] for i, f in enumerate(free)}}


def _rel(value: float, log_var: float) -> str:
    """A log-normal's standard deviation relative to its median, as text."""
    return f"{100 * _std(value, log_var) / value:.0f} %"


def _std(value: float, log_var: float) -> float:
    """The standard deviation of a log-normal of median ``value`` and log variance ``log_var``."""
    s = math.sqrt(max(float(log_var), 0.0))
    return value * math.sqrt(math.expm1(min(s, 5.0) ** 2))


def correlation(params, free, cov, seat_fit) -> list:
    """The parameters' correlation matrix, in the order of ``params`` (:func:`parameters`: the order of the
    record's file); ``cov`` the free mount parameters' (log scale, the order of ``free``), the seat's block
    from ``seat_fit``."""
    names = list(params)
    n = len(names)
    C = np.eye(n)
    fields = {v: k for k, v in FIELD_NAMES.items()}
    if cov is not None and len(free) > 1:
        std = np.sqrt(np.maximum(np.diag(cov), 1e-300))
        corr = cov / np.outer(std, std)
        for a, na in enumerate(names):
            for b, nb in enumerate(names):
                fa, fb = fields.get(na), fields.get(nb)
                if fa in free and fb in free:
                    C[a, b] = corr[free.index(fa), free.index(fb)]
    if seat_fit is not None:
        at = [names.index(f"seat_{n}") for n in seat_fit.names]
        cov = np.asarray(seat_fit.covariance) if seat_fit.covariance is not None else None
        if cov is None:
            C[at[0], at[1]] = C[at[1], at[0]] = seat_fit.correlation
        else:
            std = np.sqrt(np.maximum(np.diag(cov), 1e-300))
            C[np.ix_(at, at)] = np.clip(cov / np.outer(std, std), -1.0, 1.0)
            C[at, at] = 1.0
    return [[round(float(x), 6) for x in row] for row in C]


def series(rides, model, mounts) -> dict:
    """Time series (decimated to 200 Hz) of every ride over its window and the seat's transmissibility."""
    nt = max(r.nt for r in rides)
    res = model.run([r.load_case for r in rides], [r.speed for r in rides], [mounts] * len(rides), nt)
    step = max(int(round(model.fs / 200.0)), 1)
    out = {"rides": []}
    for n, r in enumerate(rides):
        lo, hi = r.window
        lo = max(lo - int(0.5 * model.fs), 0)
        mb = bandpass(res.base[n, :r.nt], model.fs)
        item = {"file": r.file, "load_case": r.load_case, "t0_s": lo / model.fs, "dt_s": step / model.fs,
                "measured_seat_base": bandpass(r.aligned(r.base), model.fs)[lo:hi:step].tolist(),
                "model_seat_base": mb[lo:hi:step].tolist()}
        if res.pad is not None:
            item["model_seat_pad"] = bandpass(res.pad[n, :r.nt], model.fs)[lo:hi:step].tolist()
        if r.pad is not None:
            item["measured_seat_pad"] = bandpass(r.aligned(r.pad), model.fs)[lo:hi:step].tolist()
        out["rides"].append(item)
    with_pad = [r for r in rides if r.pad is not None]
    if with_pad:
        est = seat_mod.h1_estimate([r.base for r in with_pad], [r.pad for r in with_pad], model.fs)
        keep = est["f_hz"] <= 20.0
        out["transmissibility"] = {"f_hz": est["f_hz"][keep].tolist(), "magnitude": np.abs(est["H"][keep]).tolist(),
                                   "phase_deg": np.degrees(np.angle(est["H"][keep])).tolist(),
                                   "coherence": est["coherence"][keep].tolist()}
    return out
