# Stage "cluster" (`make cluster`, configs/cluster.yaml): the VF family's frame divided between MPI
# processes by tetcast-mpi (docs/cluster.md), every division and balance on 1 to P processes: frame
# time, speedup, efficiency, load imbalance, bytes sent and memory per process, into
# tables/cluster.{csv,md,tex}. Outputs and jobs: analysis/cluster.py. A job holds the whole host
# (threads: workflow.cores): its processes are the measurement.

import os

from analysis import cluster

CLUS = cluster.parse_settings(config.get("cluster"))
# Datasets whose raw files are here (the others are skipped with the workflow's notice).
CLUS_DATASETS = [d for d in CLUS.datasets if d in CTX.plan.available]

register_targets(lambda: cluster.targets(CLUS, S.results))


rule cluster_frames:
    input:
        tool=str(S.tetcast),
        mesh=S.result("meshes", "{clus_dataset}.tcm"),
    output:
        os.path.join(S.results, "cluster", "{clus_dataset}-{clus_size}-{clus_algorithm}.json"),
    wildcard_constraints:
        clus_dataset=name_pattern(CLUS_DATASETS),
        clus_size=r"\d+",
        clus_algorithm=name_pattern(CLUS.algorithms),
    threads: workflow.cores
    resources:
        timing=1,
    log:
        S.log("cluster", "cluster_frames", "{clus_dataset}-{clus_size}-{clus_algorithm}"),
    run:
        cluster.frames_job(CLUS, S.repo, wildcards, input, output, log)


rule cluster_table:
    input:
        cluster.job_inputs(CLUS, S.results, CLUS_DATASETS),
    output:
        csv=S.result("tables", "cluster.csv"),
        md=S.result("tables", "cluster.md"),
        tex=S.result("tables", "cluster.tex"),
    log:
        S.log("cluster", "cluster_table", "cluster"),
    run:
        cluster.make_table(list(input), CTX.provenance, output.csv, log[0])


# The model of many nodes (analysis/stages/cluster_model.py): every division and balance predicted
# for 1 to cluster.model.max_processes processes on two networks from the jobs' one-process costs,
# checked against the measured points; the object-space division's largest mesh.
from analysis.stages import cluster_model as cluster_model_stage

CLUS_MODEL = cluster_model_stage.parse_settings((config.get("cluster") or {}).get("model"))
CLUS_MODEL_OUT = cluster_model_stage.output_paths(S.results)

register_targets(lambda: cluster_model_stage.targets(CLUS.enabled, CLUS_MODEL, S.results))


rule cluster_model:
    input:
        cluster.job_inputs(CLUS, S.results, CLUS_DATASETS),
    output:
        **CLUS_MODEL_OUT,
    log:
        S.log("cluster", "cluster_model", "cluster_model"),
    run:
        cluster_model_stage.make_outputs(list(input), CLUS.tile_size, CLUS.balances, CLUS_MODEL, CTX.provenance,
                                         S.results, log[0])
