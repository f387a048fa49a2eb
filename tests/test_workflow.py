"""The workflow end to end on a temporary copy of the demo data: outputs, incremental re-runs,
byte-identical results, the same results through a cluster executor, and the truck's stage."""

import json
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

from forkride.truck.parameters import MOUNT_NAMES
from workflow_utils import REPO, copy_repo, differing, planned_jobs, result_files, snakemake

pytestmark = pytest.mark.slow

DEMO = sorted(p.name for p in (REPO / "raw_data").iterdir() if (p / "supplier.yaml").is_file())


@pytest.fixture(scope="module")
def local_run(demo_run):
    return demo_run


def test_demo_has_enough_suppliers_and_formats():
    assert len(DEMO) >= 5
    size = sum(p.stat().st_size for p in (REPO / "raw_data").rglob("*") if p.is_file())
    assert size <= 15 * 2**20


def test_every_supplier_has_results(local_run):
    work = local_run
    for s in DEMO:
        for pos in ("front", "rear"):
            fit = json.loads((work / f"results/fits/{s}/{pos}.json").read_text())
            assert fit["status"] in ("fitted", "reference")
            assert (work / f"results/fits/{s}/{pos}_bounce.svg").stat().st_size > 1000
        for case in ("unloaded", "loaded"):
            ride = json.loads((work / f"results/ride/{s}/{case}.json").read_text())
            assert ride["status"] == "evaluated"
    summary = json.loads((work / "results/comparison.json").read_text())
    assert sorted(summary["ranking"]) == sorted(DEMO)  # the reference row is shown, never ranked
    for s in DEMO + ["_reference"]:
        robust = json.loads((work / f"results/robust/{s}.json").read_text())
        assert robust["status"] == "evaluated"
        assert set(summary["rank_probabilities"].get(s, [1.0])) <= {x / robust["draws"] for x in range(robust["draws"] + 1)}
    for name in ("rank_probabilities", "aw_vs_speed", "robust_kc_map"):
        assert (work / f"results/figures/{name}.svg").stat().st_size > 1000
    assert (work / "reports/forkride-report.pdf").stat().st_size > 10000


def test_table1_supplier_recovers_table1(local_run):
    """The supplier that tested the paper's Table 1 tires gets Table 1 back (2 % k, 8 % c)."""
    work = local_run
    table1 = {"front": (2.053e6, 2497.0), "rear": (1.570e6, 1661.0)}
    for pos, (k, c) in table1.items():
        tire = json.loads((work / f"results/fits/tablone/{pos}.json").read_text())["tire"]
        assert tire["k_n_per_m"] == pytest.approx(k, rel=0.02)
        assert tire["c_n_s_per_m"] == pytest.approx(c, rel=0.08)


def test_nothing_to_do_after_a_run(local_run):
    work = local_run
    assert planned_jobs(work) == []


def test_a_config_change_reruns_what_depends_on_it(local_run):
    """Every rule takes the config through declared params: a --config change re-runs its dependants."""
    title = {rule for rule, _ in planned_jobs(local_run, "--config", "report={title: Another title}")}
    assert "report" in title and "robust" not in title and "figures" not in title
    band = {rule for rule, _ in planned_jobs(local_run, "--config", "analysis={comfort_band_hz: [2.0, 6.0]}")}
    assert {"figures", "ride", "report"} <= band
    draws = {rule for rule, _ in planned_jobs(local_run, "--config", "ranking={draws: 5}")}
    assert {"robust", "compare", "robust_figures", "report"} <= draws and "fit_tire" not in draws


def test_changing_one_export_reruns_only_that_supplier(local_run):
    """A supplier re-sends one export: only that tire position, its rides and the aggregates re-run.

    Snakemake skips an input whose modification time is newer but whose content is unchanged, so
    the export's content changes here (a trailing blank line, which the reader ignores).
    """
    work = local_run
    export = work / "raw_data" / "tablone" / "front_drop1.csv"
    original = export.read_bytes()
    try:
        export.write_bytes(original + b"\n")
        later = export.stat().st_mtime + 60
        os.utime(export, (later, later))
        jobs = planned_jobs(work)
    finally:
        export.write_bytes(original)
    assert planned_jobs(work) == []  # the same content again: nothing to do
    per_supplier = {(rule, wc) for rule, wc in jobs if "supplier=" in wc}
    assert per_supplier == {("fit_tire", "supplier=tablone, position=front"),
                            ("ride", "supplier=tablone, case=loaded"),
                            ("ride", "supplier=tablone, case=unloaded"),
                            ("robust", "supplier=tablone"),
                            ("supplier_figures", "supplier=tablone")}
    aggregates = {rule for rule, wc in jobs if "supplier=" not in wc}
    assert aggregates == {"all", "compare", "figures", "provenance", "report", "robust_figures"}


def test_cluster_executor_gives_identical_results(local_run, tmp_path, monkeypatch):
    """Through snakemake-executor-plugin-cluster-generic with a stand-in submit script; also a
    second, independent run: every result file and the PDF must be byte-identical. Small jobs are
    grouped: one submission per supplier (the reference tires count as one) and one for the
    parametric study, figures and PDF."""
    work = local_run
    other = copy_repo(tmp_path / "forkride", truck=True)  # as the demo run it is compared with
    submit = other / "tests" / "data" / "fake_submit.sh"
    submissions = tmp_path / "submissions.log"
    monkeypatch.setenv("FAKE_SUBMIT_LOG", str(submissions))
    res = snakemake(other, "--executor", "cluster-generic", "--cluster-generic-submit-cmd", str(submit),
                    "--jobs", "2", "--latency-wait", "5", "--seconds-between-status-checks", "1")
    assert res.returncode == 0, res.stderr[-4000:]
    scripts = submissions.read_text().splitlines()
    # one per supplier and the reference, the summary group; with the demo's truck folder also the truck's
    # calibration and each supplier's ranking apart (it waits for the calibration, which waits for fits)
    assert len(scripts) == 2 * (len(DEMO) + 1) + 2, scripts
    assert sum("snakejob.supplier_" in s for s in scripts) == len(DEMO) + 1
    files = result_files(other)
    assert files == result_files(work)
    assert differing(work, other, files) == []


def test_the_workflow_runs_the_truck_stage_and_states_the_evaluation_point(demo_run):
    """The test copies' truck folder was ridden over their track (tests/workflow_utils.py): every ride is
    used and the truck calibrated; the ranking is at the seat pad."""
    cal = json.loads((demo_run / "results" / "truck" / "calibration.json").read_text(encoding="utf-8"))
    assert cal["status"] == "calibrated", (cal["reason"], cal["problems"])
    assert cal["problems"] == []
    assert set(MOUNT_NAMES) <= set(cal["parameters"])
    names = list(cal["parameters"])
    if cal["correlation"]:
        assert np.asarray(cal["correlation"]).shape == (len(names), len(names))
    for r in cal["rides"]:
        for key in ("file", "load_case", "speed_m_per_s", "speed_estimated_m_per_s", "measured_seat_base_aw_m_s2",
                    "model_seat_base_aw_m_s2", "measured_seat_pad_aw_m_s2", "model_seat_pad_aw_m_s2",
                    "predicted_seat_pad_aw_m_s2"):
            assert key in r
    comparison = json.loads((demo_run / "results" / "comparison.json").read_text(encoding="utf-8"))
    assert comparison["truck"] == "calibrated"
    assert comparison["evaluation_point"] == "seat_pad"
