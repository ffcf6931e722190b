# Stage "accuracy" (configs/accuracy.yaml, `make accuracy`): speed against accuracy. Every renderer and
# option on every configured mesh against the exact reference. Outputs and jobs: analysis/accuracy.py.
#
# Every rendering job takes all cores (threads: workflow.cores) so that no other job runs beside a
# timed frame; the reference is rendered once per mesh and integrator.

from analysis import accuracy, accuracy_figure

ACC = accuracy.parse_settings(config.get("accuracy"), S.datasets, S.synthetic)
ACC_PATHS = accuracy.Paths(S.results)
# Meshes of accuracy.datasets that this run can build (absent raw files: rows marked missing).
ACC_MESHES = [m for m in ACC.meshes if m.startswith(accuracy.SYNTH_PREFIX) or m in CTX.plan.available]
ACC_SKIPPED = {m: f"dataset skipped: {CTX.plan.reasons.get(m, 'not available')}" for m in ACC.meshes if m not in ACC_MESHES}
ACC_SCENE_DIR = str(S.repo / "configs" / "scenes")

register_targets(lambda: accuracy.targets(ACC, ACC_PATHS))


rule accuracy_reference:
    input:
        tool=str(S.tetcast),
        mesh=S.result("meshes", "{acc_mesh}.tcm"),
    output:
        npy=S.result("accuracy", "reference", "{acc_mesh}", "{acc_integrator}.npy"),
        json=S.result("accuracy", "reference", "{acc_mesh}", "{acc_integrator}.json"),
    wildcard_constraints:
        acc_mesh=name_pattern(ACC_MESHES),
        acc_integrator=name_pattern(ACC.reference_integrators()),
    threads: workflow.cores
    resources:
        timing=1,
    log:
        S.log("accuracy", "accuracy_reference", "{acc_mesh}-{acc_integrator}"),
    run:
        accuracy.reference_job(ACC, input.tool, ACC_SCENE_DIR, input.mesh, wildcards.acc_integrator, threads,
                               output.npy, output.json, log[0])


rule accuracy_run:
    input:
        tool=str(S.tetcast),
        mesh=S.result("meshes", "{acc_mesh}.tcm"),
        exact=S.result("accuracy", "reference", "{acc_mesh}", f"{accuracy.EXACT_INTEGRATOR}.npy"),
        same=lambda w: ACC_PATHS.reference(w.acc_mesh, ACC.option(w.acc_option).integrator(), "npy"),
    output:
        S.result("accuracy", "runs", "{acc_mesh}", "{acc_algorithm}", "{acc_option}.json"),
    wildcard_constraints:
        acc_mesh=name_pattern(ACC_MESHES),
        acc_algorithm=name_pattern(ACC.algorithms),
        acc_option=name_pattern([o.name for o in ACC.options]),
    threads: workflow.cores
    resources:
        timing=1,
    log:
        S.log("accuracy", "accuracy_run", "{acc_mesh}-{acc_algorithm}-{acc_option}"),
    run:
        accuracy.run_rule(ACC, ACC_SCENE_DIR, wildcards, input, output, log)


rule accuracy_table:
    input:
        runs=list(accuracy.run_files(ACC, ACC_PATHS, ACC_MESHES).values()),
        checksums=[p for m in ACC_MESHES for p in accuracy.checksum_inputs(ACC_PATHS, m)],
    output:
        csv=ACC_PATHS.table("csv"),
        md=ACC_PATHS.table("md"),
        tex=ACC_PATHS.table("tex"),
    log:
        S.log("accuracy", "accuracy_table", "accuracy"),
    run:
        accuracy.table_job(ACC, CTX, ACC_PATHS, ACC_MESHES, ACC_SKIPPED, output, log)


rule accuracy_figure:
    input:
        ACC_PATHS.table("csv"),
    output:
        pdf=ACC_PATHS.figure("pdf"),
        png=ACC_PATHS.figure("png"),
    log:
        S.log("accuracy", "accuracy_figure", "accuracy_pareto"),
    run:
        accuracy_figure.figure_job(input, output, log)
