"""The truck of a ranking run: the calibrated truck's Monte Carlo draws, and the configured seat.

Where the truck is calibrated (``results/truck/calibration.json``, :mod:`forkride.truck`), every draw of
the ranking (:func:`forkride.compare.robust.evaluate_supplier`) rides a draw of the truck,
:class:`TruckDraws`; otherwise the configured truck, with the configured seat (``vehicle.seat``,
:func:`seat_of`) coupled to its body where one is stated (:func:`with_seat`), or none.
"""

from __future__ import annotations

import math
import zlib

import numpy as np

from forkride.compare.uncertainty import draw_factors, supplier_seed
from forkride.study import Vehicle


#: The largest driver's share of a seat's suspended mass that a draw of the calibrated truck takes.
MAX_DRIVER_SHARE = 0.98


class TruckDraws:
    """The calibrated truck (``results/truck/calibration.json``) and its Monte Carlo draws.

    The mounts' and the seat's values are drawn log-normal about the calibrated values, with the
    calibration's standard uncertainties and correlation, from the truck's own stream (seed and the name
    ``truck``): every supplier's draw ``i`` rides the same truck, so that the truck's uncertainty is
    shared by all suppliers and cancels in their paired comparison. A parameter the rides do not
    identify keeps its configured value as the nominal and is drawn log-uniform over the range the rides
    allow (its ``range``, :func:`forkride.truck.mountfit.fit_mounts`), from a stream of its own (seed,
    ``truck`` and its name); a record without one keeps it at that value. The fitted parameters follow it
    along the rides' valley: each moves by its ``log_response`` to the held one times the held one's log
    draw (the others fitted again with it moved), so that a drawn truck fits the rides as the calibrated
    one does; their own spread about that is the calibration's, which holds the held ones at their values.

    The calibration's uncertainty holds the part of the tires the rides were driven on
    (``tires_sensitivity``, :mod:`forkride.truck.tirespread`): a tire identified stiff makes the fit find
    the mounts soft. That part is drawn from that supplier's own tire draws (its stream, as
    :func:`forkride.compare.robust.evaluate_supplier` draws them) through the calibration's log response
    to them, the rest from the truck's stream: the truck's spread is the calibration's for every supplier,
    and the supplier whose tires were on the truck rides, in each draw, the truck those tires would have
    given.
    """

    FIELDS = {"mount_k_front_n_per_m": "k_bf", "mount_k_rear_n_per_m": "k_br",
              "mount_c_front_n_s_per_m": "c_bf", "mount_c_rear_n_s_per_m": "c_br",
              "seat_natural_frequency_hz": "seat_natural_frequency_hz", "seat_damping_ratio": "seat_damping_ratio",
              "seat_cushion_frequency_hz": "seat_cushion_frequency_hz",
              "seat_cushion_damping_ratio": "seat_cushion_damping_ratio",
              "seat_driver_mass_fraction": "seat_driver_mass_fraction", "seat_suspended_mass_kg": "seat_mass_kg"}

    def __init__(self, calibration: dict, draws: int, seed: int):
        par = calibration["parameters"]
        names = list(par)
        sig = np.array([math.sqrt(math.log1p((par[n]["std"] / par[n]["value"]) ** 2))
                        if par[n].get("std") and par[n]["value"] > 0 else 0.0 for n in names])
        corr = np.asarray(calibration.get("correlation") or np.eye(len(names)), dtype=float)
        if corr.shape != (len(names), len(names)):
            corr = np.eye(len(names))
        cov = corr * np.outer(sig, sig)
        G, tires = self._tires_response(calibration, names)
        if G is not None:
            from forkride.truck.tirespread import tire_log_covariance

            cov = cov - G @ tire_log_covariance(tires["sigmas"]) @ G.T   # the rides' own part
        w, V = np.linalg.eigh(cov)  # a square root that takes a singular (unidentified) row
        root = V * np.sqrt(np.clip(w, 0.0, None))
        rng = np.random.default_rng(np.random.SeedSequence([int(seed), zlib.crc32(b"truck")]))
        z = rng.standard_normal((draws, len(names))) @ root.T
        if G is not None:
            f = draw_factors(tires["sigmas"], draws, np.random.default_rng(supplier_seed(seed, tires["supplier"])))
            z = z + np.log(np.column_stack([f[k] for k in tires["factors"]])) @ G.T
        held = []
        for j, n in enumerate(names):
            span = par[n].get("range")
            if not par[n].get("identified", True) and span and par[n]["value"] > 0:
                u = np.random.default_rng(np.random.SeedSequence([int(seed), zlib.crc32(b"truck"),
                                                                  zlib.crc32(n.encode())])).random(draws)
                lo, hi = math.log(float(span[0])), math.log(float(span[1]))
                z[:, j] = lo + (hi - lo) * u - math.log(float(par[n]["value"]))
                held.append(j)
        for j in held:   # the fitted parameters follow each held one along the rides' valley
            for m, (below, above) in (par[names[j]].get("log_response") or {}).items():
                if m in names and par[m].get("identified", True):
                    z[:, names.index(m)] += np.where(z[:, j] < 0.0, float(below), float(above)) * z[:, j]
        self.names = names
        self.nominal = {n: float(par[n]["value"]) for n in names}
        self.factors = np.exp(z)
        self.seat_behind_front_axle_m = float(calibration["seat_behind_front_axle_m"])

    @staticmethod
    def _tires_response(calibration: dict, names: list):
        """The calibration's log response of each parameter (rows in the order of ``names``) to the tires'
        log factors, and its ``tires_sensitivity``; (None, None) where it has none."""
        tires = calibration.get("tires_sensitivity") or {}
        resp = tires.get("log_response") or {}
        if not resp or not tires.get("supplier"):
            return None, None
        width = len(tires["factors"])
        return np.array([resp.get(n, [0.0] * width) for n in names], dtype=float), tires

    def value(self, name: str, i: int | None) -> float:
        v = self.nominal[name]
        return v if i is None else v * float(self.factors[i, self.names.index(name)])

    def apply(self, p, i, seat=None):
        """The half-car ``p`` on the calibrated truck (draw ``i``, or None for the calibrated values); its seat
        the calibrated one, else ``seat`` (the configured one, as :func:`with_seat` gives it), else none."""
        from dataclasses import replace

        if seat is not None:
            p = with_seat(p, seat)
        vals = {f: self.value(n, i) for n, f in self.FIELDS.items() if n in self.nominal}
        if "seat_driver_mass_fraction" in vals:  # a share: a log-normal draw must stay below the whole
            vals["seat_driver_mass_fraction"] = min(vals["seat_driver_mass_fraction"], MAX_DRIVER_SHARE)
        return replace(p, seat_behind_front_axle_m=self.seat_behind_front_axle_m, **vals)


def seat_of(vehicle: Vehicle):
    """The configured seat (``vehicle.seat``) as a :class:`forkride.ride.seat.SeatModel`, or None."""
    if getattr(vehicle, "seat", None) is None:
        return None
    from forkride.ride.seat import SeatModel

    return SeatModel(float(vehicle.seat.natural_frequency_hz), float(vehicle.seat.damping_ratio))


def with_seat(p, seat, mass_kg: float | None = None):
    """The half-car ``p`` with the suspension seat ``seat`` (a :class:`forkride.ride.seat.SeatModel`) coupled to
    its body at the seat point, of suspended mass ``mass_kg`` (default
    :data:`forkride.truck.parameters.SEAT_MASS_KG`)."""
    from dataclasses import replace

    from forkride.truck.parameters import SEAT_MASS_KG

    return replace(p, **seat.halfcar_fields(), seat_mass_kg=SEAT_MASS_KG if mass_kg is None else float(mass_kg))
