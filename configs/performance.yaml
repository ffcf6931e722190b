# `make performance` (issue 8): every renderer on the authors' own scene (configs/scenes/peer-vfray.yaml),
# single thread and two threads (the VF family with both work splits), at 512 and 1024, on the three
# datasets the authors timed. Frame time is the median of interleaved repetitions of one tetcast-bench
# process per (dataset, size) holding every (renderer, threads, split) case, so speedups come from one run;
# instructions per tet step come from one Callgrind run per (dataset, renderer) at callgrind_size.
# Outputs: results/performance/ and results/tables/performance.{csv,md,tex} (analysis/performance.py).
#
# Budget: the slow renderers dominate (reference, zsweep and bunyk take seconds to a minute a frame
# at 1024): about 1.5 to 2 hours on an idle 2-core machine. Nothing else of the workflow runs
# (no algorithms, tables or figures of the other stages).
name: performance
data_dir: ../shared/datasets     # or set TETCAST_DATA_DIR
results_dir: results
tetcast: build/bin/tetcast
strict: false
datasets: [blunt, post, spx2]
synthetic: []
algorithms: []
tables: []
figures: []
performance:
  datasets: [blunt, post, spx2]
  sizes: [512, 1024]
  threads: [1, 2]
  algorithms: [reference, bunyk, meray, emeray, vfray, evfray, evfray-fast, zsweep]
  # The VF family's second work split (scene key work_split), on 2 threads: an extra, short process.
  tile_algorithms: [vfray, evfray, evfray-fast]
  repetitions: 3
  scene: peer-vfray
  callgrind_size: 256
  # Reference frame times in seconds, single thread (../shared/docs/PEER_SCENES.md).
  reference:
    authors: {blunt: {512: 0.46, 1024: 1.77}, post: {512: 1.37, 1024: 4.76}, spx2: {512: 1.10, 1024: 3.72}}
    vtk_bunyk: {blunt: {512: 2.13, 1024: 8.56}, post: {512: 2.68, 1024: 9.70}}
  # The authors' ray-cast kernel under Callgrind (../shared/docs/PEER_SCENES.md): 5.94 G instructions
  # for 12,495,848 tet steps on spx2 at 512. The table's ir_vs_authors is this over ours, a ratio that
  # does not move with the machine's load as the ratios of times do.
  reference_ir_per_step:
    authors: {spx2: {512: 475.4}}
