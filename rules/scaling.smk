# Stage "scaling" (`make scaling`, configs/scaling.yaml; a stage of configs/thesis.yaml): frame time
# and memory of each renderer as the mesh (SPX and Blunt Fin refined by 1:8 subdivision) and the image
# grow past the thesis's sizes, instructions and simulated misses a tet step at two mesh sizes, fitted
# exponents, into tables/scaling.{csv,md,tex}, tables/scaling_fits.{csv,md,tex} and
# figures/scaling.{pdf,png}. Outputs and jobs: analysis/scaling/.
# Timing jobs hold the whole host (threads: workflow.cores) so that no two measure at once.

from snakemake.exceptions import WorkflowError

from analysis.registry import DatasetError
from analysis.scaling import jobs as scaling_jobs
from analysis.scaling import settings as scaling_settings
from analysis.scaling import stage as scaling

SCALE = scaling_settings.parse(config.get("scaling"))
try:
    scaling.check(CTX, SCALE)
except DatasetError as e:
    raise WorkflowError(str(e)) from None

register_targets(lambda: scaling.targets(CTX, SCALE))


rule scaling_frame:
    input:
        unpack(lambda w: scaling.job_inputs(CTX, w)),
    output:
        scaling_jobs.frame_path(S.results, "{mesh}", "{algorithm}", "{size}"),
    wildcard_constraints:
        algorithm=name_pattern(SCALE.algorithms),
        size=r"\d+",
    threads: workflow.cores
    resources:
        timing=1,
    log:
        S.log("scaling", "scaling_frame", "{mesh}-{algorithm}-{size}"),
    run:
        scaling.frame_job(CTX, SCALE, wildcards, input, output, log)


rule scaling_callgrind:
    input:
        unpack(lambda w: scaling.job_inputs(CTX, w)),
    output:
        scaling_jobs.callgrind_path(S.results, "{mesh}", "{algorithm}", "{size}"),
    wildcard_constraints:
        algorithm=name_pattern(SCALE.callgrind.algorithms or SCALE.algorithms),
        size=r"\d+",
    log:
        S.log("scaling", "scaling_callgrind", "{mesh}-{algorithm}-{size}"),
    run:
        scaling.callgrind_job(CTX, SCALE, wildcards, input, output, log)


rule scaling_table:
    input:
        frames=lambda w: list(scaling.frame_inputs(CTX, SCALE).values()),
        callgrind=lambda w: scaling.callgrind_inputs(CTX, SCALE),
        info=lambda w: scaling.info_inputs(CTX, SCALE),
    output:
        csv=S.result("tables", "scaling.csv"),
        md=S.result("tables", "scaling.md"),
        tex=S.result("tables", "scaling.tex"),
        fits=S.result("tables", "scaling_fits.csv"),
        fits_other=multiext(S.result("tables", "scaling_fits"), ".md", ".tex"),
        figure=S.result("figures", "scaling.pdf"),
        png=S.result("figures", "scaling.png"),
    log:
        S.log("scaling", "scaling_table", "scaling"),
    run:
        scaling.table_job(CTX, SCALE, input, output, log)
