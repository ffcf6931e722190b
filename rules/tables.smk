# Stage "tables": the thesis's tables next to ours. Outputs and jobs: analysis/stages/tables.py.

from analysis.stages import tables

register_targets(lambda: tables.targets(CTX))


rule table_7_1:
    input:
        **tables.table_7_1_inputs(CTX),
    output:
        csv=S.result("tables", "table_7_1.csv"),
        md=S.result("tables", "table_7_1.md"),
        tex=S.result("tables", "table_7_1.tex"),
    params:
        datasets=list(S.datasets),
        reasons=dict(CTX.plan.reasons),
    log:
        S.log("tables", "table_7_1", "table_7_1"),
    run:
        tables.table_7_1_job(CTX, input, output, log)
