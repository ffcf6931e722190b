# tetcast workflow. Run through the Makefile (`make reproduce`), or directly:
#   .venv/bin/snakemake --cores 2                              # configs/default.yaml
#   .venv/bin/snakemake --cores 2 --configfile configs/ci.yaml
#
# This file only loads and validates the config and includes one rules file per stage. Each stage
# file adds its targets with `register_targets(function)` (rules/common.smk); `all` asks for them.
# Outputs go under <results_dir>/<stage>/, logs under <results_dir>/logs/<stage>/.

import os
import sys

import yaml
from snakemake.utils import min_version, update_config, validate

min_version("9.0")
sys.path.insert(0, workflow.basedir)


# Without --configfile the default job runs; values given with --config still apply on top.
if not workflow.overwrite_configfiles:
    with open(os.path.join(workflow.basedir, "configs", "default.yaml"), encoding="utf-8") as _f:
        _default = yaml.safe_load(_f)
    update_config(_default, dict(config))
    config.clear()
    config.update(_default)

validate(config, "configs/schema/config.schema.yaml")


include: "rules/common.smk"
include: "rules/prepare.smk"
include: "rules/tables.smk"
include: "rules/render.smk"
include: "rules/bench.smk"
include: "rules/valgrind.smk"
include: "rules/papi.smk"
include: "rules/analysis.smk"
include: "rules/accuracy.smk"
include: "rules/stability.smk"
include: "rules/reliability.smk"
include: "rules/peers.smk"
include: "rules/performance.smk"
include: "rules/scaling.smk"
include: "rules/cluster.smk"
include: "rules/paper.smk"


rule all:
    default_target: True
    input:
        all_targets,
