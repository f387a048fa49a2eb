# forkride: supplier drop-test exports in raw_data/ -> ISO 2631-1 ride comfort comparison PDF in reports/.
import os

from snakemake.utils import min_version, validate

from forkride.pipeline.configcheck import config_problem, type_overrides

min_version("9.0")


configfile: "config.yaml"


# `--config strict=true` arrives as a string: Snakemake reads only True and False as booleans.
if str(config.get("strict")).lower() in ("true", "false"):
    config["strict"] = str(config["strict"]).lower() == "true"


# nested --config values arrive as strings: read them as YAML, as config.yaml is read
type_overrides(config, workflow.config_settings.overwrite_config)
try:
    validate(config, "workflow/schemas/config.schema.yaml")
except Exception as _exc:
    _problem = config_problem(
        config, os.path.join(workflow.basedir, "workflow/schemas/config.schema.yaml")
    )
    raise WorkflowError(_problem or str(_exc)) from None


include: "workflow/rules/common.smk"
include: "workflow/rules/identify.smk"
include: "workflow/rules/simulate.smk"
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
