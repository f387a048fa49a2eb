"""Rule compare: the comparison table, ranking, verdicts and the data-quality list."""

from pathlib import Path

from forkride import compare
from forkride.pipeline.jsonio import read_json, write_csv, write_json
from forkride.pipeline.stages import configure_logging

configure_logging(snakemake.log[0])
inp, p = snakemake.input, snakemake.params
manifests = {Path(f).stem: read_json(f) for f in inp.manifests}
fits = {(Path(f).parent.name, Path(f).stem): read_json(f) for f in inp.fits}
rides = {(Path(f).parent.name, Path(f).stem): read_json(f) for f in inp.rides}
cfg = p.config
table = compare.comparison_rows(manifests, fits, rides, cfg["reference_tires"]["manufacturer"])
order = compare.ranking(table)
labels = {k: v["label"] for k, v in cfg["vehicle"]["load_cases"].items()}
write_csv(snakemake.output.table, table)
write_json(snakemake.output.summary, {
    "ranking": order,
    "rows": table.astype(object).where(table.notna(), None).to_dict(orient="records"),
    "verdicts": compare.verdicts(table, order, labels),
    "cases": p.cases,
    "config": cfg,
}, schema="forkride.comparison")
write_json(snakemake.output.quality, compare.quality_items(manifests, fits, p.refused_folders, rides),
           schema="forkride.quality")
