"""Rule reference_fit: the paper's Table 1 tire as a fit record of the reference pseudo-supplier."""

from forkride.contracts import REFERENCE
from forkride.pipeline.jsonio import write_json
from forkride.pipeline.stages import configure_logging, reference_tire

configure_logging(snakemake.log[0])
pos = snakemake.wildcards.position
write_json(snakemake.output.fit, {
    "supplier": REFERENCE, "position": pos, "status": "reference",
    "reason": "paper Table 1 tire", "tire": reference_tire(snakemake.params.reference_tires, pos),
    "drops": [], "combined": {}, "recommended": {}, "flags": [], "validation": {},
}, schema="forkride.fit")
