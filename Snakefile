# cordsim: the whole study. `snakemake -j2` regenerates every table and figure under results/.
# Stages live in workflow/rules/; the CI smoke run uses `--configfile config/smoke.yaml`.

from snakemake.utils import min_version

from cordsim.config.validate import check_yaml_syntax
from cordsim.plan.estimate import MEASURED_CONFIGS, load_costs, summary

min_version("9.0")

# a YAML syntax error in the default configuration, named by file, line and column (Snakemake's
# own message names neither; an overlay's is Snakemake's, read before this file:
# `cordsim check-config FILE` names it)
check_yaml_syntax("config/config.yaml")


configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/setup.smk"
include: "workflow/rules/meshes.smk"
include: "workflow/rules/materials.smk"
include: "workflow/rules/indentation.smk"
include: "workflow/rules/impact.smk"
include: "workflow/rules/studies.smk"
include: "workflow/rules/gap.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/report.smk"


# what this run will do and about how long it will take, before its first job
onstart:
    print(summary(((job.rule.name, " ".join(map(str, job.wildcards_dict.values())))
                   for job in workflow.dag.needrun_jobs()),
                  load_costs("workflow/job_costs.csv"), workflow.cores,
                  measured=set(COMMON.config_files) <= MEASURED_CONFIGS), flush=True)


rule all:
    input:
        STAGES.targets(),
    default_target: True
