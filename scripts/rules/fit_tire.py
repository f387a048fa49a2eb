"""Rule fit_tire: identify one supplier's tire position from its repeat drops."""

from forkride.pipeline.jsonio import read_json, write_csv, write_json
from forkride.pipeline.stages import configure_logging, fit_position

configure_logging(snakemake.log[0])
p = snakemake.params
record, trace = fit_position(read_json(snakemake.input.manifest), snakemake.wildcards.position,
                             reference_tires=p.reference_tires, protocol=p.protocol,
                             max_file_bytes=p.max_file_bytes, strict=p.strict, vehicle=p.vehicle)
write_json(snakemake.output.fit, record, schema="forkride.fit")
write_csv(snakemake.output.trace, trace["bounce"])
write_csv(snakemake.output.law, trace["law"])
