"""Stage "scaling" (rules/scaling.smk, `make scaling`, configs/scaling.yaml): how each renderer's frame
time and memory grow with the mesh and with the image, past the thesis's sizes.

Two sweeps of single ``tetcast render`` processes on one scene:
- against the mesh: every mesh of ``meshes`` (SPX and Blunt Fin refined by 1:8 subdivision) at
  ``mesh_size``;
- against the image: the meshes of ``image_meshes`` at every size of ``sizes``;
plus Callgrind runs (instructions and simulated D1/LL misses a tet step) at ``callgrind.size`` on
the meshes of ``callgrind.meshes``. A frame whose estimate exceeds ``memory_limit`` is refused by
tetcast before it allocates and its row says so; a case above ``max_size`` of its renderer is not
run and its row says why (the time budget).

Outputs, under the results directory:
  scaling/frames/<mesh>/<algorithm>-<size>.json     the metrics JSON of one frame, or a refusal record
  scaling/callgrind/<mesh>/<algorithm>-<size>.json  Ir and misses of one frame under Callgrind
  tables/scaling.{csv,md,tex}                       one row per case
  tables/scaling_fits.{csv,md,tex}                  fitted exponents of time against pixels and tets
  figures/scaling.{pdf,png}                         log-log time and bytes against tets and pixels
"""
