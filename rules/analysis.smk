# Stage "analysis": Tables 7.2-7.5, 8.2, 8.3, EVF-Ray against Teste, the memory and miss-rate
# tables, the claims table and the figures, from the render, bench and valgrind stages. Outputs and
# jobs: analysis/stages/analysis.py.

from analysis.stages import analysis

register_targets(lambda: analysis.targets(CTX))


rule relative_table:
    input:
        **analysis.measurement_inputs(CTX),
    output:
        csv=S.result("tables", "{table}.csv"),
        md=S.result("tables", "{table}.md"),
        tex=S.result("tables", "{table}.tex"),
    wildcard_constraints:
        table=name_pattern(analysis.RELATIVE),
    log:
        S.log("analysis", "relative_table", "{table}"),
    run:
        analysis.relative_table_job(CTX, wildcards.table, input, output, log)


rule cache_table:
    input:
        valgrind=analysis.valgrind_files(CTX),
    output:
        csv=S.result("tables", "{table}.csv"),
        md=S.result("tables", "{table}.md"),
        tex=S.result("tables", "{table}.tex"),
    wildcard_constraints:
        table=name_pattern(analysis.CACHE),
    log:
        S.log("analysis", "cache_table", "{table}"),
    run:
        analysis.cache_table_job(CTX, wildcards.table, input, output, log)


rule table_8_1:
    input:
        valgrind=analysis.valgrind_files(CTX),
    output:
        csv=S.result("tables", "table_8_1.csv"),
        md=S.result("tables", "table_8_1.md"),
        tex=S.result("tables", "table_8_1.tex"),
    log:
        S.log("analysis", "table_8_1", "table_8_1"),
    run:
        analysis.table_8_1_job(CTX, input, output, log)


rule evf_vs_teste:
    input:
        **analysis.measurement_inputs(CTX),
        valgrind=analysis.valgrind_files(CTX),
    output:
        csv=S.result("tables", "evf_vs_teste.csv"),
        md=S.result("tables", "evf_vs_teste.md"),
        tex=S.result("tables", "evf_vs_teste.tex"),
    log:
        S.log("analysis", "evf_vs_teste", "evf_vs_teste"),
    run:
        analysis.evf_vs_teste_job(CTX, input, output, log)


rule memory_table:
    input:
        **analysis.measurement_inputs(CTX),
    output:
        csv=S.result("tables", "memory.csv"),
        md=S.result("tables", "memory.md"),
        tex=S.result("tables", "memory.tex"),
    log:
        S.log("analysis", "memory_table", "memory"),
    run:
        analysis.memory_table_job(CTX, input, output, log)


rule miss_rates_table:
    input:
        valgrind=analysis.valgrind_files(CTX),
    output:
        csv=S.result("tables", "miss_rates.csv"),
        md=S.result("tables", "miss_rates.md"),
        tex=S.result("tables", "miss_rates.tex"),
    log:
        S.log("analysis", "miss_rates_table", "miss_rates"),
    run:
        analysis.miss_rates_job(CTX, input, output, log)


rule claims:
    input:
        **analysis.claims_inputs(CTX),
    output:
        csv=S.result("tables", "claims.csv"),
        md=S.result("tables", "claims.md"),
        tex=S.result("tables", "claims.tex"),
    log:
        S.log("analysis", "claims", "claims"),
    run:
        analysis.claims_job(CTX, input, output, log)


rule figure:
    input:
        unpack(lambda w: analysis.figure_inputs(CTX, w.figure)),
    output:
        pdf=S.result("figures", "{figure}.pdf"),
        png=S.result("figures", "{figure}.png"),
    wildcard_constraints:
        figure=r"fig_[0-9a-z_]+",
    log:
        S.log("analysis", "figure", "{figure}"),
    run:
        analysis.figure_job(CTX, wildcards.figure, input, output, log)
