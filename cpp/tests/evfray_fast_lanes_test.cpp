// evfray-fast's walk on AVX2 lanes (evfray_fast_lanes.h) against its scalar walk (scene key
// simd: off): the same image bit for bit, the same rays, tet steps, re-entries, lost and
// terminated runs and degenerate counters, on meshes with cavities, non-convex boundaries,
// rays through vertices and along edges, early termination mid-batch and a step bound, at one and
// two threads and both work splits.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "io/mesh_io.h"
#include "io/plot3d.h"
#include "mesh/structured_grid.h"
#include "mesh/synth.h"
#include "render_test_util.h"
#include "test_data.h"

namespace tetcast {
namespace {

using testing::RenderMesh;
using testing::RenderResult;

// Everything a frame counts, but the lanes' own count of rounds.
std::map<std::string, uint64_t> Counts(const FrameStats& st) {
  std::map<std::string, uint64_t> c = {{"rays", st.rays},
                                       {"face_crossings", st.face_crossings},
                                       {"boundary_entries", st.boundary_entries},
                                       {"reentries", st.reentries},
                                       {"rays_lost", st.rays_lost},
                                       {"early_terminations", st.early_terminations}};
  for (const auto& [k, v] : st.degenerate) c["degenerate." + k] = v;
  for (const auto& [k, v] : st.counters)
    if (k != "lane_rounds") c["counters." + k] = v;
  return c;
}

std::size_t DifferingPixels(const Image& a, const Image& b) {
  std::size_t n = 0;
  for (std::size_t p = 0; p < a.size(); ++p) n += a[p].r != b[p].r || a[p].g != b[p].g || a[p].b != b[p].b || a[p].a != b[p].a;
  return n;
}

uint64_t LaneRounds(const RenderResult& r) {
  const auto it = r.stats.counters.find("lane_rounds");
  return it == r.stats.counters.end() ? 0 : it->second;
}

// The scalar walk on one thread against the lanes on 1 and 2 threads and both splits.
void ExpectLanesAreTheScalarWalk(const Mesh& mesh, const std::string& scene_yaml, const std::string& what) {
  const Scene scalar_scene = SceneFromYaml(scene_yaml + "simd: off\nthreads: 1\n", what);
  const RenderResult scalar = RenderMesh("evfray-fast", mesh, scalar_scene);
  ASSERT_GT(scalar.stats.rays, 100u) << what;
  EXPECT_EQ(LaneRounds(scalar), 0u) << what;
  for (const std::string split : {"visible-faces", "image-tiles"}) {
    for (const int threads : {1, 2}) {
      const std::string label = what + ", " + split + ", " + std::to_string(threads) + " thread(s)";
      const Scene scene = SceneFromYaml(scene_yaml + "threads: " + std::to_string(threads) +
                                            "\nwork_split: {mode: " + split + ", tile_size: 16}\n",
                                        what);
      const RenderResult lanes = RenderMesh("evfray-fast", mesh, scene);
#ifdef __AVX2__
      EXPECT_GT(LaneRounds(lanes), 0u) << label << ": the lanes did not walk";
#endif
      ASSERT_EQ(lanes.image.size(), scalar.image.size());
      EXPECT_EQ(DifferingPixels(lanes.image, scalar.image), 0u) << label;
      EXPECT_EQ(Counts(lanes.stats), Counts(scalar.stats)) << label;
    }
  }
}

const char* kPsi = "camera: {azimuth: 90, elevation: 10}\nimage: {width: 80, height: 80}\nextinction_scale: 4\n"
                   "integrator: psi\n";

TEST(EvfRayFastLanes, SyntheticMeshesWithCavitiesAndNonConvexBoundaries) {
  for (const std::string name : {"cavity", "torus", "delaunay"})
    ExpectLanesAreTheScalarWalk(MakeSynthMesh(name), kPsi, name);
}

TEST(EvfRayFastLanes, TiesAndPointEdgesOfAnAlignedGrid) {
  // Rays through vertices and along faces, vertical edges projected to points (evfray_fast_test's
  // AlignedGridTiesAndPointEdgesLoseNoRays): every exact-zero rule of the walk is met.
  const Mesh mesh = MakeSynthMesh("aligned");
  const std::string scene = "camera: {direction: [0, 0, -1], up: [0, 1, 0], framing: peer}\n"
                            "image: {width: 61, height: 61}\nmax_steps_per_ray: 5000\n";
  const RenderResult r = RenderMesh("evfray-fast", mesh, SceneFromYaml(scene + "simd: off\n"));
  ASSERT_GT(r.stats.degenerate.count("perturbed") ? r.stats.degenerate.at("perturbed") : 0u, 100u);
  ASSERT_GT(r.stats.counters.count("view_parallel_edges") ? r.stats.counters.at("view_parallel_edges") : 0u, 100u);
  ExpectLanesAreTheScalarWalk(mesh, scene, "aligned");
}

TEST(EvfRayFastLanes, EarlyTerminationStepBoundAndTheThesisAndLinearIntegrators) {
  const Mesh mesh = MakeSynthMesh("delaunay");
  ExpectLanesAreTheScalarWalk(mesh, std::string(kPsi) + "termination_opacity: 0.4\n", "termination at 0.4");
  ExpectLanesAreTheScalarWalk(mesh, std::string(kPsi) + "max_steps_per_ray: 3\n", "step bound 3");
  ExpectLanesAreTheScalarWalk(mesh, "image: {width: 80, height: 80}\nintegrator: thesis\n", "thesis integrator");
  ExpectLanesAreTheScalarWalk(mesh, "image: {width: 80, height: 80}\nintegrator: linear\n", "linear integrator");
}

TEST(EvfRayFastLanes, DoublePrecisionWalksOneRayAtATime) {
  const Mesh mesh = MakeSynthMesh("cavity");
  const RenderResult r = RenderMesh("evfray-fast", mesh, SceneFromYaml(std::string(kPsi) + "precision: double\n"));
  EXPECT_EQ(LaneRounds(r), 0u);
  EXPECT_GT(r.stats.rays, 100u);
}

TEST(EvfRayFastLanes, SpxAndBluntAtSmallSizes) {
  TETCAST_REQUIRE_DATA(spx, "spx/spx.vtk");
  TETCAST_REQUIRE_DATA(x, "bluntfin/bluntfinxyz.bin");
  TETCAST_REQUIRE_DATA(q, "bluntfin/bluntfinq.bin");
  ExpectLanesAreTheScalarWalk(LoadMesh(spx), "image: {width: 96, height: 96}\n", "spx, default scene");
  const Mesh blunt = TetrahedralizeGrid(MakePlot3dGrid(x, q, "density"));
  ExpectLanesAreTheScalarWalk(blunt,
                              "camera: {azimuth: 30, elevation: 20}\nimage: {width: 64, height: 64}\n"
                              "extinction_scale: 8\nintegrator: psi\n",
                              "blunt, psi");
}

}  // namespace
}  // namespace tetcast
