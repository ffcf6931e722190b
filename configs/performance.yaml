# `make performance`: every renderer on the authors' own scene (configs/scenes/peer-vfray.yaml),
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
# The peers (`make peers`, rules/peers.smk): the authors' EVF-Ray code (from PEERS_AUTHORS_SOURCE or
# peers.authors.source) and VTK's mappers (the vtk wheel, `make peers` installs it), timed in the same
# jobs as tetcast's renderers, round after round; the table above takes its vs_authors and
# vs_vtk_bunyk from here. The authors' code is single-threaded: its two-thread rows compare it with
# tetcast's two-thread wall time. VTK's ZSweep (one thread, about two minutes of CPU a frame on blunt
# at 512 in this view) runs once a round on blunt at 512 only; a peer that is absent is skipped with
# a notice and its rows say why.
# Budget: about 1.5 hours on an idle 2-core machine (VTK's frames dominate).
peers:
  datasets: [blunt, post, spx2]
  sizes: [512, 1024]
  threads: [1, 2]
  renderers: [evfray-fast, evfray, bunyk, zsweep]
  rounds: 5
  vtk:
    mappers: [bunyk-preint, bunyk-linear, zsweep]
    frames: 2
    frames_per_mapper: {zsweep: 1}
    datasets: {zsweep: [blunt]}
    sizes: {zsweep: [512]}
    threads: {zsweep: [1]}
