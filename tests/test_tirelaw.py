"""The contact-law family against analytic results: Hertzian impact, Hunt-Crossley energy balance,
power-law static points; the law's identification against drops simulated by solve_ivp."""

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp

from forkride import identify
from forkride.identify import bounce, drop_law
from forkride.identify.fit import law_inputs
from forkride.identify.law import identify_law, operating_points
from forkride.tirelaw import TireLaw, cubic_stiffening, hertz_then_linear, linear

G = bounce.STANDARD_GRAVITY


def test_hertz_impact_contact_time_without_gravity():
    # Johnson (1985) 11.4: F = K d^1.5, t_c = 3.2181 (m^2 / (K^2 v))^(1/5)
    law, m = TireLaw(K=2.0e7, n=1.5), 58.1
    for v in (0.5, 2.2, 5.0):
        def rhs(_, y):
            return [y[1], -law.force(y[0], y[1]) / m]  # no gravity

        def out(_, y):
            return y[0]
        out.terminal, out.direction = True, -1
        sol = solve_ivp(rhs, (0, 1), [1e-12, v], events=out, rtol=1e-12, atol=1e-15, max_step=1e-4)
        t_c = sol.t_events[0][0]
        assert t_c == pytest.approx(3.2181 * (m**2 / (law.K**2 * v)) ** 0.2, rel=2e-4)


def test_hunt_crossley_bounce_energy_balance_and_restitution():
    # the energy lost in one contact is the damping's work, and for small alpha v, e = 1 - alpha v
    K, n, alpha, m = 1.5e7, 1.5, 0.02, 30.0
    law = TireLaw(K=K, n=n, C=1.5 * alpha * K, p=n)
    for v in (0.5, 1.0, 2.0):
        def rhs(_, y):
            return [y[1], -law.force(y[0], y[1]) / m]

        def out(_, y):
            return y[0]
        out.terminal, out.direction = True, -1
        sol = solve_ivp(rhs, (0, 1), [0.0, v], events=out, rtol=1e-12, atol=1e-15, max_step=1e-5,
                        dense_output=True)
        v1 = -sol.y_events[0][0][1]
        e = v1 / v
        work, _ = quad(lambda t: law.C * sol.sol(t)[0] ** n * sol.sol(t)[1] ** 2, 0, sol.t_events[0][0],
                       limit=200)
        assert 0.5 * m * (v**2 - v1**2) == pytest.approx(work, rel=1e-6)
        assert e == pytest.approx(1 - alpha * v, abs=2 * (alpha * v) ** 2)  # first order in alpha v


def test_power_law_static_point_and_tangents():
    law = TireLaw(K=3.0e7, n=1.4, C=4.0e5, p=0.6)
    for w in (6.6e3, 14.3e3, 23.0e3, 41.8e3):
        d = law.static_deflection_m(w)
        assert law.force(d, 0.0) == pytest.approx(w, rel=1e-12)  # equilibrium
        h = 1e-7
        assert law.tangent_stiffness_n_per_m(w) == pytest.approx(
            (law.force(d + h, 0.0) - law.force(d - h, 0.0)) / (2 * h), rel=1e-6)
        assert law.tangent_stiffness_n_per_m(w) == pytest.approx(1.4 * w / d, rel=1e-12)
        assert law.tangent_damping_n_s_per_m(w) == pytest.approx(
            (law.force(d, 1e-3) - law.force(d, 0.0)) / 1e-3, rel=1e-9)
    # the linear tire: its k and c everywhere; the force can only push
    lin = linear(2.0e6, 2500.0)
    assert lin.tangent_stiffness_n_per_m(1e4) == 2.0e6 and lin.tangent_damping_n_s_per_m(1e4) == 2500.0
    assert lin.force(0.001, -10.0) == 0.0 and lin.force(-0.001, 1.0) == 0.0
    with pytest.raises(ValueError, match="'n'"):
        TireLaw(K=1.0, n=5.0)


def test_operating_point_uncertainty_and_correlation_match_a_monte_carlo_of_the_law():
    # the delta method of operating_points against the law's parameters drawn from their covariance
    # and solved for the static point directly, draw by draw
    law, d_ref = TireLaw(K=3.0e7, n=1.4, C=4.0e5, p=0.6), 0.007
    theta = np.array([np.log(law.K * d_ref ** (law.n - 1)), law.n, np.log(law.C * d_ref**law.p), law.p])
    sd = np.array([0.004, 0.003, 0.01, 0.008])
    corr = np.array([[1, 0.3, 0.8, -0.2], [0.3, 1, 0.4, -0.1], [0.8, 0.4, 1, -0.5], [-0.2, -0.1, -0.5, 1]])
    cov = corr * np.outer(sd, sd)
    record = {"form": "power", "parameters": law.as_dict(), "covariance": cov.tolist(), "d_ref_m": d_ref,
              "max_deflection_m": 0.05}
    loads = {"unloaded_front": 23.0e3, "loaded_rear": 6.6e3}
    got = operating_points(record, loads)
    draws = np.random.default_rng(7).multivariate_normal(theta, cov, 4000)
    for case, w in loads.items():
        kt, ct = [], []
        for lk, n, lc, p in draws:
            dr = TireLaw(K=np.exp(lk) * d_ref ** (1 - n), n=n, C=np.exp(lc) * d_ref ** (-p), p=p)
            kt.append(dr.tangent_stiffness_n_per_m(w))
            ct.append(dr.tangent_damping_n_s_per_m(w))
        lk_t, lc_t = np.log(kt), np.log(ct)
        op = got[case]
        assert op["tangent_stiffness_rel_sd"] == pytest.approx(np.std(lk_t), rel=0.06), case
        assert op["tangent_damping_rel_sd"] == pytest.approx(np.std(lc_t), rel=0.06), case
        assert op["tangent_correlation"] == pytest.approx(np.corrcoef(lk_t, lc_t)[0, 1], abs=0.04), case


def test_drop_simulation_of_the_linear_law_is_the_closed_form():
    # solve_ivp with events against Eq. 3 with the push-only end (two independent integrations)
    k, c, m = 1.57e6, 1661.0, 30.0
    motion = drop_law.simulate_drop(linear(k, c), m, 0.25, t_release_s=0.05)
    kin = bounce.simulate_kinematics(k, c, m, 0.25, t_release_s=0.05)
    n = 5
    np.testing.assert_allclose(motion.t_touch[:n], kin.t_touch[:n], rtol=1e-8)
    np.testing.assert_allclose(motion.v_touch[:n], kin.v_touch[:n], rtol=1e-7)
    t = np.linspace(0, kin.t_touch[n], 20001)
    np.testing.assert_allclose(motion.velocity(t), bounce.velocity(t, kin), atol=1e-6)


def _drops(law, m, heights, fs=25600, noise=1.0, hp=0.7):
    out = []
    for i, h in enumerate(heights):
        rec = drop_law.synthesise_law(law, m, h, fs_hz=fs, noise_rms=noise, highpass_hz=hp, seed=i)
        out.append(law_inputs(rec, identify.identify_record(rec, m, h)))
    return out


LOADS = {"loaded_rear": 6.6e3, "unloaded_rear": 14.3e3, "unloaded_front": 23.0e3, "loaded_front": 41.8e3}


@pytest.mark.parametrize("name,n,p,m,fs", [("hertz-dashpot", 1.5, 0.0, 58.1, 25600),
                                          ("hunt-crossley", 1.4, 1.4, 30.0, 51200),
                                          ("power", 1.3, 0.5, 58.1, 12800)])
def test_known_progressive_law_recovered_at_the_trucks_loads(name, n, p, m, fs):
    # done-when: static deflection and tangent stiffness under 6.6-42 kN within 5 % of the truth
    d_ref = 0.010
    K = 2.0e6 * d_ref ** (1 - n)  # secant stiffness 2 MN/m at 10 mm
    C = 1.5 * 0.2 * K if p == n else 2500.0 * d_ref ** (-p)  # Hunt-Crossley alpha = 0.2 s/m, or 2.5 kN s/m at 10 mm
    truth = TireLaw(K=K, n=n, C=C, p=p)
    drops = _drops(truth, m, [0.25], fs=fs)
    k = drops[0]["result"]["recommended"]["k"]
    c = drops[0]["result"]["recommended"]["c"]
    rec = identify_law(drops, m, k, c)
    assert rec["form"] != "kelvin_voigt" and rec["fallback"] is None, rec["evidence"]
    assert rec["evidence"]["delta_bic"] < -10
    # a law of the family with a damping that vanishes at touchdown (p > 0) fits to the noise: no lack
    # of fit. (With a dashpot, p = 0, the drop simulator lets the tire spring back at once after
    # lift-off while the fit's contact, like the ride's, keeps the clipped force until the wheel is
    # back at touch height: residuals 1.65 times the noise variance, and the fit says so.)
    chi2 = rec["evidence"]["reduced_chi_square"]["law"]
    if p > 0:
        assert not rec["evidence"]["lack_of_fit"] and rec["range_split"] is None and chi2 < 1.2, chi2
    else:
        assert rec["evidence"]["lack_of_fit"] == (chi2 > 1.5)
    assert rec["parameters"]["n"] == pytest.approx(n, abs=0.05)
    got = operating_points(rec, LOADS)
    for case, w in LOADS.items():
        assert got[case]["static_deflection_m"] == pytest.approx(truth.static_deflection_m(w), rel=0.05), case
        assert got[case]["tangent_stiffness_n_per_m"] == pytest.approx(truth.tangent_stiffness_n_per_m(w),
                                                                        rel=0.05), case
        # the stated uncertainty covers the error: within 3 sigma of fit plus extrapolation
        err = abs(np.log(got[case]["tangent_stiffness_n_per_m"] / truth.tangent_stiffness_n_per_m(w)))
        sd = np.hypot(got[case]["tangent_stiffness_rel_sd"], got[case]["extrapolation_rel_sd"])
        assert err < max(3 * sd, 0.01), (case, err, sd)
    # the loaded front wheel works beyond the drop's deflection
    assert got["loaded_front"]["extrapolated"] and not got["loaded_rear"]["extrapolated"]


@pytest.mark.slow
@pytest.mark.parametrize("make", [cubic_stiffening, hertz_then_linear], ids=["cubic", "hertz-then-linear"])
@pytest.mark.parametrize("m,k_ref,c", [(58.1, 2.053e6, 2497.0), (30.0, 1.57e6, 1661.0)], ids=["front", "rear"])
def test_a_tire_outside_the_family_is_flagged_and_its_uncertainty_covers_the_truth(make, m, k_ref, c):
    # no K d^n + C d^p d' follows these tires over the truck's loads: the fit's covariance (noise only)
    # says 0.3-1.4 % where the tangent is 13-32 % off; the lack of fit must show, and the stated
    # uncertainty of the tangent (fit, extrapolation, form; 90 %) must cover the truth
    truth = make(k_ref, c)
    drops = _drops(truth, m, [0.25, 0.24])
    rec = identify_law(drops, m, np.mean([d["result"]["recommended"]["k"] for d in drops]),
                       np.mean([d["result"]["recommended"]["c"] for d in drops]))
    assert rec["evidence"]["lack_of_fit"] and rec["evidence"]["reduced_chi_square"]["law"] > 1.5
    assert rec["form"] != "kelvin_voigt" and rec["range_split"] is not None
    loads = {k: v for k, v in LOADS.items() if k.endswith("front" if m > 50 else "rear")}
    for case, op in operating_points(rec, loads).items():
        err = abs(np.log(op["tangent_stiffness_n_per_m"] / truth.tangent_stiffness_n_per_m(loads[case])))
        sd = np.sqrt(op["tangent_stiffness_rel_sd"] ** 2 + op["extrapolation_rel_sd"] ** 2
                     + op["form_stiffness_rel_sd"] ** 2)
        assert op["form_stiffness_rel_sd"] > 0
        assert err < 1.645 * sd, (case, err, sd)


@pytest.mark.parametrize("fs,m,h", [(12800, 30.0, 0.20), (51200, 58.1, 0.30)])
def test_linear_tire_stays_linear(fs, m, h):
    k, c = (1.57e6, 1661.0) if m == 30.0 else (2.053e6, 2497.0)
    drops = _drops(linear(k, c), m, [h, h - 0.005], fs=fs)
    rec = identify_law(drops, m, np.mean([d["result"]["recommended"]["k"] for d in drops]),
                       np.mean([d["result"]["recommended"]["c"] for d in drops]))
    assert rec["form"] == "kelvin_voigt"
    # the rule's two gates: no decisive evidence, or evidence for exponents that are a linear tire's
    # (a 50 kHz record can lower the BIC by fitting the integrator's own error at lift-off)
    fitted = rec["evidence"]["law_fitted"]
    assert rec["evidence"]["delta_bic"] > -10 or (abs(fitted["n"] - 1) < 0.015 and fitted["p"] < 0.05)
    assert fitted["n"] == pytest.approx(1.0, abs=0.015) and fitted["p"] < 0.05
    assert rec["parameters"]["K"] == pytest.approx(k, rel=0.02) and rec["parameters"]["C"] == pytest.approx(c, rel=0.08)


def test_one_bounce_falls_back_to_the_linear_tire():
    law = TireLaw(K=2.0e6 * 0.01 ** -0.5, n=1.5, C=2500.0, p=0.0)
    drops = _drops(law, 58.1, [0.25])
    for d in drops:  # only the first impact's window is left
        d["impacts"] = d["impacts"][:2]
        d["impacts"][1] = {**d["impacts"][1], "peak_m_per_s2": 0.0}
    rec = identify_law(drops, 58.1, 2.0e6, 2500.0)
    assert rec["form"] == "kelvin_voigt" and "not identifiable" in rec["fallback"]
    assert rec["parameters"]["K"] == 2.0e6


def test_clipped_drops_fall_back_to_the_linear_tire():
    # a progressive tire whose every drop has its peaks flattened (an overloaded sensor's soft limit):
    # the pulse shape is the sensor's, not the law's, so the linear tire is kept and says why
    import dataclasses
    law = TireLaw(K=2.0e6 * 0.01 ** -0.5, n=1.5, C=2500.0, p=0.0)
    rec = drop_law.synthesise_law(law, 58.1, 0.25, fs_hz=25600, noise_rms=1.0, highpass_hz=0.7, seed=3)
    a = np.minimum(rec.a, 0.8 * rec.a.max()) + np.random.default_rng(0).normal(0, 0.5, len(rec.a))
    rec = dataclasses.replace(rec, a=a)
    res = identify.identify_record(rec, 58.1, 0.25)
    assert "clipped_plateau" in [f["code"] for f in res["signal_flags"]]
    out = identify_law([law_inputs(rec, res)], 58.1, res["recommended"]["k"], res["recommended"]["c"])
    assert out["form"] == "kelvin_voigt" and "clipped" in out["fallback"]
    assert out["parameters"]["K"] == res["recommended"]["k"] and out["evidence"] is None


def _fit_supplier(tmp_path, monkeypatch, name, records):
    """Write a supplier folder of delimited exports (``records``: position -> (mass, [records])) with its
    supplier.yaml, and run the fit stage on both positions as the workflow does. Returns the fits and
    config.yaml."""
    from pathlib import Path

    import yaml

    from forkride import exports
    from forkride.pipeline import stages
    from forkride.pipeline.manifest import manifest_record

    repo = Path(__file__).resolve().parents[1]
    cfg = yaml.safe_load((repo / "config.yaml").read_text(encoding="utf-8"))
    folder = tmp_path / "raw_data" / name.lower()
    folder.mkdir(parents=True)
    positions = {}
    for pos, (m, recs) in records.items():
        files = [f"{pos}_{i}.csv" for i in range(len(recs))]
        for fname, rec in zip(files, recs):
            exports.write_delimited(folder / fname, rec, units="m/s^2")
        positions[pos] = {"model": "T1", "size": "6.00-9", "mass_kg": m, "drop_height_m": 0.25, "files": files}
    (folder / "supplier.yaml").write_text(yaml.safe_dump({"manufacturer": name, "positions": positions}),
                                          encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    man = manifest_record(Path("raw_data") / folder.name, repo / "workflow" / "schemas" / "supplier.schema.yaml",
                          max_file_bytes=2**26)
    fits = {pos: stages.fit_position(man, pos, reference_tires=cfg["reference_tires"], protocol=cfg["protocol"],
                                     max_file_bytes=2**26, vehicle=cfg["vehicle"])[0] for pos in records}
    return fits, cfg


def test_clipped_supplier_is_fitted_linear_with_a_flag(tmp_path, monkeypatch):
    # end to end through the fit stage: the fit record keeps the linear tire, says why in its law and
    # carries a law_fallback flag; the rear tire of the same supplier still gets its law
    import dataclasses

    law = TireLaw(K=2.0e6 * 0.01 ** -0.5, n=1.5, C=2500.0, p=0.0)
    records = {}
    for pos, m, clip in (("front", 58.1, True), ("rear", 30.0, False)):
        recs = []
        for i, h in enumerate((0.25, 0.24)):
            rec = drop_law.synthesise_law(law, m, h, fs_hz=25600, noise_rms=1.0, highpass_hz=0.7, seed=10 + i)
            if clip:
                a = np.minimum(rec.a, 0.8 * rec.a.max()) + np.random.default_rng(i).normal(0, 0.5, len(rec.a))
                rec = dataclasses.replace(rec, a=a)
            recs.append(rec)
        records[pos] = (m, recs)
    fits, _ = _fit_supplier(tmp_path, monkeypatch, "ClipCo", records)
    front, rear = fits["front"], fits["rear"]
    assert front["status"] == "fitted" and front["law"]["form"] == "kelvin_voigt"
    assert "clipped" in front["law"]["fallback"]
    (flag,) = [f for f in front["flags"] if f["code"] == "law_fallback"]
    assert "clipped" in flag["message"] and "linear tire is used" in flag["message"]
    assert rear["law"]["form"] != "kelvin_voigt" and rear["law"]["fallback"] is None
    assert not [f for f in rear["flags"] if f["code"] == "law_fallback"]


@pytest.mark.slow
def test_a_supplier_outside_the_family_carries_a_note_and_a_wider_ranking_interval(tmp_path, monkeypatch):
    # end to end through the fit stage and the ranking's uncertainty: the cubic-stiffening front tire
    # gets a law_lack_of_fit note (a model note, not an input flag) and a form part in its stiffness
    # uncertainty; the rear tire, a power law of the family, gets neither
    from forkride.compare.uncertainty import tire_uncertainty
    from forkride.pipeline import stages
    from forkride.pipeline.quality import MODEL_NOTE_CODES

    laws = {"front": cubic_stiffening(2.053e6, 2497.0),
            "rear": TireLaw(K=1.57e6 * 0.01**-0.3, n=1.3, C=1661.0 * 0.01**-0.5, p=0.5)}
    records = {pos: (m, [drop_law.synthesise_law(laws[pos], m, h, fs_hz=25600, noise_rms=1.0, highpass_hz=0.7,
                                                 seed=20 + i) for i, h in enumerate((0.25, 0.24))])
               for pos, m in (("front", 58.1), ("rear", 30.0))}
    fits, cfg = _fit_supplier(tmp_path, monkeypatch, "OffCo", records)
    (note,) = [f for f in fits["front"]["flags"] if f["code"] == "law_lack_of_fit"]
    assert "law_lack_of_fit" in MODEL_NOTE_CODES and "not described" in note["message"]
    assert not [f for f in fits["rear"]["flags"] if f["code"] == "law_lack_of_fit"]
    u = {pos: tire_uncertainty(fits[pos], cfg["ranking"]["uncertainty"]) for pos in fits}
    assert u["front"]["parts"]["k"]["form"] > 0.1 and u["front"]["sigma_k_rel"] > 0.2
    assert "form" not in u["rear"]["parts"]["k"]
    # the ranking takes it: a few draws of the supplier's Monte Carlo run with the widened uncertainty
    rec = stages.robust_supplier(fits, "offco", vehicle=cfg["vehicle"], ranking={**cfg["ranking"], "draws": 2})
    assert rec["status"] == "evaluated" and rec["uncertainty"]["front"]["parts"]["k"]["form"] > 0.1
