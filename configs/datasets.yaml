# tetcast dataset registry. Schema: configs/schema/datasets.schema.yaml.
#
# One entry per dataset. Raw-file paths are relative to the data directory (config key `data_dir`,
# default ../shared/datasets, or the TETCAST_DATA_DIR environment variable). Sizes and sha256 sums are
# those recorded in each folder's PROVENANCE.md; the workflow checks both before building a mesh.
# `expected` holds the mesh counts verified when the data was collected (5 tets per hex for the
# PLOT3D grids); a built mesh with other counts is an error. `build.method` is one of plot3d (a
# PLOT3D grid and solution), convert (a file the C++ reads: .off, legacy .vtk, .tcm), import (any
# tetrahedral or hexahedral file meshio reads: .vtu, Gmsh .msh, .xdmf, Exodus .e; `tetcast mesh
# import`, which needs the Python package, `make python`) and refine (another dataset's mesh).
#
# A dataset's checksum (the `dataset_sha256` provenance column) is the sha256 of the `sha256sum`
# listing of its raw files in the order given here, so that, from the data directory,
#   sha256sum bluntfin/bluntfinxyz.bin bluntfin/bluntfinq.bin | sha256sum
# reproduces the one of `blunt`.

datasets:
  blunt:
    thesis_name: Blunt Fin
    thesis_table_7_1: Blunt
    description: >
      NASA Blunt Fin: air flow over a flat plate with a blunt fin rising from it (Mach 2.95).
      PLOT3D curvilinear grid, 40 x 32 x 32 points, single block, no iblank; scalar: density.
    files: &blunt_files
      - {role: grid, path: bluntfin/bluntfinxyz.bin, bytes: 491532,
         sha256: b0748b066152c7001d2979245e729da32b44eb6f171b0c49cf6ed0eb84fe0e6a}
      - {role: solution, path: bluntfin/bluntfinq.bin, bytes: 819712,
         sha256: 1fa8642d08f6bbbda6a7bc95571a06ec26afa8abac556a7330bfc74b60899397}
    build: {method: plot3d, grid: grid, solution: solution, scalar: density}
    expected: {vertices: 40960, faces: 381548, tets: 187395, boundary_faces: 13516}
    get: &blunt_get
      - "NASA Ames NAS data sets page, http://www.nas.nasa.gov/Resources/datasets.html (blunt.tar: blunt.x, blunt.q)"
      - "pyvista/vtk-data on GitHub, Data/bluntfinxyz.bin and Data/bluntfinq.bin (commit 126ee906165a8b2f984f08259a4a2d32cf3b3409)"

  post:
    thesis_name: Liquid Oxygen Post
    thesis_table_7_1: Post
    description: >
      NASA Liquid Oxygen Post: flow past a post in a liquid-oxygen duct. PLOT3D curvilinear grid,
      38 x 76 x 38 points, single block, with iblank (every cell is kept). Its density is constant
      (1.0), so the scalar is the velocity magnitude.
    files:
      - {role: grid, path: liquid_oxygen_post/postxyz.bin, bytes: 1755916,
         sha256: 578733b095c9a4776ad35c11c0e0f95a563bd7e9da0922045620c09991992da6}
      - {role: solution, path: liquid_oxygen_post/postq.bin, bytes: 2194908,
         sha256: 25ac2ed16d9df263541f3daa1ddda097210f31ca73b192cbac9d5182c042adfb}
    build: {method: plot3d, grid: grid, solution: solution, scalar: velocity_magnitude}
    expected: {vertices: 109744, faces: 1040588, tets: 513375, boundary_faces: 27676}
    get:
      - "NASA Ames NAS data sets page, http://www.nas.nasa.gov/Resources/datasets.html (Liquid Oxygen Post: post.x, post.q)"
      - "pyvista/vtk-data on GitHub, Data/postxyz.bin and Data/postq.bin (commit 126ee906165a8b2f984f08259a4a2d32cf3b3409)"

  spx:
    thesis_name: null
    thesis_table_7_1: null
    description: >
      LLNL SPX (Super Phenix reactor coolant flow), the small public version: an unstructured
      tetrahedral mesh, 2,896 vertices / 12,936 tets, VTK legacy ASCII with one point scalar. The
      thesis uses it refined twice (see spx2), not this mesh itself.
    files: &spx_files
      - {role: mesh, path: spx/spx.vtk, bytes: 506752,
         sha256: 15ac02eeef1ec8cde16e117c244f66924c3303c4ab5e7dbf7c096e4cc43ae10e}
    build: {method: convert, input: mesh}
    expected: {vertices: 2896, faces: 27252, tets: 12936, boundary_faces: 2760}
    get: &spx_get
      - "VisTrails/VisTrails on GitHub, examples/data/spx.vtk (added in commit c01025e0d2b9c4dd87234c28b7ab53128348d5a1; gone at HEAD, also at dat-examples/spx.vtk on branch dat)"
      - "LLNL's SPX mesh as distributed by the Stony Brook / Utah unstructured volume rendering groups (spx.off)"

  spx2:
    thesis_name: SPX (Table 7.1; SPX2 in chapter 8)
    thesis_table_7_1: SPX
    description: >
      The thesis's SPX: the small SPX refined twice with regular 1:8 subdivision (new vertices at edge
      midpoints with the mean scalar of the edge's ends), built with `tetcast mesh refine --levels 2`.
      Its counts are exactly those of the thesis's SPX (149K / 1.6M / 827K / 44K).
    files: *spx_files
    build: {method: refine, from: spx, levels: 2}
    expected: {vertices: 149224, faces: 1677888, tets: 827904, boundary_faces: 44160}
    get: *spx_get

  comb:
    thesis_name: null
    thesis_table_7_1: null
    description: >
      NASA combustion chamber (VTK's combxyz/combq): PLOT3D curvilinear grid, 57 x 33 x 25 points,
      single block, no iblank; scalar: density. Not in the thesis; a cheap extra NASA grid.
    files:
      - {role: grid, path: bonus_combustion_chamber/combxyz.bin, bytes: 564312,
         sha256: 75e20a039c7bfc02d724ef18a411ef27cbf8977926d0f4b0208ca28817e1288f}
      - {role: solution, path: bonus_combustion_chamber/combq.bin, bytes: 940528,
         sha256: a59dfe6faa76d4bc1b82a718636742e1a7220d06da17bb1ee5ab815432f9baea}
    build: {method: plot3d, grid: grid, solution: solution, scalar: density}
    expected: {vertices: 47025, faces: 437888, tets: 215040, boundary_faces: 15616}
    get:
      - "pyvista/vtk-data on GitHub, Data/combxyz.bin and Data/combq.bin (commit 126ee906165a8b2f984f08259a4a2d32cf3b3409)"
      - "NASA Ames NAS data sets page, http://www.nas.nasa.gov/Resources/datasets.html"

  delta:
    thesis_name: Delta Wing
    thesis_table_7_1: Delta
    description: >
      NASA Delta Wing: PLOT3D curvilinear grid, 56 x 54 x 70 points, single block, big-endian whole
      format like Blunt Fin; scalar: density. No public copy was found for this project, so no
      checksum is known: only the file sizes (from the format and dimensions) are checked.
    status: >
      never obtained for this project (see delta_wing/PROVENANCE.md in the shared datasets);
      its row in Table 7.1 is marked missing
    files:
      - {role: grid, path: delta_wing/delta-40.x, bytes: 2540172, sha256: null}
      - {role: solution, path: delta_wing/delta-40.q, bytes: 4233628, sha256: null}
    build: {method: plot3d, grid: grid, solution: solution, scalar: density}
    expected: {vertices: 211680, faces: 2032084, tets: 1005675, boundary_faces: 41468}
    get:
      - "NASA Ames NAS data sets page, http://www.nas.nasa.gov/Resources/datasets.html (Delta Wing: delta-40.x, delta-40.q)"
      - "VisIt's test data, data/PLOT3D_test_data.tar.gz in visit-dav/visit (Git LFS; LFS oid sha256 de4d4facb51de022e69611ebaf900fc2643156479e3b17a036a665c48648903b), PLOT3D_test_data/DeltaWing/"

  # Refined meshes for the scaling stage (configs/scaling.yaml), named like spx2 by their levels of 1:8
  # subdivision (8 times the tets a level): the same raw files, past the sizes the thesis measured.
  spx1:
    thesis_name: null
    thesis_table_7_1: null
    description: The small SPX refined once (1:8), between the small SPX and the thesis's SPX.
    files: *spx_files
    build: {method: refine, from: spx, levels: 1}
    expected: {vertices: 20108, faces: 212496, tets: 103488, boundary_faces: 11040}
    get: *spx_get

  spx3:
    thesis_name: null
    thesis_table_7_1: null
    description: The small SPX refined three times (1:8), the thesis's SPX refined once more.
    files: *spx_files
    build: {method: refine, from: spx, levels: 3}
    expected: {vertices: 1148432, faces: 13334784, tets: 6623232, boundary_faces: 176640}
    get: *spx_get

  spx4:
    thesis_name: null
    thesis_table_7_1: null
    description: >
      The small SPX refined four times (1:8): 53 million tets, a 1.1 GB mesh file; about 3.3 GB of
      memory to build and 5 GB to render with evfray-fast.
    files: *spx_files
    build: {method: refine, from: spx, levels: 4}
    expected: {vertices: 9008416, faces: 106324992, tets: 52985856, boundary_faces: 706560}
    get: *spx_get

  blunt1:
    thesis_name: null
    thesis_table_7_1: null
    description: Blunt Fin refined once (1:8).
    files: *blunt_files
    build: {method: refine, from: blunt, levels: 1}
    expected: {vertices: 276072, faces: 3025352, tets: 1499160, boundary_faces: 54064}
    get: *blunt_get

  blunt2:
    thesis_name: null
    thesis_table_7_1: null
    description: Blunt Fin refined twice (1:8), 12 million tets.
    files: *blunt_files
    build: {method: refine, from: blunt, levels: 2}
    expected: {vertices: 2078335, faces: 24094688, tets: 11993280, boundary_faces: 216256}
    get: *blunt_get
