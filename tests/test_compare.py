"""Comparison table, ranking, verdicts, data-quality items and plausibility flags."""

import math
from pathlib import Path

import pytest

from forkride import compare
from forkride.pipeline.quality import fit_flags

PROTOCOL = {"drop_height_m": 0.25, "drop_height_tolerance_m": 0.05, "mass_tolerance_rel": 0.25,
            "sanity_band_hz": [15.0, 60.0], "max_ci_rel": 0.10, "max_repeat_spread_rel": 0.10,
            "max_nrmse": 0.15, "max_method_disagreement_rel": 0.15,
            "natural_frequency_band_hz": [5.0, 200.0]}


def _tire(k, c=2000.0, source="fitted"):
    return {"k_n_per_m": k, "c_n_s_per_m": c, "mass_kg": 58.1, "diameter_m": 0.64, "model": "M", "source": source}


def _metrics(aw):
    return {"a_w_m_s2": aw, "com_a_w_m_s2": aw / 2, "vdv_m_s175": 3 * aw, "mtvv_m_s2": 1.2 * aw,
            "crest_factor": 2.0, "com_band_peak_m_s2": 1.0, "com_band_peak_hz": 4.6,
            "comfort_reaction": "fairly uncomfortable", "hours_to_action_value": 8 * (0.5 / aw) ** 2,
            "hours_to_limit_value": 8 * (1.15 / aw) ** 2}


def make_study():
    """Manifests, fits and rides of three suppliers (cc's files were refused) and the reference."""
    manifests = {s: {"manufacturer": s.upper(), "manifest_path": f"raw_data/{s}/supplier.yaml",
                     "status": "accepted", "reason": "", "positions": {}} for s in ("aa", "bb", "cc")}
    aw = {("aa", "unloaded"): 0.9, ("aa", "loaded"): 1.1, ("bb", "unloaded"): 0.8, ("bb", "loaded"): 1.3,
          ("_reference", "unloaded"): 1.0, ("_reference", "loaded"): 1.0}
    fits, rides = {}, {}
    for s in ("aa", "bb", "cc", "_reference"):
        for pos in ("front", "rear"):
            src = "reference" if s == "_reference" or (s == "bb" and pos == "rear") else "fitted"
            fits[(s, pos)] = {"status": src if s != "cc" else "rejected", "reason": "bad file" if s == "cc" else "",
                              "tire": None if s == "cc" else _tire(2e6, source=src), "drops": [], "flags": []}
        for case in ("unloaded", "loaded"):
            if s == "cc":
                rides[(s, case)] = {"status": "skipped", "reason": "not evaluated: bad file", "metrics": {}}
            else:
                rides[(s, case)] = {"status": "evaluated", "reason": "", "metrics": _metrics(aw[(s, case)])}
    return manifests, fits, rides


@pytest.fixture
def study():
    return make_study()


def _robust(study):
    """Ranking-model records: aa clearly better than bb in every draw, the reference in between."""
    import numpy as np

    rng = np.random.default_rng(0)
    med = {"aa": 1.0, "bb": 1.4, "_reference": 1.2}
    out = {}
    for s, m in med.items():
        draws = m + 0.01 * rng.standard_normal(50)
        out[s] = {"status": "evaluated", "speeds_m_per_s": [0.8, 1.0],
                  "cases": {c: {"a_w_seat_median_m_s2": m, "a_w_seat_p05_m_s2": m - 0.1,
                                "a_w_seat_p95_m_s2": m + 0.1, "lift_off_fraction": 0.25 if s == "bb" else 0.0}
                            for c in ("unloaded", "loaded")},
                  "score": {"draws_m_s2": list(draws), "median_m_s2": m, "p05_m_s2": m - 0.1, "p95_m_s2": m + 0.1}}
    out["cc"] = {"status": "skipped", "reason": "not evaluated: bad file"}
    return out


def test_rank_and_tie_group_come_from_the_ranking_model_paper_rank_from_the_paper_model(study):
    from forkride.compare.ranking import rank_statistics

    robust = _robust(study)
    stats = rank_statistics(compare.ranked_scores(robust), 0.8)
    assert stats["order"] == ["aa", "bb"]  # the reference is shown, not ranked
    table = compare.comparison_rows(*study, "Reference", robust, stats)
    assert [(r["case"], r["supplier"]) for r in table] == sorted((r["case"], r["supplier"]) for r in table)
    assert all(list(r) == compare.COLUMNS for r in table)
    unloaded = {r["supplier"]: r for r in table if r["case"] == "unloaded"}
    # the paper model ranks bb first unloaded (0.8 < 0.9 < the reference's 1.0); the ranking model aa
    assert [unloaded[s]["paper_rank"] for s in ("bb", "aa", "_reference")] == [1, 2, 3]
    assert unloaded["aa"]["rank"] == 1 and unloaded["bb"]["rank"] == 2
    assert unloaded["aa"]["tie_group"] == 1 and unloaded["bb"]["tie_group"] == 2
    assert unloaded["bb"]["lift_off_fraction"] == 0.25
    assert unloaded["aa"]["speeds_m_per_s"] == [0.8, 1.0]
    assert unloaded["cc"]["a_w_seat_m_s2"] is None and unloaded["cc"]["status"] == "skipped"
    assert unloaded["cc"]["paper_rank"] is None and unloaded["cc"]["rank"] is None
    assert unloaded["_reference"]["manufacturer"] == "Reference"
    assert unloaded["aa"]["hours_to_action"] == pytest.approx(8 * (0.5 / 0.9) ** 2)
    loaded = {r["supplier"]: r for r in table if r["case"] == "loaded"}
    assert [loaded[s]["paper_rank"] for s in ("_reference", "aa", "bb")] == [1, 2, 3]  # 1.0 < 1.1 < 1.3


def test_comparison_csv_is_the_text_pandas_writes_for_the_table(study, tmp_path):
    """The comparison CSV is written without pandas: the same text as ``DataFrame.to_csv`` of the rows
    (floats at 10 significant digits, whole-number ranks, empty cells, quoted text)."""
    pd = pytest.importorskip("pandas")
    from forkride.compare.ranking import rank_statistics
    from forkride.pipeline.jsonio import SIGNIFICANT_DIGITS, write_csv

    manifests, fits, rides = study
    manifests["aa"]["manufacturer"] = 'Roll, "Smooth" & Co'
    fits[("aa", "front")]["tire"]["k_n_per_m"] = 2052917.6171234567
    robust = _robust(study)
    table = compare.comparison_rows(manifests, fits, rides, "Reference", robust,
                                    rank_statistics(compare.ranked_scores(robust), 0.8))
    write_csv(tmp_path / "ours.csv", compare.table_columns(table))
    frame = pd.DataFrame(table, columns=compare.COLUMNS).drop(columns=compare.LIST_COLUMNS)
    for col in compare.INT_COLUMNS:
        frame[col] = frame[col].astype("Int64")
    expected = frame.to_csv(index=False, float_format=f"%.{SIGNIFICANT_DIGITS}g", lineterminator="\n")
    assert (tmp_path / "ours.csv").read_text(encoding="utf-8") == expected
    assert '"Roll, ""Smooth"" & Co"' in expected and "2052917.617," in expected


def test_the_comparison_is_made_and_written_without_pandas(tmp_path):
    """The compare job's table, ranking, verdicts and CSV, in a fresh interpreter: no pandas loaded."""
    from test_imports import heavy_modules

    code = f"""
import sys
sys.path.insert(0, {str(Path(__file__).parent)!r})
from test_compare import make_study, _robust
from forkride import compare
from forkride.compare.ranking import rank_statistics
from forkride.pipeline.jsonio import write_csv, write_json
study = make_study()
robust = _robust(study)
stats = rank_statistics(compare.ranked_scores(robust), 0.8)
table = compare.comparison_rows(*study, "Reference", robust, stats)
write_csv({str(tmp_path / "c.csv")!r}, compare.table_columns(table))
write_json({str(tmp_path / "c.json")!r}, {{"rows": table, "verdicts": compare.verdicts(table, stats, {{}})}})
"""
    assert heavy_modules(code, ("pandas",)) == []
    assert (tmp_path / "c.csv").read_text(encoding="utf-8").count("\n") == len(make_study()[2]) + 1


def test_verdicts_name_rank_ties_reference_and_untested_position(study):
    from forkride.compare.ranking import rank_statistics

    robust = _robust(study)
    robust["bb"]["score"]["draws_m_s2"] = [x - 0.4 for x in robust["bb"]["score"]["draws_m_s2"]]  # now ~1.0
    stats = rank_statistics(compare.ranked_scores(robust), 0.8)
    table = compare.comparison_rows(*study, "Reference", robust, stats)
    v = compare.verdicts(table, stats, {"unloaded": "No load", "loaded": "Loaded"})
    first = stats["order"][0]
    other = "bb" if first == "aa" else "aa"
    assert v[first].startswith(f"{first.upper()} ranks 1 of 2")
    assert f"indistinguishable from {other.upper()} (tie group 1, letters a)" in v[first]
    assert "-17% against the reference tires" in v["aa"]  # 1.0 vs 1.2
    assert "a wheel off the floor 25% of the time" in v["bb"]
    assert "rear tire is the reference tire" in v["bb"]
    assert v["cc"].startswith("CC is not ranked: not evaluated: bad file")
    # the pairwise probability behind the tie rule, counted over the paired draws
    p_next = sum(a < b for a, b in zip(robust[first]["score"]["draws_m_s2"], robust[other]["score"]["draws_m_s2"]))
    p_next /= len(robust[first]["score"]["draws_m_s2"])
    assert "paired draws" not in v[first]  # not stated without the threshold
    v = compare.verdicts(table, stats, {}, tie_probability=0.8)
    assert f"It scores lower than {other.upper()} in {100 * p_next:.0f}% of the paired draws" in v[first]
    assert ("can go either way" in v[first]) == (abs(p_next - 0.8) < compare.table.MARGINAL_P)
    assert "paired draws" not in v[other]  # the last one has no next


def test_quality_items_list_every_rejection_and_flag():
    fits = {("aa", "front"): {"status": "rejected", "reason": "no accepted drop", "flags": [],
                              "drops": [{"path": "raw_data/aa/f1.csv", "status": "rejected", "reason": "NaN"}]},
            ("aa", "rear"): {"status": "fitted", "reason": "", "drops": [],
                             "flags": [{"code": "mass", "message": "mass far off"}]}}
    man = {"aa": {"manifest_path": "raw_data/aa/supplier.yaml", "status": "accepted", "reason": ""}}
    rides = {("aa", "loaded"): {"metrics": {"wheel_lift_off": True, "min_tire_force_front_n": 900.0,
                                             "min_tire_force_rear_n": -2300.0}},
             ("aa", "unloaded"): {"metrics": {"wheel_lift_off": False}}}
    q = compare.quality_items(man, fits, [{"supplier": "Bad Id", "item": "raw_data/Bad Id", "reason": "slug"}],
                              rides)
    assert q["rejected_count"] == 3 and q["flagged_count"] == 1 and q["note_count"] == 1
    # the paper model's lift-off is a note on the model, not a flag on the supplier's data
    notes = [i for i in q["items"] if i["status"] == "note"]
    assert [i["kind"] for i in notes] == ["model validity"] and "-2.3 kN" in notes[0]["reason"]
    assert [i["item"] for i in q["items"] if i["status"] == "flagged"] == ["aa rear tire"]
    assert {i["item"] for i in q["items"] if i["status"] == "rejected"} == {
        "raw_data/Bad Id", "raw_data/aa/f1.csv", "aa front tire"}


def test_a_test_older_than_the_limit_is_flagged_with_its_date_and_source():
    epoch = 1767225600  # 2026-01-01
    man = {"aa": {"manifest_path": "raw_data/aa/supplier.yaml", "status": "accepted", "reason": "",
                  "test_date": "2022-06-30"},
           "bb": {"manifest_path": "raw_data/bb/supplier.yaml", "status": "accepted", "reason": "", "test_date": ""}}
    fits = {("bb", "front"): {"status": "fitted", "reason": "", "flags": [], "drops": [
        {"path": "raw_data/bb/f1.uff", "status": "accepted", "reason": "",
         "reader_meta": {"uff_date": "14-Feb-26 10:00:00"}},
        {"path": "raw_data/bb/f2.uff", "status": "accepted", "reason": "",
         "reader_meta": {"uff_date": "03-Jan-23 08:12:55"}}]}}
    q = compare.quality_items(man, fits, [], {}, as_of_epoch=epoch, max_test_age_years=3)
    old = {i["item"]: i for i in q["items"] if i.get("code") == "old_test"}
    # 2022-06-30 to 2026-01-01 is 1281 days (3.5 years); 2023-01-03 is 1094 days (3.0 years, not more)
    assert list(old) == ["raw_data/aa/supplier.yaml"]
    assert "tested 2022-06-30 (manifest test_date): 3.5 years" in old["raw_data/aa/supplier.yaml"]["reason"]
    future = [i for i in q["items"] if i.get("code") == "future_test_date"]
    assert [i["item"] for i in future] == ["raw_data/bb/f1.uff"]
    assert q["flagged_count"] == 2 and q["note_count"] == 0
    # no date to judge against: no age flags
    assert not any(i.get("kind") == "test date" for i in compare.quality_items(man, fits, [], {})["items"])


def test_fit_flags():
    k = (2 * math.pi * 70.0) ** 2 * 58.1  # 70 Hz: outside the 15-60 Hz sanity band
    wf = {"k": k, "c": 2000.0, "k_ci95": [0.7 * k, 1.3 * k], "c_ci95": [1990.0, 2010.0], "nrmse": 0.3}
    from forkride.identify.verdict import record_flags

    result = {"methods": {"waveform": wf}}
    # a record's own flags come from its verdict (the CLI's and the pipeline's one function)
    flags = fit_flags(tire=_tire(k), spec={"mass_kg": 90.0, "drop_height_m": 0.40},
                      combined={"recommended": {"count": 3, "k_spread_rel": 0.2, "c_spread_rel": 0.01}},
                      drops=[{"path": "d1.csv", "result": result, "flags": record_flags(result, PROTOCOL)}],
                      protocol=PROTOCOL, reference_mass_kg=58.1)
    codes = sorted(f["code"] for f in flags)
    assert codes == ["drop_height", "mass", "natural_frequency", "poor_fit", "repeat_spread", "wide_ci"]
    clean = fit_flags(tire=_tire(2.053e6), spec={"mass_kg": 58.1, "drop_height_m": 0.25},
                      combined={"recommended": {"count": 1}}, drops=[], protocol=PROTOCOL,
                      reference_mass_kg=58.1)
    assert clean == []
