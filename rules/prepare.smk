# Stage "prepare": verify the raw datasets, build their meshes and the synthetic ones, describe every
# mesh. Outputs and jobs: analysis/stages/prepare.py.

from analysis.stages import prepare

register_targets(lambda: prepare.targets(CTX))


wildcard_constraints:
    dataset=name_pattern(CTX.registry.names()),
    synth="[a-z][a-z0-9_]*",
    mesh=f"(?:{name_pattern(CTX.registry.names())}|synth-[a-z][a-z0-9_]*)",


# The raw files are inputs by presence, not by time (raw_by_presence, rules/common.smk).
rule verify_dataset:
    input:
        lambda w: raw_by_presence(prepare.raw_files(CTX, w)),
    output:
        S.result("prepare", "checksums", "{dataset}.json"),
    log:
        S.log("prepare", "verify_dataset", "{dataset}"),
    run:
        prepare.verify_dataset(CTX, wildcards, output, log)


rule mesh_dataset:
    input:
        unpack(lambda w: raw_by_presence(prepare.mesh_inputs(CTX, w))),
    output:
        S.result("meshes", "{dataset}.tcm"),
    log:
        S.log("prepare", "mesh_dataset", "{dataset}"),
    run:
        prepare.mesh_dataset(CTX, wildcards, input, output, log)


rule mesh_synthetic:
    input:
        mesh_code=prepare.mesh_code(CTX),
    output:
        S.result("meshes", "synth-{synth}.tcm"),
    log:
        S.log("prepare", "mesh_synthetic", "{synth}"),
    run:
        prepare.mesh_synthetic(CTX, wildcards, output, log)


rule mesh_info:
    input:
        unpack(lambda w: prepare.info_inputs(CTX, w)),
    output:
        S.result("meshes", "{mesh}.info.json"),
    log:
        S.log("prepare", "mesh_info", "{mesh}"),
    run:
        prepare.mesh_info(CTX, wildcards, input, output, log)
