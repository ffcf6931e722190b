# Stage "performance" (`make performance`, configs/performance.yaml): every renderer on the authors'
# scene, single and multi-thread: frame time (tetcast-bench, repetitions interleaved), tet steps per
# second, Callgrind instructions per step, bytes, and the ratios to evfray, to one thread and (where
# the config has a peers stage, rules/peers.smk) to the peers as that stage measured them in the same
# run, into tables/performance.{csv,md,tex}. Outputs and jobs: analysis/performance.py.
# Timing jobs hold the whole host (threads: workflow.cores) so that no two measure at once.

import os

from analysis import performance

PERF = performance.parse_settings(config.get("performance"))

register_targets(lambda: performance.targets(PERF, S.results))


rule performance_time:
    input:
        bench=os.path.join(S.repo, PERF.binary),
        mesh=S.result("meshes", "{perf_dataset}.tcm"),
    output:
        os.path.join(S.results, "performance", "time", "{perf_dataset}-{perf_size}.json"),
    wildcard_constraints:
        perf_dataset=name_pattern(PERF.datasets),
        perf_size=r"\d+",
    threads: workflow.cores
    resources:
        timing=1,
    log:
        S.log("performance", "performance_time", "{perf_dataset}-{perf_size}"),
    run:
        performance.run_bench(input.bench, PERF, input.mesh, int(wildcards.perf_size), output[0], log[0])


rule performance_ir:
    input:
        tool=str(S.tetcast),
        mesh=S.result("meshes", "{perf_dataset}.tcm"),
    output:
        os.path.join(S.results, "performance", "ir", "{perf_dataset}-{perf_algorithm}.json"),
    wildcard_constraints:
        perf_dataset=name_pattern(PERF.datasets),
        perf_algorithm=name_pattern(PERF.algorithms),
    log:
        S.log("performance", "performance_ir", "{perf_dataset}-{perf_algorithm}"),
    run:
        performance.run_callgrind(input.tool, input.mesh, wildcards.perf_dataset, wildcards.perf_algorithm,
                                  PERF.callgrind_size, PERF.scene, output[0], log[0])


# The authors' ray-cast kernel under Callgrind on the frame evfray's count was made on (same scene,
# size and mesh): its instructions over evfray's tet steps give ir_vs_authors.
rule performance_ir_authors:
    input:
        build=stage.build_status_path(S.results, PERF.callgrind_size),
        inputs=multiext(os.path.join(stage.inputs_dir(S.results, "{perf_dataset}"), "{perf_dataset}"),
                        ".off", ".con", ".extf", ".tf", ".lmt"),
        ours=performance.ir_path(S.results, "{perf_dataset}", performance.STEPS_FROM),
    output:
        performance.ir_path(S.results, "{perf_dataset}", performance.AUTHORS_IR),
    wildcard_constraints:
        perf_dataset=name_pattern(PERF.datasets),
    log:
        S.log("performance", "performance_ir_authors", "{perf_dataset}"),
    run:
        performance.authors_callgrind_job(PERF, S.results, wildcards, input, output[0], log[0])


rule performance_table:
    input:
        time=performance.time_inputs(PERF, S.results),
        ir=performance.ir_inputs(PERF, S.results),
        # The peers stage's table and the authors' kernel's instructions, when the config has that
        # stage (rules/peers.smk, included before this file).
        peers=[S.result("tables", "peers.csv")] if PEERS.enabled else [],
        authors_ir=performance.authors_ir_inputs(PERF, S.results, PEERS.enabled and PEERS.authors.enabled),
    output:
        csv=S.result("tables", "performance.csv"),
        md=S.result("tables", "performance.md"),
        tex=S.result("tables", "performance.tex"),
        summary=multiext(S.result("tables", "performance_summary"), ".csv", ".md", ".tex"),
    log:
        S.log("performance", "performance_table", "performance"),
    run:
        performance.make_table(PERF, input.time, input.ir + input.authors_ir, CTX.provenance, output.csv, log[0],
                               input.peers[0] if input.peers else None)
