"""Rule manifest: validate one supplier.yaml (or record why it is rejected)."""

from forkride.pipeline.jsonio import write_json
from forkride.pipeline.manifest import manifest_record
from forkride.pipeline.stages import configure_logging

configure_logging(snakemake.log[0])
record = manifest_record(snakemake.params.folder, snakemake.input.schema,
                         max_file_bytes=snakemake.params.max_file_bytes)
write_json(snakemake.output[0], record, schema="forkride.manifest")
