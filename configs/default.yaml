# The main job: `make reproduce` runs the workflow with this config.
# Keys and their meaning: configs/schema/config.schema.yaml.
#
# Budget: the whole run must finish within 45 minutes on a 2-core machine. What that leaves out of
# the thesis's sweep (configs/thesis.yaml has all of it):
#   - image sizes 512 and 1024 only (the thesis goes to 8192; 7.4/7.5 to 4096);
#   - the reference renderer is not measured (it is the accuracy stage's ground truth, not a thesis
#     algorithm);
#   - Valgrind on spx2 at 512 only, in the thesis's cache geometry only (this host's own geometry is
#     in configs/thesis.yaml). A Callgrind run of the whole volume costs about 6 CPU-minutes per
#     algorithm, and a run of the 32-face subset about as much: the subset is chosen by tracing every
#     visible face before the frame (only the frame is attributed to the functions, but the program
#     runs all of it under Valgrind). Four runs: EVF-Ray and Teste, whole volume and 32 faces;
#   - tetcast-bench (repeated frames, median) only for EVF-Ray and Teste on spx2, whole volume
#     (Figure 8.6's time difference needs a median; the thesis reports no time for the 32 faces);
#     the other times are single frames of `tetcast render`, and a table row compares single frames
#     unless every algorithm of the row has a median;
#   - so the claims table names configs/claims.yaml for the claims on memory at 4096 and 8192, on
#     VF-Ray's and ME-Ray's miss rates and on the 32-face subset's list, and configs/thesis.yaml for
#     EME-Ray above 1024.
# Estimate for an otherwise idle 2-core machine, from runs on spx2 at 512 here (7 frames and 2
# benchmarks took 131 s; a Callgrind run 5-6 CPU-minutes): render about 15 minutes, bench about 4,
# Valgrind about 12 (two runs at a time; timing jobs never run beside them), meshes about 3.
name: default
data_dir: ../shared/datasets     # or set TETCAST_DATA_DIR
results_dir: results
tetcast: build/bin/tetcast
strict: false                    # absent raw files: skip the dataset with a notice (delta is absent here)
datasets: [blunt, post, spx, spx2, comb, delta]
synthetic: [cube, slab, box, cavity, cshape, torus, aligned, delaunay, onetet]
algorithms: [vfray, evfray, evfray-teste, meray, emeray, bunyk, zsweep]
render:
  datasets: [blunt, post, spx2, delta]    # the thesis's; delta has no files here: marked gaps
  synthetic: true
  sizes: [512, 1024]
  figure: {algorithm: evfray, size: 1024, datasets: [blunt, post, spx2, delta]}
bench:
  algorithms: [evfray, evfray-teste]
  datasets: [spx2]
  sizes: [512, 1024]
  subsets: [whole]
  repetitions: 3
valgrind:
  dataset: spx2
  sizes: [512]
  algorithms: [evfray, evfray-teste]
  subsets: [whole, faces32]
  geometries: [thesis]
analysis:
  budget_note: >
    sizes 512 and 1024 only; Valgrind on spx2 at 512 in the thesis's cache geometry only; bench
    medians for EVF-Ray and Teste on spx2 only
tables: [table_7_1, table_7_2, table_7_3, table_7_4, table_7_5, table_8_1, table_8_2, table_8_3, evf_vs_teste, papi, claims]
figures: [fig_7_1, fig_7_2, fig_8_1, fig_8_2, fig_8_3, fig_8_4, fig_8_5, fig_8_6, fig_8_7, fig_time]
# The paper (rules/paper.smk) into paper/build/tetcast.pdf; needs TeX Live (make bootstrap-paper).
paper:
  build: true
# How far the results can be trusted (rules/reliability.smk): every fuzz target for 10 s from its
# seeds, configs/ci.yaml killed at three moments and resumed against a clean run of it (about two
# runs of the CI config), and the memory estimate over the measured peak per renderer.
reliability:
  fuzz_seconds: 10
  kill_config: configs/ci.yaml
  memory: true
