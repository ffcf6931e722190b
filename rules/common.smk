# Shared by every stage. CTX (analysis.workflow.Context) holds the resolved settings (CTX.settings),
# the dataset registry (CTX.registry) and which configured datasets have their raw files here
# (CTX.plan.available) or are skipped, and why (CTX.plan.skipped). The logic of each stage lives in
# analysis/stages/<stage>.py; a stage's rules file adds its targets with register_targets(function).

import re
import sys

from snakemake.exceptions import WorkflowError

from analysis import registry
from analysis.workflow import load_context

try:
    CTX = load_context(config, workflow.basedir, command_line=dict(workflow.config_settings.config))
except registry.DatasetError as e:
    raise WorkflowError(str(e)) from None
S = CTX.settings

for _notice in CTX.notices():
    print(f"tetcast: {_notice}", file=sys.stderr)

_TARGET_FUNCTIONS = []


def register_targets(function):
    """Adds a stage's targets (a function of no arguments returning a list of paths) to `all`."""
    _TARGET_FUNCTIONS.append(function)


def all_targets(wildcards):
    return [t for f in _TARGET_FUNCTIONS for t in f()]


def name_pattern(names):
    """A wildcard constraint matching exactly these names (or nothing, if there are none)."""
    return "|".join(map(re.escape, names)) if names else "(?!)"


def raw_by_presence(inputs):
    """The raw dataset files of a job's inputs as inputs by presence, not by time (ancient): a
    dataset is identified by the checksums the registry pins, and a data directory copied or
    provisioned anew (new mtimes, same bytes) must not rebuild every mesh and rerun every
    measurement made from it. Takes a list of files or an input dict with a "raw" list."""
    if isinstance(inputs, dict):
        return {**inputs, "raw": ancient(inputs["raw"])} if "raw" in inputs else inputs
    return ancient(inputs)
