"""The calibration record as the ranking reads it back from its file: the correlation matrix is in the order
of the file's parameters (forkride.truck.record), so the ranking's truck draws (forkride.compare
.truckdraws.TruckDraws) correlate the parameters the calibration correlated."""

import json

import numpy as np

from forkride.compare.truckdraws import TruckDraws
from forkride.pipeline.jsonio import dumps
from forkride.truck import record

FREE = ["k_bf", "k_br", "c_bf", "c_br", "seat_mass_kg"]
VALUES = {"k_bf": 2.0e7, "k_br": 5.0e6, "c_bf": 2.0e4, "c_br": 5.0e3, "seat_mass_kg": 75.0}
STD = np.array([0.02, 0.03, 0.10, 0.30, 0.15])


def _cov():
    corr = np.eye(5)
    corr[0, 1] = corr[1, 0] = 0.5           # the two mount stiffnesses
    corr[3, 4] = corr[4, 3] = -0.9          # the rear mount damping and the seat's mass
    return corr * np.outer(STD, STD)


def test_the_ranking_draws_the_correlation_of_the_file_it_reads():
    cov = _cov()
    params = record.parameters(VALUES, VALUES, cov, FREE, {}, None)
    corr = record.correlation(params, FREE, cov, None)
    text = dumps({"parameters": params, "correlation": corr, "seat_behind_front_axle_m": 0.95})
    read = json.loads(text)
    assert list(read["parameters"]) == sorted(read["parameters"])
    draws = TruckDraws(read, 40000, 3)
    z = np.log(draws.factors)
    at = {n: draws.names.index(n) for n in draws.names}
    c = np.corrcoef(z.T)

    def rho(a, b):
        return c[at[a], at[b]]

    assert abs(rho("mount_c_rear_n_s_per_m", "seat_suspended_mass_kg") + 0.9) < 0.01
    assert abs(rho("mount_k_front_n_per_m", "mount_k_rear_n_per_m") - 0.5) < 0.02
    assert abs(rho("mount_k_front_n_per_m", "seat_suspended_mass_kg")) < 0.02
    assert abs(rho("mount_c_front_n_s_per_m", "mount_c_rear_n_s_per_m")) < 0.02
    for n, s in zip(FREE, STD):
        name = record.FIELD_NAMES[n]
        np.testing.assert_allclose(z[:, at[name]].std(), s, rtol=0.02)


def test_a_parameter_the_rides_do_not_identify_is_drawn_log_uniform_over_its_range_apart_from_the_others():
    """The front mount damping held at its configured 2e4 (not identified), with the range the rides allow:
    its draws are log-uniform over that range (Kolmogorov-Smirnov against the uniform distribution of the log)
    and uncorrelated with the others, whose draws are those of the record without it, to the last bit."""
    from scipy import stats

    free = [n for n in FREE if n != "c_bf"]
    keep = [FREE.index(n) for n in free]
    cov = _cov()[np.ix_(keep, keep)]
    span = (2.5e3, 4.0e4)
    params = record.parameters(VALUES, VALUES, cov, free, {"c_bf": "the rides do not identify it"}, None,
                               ranges={"c_bf": span})
    corr = record.correlation(params, free, cov, None)
    held = params["mount_c_front_n_s_per_m"]
    assert held["identified"] is False and held["value"] == VALUES["c_bf"] and held["range"] == list(span)
    assert "log-uniform over 2.5e+03-4e+04" in held["note"]
    read = json.loads(dumps({"parameters": params, "correlation": corr, "seat_behind_front_axle_m": 0.95}))
    draws = TruckDraws(read, 20000, 3)
    c_bf = np.array([draws.value("mount_c_front_n_s_per_m", i) for i in range(20000)])
    assert span[0] <= c_bf.min() and c_bf.max() <= span[1]
    u = (np.log(c_bf) - np.log(span[0])) / (np.log(span[1]) - np.log(span[0]))
    assert stats.kstest(u, "uniform").pvalue > 0.01
    assert draws.value("mount_c_front_n_s_per_m", None) == VALUES["c_bf"]
    z = np.log(draws.factors)
    j = draws.names.index("mount_c_front_n_s_per_m")
    assert np.abs(np.corrcoef(z.T)[j, [k for k in range(len(draws.names)) if k != j]]).max() < 0.03
    # the others as without a range (the held parameter drawn from a stream of its own)
    no_range = json.loads(dumps({"parameters": {n: {k: v for k, v in p.items() if k != "range"}
                                                for n, p in params.items()},
                                 "correlation": corr, "seat_behind_front_axle_m": 0.95}))
    plain = TruckDraws(no_range, 20000, 3)
    assert np.all(plain.factors[:, j] == 1.0)
    others = [k for k in range(len(draws.names)) if k != j]
    assert np.array_equal(plain.factors[:, others], draws.factors[:, others])



def test_the_fitted_parameters_are_drawn_along_a_held_ones_valley():
    """The seat's mass held (not identified) where the rides correlated it -0.9 with the rear mount damping
    (the covariance of the fit before its drop, ``_cov``). The calibration holds the rest at the conditional
    covariance (the seat mass fixed) and gives the rear damping's log response to the seat mass, below and
    above its configured value: the Gaussian's regression slope Sigma_fh / Sigma_hh below, half of it above
    (a valley that bends). The ranking's draws then regress on the held one's log draw with those slopes, on
    each side, with the conditional spread about them, and the parameters it does not move are drawn as
    without the response, to the last bit."""
    full = _cov()
    h = FREE.index("seat_mass_kg")
    free = [n for n in FREE if n != "seat_mass_kg"]
    keep = [FREE.index(n) for n in free]
    beta = full[keep, h] / full[h, h]
    cond = full[np.ix_(keep, keep)] - np.outer(full[keep, h], full[keep, h]) / full[h, h]
    c = free.index("c_br")
    span = (40.0, 140.0)
    slopes = {"seat_mass_kg": {n: [float(b), 0.5 * float(b)] for n, b in zip(free, beta)}}
    params = record.parameters(VALUES, VALUES, cond, free, {"seat_mass_kg": "held"}, None,
                               ranges={"seat_mass_kg": span}, slopes=slopes)
    held = params["seat_suspended_mass_kg"]
    assert held["log_response"]["mount_c_rear_n_s_per_m"] == [beta[c], 0.5 * beta[c]]
    assert held["note"].endswith("with mount_c_rear_n_s_per_m (log slopes -1.80 below, -0.90 above) following it")
    corr = record.correlation(params, free, cond, None)
    read = json.loads(dumps({"parameters": params, "correlation": corr, "seat_behind_front_axle_m": 0.95}))
    draws = TruckDraws(read, 40000, 3)
    z = np.log(draws.factors)
    zh = z[:, draws.names.index("seat_suspended_mass_kg")]
    zc = z[:, draws.names.index("mount_c_rear_n_s_per_m")]
    for side, want in ((zh < 0, beta[c]), (zh >= 0, 0.5 * beta[c])):
        slope, icpt = np.polyfit(zh[side], zc[side], 1)
        assert abs(slope - want) < 0.05 and abs(icpt) < 0.01
        resid = zc[side] - want * zh[side]
        np.testing.assert_allclose(resid.std(), np.sqrt(cond[c, c]), rtol=0.03)
    # the held one's own draws are the same as without the response; so are the parameters it does not move
    plain = TruckDraws(json.loads(dumps({"parameters": {n: {k: v for k, v in p.items() if k != "log_response"}
                                                            for n, p in params.items()},
                                         "correlation": corr, "seat_behind_front_axle_m": 0.95})), 40000, 3)
    moved = draws.names.index("mount_c_rear_n_s_per_m")
    rest = [k for k in range(len(draws.names)) if k != moved]
    assert np.array_equal(plain.factors[:, rest], draws.factors[:, rest])
    assert not np.allclose(plain.factors[:, moved], draws.factors[:, moved])
