# The thesis's full sweep (chapters 7 and 8): every available dataset, square images from 512 to
# 8192, every algorithm, Valgrind on spx2 from 512 to 4096 in both cache geometries (EVF-Ray and
# Teste per function; VF-Ray and ME-Ray for their frames' miss rates), repeated frames for every
# time. Its claims table checks every claim but the two that need the Delta Wing. Days of computing
# on one machine: run it on a cluster (README.md, "Running on a SLURM cluster":
# `snakemake --profile profiles/slurm --configfile configs/thesis.yaml`).
# Keys and their meaning: configs/schema/config.schema.yaml.
name: thesis
data_dir: ../shared/datasets
results_dir: results
tetcast: build/bin/tetcast
strict: false                    # delta's files are absent here: its rows are marked gaps
datasets: [blunt, post, spx, spx2, comb, delta, spx1, spx3, spx4, blunt1, blunt2]  # the last five: scaling only
synthetic: [cube, slab, box, cavity, cshape, torus, aligned, delaunay, onetet]
algorithms: [vfray, evfray, evfray-teste, meray, emeray, bunyk, zsweep, reference]
render:
  datasets: [blunt, post, spx2, delta]
  synthetic: true
  sizes: [512, 1024, 2048, 4096, 8192]
  # A frame estimated above this is refused and recorded with its estimate (the memory table marks
  # it); raise it on nodes with more memory.
  memory_limit: 16G
  figure: {algorithm: evfray, size: 2048, datasets: [blunt, post, spx2, delta]}
bench:
  algorithms: [vfray, evfray, evfray-teste, meray, emeray, bunyk, zsweep]
  datasets: [blunt, post, spx2, delta]
  sizes: [512, 1024, 2048, 4096, 8192]
  subsets: [whole, faces32]
  repetitions: 5
valgrind:
  dataset: spx2
  sizes: [512, 1024, 2048, 4096]
  algorithms: [evfray, evfray-teste, vfray, meray]
  subsets: [whole, faces32]
  geometries: [thesis, host]
  crosscheck_size: 512
analysis:
  synthetic_rows: false
tables: [table_7_1, table_7_2, table_7_3, table_7_4, table_7_5, table_8_1, table_8_2, table_8_3, evf_vs_teste, memory,
         miss_rates, papi, claims]
figures: [fig_7_1, fig_7_2, fig_8_1, fig_8_2, fig_8_3, fig_8_4, fig_8_5, fig_8_6, fig_8_7, fig_time]
# The paper (rules/paper.smk) into paper/build/tetcast.pdf; needs TeX Live (make bootstrap-paper).
paper:
  build: true
# The peers beside tetcast (rules/peers.smk): the authors' EVF-Ray code (PEERS_AUTHORS_SOURCE) and VTK's
# mappers (`make peers` installs the vtk wheel) on the datasets and sizes the authors timed, timed in
# the same rounds as tetcast's renderers. The authors' code needs a step cap at 2048 (one spx2 ray
# loops forever there), so it stops at 1024. VTK's ZSweep takes minutes a frame: blunt at 512 only.
peers:
  datasets: [blunt, post, spx2]
  sizes: [512, 1024]
  threads: [1, 2]
  renderers: [evfray-fast, evfray, vfray, bunyk, zsweep]
  rounds: 5
  vtk:
    frames: 2
    frames_per_mapper: {zsweep: 1}
    datasets: {zsweep: [blunt]}
    sizes: {zsweep: [512]}
    threads: {zsweep: [1]}
# Past the thesis's sizes (rules/scaling.smk, as configs/scaling.yaml): frame time and memory against
# the mesh (SPX and Blunt Fin refined by 1:8 subdivision, up to 53 million tets) and the image.
scaling:
  algorithms: [evfray-fast, evfray, vfray, meray, emeray, bunyk, zsweep]
  meshes: [spx, spx1, spx2, spx3, spx4, blunt, blunt1, blunt2]
  mesh_size: 1024
  image_meshes: [spx2, blunt]
  sizes: [256, 512, 1024, 2048, 4096, 8192, 16384]
  memory_limit: 16G
  max_size: {bunyk: 4096, zsweep: 4096, meray: 8192, emeray: 8192}
  # the 53-million-tet mesh at 4096 x 4096 (evfray-fast took 105 s of CPU for this frame, 158 s to prepare)
  extra:
    - {mesh: spx4, size: 4096, algorithms: [evfray-fast, evfray, vfray]}
  callgrind:
    meshes: [spx1, spx3]
    size: 512
# The cluster version the thesis proposes (section 9.1; docs/cluster.md): the VF family's frame
# divided between MPI processes by groups of visible faces or image tiles, static or dynamic, or by
# parts of the mesh (mesh-parts), on 1, 2 and 4 processes (configs/cluster.yaml says what it costs).
cluster:
  datasets: [blunt, post, spx2]
  sizes: [512, 1024, 2048]
  algorithms: [vfray, evfray, evfray-fast]
  processes: [1, 2, 4]
  modes: [visible-faces, image-tiles, mesh-parts]
