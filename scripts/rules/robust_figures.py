"""Rule robust_figures: pairwise separability, P(rank), seat a_w against speed and the ranking model's k x c map."""

from pathlib import Path

from forkride.contracts import REFERENCE
from forkride.report import kcmap, robust_figures, style
from forkride.pipeline.jsonio import read_json, read_table
from forkride.pipeline.stages import configure_logging

configure_logging(snakemake.log[0])
inp, out, p = snakemake.input, snakemake.output, snakemake.params
comparison = read_json(inp.comparison)
robust = {Path(f).stem: read_json(f) for f in inp.robust}
names = {r["supplier"]: r["manufacturer"] for r in comparison["rows"]}
names[REFERENCE] = style.REFERENCE_LABEL
robust_figures.pairwise_p_better(comparison["ranking"], comparison["pairwise_p_better"], comparison["tie_group"],
                                 comparison["tie_letters"], names, comparison["tie_probability"], out.pairwise)
robust_figures.rank_probabilities(comparison["ranking"], comparison["rank_probabilities"], comparison["tie_group"],
                                  names, out.rank_probabilities, letters=comparison["tie_letters"])
robust_figures.aw_vs_speed(robust, list(p.cases), p.case_labels, names, out.aw_vs_speed)
kc = dict(read_json(inp.kc_map))
kc["label"] = "ranking model"
kcmap.kc_map(kc, out.kc_map, markers=kcmap.tire_markers(read_table(inp.table)))
