# Stage "reliability": the measurements of how far the results can be trusted, run as jobs here and
# joined into tables/reliability.{csv,md,tex}: a short run of every fuzz target, a config killed
# with SIGKILL at several moments and resumed against a clean run, and the memory estimate over
# the measured peak per renderer. Outputs and jobs: analysis/reliability.py. Each job holds the host
# (threads: workflow.cores): the fuzz build and the nested workflow runs use every core.

from analysis import reliability

REL = reliability.parse_settings(config.get("reliability"))

register_targets(lambda: reliability.targets(REL, S.results))


rule reliability_fuzz:
    output:
        S.result("reliability", "fuzz.tsv"),
    params:
        seconds=REL.fuzz_seconds,
    threads: workflow.cores
    log:
        S.log("reliability", "reliability_fuzz", "fuzz"),
    run:
        reliability.fuzz_job(workflow.basedir, params.seconds, output[0], log[0])


rule reliability_kill:
    output:
        S.result("reliability", "kill_resume.json"),
    params:
        config=REL.kill_config,
    threads: workflow.cores
    log:
        S.log("reliability", "reliability_kill", "kill"),
    run:
        reliability.kill_job(workflow.basedir, params.config, threads, output[0], log[0])


rule reliability_memory:
    input:
        tool=str(S.tetcast),
    output:
        S.result("reliability", "memory_estimate.json"),
    threads: workflow.cores
    resources:
        timing=1,
    log:
        S.log("reliability", "reliability_memory", "memory"),
    run:
        reliability.memory_job(input.tool, output[0], log[0])


rule reliability_table:
    input:
        reliability.inputs(REL, S.results),
    output:
        csv=S.result("tables", "reliability.csv"),
        md=S.result("tables", "reliability.md"),
        tex=S.result("tables", "reliability.tex"),
    log:
        S.log("reliability", "reliability_table", "reliability"),
    run:
        reliability.table_job(CTX, REL, input, output, log)
