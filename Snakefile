# forkride: supplier drop-test exports in raw_data/ -> ISO 2631-1 ride comfort comparison PDF in reports/.
import os
import sys

from snakemake.utils import min_version, validate

min_version("9.0")

# The workflow's own package (scripts/forkride) is imported while the DAG is built and by every rule
# script: take it from this workflow's sources, wherever they sit (-s elsewhere, a module of another
# workflow), rather than from whatever is installed. Jobs inherit the variable (local, conda, cluster);
# the container image has the package installed. A remote module has no local scripts/ to add and needs
# `pip install forkride` where Snakemake runs.
FORKRIDE_SCRIPTS = os.path.join(
    workflow.current_basedir.get_path_or_uri(False), "scripts"
)
if os.path.isdir(os.path.join(FORKRIDE_SCRIPTS, "forkride")):
    sys.path.insert(0, FORKRIDE_SCRIPTS)
    # set for the jobs; not a setting read from the user's environment
    _var = "PYTHONPATH"
    os.environ[_var] = os.pathsep.join(
        p for p in (FORKRIDE_SCRIPTS, os.environ.get(_var)) if p
    )


from forkride.pipeline.configcheck import config_problem, type_overrides
from forkride.study import Study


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
        config,
        os.path.join(
            workflow.current_basedir.get_path_or_uri(False),
            "workflow/schemas/config.schema.yaml",
        ),
    )
    raise WorkflowError(_problem or str(_exc)) from None
# The study, typed, built once from the validated config. Its sections reach the jobs as rule params in
# their plain form (as_dict): Snakemake compares plain values between runs to find the jobs a config
# change re-runs, and the stages read them back into the typed sections.
try:
    STUDY = Study.from_config(config)
except ValueError as _exc:
    raise WorkflowError(f"config: {_exc}") from None


report: "workflow/report/workflow.rst"


container: "docker://forkride/forkride:0.1.0"


include: "workflow/rules/common.smk"
include: "workflow/rules/identify.smk"
include: "workflow/rules/truck.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/robust.smk"
include: "workflow/rules/compare.smk"
include: "workflow/rules/report.smk"


rule all:
    default_target: True
    input:
        "reports/forkride-report.pdf",


onstart:
    claim_run_lock()
    check_pdf_renderer()


onsuccess:
    finish_run(success=True)


onerror:
    finish_run(success=False)
