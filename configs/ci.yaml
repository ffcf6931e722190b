# The CI job: synthetic meshes only, runs in a couple of minutes and needs no data directory.
# `make test` runs it for real into a scratch results directory (and dry-runs every config): every
# stage runs end to end on tiny meshes and images, so that each table and figure is made.
name: ci
results_dir: results
tetcast: build/bin/tetcast
strict: true
datasets: []
synthetic: [cube, cavity, delaunay]
algorithms: [vfray, evfray, evfray-teste, meray, emeray, bunyk, zsweep]
render:
  synthetic: true
  sizes: [32, 64]
bench:
  algorithms: [evfray, evfray-teste]
  sizes: [32]
  subsets: [whole, faces32]
  repetitions: 2
valgrind:
  dataset: synth-delaunay
  sizes: [32]
  algorithms: [evfray, evfray-teste, vfray, meray]
  subsets: [whole, faces32]
  geometries: [thesis]
  crosscheck_size: 32
analysis:
  synthetic_rows: true
tables: [table_7_2, table_7_3, table_7_4, table_7_5, table_8_1, table_8_2, table_8_3, evf_vs_teste, memory, miss_rates,
         papi, claims]
figures: [fig_7_1, fig_8_1, fig_8_3, fig_8_6, fig_time]
# The peers stage end to end on a tiny mesh. CI has neither the authors' source nor the vtk wheel, so
# their rows are marked with the reason: the path a user without them takes (not an error here).
peers:
  datasets: [synth-delaunay]
  sizes: [32]
  threads: [1]
  renderers: [evfray-fast, evfray]
  rounds: 2
  strict: false
  vtk: {mappers: [bunyk-linear], frames: 1}   # where the vtk wheel is installed: one quick mapper
# The scaling stage end to end on the synthetic meshes (each its own family: the fits against tets
# are rows marked with their too few points; against the image, three sizes of synth-delaunay).
scaling:
  algorithms: [evfray-fast, evfray]
  meshes: [synth-cube, synth-delaunay]
  mesh_size: 32
  image_meshes: [synth-delaunay]
  sizes: [16, 32, 64]
  max_size: {evfray: 32}
  callgrind: {meshes: [synth-delaunay], size: 16, algorithms: [evfray-fast]}
