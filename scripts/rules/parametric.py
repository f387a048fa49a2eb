"""Rule parametric: stiffness and damping sweeps (paper Figs 12-13) and the k x c comfort map."""

from forkride import parametric
from forkride.jsonio import write_csv, write_json
from forkride.stages import configure_logging, reference_tire

configure_logging(snakemake.log[0])
p = snakemake.params
front = reference_tire(p.reference_tires, "front")
rear = reference_tire(p.reference_tires, "rear")
res = parametric.parametric_study(p.vehicle, front, rear, p.road, p.analysis, p.parametric)
write_csv(snakemake.output.stiffness, res["stiffness_sweep"])
write_csv(snakemake.output.damping, res["damping_sweep"])
summary = {k: v for k, v in res.items() if k not in ("stiffness_sweep", "damping_sweep")}
write_json(snakemake.output.summary, summary, schema="forkride.parametric")
