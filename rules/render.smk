# Stage "render": one `tetcast render` process per (algorithm, mesh, size), and Figure 7.2's
# renderings. Outputs and jobs: analysis/stages/render.py.
#
# A measured frame occupies the whole host (threads: workflow.cores) and holds the one `timing`
# slot, so no other job runs beside it and its time is not disturbed by the workflow itself.

from analysis.stages import render

register_targets(lambda: render.targets(CTX))


rule render_frame:
    input:
        unpack(lambda w: render.render_inputs(CTX, w)),
    output:
        # The image (<algorithm>-<size>.png beside it) is written too, but a frame refused by
        # render.memory_limit has none, so only the metrics JSON is declared.
        metrics=S.result("render", "{scene}", "{mesh}", "{algorithm}-{size}.json"),
    wildcard_constraints:
        scene=re.escape(S.render.scene),
        algorithm=name_pattern(list(S.algorithms)),
        size=r"\d+",
    threads: workflow.cores
    resources:
        timing=1,
    log:
        S.log("render", "render_frame", "{scene}-{mesh}-{algorithm}-{size}"),
    run:
        render.render_job(CTX, wildcards, input, output, log)


rule render_figure:
    input:
        unpack(lambda w: render.render_inputs(CTX, w)),
    output:
        S.result("render", "figure", "{mesh}.png"),
    log:
        S.log("render", "render_figure", "{mesh}"),
    run:
        render.figure_job(CTX, wildcards, input, output, log)
