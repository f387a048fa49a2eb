"""Rule parametric: stiffness and damping sweeps (paper Figs 12-13) and the k x c comfort map."""

from forkride.compare.parametric import parametric_study
from forkride.pipeline.jsonio import write_csv, write_json
from forkride.pipeline.stages import configure_logging, reference_tire

configure_logging(snakemake.log[0])
p = snakemake.params
front = reference_tire(p.reference_tires, "front")
rear = reference_tire(p.reference_tires, "rear")
res = parametric_study(p.vehicle, front, rear, p.road, p.analysis, p.parametric, tables="dict")
write_csv(snakemake.output.stiffness, res["stiffness_sweep"])
write_csv(snakemake.output.damping, res["damping_sweep"])
kc = dict(res["kc_map"])
kc["a_w"] = kc.pop("a_w_m_s2")  # the file's name for the seat a_w grid, m/s^2 (docs/outputs.md)
summary = {
    "kc_map": kc,
    "stiffness_summary": res["stiffness_summary"],
    "damping_summary": res["damping_summary"],
}
write_json(snakemake.output.summary, summary, schema="forkride.parametric")
