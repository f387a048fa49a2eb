"""The ranking model's pieces: the test track, batched ISO metrics, tire uncertainty, the tie rule."""

import math

import numpy as np
import pytest

from forkride.compare import ranking, robust, uncertainty
from forkride.evaluate import iso2631
from forkride.evaluate.batch import apply_weighting_batch, windowed_metrics
from forkride.ride import road, track

UNC = {"transfer_k_rel": 0.03, "transfer_c_rel": 0.10, "single_drop_repeat_k_rel": 0.02,
       "single_drop_repeat_c_rel": 0.05, "reference_k_rel": 0.05, "reference_c_rel": 0.15}


def spec(**kw):
    base = dict(bars=4, first_bar_m=1.0, spacing_m=0.8, height_m=0.0045, width_m=0.025, run_out_s=2.0,
                geometry="point")
    return track.TrackSpec(**{**base, **kw})


# ------------------------------------------------------------------------------------ track


def test_point_track_is_the_bar_profile_and_the_rear_sees_it_a_wheelbase_later():
    s = spec()
    fs, v, L = 2000.0, 0.9, 1.354
    run = track.build_runs(s, [v], fs, L, (0.32, 0.255))
    t = np.arange(run.r.shape[-1]) / fs
    x = v * t
    on_front = np.zeros_like(t, dtype=bool)
    for e in track.bar_edges(s):
        on_front |= (x >= e) & (x < e + s.width_m)
    np.testing.assert_array_equal(run.r[0, 0] > 0, on_front)
    assert run.r[0, 0].max() == pytest.approx(0.0045)
    # the rear input is the front one delayed by L / v (to one sample)
    lag = int(round(L / v * fs))
    assert np.mean(run.r[0, 1, lag:] == run.r[0, 0, :-lag]) > 0.995
    # window: from the first bar to run_out_s after the rear leaves the last bar
    start, end = run.window[0] / fs
    assert start == pytest.approx((1.0 - s.width_m / 2) / v, abs=1 / fs)
    last = track.bar_edges(s)[-1]
    assert end == pytest.approx((last + s.width_m + L) / v + 2.0, abs=3 / fs)


def test_rolling_geometry_is_the_rigid_wheel_path():
    s = spec(geometry="rolling")
    R = 0.32
    x = np.linspace(0.5, 1.5, 2001)
    z = track.bar_height(x, track.bar_edges(s), s, R)
    expect = road.wheel_centre_lift(x - (1.0 + s.width_m / 2), R, s.height_m, s.width_m)
    np.testing.assert_allclose(z, expect, atol=1e-15)
    # it lifts the wheel over sqrt(2 R h - h^2) before and after the bar: longer than the bar
    assert track.lift_half_length_m(s, R) == pytest.approx(s.width_m / 2 + math.sqrt(2 * R * 0.0045 - 0.0045**2))


def test_jitter_is_seeded_and_keeps_bars_apart():
    s = spec(bars=10, spacing_jitter_rel=0.2)
    a = track.bar_edges(s, np.random.default_rng(1))
    b = track.bar_edges(s, np.random.default_rng(1))
    np.testing.assert_array_equal(a, b)
    assert np.all(np.diff(a) >= 1.5 * s.width_m)
    assert not np.allclose(np.diff(a), s.spacing_m)


def test_iso8608_floor_has_the_class_psd():
    rng = np.random.default_rng(3)
    x, z = track.iso8608_profile(400.0, "iso8608_a", rng, dx_m=0.02)
    keep = x > track.FLOOR_FADE_M
    zz = z[keep] - z[keep].mean()
    f = np.fft.rfftfreq(zz.size, 0.02)
    P = 2 * np.abs(np.fft.rfft(zz)) ** 2 * 0.02 / zz.size  # one-sided PSD, m^3
    band = (f > 0.05) & (f < 1.0)
    # Gd(n) n^2 is flat at Gd(n0) n0^2 for an ISO 8608 profile
    level = np.median(P[band] * (f[band] / 0.1) ** 2)
    assert level == pytest.approx(16e-6, rel=0.25)


# ------------------------------------------------------------------------- batch ISO metrics


def test_batched_weighting_equals_the_single_record_function():
    rng = np.random.default_rng(0)
    a = rng.standard_normal((3, 3000))
    w = apply_weighting_batch(a, 1000.0, "Wk")
    for i in range(3):
        np.testing.assert_allclose(w[i], iso2631.apply_weighting(a[i], 1000.0, "Wk"), atol=1e-12)


def test_windowed_metrics_of_a_sinusoid():
    fs, f0, A = 1000.0, 4.0, 1.3
    t = np.arange(20000) / fs
    aw = A * np.sin(2 * np.pi * f0 * t)[None, :]
    win = np.array([[2000, 2000 + 10 * 250]])  # 10 whole periods
    m = windowed_metrics(aw, fs, win)
    assert m["a_w_m_s2"][0] == pytest.approx(A / math.sqrt(2), rel=1e-9)
    # VDV of a sinusoid over T: (3/8 A^4 T)^(1/4)
    assert m["vdv_m_s175"][0] == pytest.approx((3 / 8 * A**4 * 2.5) ** 0.25, rel=1e-6)
    assert m["max_abs_m_s2"][0] == pytest.approx(A, rel=1e-4)


# ------------------------------------------------------------------------- tire uncertainty


def _fit(ks, cs, k_imp, c_imp, ci_rel=0.002):
    drops = [{"status": "accepted", "result": {"methods": {"waveform": {
        "k": k, "c": c, "k_ci95": [k * (1 - ci_rel), k * (1 + ci_rel)], "c_ci95": [c * (1 - ci_rel), c * (1 + ci_rel)]}}}}
        for k, c in zip(ks, cs)]
    k, c = float(np.mean(ks)), float(np.mean(cs))
    return {"tire": {"source": "fitted"}, "drops": drops, "combined": {
        "recommended": {"method": "waveform", "k": k, "c": c, "count": len(ks),
                        "k_std": float(np.std(ks, ddof=1)) if len(ks) > 1 else 0.0,
                        "c_std": float(np.std(cs, ddof=1)) if len(cs) > 1 else 0.0},
        "methods": {"waveform": {"k_mean": k, "c_mean": c}, "impacts": {"k_mean": k_imp, "c_mean": c_imp}}}}


def test_uncertainty_combines_the_four_parts_by_the_stated_formula():
    ks, cs = [2.0e6, 2.1e6], [2500.0, 2400.0]
    u = uncertainty.tire_uncertainty(_fit(ks, cs, 2.05e6 * 1.03, 2450.0 * 0.9), UNC)
    k, c = 2.05e6, 2450.0
    fit_k = 0.002 / 1.96, 0.002 / 1.96  # each drop's half-width relative to its own value
    u_fit = math.sqrt((fit_k[0] ** 2 + fit_k[1] ** 2) / 2) / math.sqrt(2)
    u_rep = np.std(ks, ddof=1) / k
    u_meth = abs(k * 1.03 - k) / math.sqrt(3) / k
    assert u["sigma_k_rel"] == pytest.approx(math.sqrt(u_fit**2 + u_rep**2 + u_meth**2 + 0.03**2), rel=1e-12)
    u_rep_c = np.std(cs, ddof=1) / c
    assert u["parts"]["c"]["repeat"] == pytest.approx(u_rep_c)
    assert u["parts"]["c"]["method"] == pytest.approx(0.1 / math.sqrt(3))


def test_one_drop_uses_the_configured_repeat_spread_and_reference_tires_their_own():
    u = uncertainty.tire_uncertainty(_fit([2.0e6], [2500.0], 2.0e6, 2500.0), UNC)
    assert u["parts"]["k"]["repeat"] == 0.02 and u["parts"]["c"]["repeat"] == 0.05
    ref = uncertainty.tire_uncertainty({"tire": {"source": "reference"}}, UNC)
    assert (ref["sigma_k_rel"], ref["sigma_c_rel"]) == (0.05, 0.15)


def test_repeat_and_fit_correlations_combine_by_the_summed_covariance():
    # three drops whose c rises exactly with k (repeat correlation 1), each fit with its own k-c
    # correlation of -0.5; the method, transfer parts uncorrelated
    ks, cs = [2.0e6, 2.1e6, 2.2e6], [2400.0, 2500.0, 2600.0]
    fit = _fit(ks, cs, 2.1e6, 2500.0)
    for d in fit["drops"]:
        d["result"]["methods"]["waveform"]["kc_correlation"] = -0.5
    fit["combined"]["recommended"]["kc_correlation"] = float(np.corrcoef(ks, cs)[0, 1])
    u = uncertainty.tire_uncertainty(fit, UNC)
    assert u["correlation_parts"] == {"fit": -0.5, "repeat": pytest.approx(1.0), "method": 0.0, "transfer": 0.0}
    pk, pc = u["parts"]["k"], u["parts"]["c"]
    cov = -0.5 * pk["fit"] * pc["fit"] + pk["repeat"] * pc["repeat"]
    assert u["correlation"] == pytest.approx(cov / (u["sigma_k_rel"] * u["sigma_c_rel"]), rel=1e-12)
    assert 0 < u["correlation"] < 1
    # two drops always lie on a line: no repeat correlation is taken from them
    two = uncertainty.tire_uncertainty(_fit(ks[:2], cs[:2], 2.05e6, 2450.0), UNC)
    assert two["correlation_parts"]["repeat"] == 0.0 and two["correlation"] == 0.0


def test_correlated_draws_have_the_stated_correlation_and_keep_the_independent_stream():
    sig = {"front": {"sigma_k_rel": 0.05, "sigma_c_rel": 0.12, "correlation": 0.7},
           "rear": {"sigma_k_rel": 0.04, "sigma_c_rel": 0.10}}
    f = uncertainty.draw_factors(sig, 20000, np.random.default_rng(3))
    lk, lc = np.log(f["front_k"]), np.log(f["front_c"])
    # sampling error of r: (1 - rho^2) / sqrt(N) = 0.004
    assert np.corrcoef(lk, lc)[0, 1] == pytest.approx(0.7, abs=0.02)
    assert np.std(lk) == pytest.approx(0.05, rel=0.02) and np.std(lc) == pytest.approx(0.12, rel=0.02)
    # the same normal numbers in the same order as uncorrelated draws
    rng = np.random.default_rng(3)
    z = [rng.standard_normal(20000) for _ in range(4)]
    assert np.array_equal(f["front_k"], np.exp(0.05 * z[0]))
    assert np.array_equal(f["rear_k"], np.exp(0.04 * z[2])) and np.array_equal(f["rear_c"], np.exp(0.10 * z[3]))
    assert abs(np.corrcoef(np.log(f["rear_k"]), np.log(f["rear_c"]))[0, 1]) < 0.03


# ------------------------------------------------------------------------------ rank and ties


def test_rank_probabilities_and_the_tie_rule():
    rng = np.random.default_rng(7)
    D = 4000
    scores = {
        "a": 1.0 + 0.01 * rng.standard_normal(D),   # clearly best
        "b": 1.5 + 0.10 * rng.standard_normal(D),   # b and c overlap heavily: tied
        "c": 1.52 + 0.10 * rng.standard_normal(D),
        "d": 3.0 + 0.10 * rng.standard_normal(D),   # clearly worst
    }
    st = ranking.rank_statistics(scores, 0.8)
    assert st["order"] == ["a", "b", "c", "d"]
    assert st["tie_group"] == {"a": 1, "b": 2, "c": 2, "d": 3}
    assert ranking.tie_groups(st) == [["a"], ["b", "c"], ["d"]]
    for s, p in st["rank_probabilities"].items():
        assert sum(p) == pytest.approx(1.0)
    assert st["rank_probabilities"]["a"][0] == 1.0
    # P(b better than c) for two normals 0.02 apart with sd 0.1 each: Phi(0.02 / (0.1 sqrt 2))
    expect = 0.5 * (1 + math.erf(0.02 / (0.1 * math.sqrt(2)) / math.sqrt(2)))
    assert st["p_better_than_next"]["b"] == pytest.approx(expect, abs=0.02)
    assert st["p_better_than_next"]["d"] is None
    # a stricter threshold cannot split a group; a looser one (0.51) separates b and c? no: P ~ 0.56
    assert ranking.rank_statistics(scores, 0.55)["tie_group"]["c"] == 3


def test_supplier_streams_are_independent_of_the_other_suppliers():
    a = np.random.default_rng(uncertainty.supplier_seed(5, "tablone")).standard_normal(3)
    b = np.random.default_rng(uncertainty.supplier_seed(5, "tablone")).standard_normal(3)
    c = np.random.default_rng(uncertainty.supplier_seed(5, "softgrip")).standard_normal(3)
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)


# --------------------------------------------------------------------- Monte Carlo on real fits

import json  # noqa: E402
from pathlib import Path  # noqa: E402

import yaml  # noqa: E402

from forkride.pipeline.stages import rank_fit_folder, robust_supplier  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
CFG = yaml.safe_load((REPO / "config.yaml").read_text())


def _reference_fits():
    tires = CFG["reference_tires"]
    return {pos: {"status": "reference", "reason": "", "tire": {**tires[pos], "source": "reference"}}
            for pos in ("front", "rear")}


def test_monte_carlo_is_reproducible_and_each_supplier_has_its_own_stream():
    rk = {**CFG["ranking"], "draws": 4, "speeds_m_per_s": [0.9, 1.1]}
    a = robust_supplier(_reference_fits(), "aa", vehicle=CFG["vehicle"], ranking=rk)
    b = robust_supplier(_reference_fits(), "aa", vehicle=CFG["vehicle"], ranking=rk)
    c = robust_supplier(_reference_fits(), "bb", vehicle=CFG["vehicle"], ranking=rk)
    assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)
    assert a["factors"] != c["factors"]
    # the nominal runs do not depend on the draws simulated beside them (to rounding: the batch's
    # arithmetic is vectorised over its runs)
    for key, vals in a["cases"]["loaded"]["nominal"].items():
        np.testing.assert_allclose(vals, c["cases"]["loaded"]["nominal"][key], rtol=1e-12, atol=0, err_msg=key)
    # uncertainty of the paper's Table 1 tires: the configured reference values
    assert a["uncertainty"]["front"]["sigma_k_rel"] == CFG["ranking"]["uncertainty"]["reference_k_rel"]


def _ranked_with_scale(job, scale):
    return job(k_scale=scale)


@pytest.fixture(scope="module")
def demo_fits(tmp_path_factory):
    """The demo suppliers' fit records, fitted in this process (as the workflow's fit rules write them)."""
    from workflow_utils import fit_records

    return fit_records(tmp_path_factory.mktemp("fits"))


@pytest.mark.slow
def test_tie_groups_survive_a_5_percent_change_of_every_tire_stiffness(demo_fits):
    """The point of the ranking model: k x 0.95 or x 1.05 for every tire (its tangents at every load for a
    progressive tire) reverses no pair of suppliers the ranking separates, keeps every clear boundary
    between groups and splits no clear tie (reduced Monte Carlo: 40 draws; benchmarks/robust_stability.py
    runs the full study). The tie rule is a threshold on P(better than the next): a boundary whose P lies
    within the draws' binomial noise (0.063 at 40 draws) and the shift's reach of it (MARGIN) can cross it
    either way; those are the marginal verdicts the report prints with their P. Groups do not chain: a
    clear tie of neighbours may still be split, but only by a member of the group above that the shifted
    draws separate from the second and that was no clear tie with it either."""
    MARGIN = 0.15
    rk = {**CFG["ranking"], "draws": 40}
    t = CFG["ranking"]["tie_probability"]
    from concurrent.futures import ProcessPoolExecutor
    from functools import partial

    # the three rankings are independent: one process each, so that both cores work (the numbers are each
    # process's own, as they would be in turn)
    scales = (1.0, 0.95, 1.05)
    job = partial(rank_fit_folder, demo_fits, vehicle=CFG["vehicle"], ranking=rk)
    with ProcessPoolExecutor(max_workers=len(scales)) as pool:
        stats = dict(zip(scales, pool.map(_ranked_with_scale, [job] * len(scales), scales)))
    nominal = stats[1.0]
    order, p_next = nominal["order"], nominal["p_better_than_next"]
    cuts = [j for j in range(1, len(order)) if p_next[order[j - 1]] >= t + MARGIN]
    ties = [j for j in range(1, len(order)) if p_next[order[j - 1]] <= t - MARGIN]
    assert cuts, nominal  # the ranking separates something clearly
    for scale in (0.95, 1.05):
        g0, g = nominal["tie_group"], stats[scale]["tie_group"]
        for a in order:
            for b in order:
                assert not (g0[a] < g0[b] and g[a] > g[b]), (scale, a, b, stats[scale])  # no reversal
        for j in cuts:
            above, below = order[:j], order[j:]
            assert max(g[s] for s in above) < min(g[s] for s in below), (scale, j, stats[scale])
        P, P0 = stats[scale]["pairwise_p_better"], nominal["pairwise_p_better"]
        for j in ties:
            a, b = order[j - 1], order[j]
            if g[a] != g[b]:
                split_by = [x for x in g if g[x] == g[a] and max(P[x][b], P[b][x]) >= t]
                assert split_by, (scale, j, stats[scale])
                assert all(max(P0[x][b], P0[b][x]) > t - MARGIN for x in split_by), (scale, j, stats[scale])


@pytest.mark.parametrize("n,p", [(1.0, 0.0), (1.45, 1.45), (1.3, 0.5)])
def test_a_law_draw_scales_the_tangents_at_every_static_load(n, p):
    # the Monte Carlo's factors are on the tangent stiffness and damping: K f^n, C g f^p must scale the
    # tangents n W / d_s and C d_s^p by f and g whatever the load (tirelaw's own derivatives, analytic)
    from forkride.tirelaw import TireLaw

    law = TireLaw(K=2.0e6 * 0.01 ** (1 - n), n=n, C=2500.0 * 0.01 ** (-p), p=p)
    tire = {"k_n_per_m": 2.0e6, "c_n_s_per_m": 2500.0, "law": law.as_dict()}
    drawn = robust.law_draw(tire, 1.07, 0.9)
    for w in (6.6e3, 14.3e3, 41.8e3):
        assert drawn.tangent_stiffness_n_per_m(w) == pytest.approx(1.07 * law.tangent_stiffness_n_per_m(w), rel=1e-12)
        assert drawn.tangent_damping_n_s_per_m(w) == pytest.approx(0.9 * law.tangent_damping_n_s_per_m(w), rel=1e-12)
    lin = robust.law_draw({"k_n_per_m": 2.0e6, "c_n_s_per_m": 2500.0}, 1.07, 0.9)
    assert lin.is_linear and lin.K == pytest.approx(2.14e6) and lin.C == pytest.approx(2250.0)


def test_a_scaled_tire_moves_every_operating_point_alike():
    # the stability check's perturbation (k x 1.05 for every tire) must reach a progressive tire's law and
    # operating points as it reaches a linear tire's k: the scaled law's tangents at the static loads are
    # 1.05 x the law's own (tirelaw's derivatives), and the operating points' tangents follow
    from forkride.tirelaw import TireLaw

    law = TireLaw(K=2.0e6 * 0.01 ** (1 - 1.4), n=1.4, C=2500.0 * 0.01 ** -0.6, p=0.6)
    loads = {"unloaded": 14.3e3, "loaded": 41.8e3}
    ops = {case: {"k_n_per_m": law.tangent_stiffness_n_per_m(w), "c_n_s_per_m": law.tangent_damping_n_s_per_m(w)}
           for case, w in loads.items()}
    tire = {"k_n_per_m": 2.0e6, "c_n_s_per_m": 2500.0, "law": law.as_dict(), "operating_points": ops}
    out = robust.scaled_tire(tire, 1.05)
    moved = TireLaw(**out["law"])
    for case, w in loads.items():
        assert moved.tangent_stiffness_n_per_m(w) == pytest.approx(1.05 * ops[case]["k_n_per_m"], rel=1e-12)
        assert moved.tangent_damping_n_s_per_m(w) == pytest.approx(ops[case]["c_n_s_per_m"], rel=1e-12)
        assert robust.at_case(out, case)["k_n_per_m"] == pytest.approx(1.05 * ops[case]["k_n_per_m"], rel=1e-12)
    assert out["k_n_per_m"] == pytest.approx(2.1e6) and tire["law"]["K"] == law.K  # the input is not changed
    assert robust.scaled_tire({"k_n_per_m": 2.0e6, "c_n_s_per_m": 2500.0}, 0.95) == {
        "k_n_per_m": 1.9e6, "c_n_s_per_m": 2500.0}
