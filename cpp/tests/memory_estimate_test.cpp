// The frame-memory estimate (render/frame/memory_estimate.h): an upper bound of what a frame really
// tracks plus its frame buffer, not far above it; the limit refuses before allocating.
#include <gtest/gtest.h>

#include "core/error.h"
#include "mesh/synth.h"
#include "render/frame/memory_estimate.h"
#include "render_test_util.h"
#include "stability/stability_cases.h"

namespace tetcast {
namespace {

std::vector<std::string> Available() {
  std::vector<std::string> names;
  for (const auto& r : Renderers())
    if (IsAvailable(r.name)) names.push_back(r.name);
  return names;
}

class MemoryEstimateOf : public ::testing::TestWithParam<std::string> {};

TEST_P(MemoryEstimateOf, BoundsTheTrackedBytesWithinAFactorOfFour) {
  const std::string& a = GetParam();
  for (const std::string mesh_name : {"delaunay", "cshape"}) {  // irregular (ZSweep's lists), non-convex
    const Mesh mesh = MakeSynthMesh(mesh_name);
    for (const int size : {48, 128}) {
      for (const std::string precision : {"float", "double"}) {
        const Scene scene = SceneFromYaml("camera: {azimuth: 25, elevation: 35}\nimage: {width: " +
                                          std::to_string(size) + ", height: " + std::to_string(size) +
                                          "}\nprecision: " + precision + "\n");
        SCOPED_TRACE(a + " on " + mesh_name + " at " + std::to_string(size) + ", " + precision);
        const RendererOptions options = RendererOptions::FromScene(scene);
        auto r = MakeRenderer(a, options);
        const auto integrator = MakeIntegrator(scene.integrator, scene.tf, scene.source);
        r->Prepare(mesh);
        const FrameInput frame = MakeFrameInput(scene, mesh, *integrator);
        const MemoryEstimate e = EstimateFrameMemory(a, options, r->Memory(), mesh, frame.view);
        Image image(frame.view.width, frame.view.height);
        FrameStats stats;
        r->PrepareFrame(frame);
        r->Render(frame, image, stats);
        const std::size_t actual = r->Memory().TotalPeak() + image.Bytes();
        EXPECT_GE(e.Total(), actual) << e.Describe();
        EXPECT_LE(e.Total(), 4 * actual) << e.Describe();
        EXPECT_EQ(e.framebuffer, image.Bytes());
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, MemoryEstimateOf, ::testing::ValuesIn(Available()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string s = i.param;
                           for (char& ch : s) if (ch == '-') ch = '_';
                           return s;
                         });

// evfray-fast keeps no per-frame copy of the mesh (vertices transformed in place, no face
// parameters): its estimate counts only the visible-face list, so it stays close to what it tracks.
// Close means within 2.5 times here: besides the frame buffer, the estimate keeps room for the
// side lists of re-entering rays (one in four covered pixels, at the heap cost of each), which
// this convex mesh never uses (the estimate is 2.1 times the tracked bytes here; it was within 2
// while the side lists were counted at the runs' own bytes, below what they take from the heap).
TEST(MemoryEstimate, EvfRayFastCountsOnlyItsVisibleFacesPerFrame) {
  const Mesh mesh = MakeSynthMesh("delaunay");
  const Scene scene = SceneFromYaml("camera: {azimuth: 25, elevation: 35}\nimage: {width: 256, height: 256}\n");
  const RendererOptions options = RendererOptions::FromScene(scene);
  auto r = MakeRenderer("evfray-fast", options);
  const auto integrator = MakeIntegrator(scene.integrator, scene.tf, scene.source);
  r->Prepare(mesh);
  const FrameInput frame = MakeFrameInput(scene, mesh, *integrator);
  const MemoryEstimate e = EstimateFrameMemory("evfray-fast", options, r->Memory(), mesh, frame.view);
  EXPECT_LE(e.frame_mesh, r->Memory().Peak("boundary_faces")) << e.Describe();
  Image image(frame.view.width, frame.view.height);
  FrameStats stats;
  r->PrepareFrame(frame);
  r->Render(frame, image, stats);
  EXPECT_GE(e.frame_mesh, r->Memory().Peak("visible_faces"));
  const std::size_t actual = r->Memory().TotalPeak() + image.Bytes();
  EXPECT_GE(e.Total(), actual) << e.Describe();
  EXPECT_LE(e.Total(), 5 * actual / 2) << e.Describe();
}

TEST(MemoryEstimate, FootprintIsTheProjectedRectangleAndNothingOutsideTheView) {
  const Mesh mesh = MakeSynthMesh("box");
  const Scene inside = SceneFromYaml("camera: {direction: [0, 0, -1], up: [0, 1, 0]}\nimage: {width: 100, height: 100}\n");
  const auto integrator = MakeIntegrator(inside.integrator, inside.tf, inside.source);
  const ScreenFootprint f = MeasureFootprint(mesh, MakeFrameInput(inside, mesh, *integrator).view);
  EXPECT_EQ(f.image_pixels, 10000u);
  EXPECT_GT(f.footprint_pixels, 8000u);  // the fitted box fills the image up to its margin
  EXPECT_LE(f.footprint_pixels, 10000u);
  // Seen along an axis the unit box's tets stack 8 cubes deep, 5 tets per cube at most: each ray
  // crosses between 8 and 8 x 5 of them.
  EXPECT_GT(f.depth_complexity, 8.0 * 0.8);
  EXPECT_LT(f.depth_complexity, 40.0);
  const Scene outside = SceneFromYaml(
      "camera: {azimuth: 25, elevation: 35, center: [50, 50, 50], zoom: 20}\nimage: {width: 64, height: 64}\n");
  EXPECT_EQ(MeasureFootprint(mesh, MakeFrameInput(outside, mesh, *integrator).view).footprint_pixels, 0u);
}

TEST(MemoryEstimate, ParsesSizesAndRejectsNonsense) {
  EXPECT_EQ(ParseByteSize("123", "x"), 123u);
  EXPECT_EQ(ParseByteSize("8G", "x"), std::size_t{8} << 30);
  EXPECT_EQ(ParseByteSize("1.5GiB", "x"), std::size_t{3} << 29);
  EXPECT_EQ(ParseByteSize("512m", "x"), std::size_t{512} << 20);
  EXPECT_THROW(ParseByteSize("lots", "--memory-limit"), InputError);
  EXPECT_THROW(ParseByteSize("8Q", "--memory-limit"), InputError);
  EXPECT_THROW(ParseByteSize("-1G", "--memory-limit"), InputError);
  EXPECT_THROW(ParseByteSize("8 G extra", "--memory-limit"), InputError);
  EXPECT_GT(DefaultMemoryLimit(), 0u);
  EXPECT_LE(DefaultMemoryLimit(), std::size_t{8} << 30);
}

TEST(MemoryEstimate, RefusalNamesTheEstimateAndTheLimit) {
  MemoryEstimate e;
  e.framebuffer = std::size_t{4} << 30;
  EXPECT_NO_THROW(CheckMemoryLimit("evfray", e, std::size_t{5} << 30));
  try {
    CheckMemoryLimit("evfray", e, std::size_t{1} << 30);
    FAIL() << "no refusal";
  } catch (const RefusedError& err) {
    const std::string m = err.what();
    EXPECT_NE(m.find("4.00 GiB"), std::string::npos) << m;
    EXPECT_NE(m.find("1.00 GiB"), std::string::npos) << m;
    EXPECT_NE(m.find("evfray"), std::string::npos) << m;
  }
}

// The 16384 x 16384 case under a 1 GiB limit: every renderer is refused at once (its reference
// first), before a 4 GiB frame buffer is allocated; a row, not a crash.
TEST(MemoryEstimate, TheLargeStabilityCaseIsRefusedUnderASmallLimit) {
  for (const StabilityCase& c : StabilityCases()) {
    if (c.name != "image-16384") continue;
    ASSERT_TRUE(c.large);
    for (const std::string& a : Available()) {
      if (a == "reference") continue;
      const StabilityResult r = RunStabilityCase(c, a, {}, std::size_t{1} << 30);
      EXPECT_TRUE(r.refused) << a << ": " << r.failure;
      EXPECT_FALSE(r.completed);
      EXPECT_NE(r.failure.find("memory limit"), std::string::npos) << r.failure;
    }
    return;
  }
  FAIL() << "no image-16384 case";
}

TEST(BlockMeans, AveragesFullAndPartialBlocks) {
  Image img(3, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) img.At(x, y) = {float(x + 3 * y), 0, 0, 1};
  const Image m = BlockMeans(img, 2);
  ASSERT_EQ(m.width(), 2);
  ASSERT_EQ(m.height(), 2);
  EXPECT_FLOAT_EQ(m.At(0, 0).r, (0 + 1 + 3 + 4) / 4.0f);
  EXPECT_FLOAT_EQ(m.At(1, 0).r, (2 + 5) / 2.0f);
  EXPECT_FLOAT_EQ(m.At(0, 1).r, (6 + 7) / 2.0f);
  EXPECT_FLOAT_EQ(m.At(1, 1).r, 8.0f);
  EXPECT_FLOAT_EQ(m.At(1, 1).a, 1.0f);
}

}  // namespace
}  // namespace tetcast
