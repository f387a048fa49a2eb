"""Rule robust: the ranking model's Monte Carlo for one supplier over the test track."""

from forkride.pipeline.jsonio import read_json, write_json
from forkride.pipeline.stages import configure_logging, robust_supplier

configure_logging(snakemake.log[0])
p = snakemake.params
fits = {"front": read_json(snakemake.input.front), "rear": read_json(snakemake.input.rear)}
truck = snakemake.input.get("truck") or None  # the calibration, a one-file list where the study has a truck folder
truck = read_json(truck[0] if isinstance(truck, list) else truck) if truck else None
record = robust_supplier(fits, snakemake.wildcards.supplier, vehicle=p.vehicle, ranking=p.ranking, rigid=p.rigid,
                         truck=truck)
write_json(snakemake.output[0], record, schema="forkride.robust")
