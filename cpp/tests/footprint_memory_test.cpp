// "Build only what the scene needs": per-pixel storage that follows the mesh's projected
// footprint, and degenerate-ray structures only for the strategy that uses them.
#include <gtest/gtest.h>

#include "core/parallel.h"
#include "mesh/synth.h"
#include "render/frame/run_compositor.h"
#include "render_test_util.h"

namespace tetcast {
namespace {

using testing::ExpectAgreement;
using testing::RenderMesh;

// The box at a tenth of the fitted size in a 512 x 512 image: about 1% of the pixels.
constexpr const char* kSmallInLarge =
    "camera: {azimuth: 25, elevation: 35, zoom: 0.1}\nimage: {width: 512, height: 512}\nextinction_scale: 3\n";

TEST(FootprintMemory, RunCompositorStartDepthsCoverTheTouchedTilesOnly) {
  const Mesh mesh = MakeSynthMesh("box");
  const Scene scene = SceneFromYaml(kSmallInLarge);
  for (const std::string a : {"vfray", "evfray"}) {
    if (!IsAvailable(a)) continue;
    SCOPED_TRACE(a);
    const auto r = RenderMesh(a, mesh, scene);
    ASSERT_GT(r.stats.rays, 100u);
    const std::size_t whole_image = 512u * 512u * sizeof(float);
    // A footprint of about 52 x 52 pixels touches at most 2 x 2 tiles of 64 x 64.
    EXPECT_LE(r.ledger.Peak("run_compositor"), 4u * 64 * 64 * sizeof(float) + whole_image / 256) << a;
    EXPECT_GT(r.ledger.Peak("run_compositor"), 0u);
    ExpectAgreement(r, RenderMesh("reference", mesh, scene), scene, a + " small in a large image");
  }
}

TEST(FootprintMemory, RunCompositorKeepsFirstRunsAndOrdersLaterOnesAcrossTiles) {
  RunCompositor c;
  Image image(130, 70);
  c.Reset(130, 70);
  RayAccumulator front, back;
  front.Add({0.25, 0, 0, 0.5});
  back.Add({0, 0.5, 0, 0.5});
  const std::size_t p = 69 * 130 + 129;  // the last pixel: a partial tile at the corner
  c.AddRun(image, p, 2.0, 3.0, back);
  EXPECT_EQ(c.TouchedTiles(), 1u);
  c.AddRun(image, p, 0.5, 1.0, front);  // arrives second, lies in front
  c.AddRun(image, 5, 1.0, 2.0, front);  // another tile
  EXPECT_EQ(c.TouchedTiles(), 2u);
  c.Resolve(image, 1.0);
  EXPECT_FLOAT_EQ(image[p].r, 0.25f);               // the front run first
  EXPECT_FLOAT_EQ(image[p].g, 0.5f * (1 - 0.5f));   // the back one behind it
  EXPECT_FLOAT_EQ(image[5].r, 0.25f);
  EXPECT_EQ(image[6].a, 0.0f);  // untouched pixels stay empty
  c.Reset(130, 70);
  EXPECT_EQ(c.TouchedTiles(), 0u);
}

// Image tiles never share a pixel, but a 64-pixel start-depth tile spans several image tiles: two
// threads on alternate columns of one compositor tile, every frame creating its tiles afresh.
// The sharing mode must come from the thread count (SharingOf): in the one-thread mode, which
// creates tiles without a lock, two threads here raced on the tile creation and corrupted the heap
// now and then.
TEST(FootprintMemory, RunCompositorDisjointPixelsFromTwoThreads) {
  RunCompositor c;
  Image image(64, 64);
  RayAccumulator run;
  run.Add({0.25, 0, 0, 0.5});
  for (int frame = 0; frame < 200; ++frame) {
    image.Clear();
    c.Reset(64, 64, SharingOf(2, true));
    ParallelFor(2, 2, [&](std::size_t column, int) {
      for (std::size_t y = 0; y < 64; ++y)
        for (std::size_t x = column; x < 64; x += 2) c.AddRun(image, y * 64 + x, 1.0, 2.0, run);
    });
    c.Resolve(image, 1.0);
    ASSERT_EQ(c.TouchedTiles(), 1u) << "frame " << frame;
    for (std::size_t p = 0; p < image.size(); ++p) ASSERT_FLOAT_EQ(image[p].r, 0.25f) << p;
  }
  EXPECT_EQ(SharingOf(1, true), RunSharing::kOneThread);
  EXPECT_EQ(SharingOf(2, false), RunSharing::kSharedPixels);
}

TEST(FootprintMemory, UseSetsOnlyForTheUseSetStrategy) {
  const Mesh mesh = MakeSynthMesh("box");
  for (const std::string& a : {std::string("bunyk"), std::string("meray"), std::string("emeray"), std::string("vfray"),
                               std::string("evfray")}) {
    if (!IsAvailable(a)) continue;
    for (const std::string strategy : {"none", "useset", "perturb"}) {
      const Scene scene = SceneFromYaml(std::string(kSmallInLarge) + "degenerate: " + strategy + "\n");
      const auto r = RenderMesh(a, mesh, scene);
      EXPECT_EQ(r.ledger.Peak("use_sets") > 0, strategy == "useset") << a << " " << strategy;
    }
  }
}

}  // namespace
}  // namespace tetcast
