"""Rule provenance: SHA-256 of every input, the configuration, package versions, the commit."""

from forkride.pipeline.jsonio import write_json
from forkride.pipeline.provenance import provenance_record
from forkride.pipeline.stages import configure_logging

configure_logging(snakemake.log[0])
write_json(snakemake.output[0], provenance_record(snakemake.input.exports, snakemake.input.config[0]),
           schema="forkride.provenance")
