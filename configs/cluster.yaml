# `make cluster`: the VF family's frame divided between MPI processes (tetcast-mpi, docs/cluster.md),
# the mesh replicated on each: both divisions (groups of visible faces, image tiles) with both
# balances (static, dynamic) on 1, 2 and 4 processes, on the thesis's three datasets at 512 to 2048;
# and the object-space division (mesh-parts: the job partitions the mesh into 1, 2 and 4 parts with
# METIS first, each process holding its part only; it has no balance).
# One job per (dataset, size, renderer) runs its 30 frames three rounds, so that a speedup is a
# ratio of medians from one job. This machine has 2 cores: the 4-process rows share cores
# (cores_shared in the table), and measure the scheduler rather than the scaling.
# Outputs: results/cluster/ and results/tables/cluster.{csv,md,tex} (analysis/cluster.py); the model of
# 1 to 1,024 nodes fed with the one-process costs measured here, checked against the measured points:
# results/tables/cluster_model.{csv,md,tex}, cluster_capacity.{csv,md,tex} and
# results/figures/cluster_model.{pdf,png} (analysis/cluster_model.py, analysis/stages/cluster_model.py).
#
# Budget: 9 jobs per renderer of 90 frames each, about a second of MPI start-up a frame besides
# the frame itself: about 50 minutes on an idle 2-core machine for the three renderers.
name: cluster
data_dir: ../shared/datasets     # or set TETCAST_DATA_DIR
results_dir: results
tetcast: build/bin/tetcast
strict: false
datasets: [blunt, post, spx2]
synthetic: []
algorithms: []
tables: []
figures: []
cluster:
  datasets: [blunt, post, spx2]
  sizes: [512, 1024, 2048]
  algorithms: [vfray, evfray, evfray-fast]
  processes: [1, 2, 4]
  modes: [visible-faces, image-tiles, mesh-parts]
  balances: [static, dynamic]
  repetitions: 3
  model:
    max_processes: 1024   # predicted for 1, 2, 4, ..., 1024 processes, one a node
    node_memory_gib: 24   # a node's memory, for the object-space division's largest mesh
