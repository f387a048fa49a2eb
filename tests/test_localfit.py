"""The mount fit's choice between ends and its test of a held parameter (forkride.truck.localfit), on local
models built by hand."""

import math

import numpy as np
import pytest

from forkride.truck import localfit
from forkride.truck.localfit import LOG_ENERGY_FLOOR, LocalModel

RIDES, BANDS = 5, 20


def _local(r0, var=0.0, jac=None, centre=(0.0,)):
    centre = np.asarray(centre, dtype=float)
    r0 = np.asarray(r0, dtype=float) * np.ones((RIDES, BANDS))
    jac = np.zeros((RIDES, BANDS, centre.size)) if jac is None else np.asarray(jac, dtype=float)
    return LocalModel(centre=centre, r0=r0, jac=jac, var=np.asarray(var, dtype=float) * np.ones((RIDES, BANDS)),
                      half=np.full(centre.size, 0.1))


def test_an_end_is_costed_by_its_plane_over_every_ride_but_the_worst():
    # residual 0.1 in every band of every ride, no chaos: each ride's chi-square is BANDS (0.1 / floor)^2
    per_ride = BANDS * (0.1 / LOG_ENERGY_FLOOR) ** 2
    flat = _local(0.1)
    # the same, with one ride that no truck meets (residual 3 in every band)
    r0 = np.full((RIDES, BANDS), 0.1)
    r0[2] = 3.0
    one_bad = _local(r0)
    # a plane with a slope: its value at the end, not at its centre, is costed
    sloped = _local(0.0, jac=np.full((RIDES, BANDS, 1), 1.0))
    costs, tol = localfit.end_costs([flat, one_bad, sloped], [np.zeros(1), np.zeros(1), np.array([0.1])])
    assert costs[0] == pytest.approx((RIDES - 1) * per_ride)
    assert costs[1] == pytest.approx((RIDES - 1) * per_ride)   # the worst ride left out
    assert costs[2] == pytest.approx((RIDES - 1) * per_ride)
    # a chi-square of (rides - 1) x bands degrees of freedom scatters by sqrt(2 dof)
    assert tol == pytest.approx(math.sqrt(2 * (RIDES - 1) * BANDS))


def test_an_end_does_not_excuse_its_misfit_by_its_own_chaos():
    # end A misses by 0.3 where its own design scattered by 0.3 (a chaotic region); end B misses by 0.1 and
    # its design hardly scattered: in pooled variances B fits better, as its residuals are smaller
    a = _local(0.3, var=0.3 ** 2)
    b = _local(0.1, var=0.0)
    costs, _ = localfit.end_costs([a, b], [np.zeros(1), np.zeros(1)])
    pooled = (0.3 ** 2 + 0.0) / 2 + LOG_ENERGY_FLOOR ** 2
    assert costs[0] == pytest.approx((RIDES - 1) * BANDS * 0.3 ** 2 / pooled)
    assert costs[1] == pytest.approx((RIDES - 1) * BANDS * 0.1 ** 2 / pooled)
    assert costs[1] < costs[0]
    # by their own variances A would look the better: 0.97 per band against 4 (the floor alone)
    own_a = 0.3 ** 2 / (0.3 ** 2 + LOG_ENERGY_FLOOR ** 2)
    own_b = 0.1 ** 2 / LOG_ENERGY_FLOOR ** 2
    assert own_a < own_b


def test_a_held_parameter_is_rejected_only_beyond_the_chi_square_scatter():
    # the held fit's residuals grow by d in every band: its chi-square by (rides - 1) bands d^2 / floor^2
    free = _local(0.0)
    tol = math.sqrt(2 * (RIDES - 1) * BANDS)
    d_edge = LOG_ENERGY_FLOOR * math.sqrt(tol / ((RIDES - 1) * BANDS))
    assert localfit.rejected(free, np.zeros(1), _local(0.9 * d_edge), np.zeros(1)) is None
    worse = localfit.rejected(free, np.zeros(1), _local(1.1 * d_edge), np.zeros(1))
    assert worse is not None
    assert worse[0] == pytest.approx(1.21 * tol) and worse[1] == pytest.approx(tol)


def test_an_end_is_costed_on_a_design_of_its_own_not_on_the_plane_it_minimised(monkeypatch):
    """An end is the minimum of its last design's regression plane, and a step may take it up to twice that
    design's half-width from its centre: a plane under-reaches a curved response there, and its cost is
    optimistic. The end's check design, about the end itself, costs the mean response there, up to its
    intercept's sampling variance; the ends of several starts are compared on it."""
    rng = np.random.default_rng(11)
    sd, curv = 0.05, 4.0
    slope = np.linspace(0.5, 1.5, BANDS)[None, :] * np.ones((RIDES, 1))

    x_end = 0.0

    def mean_response(x):                      # residuals (rides, bands), convex in the one parameter
        return 0.35 + slope * (x - x_end) + curv * (x - x_end) ** 2

    def fake_design(obj, points, tire_factors=None):
        x = np.array([math.log(pt["k"]) for pt in points])
        return np.stack([mean_response(v) for v in x]) + rng.normal(0.0, sd, (len(points), RIDES, BANDS))

    monkeypatch.setattr(localfit, "design_residuals", fake_design)

    class Obj:
        free, fixed, rides = ["k"], {}, [None] * RIDES

    lo, hi = np.array([-5.0]), np.array([5.0])
    half = np.array([localfit.DESIGN_HALF_WIDTHS["k"][0]])
    v = np.full((RIDES, BANDS), sd ** 2 + LOG_ENERGY_FLOOR ** 2)

    def cost(r):
        return np.sort(np.sum(r ** 2 / v, axis=1))[:RIDES - 1].sum()

    x = np.array([x_end])
    centre = x - 2 * half                      # a step goes as far as twice the half-width from its design
    last = localfit.local_model(Obj(), centre, half, lo, hi, seed=1)
    check = localfit.check_model(Obj(), x, half, lo, hi)
    assert np.array_equal(check.centre, x)
    true = cost(mean_response(float(x[0])))
    own = cost(last.r0 + last.jac @ (x - last.centre))
    # the plane misses the curvature by curv (4 - 1/3) half^2 in every band: analytic, for a uniform design
    under = curv * (4.0 - 1.0 / 3.0) * half[0] ** 2
    assert own == pytest.approx(cost(mean_response(float(x[0])) - under), abs=0.1 * true)
    assert own < 0.2 * true
    # the check about the end: the mean response there, its box's own average of the curvature
    # (curv half^2 / 3) added, up to its intercept's sampling error
    assert cost(check.r0) == pytest.approx(cost(mean_response(float(x[0])) + curv * half[0] ** 2 / 3), rel=0.1)
    assert cost(check.r0) == pytest.approx(true, rel=0.25)
    # a run of the stages ends with its check about its end
    run = localfit._stage(Obj(), localfit._Run(np.zeros(1)), 0, lo, hi)
    assert np.array_equal(run.check.centre, run.x)


def _profile(monkeypatch, slope_k, slope_c, sd=0.05, seed=3):
    """The profile rivals of an end at the truth of a response linear in two parameters (log), with noise."""
    from forkride.truck import mountfit, profile

    rng = np.random.default_rng(seed)
    names = ["k_bf", "c_bf"]

    def fake_design(obj, points, tire_factors=None):
        x = np.array([[math.log(pt[n]) for n in names] for pt in points])
        mean = (0.03 + slope_k[None] * (x[:, None, None, 0] - math.log(2e7))
                + slope_c[None] * (x[:, None, None, 1] - math.log(2e4)))
        return mean + rng.normal(0.0, sd, (len(points), RIDES, BANDS))

    monkeypatch.setattr(localfit, "design_residuals", fake_design)

    class Obj:
        free, fixed, rides = names, {}, [None] * RIDES

    lo, hi = mountfit.bounds(names)
    x = np.array([math.log(2e7), math.log(2e4)])
    half = np.array([localfit.DESIGN_HALF_WIDTHS["k"][-1], localfit.DESIGN_HALF_WIDTHS["c"][-1]])
    check = localfit.check_model(Obj(), x, half, lo, hi)
    return x, profile.profile_rivals(Obj(), x, check, None, lo, hi)


def test_a_parameter_the_rides_do_not_see_has_rivals_a_factor_of_two_either_way(monkeypatch):
    from forkride.truck import mountfit, profile

    slope = np.linspace(1.0, 3.0, BANDS)[None, :] * np.ones((RIDES, 1))
    # the damping moves no band: both sides of its profile fit as well; the stiffness is fitted again there
    x, rivals = _profile(monkeypatch, slope, np.zeros((RIDES, BANDS)))
    assert len(rivals) == 2
    moved = sorted(float(r[1] - x[1]) for r in rivals)
    assert moved == pytest.approx([-profile.PROFILE_STEP, profile.PROFILE_STEP])
    assert all(abs(r[0] - x[0]) < 0.02 for r in rivals)
    # their spread makes the damping's log std exceed MAX_LOG_STD: it is not identified
    spread = sum(np.outer(r - x, r - x) for r in rivals)
    free, std = ["k_bf", "c_bf"], np.sqrt(np.diag(spread))
    lo, hi = mountfit.bounds(free)
    assert mountfit._unidentified(free, x, std, spread + 1e-9 * np.eye(2), lo, hi)[0] == "c_bf"


def test_a_parameter_the_rides_see_has_no_rival_on_its_profile(monkeypatch):
    slope = np.linspace(1.0, 3.0, BANDS)[None, :] * np.ones((RIDES, 1))
    # a factor of two in the damping moves every band by 0.14 in log energy, alternately up and down (no
    # stiffness makes up for it): far beyond the scatter; a factor of two in the stiffness more so
    x, rivals = _profile(monkeypatch, slope, 0.2 * (-1.0) ** np.arange(BANDS)[None, :] * np.ones((RIDES, 1)))
    assert rivals == []


# --------------------------------------------------------------------------------------------- #
# the parameters' covariance with a ride's chaos correlated across its bands (forkride.truck.mountcov)


def _chaos_fit(rho: float, seed: int = 4):
    """A fit at the centre of a local model of three parameters, whose rides' band scatter has variance 0.04
    and correlation ``rho`` between any two bands of a ride (a ride's common shock), the floor on top."""
    from forkride.truck.localfit import weighted

    rng = np.random.default_rng(seed)
    p = 3
    jac = rng.normal(0.0, 1.0, (RIDES, BANDS, p)) * np.linspace(0.2, 1.0, BANDS)[None, :, None]
    var = 0.04
    cov = var * (rho * np.ones((BANDS, BANDS)) + (1.0 - rho) * np.eye(BANDS))
    local = LocalModel(centre=np.zeros(p), r0=np.zeros((RIDES, BANDS)), jac=jac, var=np.full((RIDES, BANDS), var),
                       half=np.full(p, 0.1), chaos_cov=np.repeat(cov[None], RIDES, axis=0))
    scale = np.linspace(1.0, 2.0, RIDES)   # each ride's variance scale, as the fit's passes set it
    sw, r, J = weighted(local, local.centre, np.arange(RIDES), scale)
    fit = {"free": ["a", "b", "c"], "x": local.centre, "local": local, "ride_scale": scale, "jac": J,
           "residuals": r, "log_cov": np.linalg.pinv(J.T @ J), "rival_cov": np.zeros((p, p))}
    return fit, cov, scale


@pytest.mark.parametrize("rho", [0.0, 0.6, 0.95])
def test_the_chaos_covariance_is_the_spread_of_the_fits_weighted_least_squares_over_correlated_bands(rho):
    """Against a Monte Carlo: band errors drawn with the stated covariance (the floor and each ride's scale
    added, as the fit weighs them), the fit's weighted least-squares step solved for each draw; the spread
    of those steps is the covariance. With independent bands it is the Gauss-Newton one."""
    from forkride.truck import mountcov
    from forkride.truck.localfit import weighted

    fit, cov, scale = _chaos_fit(rho)
    got = mountcov.chaos_covariance(fit)
    local = fit["local"]
    rng = np.random.default_rng(11)
    n = 20000
    steps = np.empty((n, 3))
    root = np.linalg.cholesky(cov + LOG_ENERGY_FLOOR ** 2 * np.eye(BANDS))
    for k in range(n):
        e = (rng.standard_normal((RIDES, BANDS)) @ root.T) * np.sqrt(scale)[:, None]
        drawn = LocalModel(centre=local.centre, r0=e, jac=local.jac, var=local.var, half=local.half)
        sw, r, J = weighted(drawn, drawn.centre, np.arange(RIDES), scale)
        steps[k] = -np.linalg.lstsq(J, r, rcond=None)[0]
    mc = np.cov(steps.T)
    np.testing.assert_allclose(np.sqrt(np.diag(got)), np.sqrt(np.diag(mc)), rtol=0.03)
    np.testing.assert_allclose(got, mc, atol=0.05 * np.max(np.abs(mc)))
    if rho == 0.0:
        np.testing.assert_allclose(got, fit["log_cov"], rtol=1e-9)


def test_bands_that_move_together_hold_less_than_independent_ones():
    """One parameter that moves every band of a ride alike: a shock common to the ride's bands is not averaged
    out over them, and the parameter's variance is (1 + (b - 1) rho') times the Gauss-Newton one of
    independent bands (b bands, rho' their correlation with the floor's variance added), in closed form."""
    from forkride.truck import mountcov
    from forkride.truck.localfit import weighted

    rho, var = 0.6, 0.04
    cov = var * (rho * np.ones((BANDS, BANDS)) + (1.0 - rho) * np.eye(BANDS))
    local = LocalModel(centre=np.zeros(1), r0=np.zeros((RIDES, BANDS)), jac=np.full((RIDES, BANDS, 1), 0.7),
                       var=np.full((RIDES, BANDS), var), half=np.full(1, 0.1),
                       chaos_cov=np.repeat(cov[None], RIDES, axis=0))
    sw, r, J = weighted(local, local.centre, np.arange(RIDES))
    fit = {"free": ["a"], "x": local.centre, "local": local, "ride_scale": None, "jac": J, "residuals": r,
           "log_cov": np.linalg.pinv(J.T @ J)}
    rho_floor = rho * var / (var + LOG_ENERGY_FLOOR ** 2)
    assert mountcov.chaos_covariance(fit)[0, 0] / fit["log_cov"][0, 0] == pytest.approx(1 + (BANDS - 1) * rho_floor,
                                                                                        rel=1e-9)


def test_the_local_model_estimates_the_scatters_covariance_across_a_rides_bands(monkeypatch):
    """The regression's scatter of runs whose every band of a ride shares one shock (a bouncing wheel's
    landings) gives that covariance back, within its sampling error over the design's runs."""
    rng = np.random.default_rng(5)
    nr, nb, p = 2, 8, 2
    slope = rng.normal(0.0, 1.0, (nr, nb, p))
    sd_common, sd_own = 0.3, 0.1

    def fake_design(obj, points, tire_factors=None):
        x = np.array([[math.log(pt["a"]), math.log(pt["b"])] for pt in points])
        shock = rng.normal(0.0, sd_common, (len(points), nr, 1)) + rng.normal(0.0, sd_own, (len(points), nr, nb))
        return np.einsum("rbp,np->nrb", slope, x) + shock

    monkeypatch.setattr(localfit, "design_residuals", fake_design)
    monkeypatch.setattr(localfit, "DESIGN_POINTS", 4000)

    class Obj:
        free, fixed = ["a", "b"], {}

    local = localfit.local_model(Obj(), np.zeros(p), np.full(p, 1.0), np.full(p, -5.0), np.full(p, 5.0), seed=1)
    truth = sd_common ** 2 * np.ones((nb, nb)) + sd_own ** 2 * np.eye(nb)
    for i in range(nr):
        np.testing.assert_allclose(local.chaos_cov[i], truth, atol=0.012)
    np.testing.assert_allclose(local.var, np.einsum("iaa->ia", local.chaos_cov))
    np.testing.assert_allclose(local.jac, slope, atol=0.03)


def test_the_envelope_gives_each_parameter_its_largest_variance_and_stays_a_covariance():
    """Of two estimates that each find another parameter uncertain, each parameter takes its larger variance;
    the correlation is the larger one's (by trace); the result is positive semi-definite."""
    from forkride.truck.mountcov import envelope

    a = np.array([[4.0, 1.2, 0.0], [1.2, 1.0, 0.3], [0.0, 0.3, 0.25]])   # trace 5.25
    b = np.array([[1.0, 0.0, 0.0], [0.0, 3.0, -0.9], [0.0, -0.9, 0.36]])  # trace 4.36
    got = envelope([a, b])
    np.testing.assert_allclose(np.diag(got), [4.0, 3.0, 0.36])
    sd = np.sqrt(np.diag(got))
    np.testing.assert_allclose(got / np.outer(sd, sd), a / np.outer(np.sqrt(np.diag(a)), np.sqrt(np.diag(a))))
    assert np.linalg.eigvalsh(got).min() > -1e-12
    np.testing.assert_allclose(envelope([a]), a)


# --------------------------------------------------------------------------------------------- #
# the mount fit's rules after a weak parameter (forkride.truck.mountfit.fit_mounts)


def test_a_weak_parameter_does_not_shelter_another_that_the_rides_do_not_identify(monkeypatch):
    """The fit's first drop (the rear damping, on which one rival end differs by a factor 2.3) is rejected:
    held at its configured value, the rides fit worse. The fit before that drop is judged again, the rear
    damping exempt: another rival end fits as well with a front damping ten times smaller, so the front damping
    is not identified and keeps its configured value; the rear damping stays fitted, weak."""
    from types import SimpleNamespace

    from forkride.truck import mountfit

    names = ["k_bf", "k_br", "c_bf", "c_br", "seat_mass_kg"]
    configured = {"k_bf": 1e8, "k_br": 1e8, "c_bf": 2e4, "c_br": 2e4, "seat_mass_kg": 75.0}
    truth = dict(zip(names, (2e7, 5e6, 1.8e4, 7.4e3, 58.0)))

    class Obj:
        def __init__(self, rides, model, free, fixed):
            self.free, self.fixed, self.evaluations = list(free), dict(fixed), 0

    def ends_of(obj, starts, lo, hi):
        x0 = np.log([truth[n] for n in obj.free])
        end = lambda dx: SimpleNamespace(x=x0 + np.asarray(dx, float), local=None, scale=None,
                                         check=tuple(obj.free))
        if obj.free == names:   # the best end, a rival in the rear damping, a rival in the front damping
            return [end(np.zeros(5)), end([0, 0, 0.31, -0.85, 0.3]), end([0, 0, -2.3, 0, 0.1])]
        return [end(np.zeros(len(obj.free)))]

    def weighted(local, x, rides, scale):
        return None, np.zeros(120), 10.0 * np.eye(120, x.size)

    monkeypatch.setattr(mountfit, "Objective", Obj)
    monkeypatch.setattr(mountfit, "_grid_start", lambda obj, free, conf: [np.zeros(len(free))])
    monkeypatch.setattr(mountfit, "local_fits", ends_of)
    monkeypatch.setattr(mountfit, "end_costs", lambda checks, xs: (np.arange(len(xs), dtype=float), 5.0))
    monkeypatch.setattr(mountfit, "weighted", weighted)
    monkeypatch.setattr(mountfit, "profile_rivals", lambda *a: [])
    # the rides reject the rear damping's configured value, not the front's
    monkeypatch.setattr(mountfit, "rejected",
                        lambda held_check, held_x, check, x: (480.0, 14.0) if "c_br" not in check else None)
    traced = []

    def valley(obj, x, held_at, ends, scale, lo, hi):
        traced.append((obj.free, dict(obj.fixed), held_at, list(ends)))
        return {n: [0.1, 0.2] for n in obj.free[:-1]}

    monkeypatch.setattr(mountfit, "valley_slopes", valley)
    fit = mountfit.fit_mounts([None] * 6, None, configured)
    assert list(fit["weak"]) == ["c_br"] and "fit worse" in fit["weak"]["c_br"]
    # its reason is that of the fit in which the front damping was still free, and its note says so
    assert fit["weak"]["c_br"].endswith("(judged with mount_c_front_n_s_per_m free, since held)")
    assert list(fit["not_identified"]) == ["c_bf"] and "1.8e+03 and 1.8e+04" in fit["not_identified"]["c_bf"]
    assert fit["free"] == ["k_bf", "k_br", "c_br", "seat_mass_kg"]
    assert fit["values"]["c_bf"] == configured["c_bf"]
    assert fit["values"]["c_br"] == pytest.approx(truth["c_br"])
    # the range the ranking draws it over: from the rival end ten times smaller to twice its configured value
    # (the end, 1.8e4, and its own std of 0.1 in the log lie inside)
    assert list(fit["ranges"]) == ["c_bf"]
    assert fit["ranges"]["c_bf"] == pytest.approx((truth["c_bf"] * math.exp(-2.3), 2.0 * configured["c_bf"]))
    # its valley is traced once, about the final fit with it free again, from its configured value to the
    # ends of that range; the fitted parameters' slopes are the ranking's
    [(free, fixed, held_at, ends)] = traced
    assert free == ["k_bf", "k_br", "c_br", "seat_mass_kg", "c_bf"] and "c_bf" not in fixed
    assert held_at == pytest.approx(math.log(configured["c_bf"]))
    assert ends == pytest.approx(list(np.log(fit["ranges"]["c_bf"])))
    assert fit["slopes"] == {"c_bf": {n: [0.1, 0.2] for n in fit["free"]}}



def test_the_fitted_parameters_follow_a_held_one_along_the_rides_valley(monkeypatch):
    """A held parameter's valley (forkride.truck.profile.valley_slopes) against the refit itself: on rides
    whose log band-energy residuals are linear in the log parameters, r = A x - y (6 rides x 20 bands), the
    seat's mass moved from its configured 75 kg to each end of its range (37.5 and 150 kg) and the three
    fitted parameters fitted again by scipy's least_squares. The valley's passes (designs of the real local
    regression, each step within twice its box) reach the refit where one step could not: the rear mount
    stiffness moves 0.55 in the log, beyond one pass's 0.30."""
    from types import SimpleNamespace

    from scipy.optimize import least_squares

    from forkride.truck import localfit
    from forkride.truck.mountfit import bounds
    from forkride.truck.profile import valley_slopes

    rng = np.random.default_rng(5)
    names = ["k_bf", "k_br", "c_bf", "seat_mass_kg"]
    A = rng.standard_normal((120, 4))
    A[:, 3] = -0.8 * A[:, 1] + 0.1 * A[:, 0] + 0.01 * rng.standard_normal(120)   # a heavier seat, a stiffer rear
    x_true = np.log([2e7, 5e6, 2e4, 75.0])
    y = A @ x_true + 0.02 * rng.standard_normal(120)

    def residuals(obj, points):
        X = np.log([[p[n] for n in obj.free] for p in points])
        obj.evaluations += len(points)
        return (X @ A.T - y).reshape(len(points), 6, 20)

    monkeypatch.setattr(localfit, "design_residuals", residuals)
    obj = SimpleNamespace(rides=[None] * 6, free=names, fixed={}, evaluations=0)
    h0 = math.log(75.0)

    def refit(h):
        return least_squares(lambda f: A @ np.append(f, h) - y, x_true[:3], xtol=1e-15, ftol=1e-15, gtol=1e-15).x

    x = refit(h0)
    ends = np.log([37.5, 150.0])
    got = valley_slopes(obj, x, h0, ends, np.ones(6), *bounds(names))
    assert list(got) == names[:3]
    for side, end in enumerate(ends):
        want = (refit(end) - x) / (end - h0)
        np.testing.assert_allclose([got[n][side] for n in names[:3]], want, atol=1e-6)
    assert abs(got["k_br"][1] * math.log(2.0)) > 0.5
    assert obj.evaluations == 2 * 3 * localfit.DESIGN_POINTS
