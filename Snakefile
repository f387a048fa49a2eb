# forkride: supplier drop-test exports in raw_data/ -> ISO 2631-1 ride comfort comparison PDF in reports/.
from snakemake.utils import min_version, validate

min_version("9.0")


configfile: "config.yaml"


# `--config strict=true` arrives as a string: Snakemake reads only True and False as booleans.
if str(config.get("strict")).lower() in ("true", "false"):
    config["strict"] = str(config["strict"]).lower() == "true"


validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/identify.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/robust.smk"
include: "workflow/rules/compare.smk"
include: "workflow/rules/report.smk"


rule all:
    default_target: True
    input:
        "reports/forkride-report.pdf",


onsuccess:
    print_rejection_summary()


onerror:
    print_rejection_summary()
