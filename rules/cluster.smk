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
