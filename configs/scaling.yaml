# `make scaling`: how each renderer's frame time and memory grow with the mesh and the image, past the
# thesis's sizes (analysis/scaling/). The meshes are SPX refined 0 to 4 times by 1:8 subdivision
# (12,936 to 53 million tets; spx2 is the thesis's SPX) and Blunt Fin refined 0 to 2 times (187,395
# to 12 million), all on the authors' scene (peer-vfray), single thread:
# - against the mesh: every mesh at 1024 x 1024;
# - against the image: spx2 and Blunt Fin from 256 to 16,384 pixels a side;
# - the 53-million-tet mesh at 4096 x 4096 with evfray-fast, evfray and vfray;
# - Callgrind (instructions, simulated D1 and LL misses a tet step) on spx1 and spx3 at 512.
# A frame whose estimate exceeds memory_limit is refused before it allocates and its row says so;
# max_size leaves out the frames that would take hours, and their rows say that.
# reference (the exact renderer, minutes a frame at 1024 on spx2) is left out.
# Budget: several hours on a 2-core machine, most of it the slow renderers at the large sizes (which
# max_size bounds) and the frames on spx4; the 53-million-tet mesh takes 3.3 GB of memory to build,
# 6.2 GB to prepare for evfray-fast, and 1.1 GB on disk in results/meshes/.
name: scaling
data_dir: ../shared/datasets     # or set TETCAST_DATA_DIR
results_dir: results
tetcast: build/bin/tetcast
strict: false
datasets: [spx, spx1, spx2, spx3, spx4, blunt, blunt1, blunt2]
synthetic: []
algorithms: []
tables: []
figures: []
scaling:
  algorithms: [evfray-fast, evfray, vfray, meray, emeray, bunyk, zsweep]
  meshes: [spx, spx1, spx2, spx3, spx4, blunt, blunt1, blunt2]
  mesh_size: 1024
  image_meshes: [spx2, blunt]
  sizes: [256, 512, 1024, 2048, 4096, 8192, 16384]
  threads: 1
  scene: peer-vfray
  memory_limit: 16G
  max_size: {bunyk: 4096, zsweep: 4096, meray: 8192, emeray: 8192}
  # the 53-million-tet mesh at 4096 x 4096 (evfray-fast took 105 s of CPU for this frame, 158 s to prepare)
  extra:
    - {mesh: spx4, size: 4096, algorithms: [evfray-fast, evfray, vfray]}
  callgrind:
    meshes: [spx1, spx3]
    size: 512
