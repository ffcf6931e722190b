// Numerical stability at the extremes: every renderer finishes every case without a crash or an
// endless walk, and meets the agreement criteria where the case does not defeat it by design.
// The full table (which renderer and option fails where) is written by `tetcast stability`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "integrate/integrator.h"
#include "mesh/synth.h"
#include "render/frame/registry.h"
#include "render_test_util.h"
#include "scene/scene.h"
#include "stability/crossing_bound.h"
#include "stability/stability_cases.h"

namespace tetcast {
namespace {

std::vector<std::string> Available() {
  std::vector<std::string> names;
  for (const auto& r : Renderers())
    if (r.name != "reference" && r.name != "evfray-teste" && IsAvailable(r.name)) names.push_back(r.name);
  return names;
}

const StabilityCase& CaseNamed(const std::string& name) {
  for (const StabilityCase& c : StabilityCases())
    if (c.name == name) return c;
  throw std::runtime_error("no stability case " + name);
}

// The face crossings the case's rays allow (stability/crossing_bound.h).
CrossingBound CrossingBoundOf(const StabilityCase& c) {
  const Mesh mesh = MakeSynthMesh(c.mesh.substr(6));
  const Scene scene = SceneFromYaml(c.scene, c.name);
  const auto integrator = MakeIntegrator(scene.integrator, scene.tf, scene.source);
  const FrameInput frame = MakeFrameInput(scene, mesh, *integrator);
  return CrossingBoundOf(mesh, frame.view, frame.max_steps_per_ray);
}

class Stability : public ::testing::TestWithParam<std::string> {};

TEST_P(Stability, EveryCaseFinishesAndTheBenignOnesAgree) {
  for (const StabilityCase& c : StabilityCases()) {
    if (c.large) continue;  // gigabytes and minutes: `tetcast stability` (the workflow) runs it
    const CrossingBound bound = CrossingBoundOf(c);
    for (const std::string precision : {"float", "double"}) {
      SCOPED_TRACE(c.name + " / " + precision);
      const StabilityResult r = RunStabilityCase(c, GetParam(), {"precision=" + precision});
      ASSERT_TRUE(r.completed) << r.failure;
      EXPECT_LE(r.face_crossings, bound.For(r.step_bounded))
          << "more crossings than the rays' tets allow (" << bound.along_rays << " along the rays, "
          << r.step_bounded << " walks at the step bound of " << bound.max_steps << ")";
      if (c.must_agree) {
        EXPECT_TRUE(r.agrees) << "rmse " << r.error.rmse * 255 << "/255, share over 2/255 " << r.error.frac_over_2
                              << ", lost " << r.error.lost << ", reference covers " << r.error.covered_by_reference
                              << (c.reference_empty ? " (declared empty)" : "");
        EXPECT_EQ(r.rays_lost, 0u);
      }
    }
  }
}

// The reference, compared with itself, agrees exactly where the case says what it covers: a case
// declared empty covers nothing, every other case covers some pixel (else it proves nothing).
TEST(StabilityCases, TheReferenceCoversPixelsUnlessTheCaseIsDeclaredEmpty) {
  int declared_empty = 0;
  for (const StabilityCase& c : StabilityCases()) {
    if (c.large) continue;
    SCOPED_TRACE(c.name);
    const StabilityResult r = RunStabilityCase(c, "reference", {});
    ASSERT_TRUE(r.completed) << r.failure;
    EXPECT_EQ(r.error.covered_by_reference == 0, c.reference_empty) << r.error.covered_by_reference << " covered";
    EXPECT_TRUE(r.agrees);
    declared_empty += c.reference_empty;
  }
  EXPECT_EQ(declared_empty, 2) << "outside-view and extinction-near-zero";
}

// The guard itself: identical empty images agree only where emptiness is declared.
TEST(StabilityCases, AgreementNeedsCoverageUnlessDeclaredEmpty) {
  ImageError empty;
  empty.pixels = 100;
  EXPECT_FALSE(MeetsAgreement(empty, false));
  EXPECT_TRUE(MeetsAgreement(empty, true));
  ImageError covered = empty;
  covered.covered_by_reference = 40;
  EXPECT_TRUE(MeetsAgreement(covered, false));
  EXPECT_FALSE(MeetsAgreement(covered, true));
}

TEST(StabilityCases, OutsideViewAndOnePixelAreWhatTheySay) {
  for (const StabilityCase& c : StabilityCases()) {
    if (c.name != "outside-view" && c.name != "one-pixel") continue;
    const StabilityResult r = RunStabilityCase(c, "reference", {});
    ASSERT_TRUE(r.completed) << r.failure;
    if (c.name == "outside-view") {
      EXPECT_EQ(r.rays, 0u);
    } else {
      EXPECT_EQ(r.error.pixels, 1u);
      EXPECT_EQ(r.rays, 1u);
      EXPECT_EQ(r.error.covered_by_reference, 1u);
    }
  }
}

// Extinction 1e6 (times the scene's scale of 3, per diagonal length) saturates every ray within a
// millionth of the diagonal: every pixel a ray entered is opaque up to float rounding (1e-6), and
// only those pixels are painted. Extinction 1e-12 leaves every ray's opacity below its optical
// depth, 3e-12 at most (1 - exp(-x) <= x, and no chord is longer than the diagonal): the image
// is nearly clear, but not empty (each ray did cross the medium). For the reference and every
// renderer.
TEST(StabilityCases, HugeExtinctionSaturatesAndTinyIsNearlyClear) {
  std::vector<std::string> algorithms = {"reference"};
  for (const std::string& a : Available()) algorithms.push_back(a);
  const StabilityCase& huge = CaseNamed("extinction-huge");
  const StabilityCase& tiny = CaseNamed("extinction-near-zero");
  for (const std::string& a : algorithms) {
    SCOPED_TRACE(a);
    {
      const Scene scene = SceneFromYaml(huge.scene, huge.name);
      const testing::RenderResult r = testing::RenderMesh(a, MakeSynthMesh(huge.mesh.substr(6)), scene);
      EXPECT_GT(r.stats.rays, 1000u);
      uint64_t painted = 0, saturated = 0;
      for (std::size_t i = 0; i < r.image.size(); ++i) {
        painted += r.image[i].a > 0;
        saturated += r.image[i].a >= 1 - 1e-6 && r.image[i].a <= 1 + 1e-6;
      }
      EXPECT_EQ(painted, r.stats.rays) << "pixels painted against rays that entered the mesh";
      EXPECT_EQ(saturated, r.stats.rays) << "rays that did not saturate";
    }
    {
      const Scene scene = SceneFromYaml(tiny.scene, tiny.name);
      const testing::RenderResult r = testing::RenderMesh(a, MakeSynthMesh(tiny.mesh.substr(6)), scene);
      EXPECT_GT(r.stats.rays, 1000u);
      uint64_t painted = 0;
      float most = 0;
      for (std::size_t i = 0; i < r.image.size(); ++i) {
        painted += r.image[i].a > 0;
        most = std::max(most, r.image[i].a);
      }
      EXPECT_EQ(painted, r.stats.rays) << "a ray through the medium left its pixel exactly clear";
      EXPECT_LE(most, 3e-12 * (1 + 1e-5)) << "opacity above the largest optical depth";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, Stability, ::testing::ValuesIn(Available()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string s = i.param;
                           for (char& ch : s) if (ch == '-') ch = '_';
                           return s;
                         });

}  // namespace
}  // namespace tetcast
