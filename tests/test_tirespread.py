"""The tires' uncertainty carried into the truck's calibration (forkride.truck.tirespread), on a ride model
whose log band energies are linear in the truck's and the tires' log parameters: the propagated covariance
against the refits of the fit's own weighted least squares on the tires' Monte Carlo draws (scipy's
lstsq), and the sensitivities against refits at shifted tires."""

import numpy as np
import pytest

from forkride.truck import localfit, tirespread

RIDES, BANDS = 4, 12
FREE = ["k_bf", "k_br", "c_br"]
TRUTH = np.log([2.0e7, 5.0e6, 5.0e3])


class _Runs:
    def __init__(self, base):
        self.base = base


class _Model:
    """Log band energies ``m + A (x - truth) + C phi`` of every ride (x the free parameters' logs, phi the
    tires' log factors in the order of tirespread.FACTORS)."""

    fs = 1.0

    def __init__(self, m, A, C):
        self.m, self.A, self.C = m, A, C

    def run(self, cases, speeds, mounts_list, nt, tire_factors=None):
        out = np.zeros((len(speeds), nt))
        for j, (v, mounts) in enumerate(zip(speeds, mounts_list)):
            i = int(v)
            x = np.log([mounts[n] for n in FREE])
            phi = np.zeros(4) if tire_factors is None else np.log([tire_factors[j][f] for f in tirespread.FACTORS])
            out[j] = np.exp(self.m[i] + self.A[i] @ (x - TRUTH) + self.C[i] @ phi)
        return _Runs(out)


class _Ride:
    def __init__(self, i):
        self.load_case, self.speed = "unloaded", float(i)


class _Objective:
    def __init__(self, model):
        self.rides = [_Ride(i) for i in range(RIDES)]
        self.model, self.free, self.fixed = model, list(FREE), {"c_bf": 2.0e4}
        self.nt, self.window = BANDS, np.zeros((RIDES, 2), dtype=int)
        self.edges = np.arange(BANDS + 1.0)
        self.meas_e = model.m
        self.evaluations = 0


SIGMAS = {"front": {"sigma_k_rel": 0.03, "sigma_c_rel": 0.10, "correlation": 0.4},
          "rear": {"sigma_k_rel": 0.05, "sigma_c_rel": 0.0, "correlation": 0.0}}


@pytest.fixture()
def problem(monkeypatch):
    # the band energies are what the model returns (its "accelerations" are the energies themselves)
    monkeypatch.setattr(localfit, "band_energies", lambda x, fs, window, edges: np.asarray(x)[:, :BANDS])
    rng = np.random.default_rng(7)
    m = rng.normal(0.0, 1.0, (RIDES, BANDS))
    A = rng.normal(0.0, 1.0, (RIDES, BANDS, len(FREE)))
    C = rng.normal(0.0, 1.0, (RIDES, BANDS, 4))
    obj = _Objective(_Model(m, A, C))
    lo, hi = TRUTH - 3.0, TRUTH + 3.0
    local = localfit.local_model(obj, TRUTH + 0.05, np.full(len(FREE), 0.1), lo, hi, seed=1)
    x = localfit.local_step(local, np.arange(RIDES), lo, hi)
    fit = {"free": list(FREE), "fixed": dict(obj.fixed), "x": x, "local": local, "ride_scale": None,
           "values": localfit.mounts_from(x, FREE, obj.fixed)}
    # the fit's weights: the regression's scatter (none here) and the floor
    w = 1.0 / (local.var + localfit.LOG_ENERGY_FLOOR ** 2)
    return obj, fit, A, C, w


def _refit(A, C, w, phi):
    """The fit's own weighted least squares with the rides' energies shifted by tires at ``phi`` (4,) or at
    each row of ``phi`` (n, 4): the step from the fit."""
    phi = np.atleast_2d(phi)
    sw = np.sqrt(w)
    J = (sw[..., None] * A).reshape(-1, len(FREE))
    rhs = -(sw[None] * np.einsum("rbf,nf->nrb", C, phi)).reshape(len(phi), -1)
    step, *_ = np.linalg.lstsq(J, rhs.T, rcond=None)
    return step.T.squeeze()


def test_the_fit_is_the_truth_and_the_tires_log_covariance_is_as_the_ranking_draws_them(problem):
    _, fit, *_ = problem
    np.testing.assert_allclose(fit["x"], TRUTH, atol=1e-9)
    S = tirespread.tire_log_covariance(SIGMAS)
    np.testing.assert_allclose(np.diag(S), [0.03 ** 2, 0.10 ** 2, 0.05 ** 2, 0.0])
    assert S[0, 1] == pytest.approx(0.4 * 0.03 * 0.10) and S[0, 2] == 0.0 and S[2, 3] == 0.0


def test_sensitivity_is_the_refit_at_shifted_tires(problem):
    obj, fit, A, C, w = problem
    G, _ = tirespread.sensitivity(obj, fit, SIGMAS)
    for j in range(3):          # the rear damping has no uncertainty: it is not varied, and has no column
        phi = np.zeros(4)
        phi[j] = 0.02
        np.testing.assert_allclose(G @ phi, _refit(A, C, w, phi), rtol=1e-6, atol=1e-10)
    np.testing.assert_array_equal(G[:, 3], 0.0)


def test_the_propagated_covariance_is_the_monte_carlo_of_refits(problem):
    obj, fit, A, C, w = problem
    cov = tirespread.tire_covariance(obj, fit, SIGMAS)
    S = tirespread.tire_log_covariance(SIGMAS)
    rng = np.random.default_rng(11)
    draws = rng.multivariate_normal(np.zeros(4), S, size=20000)
    steps = _refit(A, C, w, draws)
    mc = np.cov(steps.T)
    np.testing.assert_allclose(np.sqrt(np.diag(cov)), np.sqrt(np.diag(mc)), rtol=0.03)
    corr = cov / np.sqrt(np.outer(np.diag(cov), np.diag(cov)))
    corr_mc = mc / np.sqrt(np.outer(np.diag(mc), np.diag(mc)))
    np.testing.assert_allclose(corr, corr_mc, atol=0.03)


def test_no_free_parameter_or_no_tire_uncertainty_adds_nothing(problem):
    obj, fit, *_ = problem
    none = {"front": {"sigma_k_rel": 0.0, "sigma_c_rel": 0.0}, "rear": {"sigma_k_rel": 0.0, "sigma_c_rel": 0.0}}
    np.testing.assert_array_equal(tirespread.tire_covariance(obj, fit, none), np.zeros((3, 3)))
    held = {**fit, "free": [], "local": None}
    assert tirespread.tire_covariance(obj, held, SIGMAS).shape == (0, 0)


def test_the_rankings_truck_draws_the_tires_part_from_that_suppliers_own_draws():
    """The calibrated truck's draws spread as the calibration says (its stds and correlation), and the part
    of that spread due to the tires the rides were driven on is that supplier's own tire draws through the
    calibration's log response: regressed on them, a truck draw's log values give the response back."""
    from forkride.compare.truckdraws import TruckDraws
    from forkride.compare.uncertainty import draw_factors, supplier_seed

    G = np.array([[-4.0, 0.0, -0.5, 0.0], [-0.3, 0.0, -3.0, 0.2]])
    S = tirespread.tire_log_covariance(SIGMAS)
    rides = np.array([[0.02 ** 2, 0.3 * 0.02 * 0.03], [0.3 * 0.02 * 0.03, 0.03 ** 2]])
    cov = rides + G @ S @ G.T
    sd = np.sqrt(np.diag(cov))
    value = {"mount_k_front_n_per_m": 2e7, "mount_k_rear_n_per_m": 5e6}
    par = {n: {"value": v, "std": v * np.sqrt(np.expm1(s ** 2))} for (n, v), s in zip(value.items(), sd)}
    cal = {"parameters": par, "correlation": (cov / np.outer(sd, sd)).tolist(), "seat_behind_front_axle_m": 0.95,
           "tires_sensitivity": {"supplier": "acme", "factors": list(tirespread.FACTORS), "sigmas": SIGMAS,
                                 "log_response": dict(zip(value, G.tolist()))}}
    n, seed = 40000, 5
    draws = TruckDraws(cal, n, seed)
    z = np.log(draws.factors)
    np.testing.assert_allclose(np.sqrt(np.diag(np.cov(z.T))), sd, rtol=0.02)
    np.testing.assert_allclose(np.corrcoef(z.T)[0, 1], cov[0, 1] / (sd[0] * sd[1]), atol=0.02)
    f = draw_factors(SIGMAS, n, np.random.default_rng(supplier_seed(seed, "acme")))
    phi = np.log(np.column_stack([f[k] for k in tirespread.FACTORS]))
    on = [0, 1, 2]    # the rear damping has no uncertainty
    coef, *_ = np.linalg.lstsq(np.hstack([np.ones((n, 1)), phi[:, on]]), z, rcond=None)
    np.testing.assert_allclose(coef[1:].T, G[:, on], atol=0.05 * np.abs(G).max())
    # without the response, the same spread, from the truck's own stream alone
    plain = TruckDraws({**cal, "tires_sensitivity": None}, n, seed)
    zp = np.log(plain.factors)
    np.testing.assert_allclose(np.sqrt(np.diag(np.cov(zp.T))), sd, rtol=0.02)
    assert abs(np.corrcoef(zp[:, 0], phi[:, 0])[0, 1]) < 0.03
