"""Rule compare: the comparison table, the robust ranking, verdicts and the data-quality list."""

from pathlib import Path

from forkride import compare
from forkride.compare.ranking import rank_statistics
from forkride.compare.truck_effect import truck_side_by_side
from forkride.pipeline.dates import report_epoch
from forkride.pipeline.jsonio import read_json, write_csv, write_json
from forkride.pipeline.stages import configure_logging

configure_logging(snakemake.log[0])
inp, p = snakemake.input, snakemake.params
manifests = {Path(f).stem: read_json(f) for f in inp.manifests}
fits = {(Path(f).parent.name, Path(f).stem): read_json(f) for f in inp.fits}
rides = {(Path(f).parent.name, Path(f).stem): read_json(f) for f in inp.rides}
robust = {Path(f).stem: read_json(f) for f in inp.robust}
stats = rank_statistics(compare.ranked_scores(robust), float(p.tie_probability))
table = compare.comparison_rows(manifests, fits, rides, p.reference_name, robust, stats)
labels = dict(p.case_labels)
quality = compare.quality_items(manifests, fits, p.refused_folders, rides, as_of_epoch=report_epoch()[0],
                                max_test_age_years=float(p.max_test_age_years))
write_csv(snakemake.output.table, compare.table_columns(table))
scores = {s: {k: r["score"][k] for k in ("median_m_s2", "p05_m_s2", "p95_m_s2")}
          for s, r in robust.items() if r.get("status") == "evaluated"}
calibration = inp.get("truck") or None
calibration = read_json(calibration[0] if isinstance(calibration, list) else calibration) if calibration else None
evaluated = {s: r for s, r in robust.items() if r.get("status") == "evaluated"}
points = sorted({r.get("evaluation_point", "seat_base") for r in evaluated.values()}) or ["seat_base"]
write_json(snakemake.output.summary, {
    "evaluation_point": points[0],
    "truck": "calibrated" if (calibration or {}).get("status") == "calibrated" else "configured",
    "truck_comparison": truck_side_by_side(evaluated),
    "ranking": stats["order"],
    "suppliers": sorted(manifests),
    "rank_probabilities": stats["rank_probabilities"],
    "tie_group": stats["tie_group"],
    "tie_letters": stats["tie_letters"],
    "pairwise_p_better": stats["pairwise_p_better"],
    "p_better_than_next": stats["p_better_than_next"],
    "scores": scores,
    "tie_probability": float(p.tie_probability),
    "rows": table,
    "verdicts": compare.verdicts(table, stats, labels, quality.get("duplicate_of"),
                                 tie_probability=float(p.tie_probability)),
    "duplicate_of": quality.get("duplicate_of") or {},
    "cases": p.cases,
}, schema="forkride.comparison")
write_json(snakemake.output.quality, quality, schema="forkride.quality")
