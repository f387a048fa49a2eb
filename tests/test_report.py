"""The PDF report: contents, ranking, escaping of supplier text, URL fetching, reproducibility.

The report is rendered from synthetic result files that follow the results contract
(:func:`write_results`, also used by ``benchmarks/bench_report.py``). Their numbers are chosen,
not computed, so the tests assert against known values: the ranking by mean seat a_w is
``bolt-rubber`` (0.465), ``_reference`` (0.525), ``acme-tyres`` (0.573), ``hostile-co`` (0.680),
the reference row ranked with the suppliers as the comparison does; ``broken-co``'s manifest is
rejected; ``hostile-co`` did not
test a rear tire (the reference tire stands in) and its texts try HTML, script and CSS url().
"""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from forkride.pipeline import jsonio
from forkride.contracts import REFERENCE
from forkride.report import figures as plots
from forkride.report import supplier_figures

REPO = Path(__file__).resolve().parents[1]
TEMPLATES = REPO / "workflow" / "templates"

HOSTILE_NAME = '<script>alert("x")</script>Hostile & Co'
HOSTILE_NOTES = ('<img src="file:///etc/passwd"> <style>body{background:url(http://198.51.100.7/x.png)}</style> '
                 'div { background: url("file:///etc/shadow") } <a href="http://198.51.100.7/">link</a> '
                 '<link rel="stylesheet" href="file:///etc/passwd"> ' + "A" * 400)
HOSTILE_MODEL = '<img src="http://198.51.100.7/m.png">SX-9'

#: (supplier, manufacturer, seat a_w unloaded, seat a_w loaded); the reference last.
SUPPLIERS = [
    ("acme-tyres", "Acme Tyres GmbH", 0.612, 0.534),
    ("bolt-rubber", "Bolt Rubber Ltd.", 0.480, 0.450),
    ("hostile-co", HOSTILE_NAME, 0.700, 0.660),
]
REFERENCE_AW = (0.550, 0.500)
#: As the comparison ranks them (the ranking model; the reference row is shown, not ranked).
EXPECTED_RANKING = ["bolt-rubber", "acme-tyres", "hostile-co"]
REJECTED = ("broken-co", "supplier.yaml: field 'positions': required property missing")


def load_config() -> dict:
    with open(REPO / "config.yaml", encoding="utf-8") as fh:
        return yaml.safe_load(fh)


def _comfort(aw: float) -> str:
    if aw < 0.315:
        return "not uncomfortable"
    if aw < 0.5:
        return "a little uncomfortable"
    if aw < 0.8:
        return "fairly uncomfortable"
    return "uncomfortable"


def _tire(k, c, mass, diameter, model, source):
    return {"k_n_per_m": k, "c_n_s_per_m": c, "mass_kg": mass, "diameter_m": diameter, "model": model,
            "source": source}


def _drop_result(k, c, scale):
    return {"methods": {
        "paper": {"k": k * (1.04 + 0.01 * scale), "c": c * (0.93 + 0.01 * scale), "eps": 0.70,
                  "contact_time_s": 0.0168, "n": 5},
        "impacts": {"k": k * (1.01 + 0.002 * scale), "c": c * (0.98 + 0.003 * scale), "eps": 0.69},
        "waveform": {"k": k * (1 + 0.001 * scale), "c": c * (1 + 0.002 * scale),
                     "k_ci95": [k * 0.99, k * 1.01], "c_ci95": [c * 0.97, c * 1.03], "nrmse": 0.05 + 0.01 * scale},
    }}


def _bounce_trace(k, mass):
    t = np.arange(0, 0.6, 1 / 5000)
    fn = np.sqrt(k / mass) / (2 * np.pi)
    env = np.exp(-4 * t)
    meas = -9.81 + 400 * env * np.maximum(np.sin(2 * np.pi * fn * t * 0.05) ** 40, 0)
    return pd.DataFrame({"t_s": t, "measured_m_s2": meas + 3 * np.sin(977 * t), "simulated_m_s2": meas})


def _ride_frames(aw, duration_s=4.0, fs=500.0):
    t = np.arange(0, duration_s, 1 / fs)
    a = aw * np.sqrt(2) * (0.8 * np.sin(2 * np.pi * 1.15 * t) + 0.6 * np.sin(2 * np.pi * 4.6 * t))
    ts = pd.DataFrame({"t_s": t, "road_front_m": 0.0045 * (np.sin(2 * np.pi * 1.15 * t) > 0.98),
                       "road_rear_m": 0.0, "body_com_acc_m_s2": a, "seat_acc_m_s2": 1.1 * a,
                       "seat_acc_weighted_m_s2": 0.95 * a, "x_wf_m": 0.0, "x_wr_m": 0.0,
                       "tire_force_front_n": 2e4, "tire_force_rear_n": 1.6e4})
    f = np.arange(0, 60, 0.25)
    peak = aw * 2.1 / (1 + ((f - 4.6) / 0.6) ** 2)
    spec = pd.DataFrame({"f_hz": f, "com_amplitude_m_s2": peak, "seat_amplitude_m_s2": 1.1 * peak})
    third = pd.DataFrame({"f_centre_hz": [1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0],
                          "seat_rms_m_s2": [aw * 0.3] * 8, "seat_weighted_rms_m_s2": [aw * 0.25] * 8})
    return ts, spec, third


def write_results(root, suppliers=None, *, config=None, figures=True) -> dict:
    """Write a complete synthetic ``results/`` tree under ``root``; returns the config used."""
    root = Path(root)
    config = copy.deepcopy(config or load_config())
    suppliers = SUPPLIERS if suppliers is None else suppliers
    ref = config["reference_tires"]
    cases = list(config["vehicle"]["load_cases"])
    rows, quality, inputs, spectra = [], [], [], {c: {} for c in cases}

    def ride(sid, manufacturer, front, rear, aws):
        for case, aw in zip(cases, aws):
            ts, spec, third = _ride_frames(aw)
            base = root / "ride" / sid
            jsonio.write_json(base / f"{case}.json", {
                "supplier": sid, "case": case, "status": "evaluated", "reason": "", "front": front,
                "rear": rear, "metrics": {"a_w_seat_m_s2": aw}})
            jsonio.write_csv(base / f"{case}_timeseries.csv", ts)
            jsonio.write_csv(base / f"{case}_spectrum.csv", spec)
            jsonio.write_csv(base / f"{case}_thirdoctave.csv", third)
            if figures:
                supplier_figures.ride_time_history(ts, base / f"{case}_time.svg", title=f"{sid}: {case}")
                supplier_figures.ride_spectrum(spec, base / f"{case}_spectrum.svg", title=f"{sid}: {case}")
            spectra[case][sid] = spec
            rows.append({
                "supplier": sid, "manufacturer": manufacturer, "status": "evaluated", "reason": "", "case": case,
                "front_model": front["model"], "rear_model": rear["model"],
                "front_source": front["source"], "rear_source": rear["source"],
                "k_front_n_per_m": front["k_n_per_m"], "c_front_n_s_per_m": front["c_n_s_per_m"],
                "k_rear_n_per_m": rear["k_n_per_m"], "c_rear_n_s_per_m": rear["c_n_s_per_m"],
                "a_w_seat_m_s2": aw, "a_w_com_m_s2": aw * 0.9, "vdv_seat_m_s1_75": aw * 2.4,
                "mtvv_seat_m_s2": aw * 1.3, "crest_factor": 2.1, "peak_com_m_s2": aw * 2.1,
                "peak_com_hz": 4.6, "comfort_reaction": _comfort(aw),
                "hours_to_action": 8 * (0.5 / aw) ** 2, "hours_to_limit": 8 * (1.15 / aw) ** 2, "rank": None})

    for i, (sid, manufacturer, aw_u, aw_l) in enumerate(suppliers):
        hostile = sid == "hostile-co"
        positions = {}
        tires = {}
        for j, pos in enumerate(("front", "rear")):
            r = ref[pos]
            k = r["k_n_per_m"] * (0.9 + 0.05 * ((i + j) % 5))
            c = r["c_n_s_per_m"] * (0.95 + 0.04 * ((i * 3 + j) % 4))
            model = HOSTILE_MODEL if hostile else f"{manufacturer.split()[0]} {r['model']}"
            files = [{"path": f"raw_data/{sid}/{pos}_drop{n}.csv", "sha256": f"{i:02d}{j}{n}" + "ab" * 30,
                      "bytes": 120000 + n} for n in (1, 2, 3)]
            inputs += files
            if hostile and pos == "rear":
                tire = _tire(r["k_n_per_m"], r["c_n_s_per_m"], r["mass_kg"], r["diameter_m"], r["model"],
                             "reference")
                fit = {"supplier": sid, "position": pos, "status": "reference",
                       "reason": "rear tire not tested by the supplier: reference tire of paper Table 1 used",
                       "tire": tire, "drops": [], "combined": {}, "recommended": {}, "flags": [], "validation": {}}
                trace = pd.DataFrame(columns=["t_s", "measured_m_s2", "simulated_m_s2"])
            else:
                positions[pos] = {"model": model, "size": r["model"], "mass_kg": r["mass_kg"],
                                  "drop_height_m": 0.25, "files": files}
                tire = _tire(k, c, r["mass_kg"], r["diameter_m"], model, "fitted")
                drops = []
                for n, f in enumerate(files):
                    bad = hostile and n == 2
                    drops.append({"path": f["path"], "sha256": f["sha256"],
                                  "status": "rejected" if bad else "accepted",
                                  "reason": "Overrun: True (overloaded record)" if bad else "",
                                  "fmt": "csv", "fs_hz": 25600.0, "unit_in_file": "g",
                                  "result": None if bad else _drop_result(k, c, n)})
                    quality.append({"supplier": sid, "item": f["path"], "kind": "export",
                                    "status": "rejected" if bad else "accepted",
                                    "reason": "Overrun: True (overloaded record)" if bad else ""})
                flags = [{"code": "repeat_spread", "message": "repeat drops disagree: damping spread 11.2% above 10%"}] \
                    if (hostile and pos == "front") else []
                if flags:
                    quality.append({"supplier": sid, "item": f"fits/{sid}/{pos}", "kind": "fit",
                                    "status": "flagged", "reason": flags[0]["message"]})
                fit = {"supplier": sid, "position": pos, "status": "fitted", "reason": "", "tire": tire,
                       "drops": drops,
                       "combined": {"methods": {
                           "paper": {"k_mean": k * 1.05, "k_std": k * 0.04, "c_mean": c * 0.94, "c_std": c * 0.06,
                                     "count": 3},
                           "impacts": {"k_mean": k * 1.012, "k_std": k * 0.01, "c_mean": c * 0.985,
                                       "c_std": c * 0.02, "count": 3},
                           "waveform": {"k_mean": k, "k_std": k * 0.004, "c_mean": c, "c_std": c * 0.012,
                                        "count": 3}},
                           "recommended": {"k": k, "c": c, "method": "waveform",
                                           "reason": "smallest confidence interval"}},
                       "recommended": {"k": k, "c": c, "method": "waveform", "reason": "smallest confidence interval"},
                       "flags": flags, "validation": {"path": files[0]["path"], "nrmse": 0.051}}
                trace = _bounce_trace(k, r["mass_kg"])
            tires[pos] = tire
            jsonio.write_json(root / "fits" / sid / f"{pos}.json", fit)
            jsonio.write_csv(root / "fits" / sid / f"{pos}_bounce.csv", trace)
            if figures:
                supplier_figures.bounce_overlay(trace, root / "fits" / sid / f"{pos}_bounce.svg", title=f"{sid}: {pos} tire",
                                     nrmse=fit["validation"].get("nrmse"))
        jsonio.write_json(root / "manifests" / f"{sid}.json", {
            "supplier": sid, "status": "accepted", "reason": "", "manufacturer": manufacturer,
            "notes": HOSTILE_NOTES if hostile else "Tested at the supplier's lab, March.",
            "positions": positions, "manifest_path": f"raw_data/{sid}/supplier.yaml",
            "manifest_sha256": "cd" * 32, "test_date": "2025-03-14" if sid == "acme-tyres" else ""})
        quality.append({"supplier": sid, "item": f"raw_data/{sid}/supplier.yaml", "kind": "manifest",
                        "status": "accepted", "reason": ""})
        ride(sid, manufacturer, tires["front"], tires["rear"], (aw_u, aw_l))

    ref_front = _tire(ref["front"]["k_n_per_m"], ref["front"]["c_n_s_per_m"], ref["front"]["mass_kg"],
                      ref["front"]["diameter_m"], ref["front"]["model"], "reference")
    ref_rear = _tire(ref["rear"]["k_n_per_m"], ref["rear"]["c_n_s_per_m"], ref["rear"]["mass_kg"],
                     ref["rear"]["diameter_m"], ref["rear"]["model"], "reference")
    for pos, tire in (("front", ref_front), ("rear", ref_rear)):
        jsonio.write_json(root / "fits" / REFERENCE / f"{pos}.json", {
            "supplier": REFERENCE, "position": pos, "status": "reference", "reason": "paper Table 1",
            "tire": tire, "drops": [], "combined": {}, "recommended": {}, "flags": [], "validation": {}})
    ride(REFERENCE, ref["manufacturer"], ref_front, ref_rear, REFERENCE_AW)

    # the paper model's lift-off: a note on the model, not a flag on the supplier's data
    quality.append({"supplier": "bolt-rubber", "item": "bolt-rubber ride, loaded", "kind": "model validity",
                    "status": "note", "code": "wheel_lift_off",
                    "reason": "paper model: the linear tire force goes tensile (minimum -2.3 kN)"})
    bad_id, bad_reason = REJECTED
    jsonio.write_json(root / "manifests" / f"{bad_id}.json", {
        "supplier": bad_id, "status": "rejected", "reason": bad_reason, "manufacturer": "Broken Co",
        "notes": "", "positions": {}, "manifest_path": f"raw_data/{bad_id}/supplier.yaml", "manifest_sha256": "ef" * 32})
    quality.append({"supplier": bad_id, "item": f"raw_data/{bad_id}/supplier.yaml", "kind": "manifest",
                    "status": "rejected", "reason": bad_reason})
    for case in cases:
        rows.append({"supplier": bad_id, "manufacturer": "Broken Co", "status": "rejected", "reason": bad_reason,
                     "case": case, **{k: None for k in (
                         "front_model", "rear_model", "front_source", "rear_source", "k_front_n_per_m",
                         "c_front_n_s_per_m", "k_rear_n_per_m", "c_rear_n_s_per_m", "a_w_seat_m_s2",
                         "a_w_com_m_s2", "vdv_seat_m_s1_75", "mtvv_seat_m_s2", "crest_factor", "peak_com_m_s2",
                         "peak_com_hz", "comfort_reaction", "hours_to_action", "hours_to_limit", "rank")}})

    for case in cases:
        ev = sorted((r for r in rows if r["case"] == case and r["status"] == "evaluated"),
                    key=lambda r: r["a_w_seat_m_s2"])
        for n, r in enumerate(ev, 1):
            r["rank"] = n
    mean = {}
    for r in rows:
        if r["status"] == "evaluated":
            mean.setdefault(r["supplier"], []).append(r["a_w_seat_m_s2"])
    score = {s: sum(v) / len(v) for s, v in mean.items()}
    ranking = sorted((s for s in mean if s != REFERENCE), key=score.get)
    for r in rows:  # the ranking model's columns: here the same numbers as the paper model's
        if r["status"] == "evaluated":
            r.update(a_w_seat_median_m_s2=r["a_w_seat_m_s2"], a_w_seat_p05_m_s2=0.9 * r["a_w_seat_m_s2"],
                     a_w_seat_p95_m_s2=1.1 * r["a_w_seat_m_s2"], lift_off_fraction=0.0,
                     speeds_m_per_s=[0.8, 1.0])
            if r["supplier"] in ranking:
                r.update(rank=ranking.index(r["supplier"]) + 1, tie_group=ranking.index(r["supplier"]) + 1)
    verdicts = {s: f"Verdict for {s}: mean seat a_w {sum(v) / len(v):.3f} m/s²." for s, v in mean.items()}
    verdicts["hostile-co"] = "Worst ride. <b>bold?</b> url(file:///etc/passwd)"
    jsonio.write_json(root / "comparison.json", {
        "ranking": ranking, "rows": rows, "verdicts": verdicts, "config": config,
        "suppliers": sorted([sid for sid, *_ in suppliers] + [bad_id]),
        "scores": {s: {"median_m_s2": v, "p05_m_s2": 0.9 * v, "p95_m_s2": 1.1 * v} for s, v in score.items()},
        "tie_group": {s: i + 1 for i, s in enumerate(ranking)},
        "tie_letters": {s: "abcdefghijklmnopqrstuvwxyz"[i] for i, s in enumerate(ranking)},
        "pairwise_p_better": {a: {b: float(i < j) for j, b in enumerate(ranking) if b != a}
                              for i, a in enumerate(ranking)},
        "rank_probabilities": {s: [float(i == j) for j in range(len(ranking))] for i, s in enumerate(ranking)},
        "tie_probability": 0.8})
    frame = pd.DataFrame(rows)
    jsonio.write_csv(root / "comparison.csv", frame)
    jsonio.write_json(root / "quality.json", {
        "items": quality, "rejected_count": sum(q["status"] == "rejected" for q in quality),
        "flagged_count": sum(q["status"] == "flagged" for q in quality)})
    jsonio.write_json(root / "provenance.json", {
        "inputs": inputs, "config_sha256": "0f" * 32,
        "packages": {"forkride": "0.1.0", "matplotlib": "3.11.2", "weasyprint": "70.0"},
        "commit": "1234567890abcdef1234567890abcdef12345678", "source_date_epoch": 1767225600})

    par = config["parametric"]
    k = np.linspace(*par["map_k_range_n_per_m"], 25)
    c = np.linspace(*par["map_c_range_n_s_per_m"], 25)
    K, C = np.meshgrid(k, c, indexing="ij")
    kc = {"k_n_per_m": k, "c_n_s_per_m": c, "a_w": 0.2 + 0.16 * K / 1e6 + 0.04 * np.sqrt(C / 1e3)}
    jsonio.write_json(root / "parametric" / "parametric.json", {"kc_map": kc})
    t = np.arange(0, 4, 1 / 500)
    sweep = pd.DataFrame({"t_s": t, **{f"{x:g}": x * np.sin(2 * np.pi * 4.6 * t) for x in par["stiffness_factors"]}})
    jsonio.write_csv(root / "parametric" / "stiffness_sweep.csv", sweep)
    jsonio.write_csv(root / "parametric" / "damping_sweep.csv", sweep)
    if figures:
        fig = root / "figures"
        plots.comparison_figures(
            comparison=frame, parametric={"kc_map": kc}, stiffness=sweep, damping=sweep, spectra=spectra,
            outputs={**{f"spectra_{c}": fig / f"spectra_overlay_{c}.svg" for c in cases},
                     **{n: fig / f"{n}.svg" for n in ("aw_by_supplier", "kc_map", "parametric_stiffness",
                                                      "parametric_damping")}},
            case_labels={c: config["vehicle"]["load_cases"][c]["label"] for c in cases})
        from forkride.report import robust_figures

        comparison = jsonio.read_json(root / "comparison.json")
        robust_figures.pairwise_p_better(ranking, comparison["pairwise_p_better"], comparison["tie_group"],
                                         comparison["tie_letters"], {r["supplier"]: r["manufacturer"] for r in rows},
                                         0.8, fig / "pairwise_p_better.svg")
    return config



# --------------------------------------------------------------------------------------------
# tests

import re  # noqa: E402

import pytest  # noqa: E402
from pypdf import PdfReader  # noqa: E402

from forkride.report import fetcher as fetcher_mod  # noqa: E402
from forkride.report import render  # noqa: E402

EPOCH = 1767225600  # 2026-01-01T00:00:00Z, the fixture's provenance record


def _squash(text: str) -> str:
    return re.sub(r"\s+", " ", text)


@pytest.fixture(scope="module")
def rendered(tmp_path_factory):
    root = tmp_path_factory.mktemp("run")
    results = root / "results"
    config = write_results(results)
    fetcher = render.make_url_fetcher([results])
    with pytest.MonkeyPatch.context() as mp:  # the run's date, not one the caller's environment exports
        mp.delenv("SOURCE_DATE_EPOCH", raising=False)
        pdf = render.render_report(results, config, root / "reports" / "forkride-report.pdf",
                                   template_dir=TEMPLATES, url_fetcher=fetcher)
    reader = PdfReader(pdf)
    pages = [_squash(p.extract_text() or "") for p in reader.pages]
    return {"root": root, "results": results, "config": config, "pdf": pdf, "fetcher": fetcher,
            "reader": reader, "pages": pages, "text": " ".join(pages)}


def _summary_page(pages) -> str:
    """The text of chapter 1 (its pages carry the chapter's running header), table then verdicts."""
    return " ".join(p for p in pages if "1 Summary and ranking" in p and "Contents" not in p)


def test_every_supplier_and_the_reference_row_are_in_the_pdf(rendered):
    text = rendered["text"]
    for sid, manufacturer, _, _ in SUPPLIERS:
        assert sid in text
        assert _squash(manufacturer) in text, manufacturer
    summary = _summary_page(rendered["pages"])
    assert "Reference (paper Table 1)" in summary
    assert "Broken Co" in summary and "not ranked" in summary
    for aw in ("0.480", "0.450", "0.612", "0.534", "0.700", "0.660", "0.550", "0.500"):
        assert aw in summary, aw


def test_ranking_in_the_pdf_agrees_with_the_comparison(rendered):
    comparison = jsonio.read_json(rendered["results"] / "comparison.json")
    assert comparison["ranking"] == EXPECTED_RANKING
    summary = _summary_page(rendered["pages"])
    table = summary.split("Verdicts")[0]
    names = {"bolt-rubber": "Bolt Rubber Ltd.", "acme-tyres": "Acme Tyres GmbH", "hostile-co": "Hostile & Co",
             REFERENCE: "Reference (paper Table 1)", "broken-co": "Broken Co"}
    positions = {sid: table.index(name) for sid, name in names.items()}
    order = sorted(positions, key=positions.get)
    # Ranked suppliers in ranking order, the reference where its score (0.525) puts it, the
    # rejected supplier last.
    assert order == ["bolt-rubber", REFERENCE, "acme-tyres", "hostile-co", "broken-co"]
    for rank, sid in enumerate(EXPECTED_RANKING, 1):
        assert re.search(rf"\b{rank}\b[^A-Za-z]*group {rank}\b", table), rank
    assert "rank 2 of 3" in rendered["text"]  # acme-tyres' section, numbered as the comparison ranks
    assert "0.465" in table and "0.573" in table and "0.680" in table and "0.525" in table
    cover = rendered["pages"][0]
    assert "most comfortable ride" in cover.lower() and "Bolt Rubber Ltd." in cover


def test_cover_and_summary_name_the_best_group_and_the_pairwise_figure_is_in(rendered):
    """The fixture's three ranked suppliers are each told apart from the others (P 1 or 0 for every pair):
    three groups of one, one letter each, and the best alone in group 1."""
    cover = rendered["pages"][0]
    assert "Told apart from every other supplier: alone in tie group 1." in cover
    assert re.search(r"Rank Tie group Letters Supplier", cover)
    summary = _summary_page(rendered["pages"])
    assert "Best group (tie group 1): Bolt Rubber Ltd. a." in summary and "3 tie groups in all." in summary
    assert "overlap" not in summary.split("Verdicts")[0]
    assert "Who can be told apart from whom" in summary
    assert any(u.endswith("figures/pairwise_p_better.svg") for u in rendered["fetcher"].requested)


def test_page_count_is_sane(rendered):
    n = len(rendered["reader"].pages)
    assert 12 <= n <= 40, n
    last = rendered["pages"][-1]
    assert f"Page {n} of {n}" in last


def test_contents_lists_chapters_with_page_numbers(rendered):
    toc = next(p for p in rendered["pages"] if p.startswith("Contents") or " Contents " in p[:40])
    for chapter in ("1 Summary and ranking", "2 Method and configuration", "3 Suppliers", "4 Comparison",
                    "5 Data quality", "6 Provenance"):
        assert re.search(re.escape(chapter) + r"[ .]*\d+", toc), chapter


def test_method_section_prints_the_configuration_that_shaped_the_numbers(rendered):
    text = rendered["text"]
    cfg = rendered["config"]
    veh = cfg["vehicle"]
    assert f"{veh['wheelbase_m']} m" in text
    assert f"{veh['seat_behind_front_axle_m']} m" in text
    assert "100.0 / 100.0 MN/m" in text  # mount stiffness 1e8 N/m
    assert "20.0 / 20.0 kN·s/m" in text  # mount damping 2e4 N s/m
    assert f"Harmonics {cfg['road']['harmonics']}" in text
    assert "Simulated duration 20.0 s" in text
    assert "3,720.0" in text and "4,850.0" in text and "2,266.324" in text
    for eq in ("Eq. 5", "Eq. 6", "Eq. 7", "Eq. 16", "Eq. 8-11"):
        assert eq in text, eq


def test_supplier_sections_have_fits_metrics_and_reference_note(rendered):
    text = rendered["text"]
    assert "Reference tire used" in text
    assert "rear tire not tested by the supplier" in text
    # bolt-rubber's front tire: k = 2.0529e6 * 0.95 (fixture formula), waveform used
    assert "1.950 MN/m" in text
    assert "Waveform least squares" in text and "Paper (Eq. 5-7" in text and "Impacts" in text
    assert "Overrun: True (overloaded record)" in text
    assert "repeat drops disagree" in text
    # the flag is repeated in hostile-co's own section, next to its results
    section = next(p for p in rendered["pages"] if "Hostile & Co" in p and "Supplier notes" in p)
    assert "repeat drops disagree" in section
    assert "fairly uncomfortable" in text and "a little uncomfortable" in text


def test_data_quality_and_provenance(rendered):
    text = rendered["text"]
    quality = " ".join(p for p in rendered["pages"] if "5.1 Input data" in p or "5.2 Model notes" in p)
    assert "2 rejected" in quality and "1 flagged" in quality
    assert "required property missing" in quality
    # the model note is listed apart, after the input items, and not counted as flagged
    inputs, notes = quality.split("5.2 Model notes", 1)
    assert "minimum -2.3 kN" in notes and "minimum -2.3 kN" not in inputs
    assert "1 note(s)" in notes
    cover = rendered["pages"][0]
    assert "Input data 2 item(s) rejected, 1 flagged (section 5.1)" in cover
    assert "Model notes 1:" in cover
    assert "fixed by SOURCE_DATE_EPOCH = 1767225600" in text  # the run's provenance record
    assert "1234567890abcdef1234567890abcdef12345678" in text
    assert "0f" * 32 in text.replace(" ", "")
    assert "weasyprint 70.0" in text


def test_supplier_text_is_escaped_not_interpreted(rendered):
    results, config = rendered["results"], rendered["config"]
    html = render.render_html(render.build_context(results, config), TEMPLATES)
    assert "<script" not in html
    assert "&lt;script&gt;" in html
    assert 'src="file:///etc/passwd"' not in html and "&lt;img src=" in html
    assert "<style>body" not in html
    # The literal text is what the reader sees.
    assert '<script>alert("x")</script>Hostile & Co' in rendered["text"]
    assert "url(file:///etc/passwd)" in rendered["text"]


def test_url_fetcher_only_served_the_runs_own_figures(rendered):
    fetcher, results = rendered["fetcher"], rendered["results"].resolve()
    assert fetcher.refused == []
    served = set()
    for url in fetcher.requested:
        assert url.startswith("file://"), url
        path = Path(fetcher_mod.url2pathname(fetcher_mod.unquote(fetcher_mod.urlsplit(url).path))).resolve()
        assert path.is_relative_to(results), url
        served.add(path)
    figures = {p.resolve() for p in results.rglob("*.svg")}
    # hostile-co's rear position is the reference tire: no drop test, so no bounce figure shown.
    figures.discard((results / "fits" / "hostile-co" / "rear_bounce.svg").resolve())
    assert served == figures  # every figure shown, nothing else fetched
    assert not any("etc/passwd" in u or "198.51.100.7" in u or "shadow" in u for u in fetcher.requested)


def test_url_fetcher_refuses_everything_else(tmp_path):
    inside = tmp_path / "results"
    (inside / "figures").mkdir(parents=True)
    ok = inside / "figures" / "a.svg"
    ok.write_text("<svg xmlns='http://www.w3.org/2000/svg'/>")
    (inside / "comparison.json").write_text("{}")
    outside = tmp_path / "secret.svg"
    outside.write_text("<svg xmlns='http://www.w3.org/2000/svg'/>")
    (inside / "figures" / "link.svg").symlink_to(outside)
    fetcher = render.make_url_fetcher([inside])
    assert fetcher.fetch(ok.as_uri()).read().startswith(b"<svg")
    for url in ("http://198.51.100.7/x.svg", "https://example.org/a.svg", "ftp://example.org/a.svg",
                "data:image/svg+xml,<svg/>", "file:///etc/passwd", outside.as_uri(),
                (inside / "figures" / "link.svg").as_uri(), (inside / "comparison.json").as_uri(),
                inside.as_uri() + "/figures/../../secret.svg", "file://otherhost" + ok.as_posix(),
                (inside / "figures" / "missing.svg").as_uri()):
        with pytest.raises(ValueError):
            fetcher.fetch(url)
        assert fetcher.refused[-1] == url
    assert len(fetcher.refused) == 11


def test_two_renders_are_byte_identical_and_dates_follow_source_date_epoch(rendered, tmp_path, monkeypatch):
    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    again = render.render_report(rendered["results"], rendered["config"], tmp_path / "again.pdf",
                                 template_dir=TEMPLATES)
    assert again.read_bytes() == rendered["pdf"].read_bytes()
    meta = rendered["reader"].metadata
    assert meta.title == rendered["config"]["report"]["title"]
    assert meta["/CreationDate"].startswith("D:20260101000000")  # the run's SOURCE_DATE_EPOCH
    assert "01 January 2026" in rendered["pages"][0]


def test_missing_figures_do_not_break_the_report_and_the_date_can_be_given(tmp_path, monkeypatch):
    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    results = tmp_path / "results"
    config = write_results(results, suppliers=SUPPLIERS[:1], figures=False)
    pdf = render.render_report(results, config, tmp_path / "r.pdf", source_date_epoch=EPOCH + 86400 * 40,
                               template_dir=TEMPLATES)
    reader = PdfReader(pdf)
    text = _squash(" ".join(p.extract_text() for p in reader.pages))
    assert "figure not available" in text
    assert "Acme Tyres GmbH" in text
    assert reader.metadata["/CreationDate"].startswith("D:20260210")
    assert "10 February 2026" in text
    monkeypatch.setenv("SOURCE_DATE_EPOCH", str(EPOCH + 86400))
    assert render.build_context(results, config)["date"] == "02 January 2026"


def test_a_reference_row_left_unranked_sits_where_its_mean_puts_it(tmp_path):
    results = tmp_path / "results"
    config = write_results(results, figures=False)
    comparison = jsonio.read_json(results / "comparison.json")
    ctx = render.build_context(results, config)
    assert [s["id"] for s in ctx["summary"]] == ["bolt-rubber", REFERENCE, "acme-tyres", "hostile-co",
                                                 "broken-co"]
    ranks = {s["id"]: s["rank"] for s in ctx["summary"]}
    assert ranks == {"bolt-rubber": 1, REFERENCE: None, "acme-tyres": 2, "hostile-co": 3, "broken-co": None}
    assert ctx["suppliers"][-1]["is_reference"]  # its section comes last
    # the per-supplier colours are the figures' colours
    colours = plots.supplier_colors([r["supplier"] for r in comparison["rows"]])
    assert all(s["color"] == colours[s["id"]][0] for s in ctx["suppliers"])


def test_no_comparison_no_report(tmp_path):
    with pytest.raises(FileNotFoundError, match="comparison.json"):
        render.render_report(tmp_path, load_config(), tmp_path / "r.pdf", template_dir=TEMPLATES)
    assert not (tmp_path / "r.pdf").exists()


def test_a_supplier_removed_from_raw_data_is_not_in_the_report(tmp_path):
    """Only the run's suppliers (comparison.json) are read: a stale manifest of a removed one is not."""
    results = tmp_path / "results"
    config = write_results(results, figures=False)
    ghost = jsonio.read_json(results / "manifests" / "acme-tyres.json")
    jsonio.write_json(results / "manifests" / "ghost-co.json", {**ghost, "supplier": "ghost-co",
                                                                 "manufacturer": "Ghost Co"})
    ctx = render.build_context(results, config)
    assert "ghost-co" not in {s["id"] for s in ctx["suppliers"]}
    assert "Ghost Co" not in render.render_html(ctx, TEMPLATES)


def test_supplier_sections_show_the_test_dates(rendered):
    acme = next(p for p in rendered["pages"] if "Acme Tyres GmbH" in p and "Tested" in p)
    assert "Tested 2025-03-14 (manifest test_date)" in acme
    assert "date not given (no test_date in the manifest, no dated export)" in rendered["text"]


def test_without_source_date_epoch_the_report_carries_the_date_of_the_run(tmp_path, monkeypatch):
    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    results = tmp_path / "results"
    config = write_results(results, suppliers=SUPPLIERS[:1], figures=False)
    prov = jsonio.read_json(results / "provenance.json")
    jsonio.write_json(results / "provenance.json", {**prov, "source_date_epoch": ""})  # a run without it
    import datetime as dt
    today = dt.datetime.now(dt.UTC)
    ctx = render.build_context(results, config)
    assert ctx["date"] in {today.strftime("%d %B %Y"), (today + dt.timedelta(days=1)).strftime("%d %B %Y")}
    assert not ctx["date_fixed"]
    html = render.render_html(ctx, TEMPLATES)
    assert "the date of the run (SOURCE_DATE_EPOCH not set)" in html
    assert f"<th>Date</th><td>{ctx['date']}</td>" in html
