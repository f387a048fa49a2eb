"""The ranking model with progressive tires against independent results: today's exact linear solver,
solve_ivp with contact events (forkride.ride.law.reference), the lever rule, and the tangent linearisation."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from forkride.evaluate.batch import apply_weighting_batch, windowed_metrics
from forkride.ride import contact, halfcar, law, track
from forkride.ride.law import reference
from forkride.ride.runs import simulate_runs
from forkride.tirelaw import TireLaw, linear

CFG = yaml.safe_load((Path(__file__).resolve().parents[1] / "config.yaml").read_text())
TIRES = CFG["reference_tires"]
FS = 1000.0
RADII = (TIRES["front"]["diameter_m"] / 2, TIRES["rear"]["diameter_m"] / 2)
# a short track (two bars, 1 s of settling) keeps the solve_ivp references to seconds
SHORT = track.TrackSpec(bars=2, first_bar_m=0.5, spacing_m=0.8, height_m=0.0045, width_m=0.025, run_out_s=1.0)


def truck(case):
    return halfcar.params_from_config(CFG["vehicle"], case, TIRES["front"], TIRES["rear"])


def law_with_tangent(k, c, load, n, p):
    """The law ``K d^n + C d^p d'`` whose tangent stiffness and damping at ``load`` are ``k`` and ``c``."""
    ds = n * load / k
    return TireLaw(K=load / ds**n, n=n, C=c / ds**p, p=p)


def laws_for(params, n, p):
    Pf, Pr = halfcar.static_tire_loads_n(params)
    return (law_with_tangent(params.k_wf, params.c_wf, Pf, n, p),
            law_with_tangent(params.k_wr, params.c_wr, Pr, n, p))


def a_w(acc, window):
    return windowed_metrics(apply_weighting_batch(np.atleast_2d(acc), FS, "Wk"), FS,
                            np.atleast_2d(window))["a_w_m_s2"]


def test_linear_laws_give_todays_solver_bit_for_bit():
    speeds = [0.8, 1.1, 0.8, 1.1]
    params = [truck("unloaded")] * 2 + [truck("loaded")] * 2
    laws = [(linear(p.k_wf, p.c_wf), linear(p.k_wr, p.c_wr)) for p in params]
    ref = contact.simulate_runs(params, SHORT, speeds, FS, RADII)
    got = law.simulate_runs_law(params, laws, SHORT, speeds, FS, RADII)
    assert np.array_equal(got.seat_acc, ref.seat_acc) and np.array_equal(got.com_acc, ref.com_acc)
    assert np.array_equal(got.force_max, ref.force_max) and np.array_equal(got.lift_off, ref.lift_off)
    np.testing.assert_allclose(a_w(got.seat_acc, got.window), a_w(ref.seat_acc, ref.window), rtol=1e-6)


@pytest.mark.parametrize("case", ["unloaded", "loaded"])
def test_integrator_with_linear_laws_agrees_with_the_exact_solver(case):
    """The integrator (forced) against the exact piecewise-linear solver, lift-off included (loaded)."""
    p = truck(case)
    speeds = [0.75, 0.95, 1.15]
    laws = [(linear(p.k_wf, p.c_wf), linear(p.k_wr, p.c_wr))] * 3
    ref = contact.simulate_runs([p] * 3, SHORT, speeds, FS, RADII)
    # exact where no tire lifts off (the linear part holds the tires), second order through lift-off
    for substeps, tol in ((1, 1e-4 if case == "unloaded" else 2e-3), (4, 2.5e-4)):
        got = law.simulate_runs_law([p] * 3, laws, SHORT, speeds, FS, RADII, method="integrate",
                                         substeps=substeps)
        np.testing.assert_allclose(a_w(got.seat_acc, got.window), a_w(ref.seat_acc, ref.window), rtol=tol)
        np.testing.assert_allclose(got.lift_off, ref.lift_off, atol=3e-3)
        exact = ref.lift_off == 0  # no switch: the linear part holds the tires, nothing is interpolated
        np.testing.assert_allclose(a_w(got.seat_acc[exact], got.window[exact]),
                                   a_w(ref.seat_acc[exact], ref.window[exact]), rtol=1e-9)
    if case == "loaded":
        assert ref.lift_off.max() > 0.05  # the check covers lift-off and re-contact


@pytest.mark.parametrize("n, p", [(1.3, 0.0), (1.5, 1.5), (1.3, 1.3), (1.6, 0.5)])
def test_progressive_laws_agree_with_solve_ivp_unloaded(n, p):
    """Non-bouncing runs (unloaded truck): seat a_w within 0.5 % of solve_ivp (DOP853, rtol 1e-10)."""
    params = truck("unloaded")
    laws = laws_for(params, n, p)
    spec = track.TrackSpec(bars=1, first_bar_m=0.5, spacing_m=0.8, height_m=0.0045, width_m=0.025, run_out_s=1.0)
    got = law.simulate_runs_law([params], [laws], spec, [0.9], FS, RADII)
    runs = track.build_runs(spec, [0.9], FS, params.wheelbase_m, RADII)
    ref = reference.reference_run(params, laws, runs.r[runs.road[0]], FS)
    assert ref["switches"] == 0 and got.lift_off[0] == 0.0
    a, a_ref = a_w(got.seat_acc, got.window)[0], a_w(ref["acc"][0], runs.window)[0]
    assert abs(a / a_ref - 1) < 5e-3
    # and the largest tire forces
    win = slice(*runs.window[0])
    np.testing.assert_allclose(got.force_max[0], ref["force"][:, win].max(axis=1), rtol=5e-3)


def test_progressive_law_with_lift_off_agrees_with_solve_ivp():
    """A loaded truck whose rear wheel leaves the floor over two bars (few contacts: not yet chaotic)."""
    params = truck("loaded")
    laws = laws_for(params, 1.5, 1.5)
    got = law.simulate_runs_law([params], [laws], SHORT, [0.9], FS, RADII, substeps=2)
    runs = track.build_runs(SHORT, [0.9], FS, params.wheelbase_m, RADII)
    ref = reference.reference_run(params, laws, runs.r[runs.road[0]], FS)
    assert ref["switches"] >= 4 and got.lift_off[0] > 0.02
    assert abs(a_w(got.seat_acc, got.window)[0] / a_w(ref["acc"][0], runs.window)[0] - 1) < 5e-3


@pytest.mark.parametrize("n, p", [(1.5, 1.5), (1.2, 0.0)])
@pytest.mark.parametrize("rigid", [False, True])
def test_static_equilibrium_on_a_flat_floor(n, p, rigid):
    """Bars of 1e-13 m: the truck stays at rest, each tire carrying the lever-rule load."""
    g = 9.80665
    out = []
    for case in ("unloaded", "loaded"):
        prm = truck(case)
        L, lf = prm.wheelbase_m, prm.cog_behind_front_axle_m
        loads = (prm.body_mass_kg * g * (L - lf) / L + prm.front_wheel_mass_kg * g,
                 prm.body_mass_kg * g * lf / L + prm.rear_wheel_mass_kg * g)
        out.append((prm, laws_for(prm, n, p), loads))
    flat = track.TrackSpec(bars=2, first_bar_m=0.5, spacing_m=0.8, height_m=1e-13, width_m=0.025, run_out_s=1.0)
    res = law.simulate_runs_law([o[0] for o in out], [o[1] for o in out], flat, [1.0, 1.0], FS, RADII,
                                     rigid=rigid)
    assert np.abs(res.seat_acc).max() < 1e-9 and np.abs(res.com_acc).max() < 1e-9
    np.testing.assert_allclose(res.force_max, [o[2] for o in out], rtol=1e-9)
    assert np.all(res.lift_off == 0.0)
    # about 23 / 14 kN unloaded and 42 / 6.6 kN loaded (domain notes, section 7)
    np.testing.assert_allclose(res.force_max, [[23.0e3, 14.3e3], [41.8e3, 6.6e3]], rtol=0.01)


def test_tangent_linearisation_for_tiny_bars():
    """A progressive tire and the linear tire of its tangent stiffness and damping at the static load ride
    alike on bars small against the static deflection (first-order agreement), and differ on real bars."""
    params = truck("unloaded")
    front = TireLaw(K=3.0e8, n=1.5, C=4.0e6, p=1.5)
    rear = TireLaw(K=2.5e8, n=1.5, C=3.0e6, p=1.5)
    lin = law.tangent_params(params, front, rear)
    Pf, Pr = halfcar.static_tire_loads_n(params)
    ds = front.static_deflection_m(Pf)
    assert lin.k_wf == pytest.approx(1.5 * Pf / ds) and lin.c_wf == pytest.approx(4.0e6 * ds**1.5)
    ratios = {}
    for h in (2e-5, 4.5e-3):
        spec = track.TrackSpec(bars=2, first_bar_m=0.5, spacing_m=0.8, height_m=h, width_m=0.025, run_out_s=1.0)
        nl = law.simulate_runs_law([params] * 2, [(front, rear)] * 2, spec, [0.8, 1.1], FS, RADII, substeps=2)
        ln = contact.simulate_runs([lin] * 2, spec, [0.8, 1.1], FS, RADII)
        ratios[h] = a_w(nl.seat_acc, nl.window) / a_w(ln.seat_acc, ln.window)
    np.testing.assert_allclose(ratios[2e-5], 1.0, atol=2e-3)
    assert np.max(np.abs(ratios[4.5e-3] - 1.0)) > 5 * np.max(np.abs(ratios[2e-5] - 1.0))


def test_bad_laws_are_refused():
    p = truck("unloaded")
    with pytest.raises(ValueError, match="laws"):
        law.simulate_runs_law([p], [(linear(1e6, 1e3),)], SHORT, [1.0], FS, RADII)
    with pytest.raises(ValueError, match="one entry per run"):
        law.simulate_runs_law([p, p], [(linear(1e6, 1e3), linear(1e6, 1e3))], SHORT, [1.0, 1.0], FS, RADII)


def test_runs_dispatch():
    p = truck("unloaded")
    laws = [laws_for(p, 1.5, 1.5)]
    a = simulate_runs([p], SHORT, [1.0], FS, RADII, laws=laws)
    b = law.simulate_runs_law([p], laws, SHORT, [1.0], FS, RADII)
    c = simulate_runs([p], SHORT, [1.0], FS, RADII)
    d = contact.simulate_runs([p], SHORT, [1.0], FS, RADII)
    assert np.array_equal(a.seat_acc, b.seat_acc) and np.array_equal(c.seat_acc, d.seat_acc)


def test_reference_takes_a_law_outside_the_family_as_its_own():
    """The solve_ivp reference with a generic spring and dashpot written as K d^n + c d' gives the
    family's answer (the truths of benchmarks/off_family_truth.py ride such laws)."""
    from forkride.tirelaw import SpringDashpot

    params = truck("unloaded")
    laws = laws_for(params, 1.3, 0.0)
    generic = tuple(SpringDashpot(lambda d, K=law.K: K * d**1.3, lambda d, K=law.K: 1.3 * K * d**0.3, law.C)
                    for law in laws)
    spec = track.TrackSpec(bars=1, first_bar_m=0.5, spacing_m=0.8, height_m=0.0045, width_m=0.025, run_out_s=1.0)
    runs = track.build_runs(spec, [0.9], FS, params.wheelbase_m, RADII)
    ref = reference.reference_run(params, laws, runs.r[runs.road[0]], FS)
    gen = reference.reference_run(params, generic, runs.r[runs.road[0]], FS)
    np.testing.assert_allclose(gen["acc"], ref["acc"], rtol=1e-6, atol=1e-6)
    assert isinstance(laws[0], TireLaw) and gen["switches"] == ref["switches"]
