# Stage "paper": paper/tetcast.tex built to PDF with latexmk, every number from the results.
# Only with `paper: {build: true}` in the config (TeX Live: scripts/debian-packages-paper.txt).
# Outputs and jobs: analysis/stages/paper.py.

from analysis.stages import paper as paper_stage

PAPER = paper_stage.settings(config, workflow.basedir)

register_targets(lambda: paper_stage.targets(CTX, PAPER))


rule paper_numbers:
    input:
        **paper_stage.numbers_inputs(CTX),
        # The cluster stage's model, where this config runs it (thesis.yaml): the paper shows it.
        cluster_model=cluster_model_stage.targets(CLUS.enabled, CLUS_MODEL, S.results),
    output:
        PAPER.numbers,
    log:
        S.log("paper", "paper_numbers", "numbers"),
    run:
        paper_stage.numbers_job(CTX, output, log)


rule paper:
    input:
        **paper_stage.paper_inputs(CTX, PAPER),
        cluster_model=cluster_model_stage.targets(CLUS.enabled, CLUS_MODEL, S.results),
    output:
        PAPER.pdf,
    log:
        S.log("paper", "paper", "tetcast"),
    run:
        paper_stage.paper_job(PAPER, log)
