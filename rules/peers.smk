# Stage "peers" (`make peers`; configs/performance.yaml and configs/thesis.yaml): the authors' EVF-Ray
# code, the original ZSweep research code and VTK's unstructured-grid mappers, built or installed
# here and timed beside tetcast's renderers in the same jobs, round after round, on the same scene,
# with the images compared.
# A peer whose source or package is absent is skipped with a notice and its rows say why (an error
# with `strict: true`). Outputs and jobs: analysis/peers/ (stage.py names every file).
# Timing jobs hold the whole host (threads: workflow.cores) so that no two measure at once.

import os

from analysis.peers import authors, stage, zsweep_orig
from analysis.peers import settings as peer_settings

PEERS = peer_settings.parse(config.get("peers"), strict=S.strict)
PEER_AVAILABLE = set(CTX.plan.available)

register_targets(lambda: stage.targets(PEERS, S.results, PEER_AVAILABLE))


rule peers_build_authors:
    output:
        stage.build_status_path(S.results, "{peer_size}"),
    wildcard_constraints:
        peer_size=r"\d+",
    params:
        # A change of source (config or environment) rebuilds; so does a change of the edits.
        source=lambda w: str(authors.source_from(PEERS.authors.source)),
        edits=authors.edits_digest(),
        step_cap=PEERS.authors.step_cap,
    log:
        S.log("peers", "peers_build_authors", "{peer_size}"),
    run:
        stage.build_job(PEERS, S.repo, int(wildcards.peer_size), output[0], log[0])


# The original ZSweep takes its image size at run time: one build for every size.
rule peers_build_zsweep_orig:
    output:
        zsweep_orig.build_status_path(S.results),
    params:
        # A change of source (config or environment) rebuilds; so does a change of the edits or driver.
        source=lambda w: str(zsweep_orig.source_from(PEERS.zsweep_orig.source)),
        edits=zsweep_orig.edits_digest(),
    log:
        S.log("peers", "peers_build_zsweep_orig", "zsweep-orig"),
    run:
        zsweep_orig.build_job(PEERS, S.repo, output[0], log[0])


rule peers_inputs:
    input:
        tool=str(S.tetcast),
        mesh=S.result("meshes", "{peer_dataset}.tcm"),
    output:
        multiext(os.path.join(stage.inputs_dir(S.results, "{peer_dataset}"), "{peer_dataset}"),
                 ".off", ".con", ".extf", ".tf", ".lmt", ".vtk"),
    wildcard_constraints:
        peer_dataset=name_pattern(PEERS.datasets),
    log:
        S.log("peers", "peers_inputs", "{peer_dataset}"),
    run:
        stage.write_inputs(input.tool, input.mesh, wildcards.peer_dataset,
                           stage.inputs_dir(S.results, wildcards.peer_dataset), log[0])


rule peers_inputs_zsweep_orig:
    input:
        os.path.join(stage.inputs_dir(S.results, "{peer_dataset}"), "{peer_dataset}.off"),
    output:
        *zsweep_orig.input_paths(stage.inputs_dir(S.results, "{peer_dataset}"), "{peer_dataset}").values(),
    wildcard_constraints:
        peer_dataset=name_pattern(PEERS.datasets),
    log:
        S.log("peers", "peers_inputs_zsweep_orig", "{peer_dataset}"),
    run:
        zsweep_orig.inputs_job(input[0], stage.inputs_dir(S.results, wildcards.peer_dataset), wildcards.peer_dataset,
                               log[0])


rule peers_reference:
    input:
        tool=str(S.tetcast),
        mesh=S.result("meshes", "{peer_dataset}.tcm"),
    output:
        stage.reference_path(S.results, "{peer_dataset}", "{peer_size}"),
    wildcard_constraints:
        peer_dataset=name_pattern(PEERS.datasets),
        peer_size=r"\d+",
    threads: workflow.cores
    log:
        S.log("peers", "peers_reference", "{peer_dataset}-{peer_size}"),
    run:
        stage.render_reference(input.tool, input.mesh, PEERS.scene, int(wildcards.peer_size), threads, output[0],
                               log[0])


rule peers_time:
    input:
        tool=str(S.tetcast),
        mesh=S.result("meshes", "{peer_dataset}.tcm"),
        build=stage.build_status_path(S.results, "{peer_size}"),
        zsweep_build=zsweep_orig.build_status_path(S.results),
        zsweep_inputs=list(zsweep_orig.input_paths(stage.inputs_dir(S.results, "{peer_dataset}"), "{peer_dataset}").values()),
        inputs=multiext(os.path.join(stage.inputs_dir(S.results, "{peer_dataset}"), "{peer_dataset}"),
                        ".off", ".con", ".extf", ".tf", ".lmt", ".vtk"),
    output:
        stage.time_path(S.results, "{peer_dataset}", "{peer_size}", "{peer_threads}"),
    wildcard_constraints:
        peer_dataset=name_pattern(PEERS.datasets),
        peer_size=r"\d+",
        peer_threads=r"\d+",
    threads: workflow.cores
    resources:
        timing=1,
    log:
        S.log("peers", "peers_time", "{peer_dataset}-{peer_size}-t{peer_threads}"),
    run:
        stage.time_job(PEERS, S.results, wildcards, input, output[0], log[0])


rule peers_table:
    input:
        time=stage.time_inputs(PEERS, S.results, PEER_AVAILABLE),
        reference=list(stage.reference_inputs(PEERS, S.results, PEER_AVAILABLE).values()),
    output:
        csv=S.result("tables", "peers.csv"),
        md=S.result("tables", "peers.md"),
        tex=S.result("tables", "peers.tex"),
        pdf=S.result("figures", "peers.pdf"),
        png=S.result("figures", "peers.png"),
    log:
        S.log("peers", "peers_table", "peers"),
    run:
        stage.table_job(PEERS, S.results, PEER_AVAILABLE, input.time, CTX.provenance, output, log[0])
