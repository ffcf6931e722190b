# Stage "valgrind": Callgrind with cache simulation of the cache-study build, one run per
# (algorithm, size, subset, cache geometry). Outputs and jobs: analysis/stages/valgrind.py.
# Simulated counts do not depend on the host's load, so these runs share the host with each other
# (not with timing jobs, which hold every core).

from analysis.stages import valgrind

register_targets(lambda: valgrind.targets(CTX) + valgrind.crosscheck_targets(CTX))


rule callgrind_run:
    input:
        unpack(lambda w: valgrind.valgrind_inputs(CTX, w)),
    output:
        json=S.result("valgrind", "{mesh}", "{algorithm}-{size}-{subset}-{geometry}.json"),
        raw=S.result("valgrind", "{mesh}", "{algorithm}-{size}-{subset}-{geometry}.callgrind.gz"),
    wildcard_constraints:
        algorithm="|".join(valgrind.ALGORITHMS),
        size=r"\d+",
        subset="whole|faces32",
        geometry="thesis|host",
    log:
        S.log("valgrind", "callgrind_run", "{mesh}-{algorithm}-{size}-{subset}-{geometry}"),
    run:
        valgrind.valgrind_job(CTX, wildcards, input, output, log)


# valgrind.crosscheck_size: the frame of the one-run method against a run that collects the frame
# only (tetcast's own toggles with --collect-atstart=no); fails if they differ.
rule callgrind_crosscheck:
    input:
        **valgrind.crosscheck_inputs(CTX),
    output:
        S.result("valgrind", "{mesh}", "crosscheck-{size}.csv"),
    wildcard_constraints:
        size=r"\d+",
    log:
        S.log("valgrind", "callgrind_crosscheck", "{mesh}-{size}"),
    run:
        valgrind.crosscheck_job(CTX, input, output, log)
