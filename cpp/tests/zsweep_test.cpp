// ZSweep's own properties, beyond the image checks every renderer gets in renderers_test.cpp:
// the per-pixel lists (all freed, their peak grows with the image, the z-target bounds them),
// compositing at z-targets equals compositing once, and threads do not change the image.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "io/mesh_io.h"
#include "io/plot3d.h"
#include "mesh/structured_grid.h"
#include "mesh/synth.h"
#include "render/zsweep/zsweep.h"
#include "render_test_util.h"
#include "test_data.h"

namespace tetcast {
namespace {

using testing::RenderResult;

Scene ZScene(int size, int threads = 1, const std::string& extra = "extinction_scale: 3\n") {
  return SceneFromYaml("camera: {azimuth: 25, elevation: 35}\nimage: {width: " + std::to_string(size) +
                           ", height: " + std::to_string(size) + "}\nthreads: " + std::to_string(threads) + "\n" +
                           extra,
                       "zsweep-scene");
}

RenderResult RenderZSweep(const Mesh& mesh, const Scene& scene, const ZSweepOptions& z = {}) {
  return testing::RenderWith(*MakeZSweepRenderer(RendererOptions::FromScene(scene), z), mesh, scene);
}

bool SameImage(const Image& a, const Image& b) {
  return a.size() == b.size() && std::memcmp(&a[0], &b[0], a.Bytes()) == 0;
}

TEST(ZSweep, EveryListEntryIsFreedByTheEndOfTheFrame) {
  for (const std::string name : {"cavity", "torus", "delaunay"}) {
    const RenderResult r = RenderZSweep(MakeSynthMesh(name), ZScene(96));
    const auto& c = r.stats.counters;
    ASSERT_GT(c.at("list_entries"), 0u) << name;
    EXPECT_EQ(c.at("list_entries"), c.at("list_entries_freed")) << name;
    EXPECT_GT(c.at("z_targets"), 0u) << name;
    EXPECT_EQ(r.stats.rays_lost, 0u) << name;
  }
}

TEST(ZSweep, PeakListMemoryGrowsWithTheImage) {
  const Mesh mesh = MakeSynthMesh("delaunay");
  const RenderResult small = RenderZSweep(mesh, ZScene(64));
  const RenderResult large = RenderZSweep(mesh, ZScene(256));
  // 16 times the pixels: the entries grow with the covered pixels, the heads with all of them.
  EXPECT_GT(large.ledger.Peak("pixel_lists"), 10 * small.ledger.Peak("pixel_lists"));
  EXPECT_GT(large.stats.counters.at("list_entries_peak"), 10 * small.stats.counters.at("list_entries_peak"));
}

// The z-target is a memory device: compositing as the sweep passes it must give exactly the image
// of compositing every list once after the whole mesh is projected, with shorter lists.
TEST(ZSweep, ZTargetCompositingEqualsCompositingOnceAtTheEnd) {
  for (const std::string name : {"cavity", "cshape", "delaunay"}) {
    const Mesh mesh = MakeSynthMesh(name);
    const Scene scene = ZScene(128);
    const RenderResult staged = RenderZSweep(mesh, scene);
    const RenderResult once = RenderZSweep(mesh, scene, ZSweepOptions{.z_targets = false});
    EXPECT_TRUE(SameImage(staged.image, once.image)) << name;
    EXPECT_EQ(staged.stats.face_crossings, once.stats.face_crossings) << name;
    EXPECT_EQ(once.stats.counters.at("z_targets"), 0u);
    EXPECT_LT(staged.stats.counters.at("list_entries_peak"), once.stats.counters.at("list_entries_peak")) << name;
  }
}

TEST(ZSweep, BandsAndThreadsGiveTheSameImageAsOneThread) {
  const Mesh mesh = MakeSynthMesh("torus");
  const RenderResult one = RenderZSweep(mesh, ZScene(120));
  for (const int threads : {2, 3}) {
    const RenderResult many = RenderZSweep(mesh, ZScene(120, threads));
    EXPECT_TRUE(SameImage(one.image, many.image)) << threads << " threads";
    EXPECT_EQ(one.stats.face_crossings, many.stats.face_crossings);
    EXPECT_EQ(one.stats.rays, many.stats.rays);
    EXPECT_EQ(one.stats.counters.at("faces_projected"), many.stats.counters.at("faces_projected"));
    EXPECT_EQ(one.stats.DegenerateTotal(), many.stats.DegenerateTotal());
  }
  // Many thin bands on one thread: faces straddle band edges everywhere.
  const RenderResult thin = RenderZSweep(mesh, ZScene(120, 1, "extinction_scale: 3\nzsweep_bands: 37\n"));
  EXPECT_TRUE(SameImage(one.image, thin.image));
}

// The scene key reaches the registry's renderer: bands on one thread give the same image with
// smaller per-pixel lists (each band keeps only its own pixels' entries).
TEST(ZSweep, SceneBandsGiveTheSameImageWithSmallerLists) {
  const Mesh mesh = MakeSynthMesh("box");
  const RenderResult one = testing::RenderMesh("zsweep", mesh, ZScene(96));
  const RenderResult banded = testing::RenderMesh("zsweep", mesh, ZScene(96, 1, "extinction_scale: 3\nzsweep_bands: 8\n"));
  EXPECT_TRUE(SameImage(one.image, banded.image));
  EXPECT_EQ(one.stats.face_crossings, banded.stats.face_crossings);
  EXPECT_LT(banded.ledger.Peak("pixel_lists"), one.ledger.Peak("pixel_lists"));
}

TEST(ZSweep, DatasetWithThreadsMatchesOneThread) {
  TETCAST_REQUIRE_DATA(spx, "spx/spx.vtk");
  const Mesh mesh = LoadMesh(spx);
  const RenderResult one = RenderZSweep(mesh, ZScene(160));
  const RenderResult two = RenderZSweep(mesh, ZScene(160, 2));
  EXPECT_TRUE(SameImage(one.image, two.image));
  EXPECT_EQ(one.stats.rays_lost, two.stats.rays_lost);
}

// Early termination frees a pixel's list and stores nothing more for it.
TEST(ZSweep, EarlyTerminationStopsStoringEntries) {
  const Mesh mesh = MakeSynthMesh("box");
  const RenderResult full = RenderZSweep(mesh, ZScene(96, 1, "termination_opacity: 1\nextinction_scale: 400\n"));
  const RenderResult early = RenderZSweep(mesh, ZScene(96, 1, "termination_opacity: 0.9\nextinction_scale: 400\n"));
  EXPECT_GT(early.stats.early_terminations, 0u);
  EXPECT_LT(early.stats.counters.at("list_entries"), full.stats.counters.at("list_entries"));
  EXPECT_EQ(early.stats.counters.at("list_entries"), early.stats.counters.at("list_entries_freed"));
}

// Post's O-grid seam keeps duplicated points: a ray crossing it leaves the mesh and re-enters at
// once through a coplanar face whose triangle, split the other way, interpolates the scalar
// differently. Each side's segment must end and start with its own face's scalar, whatever order
// the two faces were projected in; in double the image then equals the reference's.
TEST(ZSweep, SeamExitComesBeforeTheCoincidentReentry) {
  TETCAST_REQUIRE_DATA(x, "liquid_oxygen_post/postxyz.bin");
  TETCAST_REQUIRE_DATA(q, "liquid_oxygen_post/postq.bin");
  const Mesh post = TetrahedralizeGrid(MakePlot3dGrid(x, q, "velocity_magnitude"));
  const Scene scene = SceneFromYaml("camera: {azimuth: 30, elevation: 20}\nimage: {width: 160, height: 160}\n"
                                    "extinction_scale: 8\nprecision: double\n",
                                    "seam-scene");
  const RenderResult ref = testing::RenderMesh("reference", post, scene);
  const RenderResult got = RenderZSweep(post, scene);
  ASSERT_GT(got.stats.reentries, ref.stats.reentries) << "the view must cross the seam";
  const ImageError e = CompareImages(got.image, ref.image, scene.background);
  EXPECT_LT(e.max_error, 1e-5) << "max error " << e.max_error * 255 << "/255";
  EXPECT_EQ(got.stats.face_crossings, ref.stats.face_crossings);
}

}  // namespace
}  // namespace tetcast
