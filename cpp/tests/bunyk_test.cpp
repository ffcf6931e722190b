// Bunyk beyond the registry-wide suites (renderers_test.cpp): its three degenerate strategies on
// rays through vertices and along edges, each image checked against the reference.
//
// As published Bunyk does not resolve degenerate rays (ALGORITHMS.md: "some degenerate cases are
// not resolved (pixels go missing)"): with strategy `none`, a ray that reaches a vertex or an edge
// with no face plane strictly beyond it is lost. The `useset` and `perturb` strategies are
// tetcast's additions for measuring what resolving them costs, and on this grid neither resolves
// every ray, because both sit on Bunyk's exit test, which takes the nearest face plane beyond the
// current depth rather than a face that holds the ray: `useset` is consulted only when no plane
// lies beyond, and finds a continuation for part of those rays only; `perturb` only re-decides
// among the planes beyond when one was found, so it rescues none of the rays that had none (on
// the first grid below it loses exactly as many as `none`). The measured counts (pixels off by
// more than 2/255, rays lost; float and double differ where the walk's arithmetic does) are
// pinned exactly, so that a change either way is noticed.
#include <gtest/gtest.h>

#include <map>
#include <tuple>

#include "mesh/synth.h"
#include "render_test_util.h"
#include "stability/stability_cases.h"

namespace tetcast {
namespace {

using testing::ExpectAgreement;
using testing::RenderMesh;
using testing::RenderResult;

uint64_t Event(const FrameStats& s, const std::string& k) {
  const auto it = s.degenerate.find(k);
  return it == s.degenerate.end() ? 0 : it->second;
}

struct Pinned {
  uint64_t bad_pixels, rays_lost;
};

// The aligned grid seen along an axis with a pixel centre on every grid line crossing: rays
// exactly through vertices and along edges (the renderers_test.cpp view, with each strategy).
TEST(Bunyk, DegenerateStrategiesOnTheAlignedGrid) {
  // (precision, strategy) -> the failure as measured.
  const std::map<std::tuple<std::string, std::string>, Pinned> pinned = {
      {{"float", "none"}, {2736, 2736}},    {{"double", "none"}, {2736, 2736}},
      {{"float", "useset"}, {1125, 1188}},  {{"double", "useset"}, {643, 1080}},
      {{"float", "perturb"}, {2736, 2736}}, {{"double", "perturb"}, {2736, 2736}},
  };
  const Mesh mesh = MakeSynthMesh("aligned");
  for (const std::string precision : {"float", "double"})
    for (const std::string strategy : {"none", "useset", "perturb"}) {
      const Scene scene = SceneFromYaml(
          "camera: {direction: [0, 0, -1], up: [0, 1, 0], framing: peer}\nimage: {width: 121, height: 121}\n"
          "max_steps_per_ray: 5000\nprecision: " + precision + "\ndegenerate: " + strategy + "\n",
          "aligned-scene");
      const RenderResult ref = RenderMesh("reference", mesh, scene);
      const RenderResult got = RenderMesh("bunyk", mesh, scene);
      const std::string what = precision + " / " + strategy;
      SCOPED_TRACE(what);
      EXPECT_GT(Event(got.stats, "edge") + Event(got.stats, "vertex"), 1000u) << "the view must be degenerate";
      EXPECT_EQ(Event(got.stats, "step_bound"), 0u);
      if (strategy == "useset") {
        EXPECT_GT(Event(got.stats, "useset_resolved"), 0u);
      } else if (strategy == "perturb") {
        EXPECT_GT(Event(got.stats, "perturbed"), 0u);
      }
      const Pinned& p = pinned.at({precision, strategy});
      ExpectAgreement(got, ref, scene, what, p.bad_pixels);
      EXPECT_EQ(got.stats.rays_lost, p.rays_lost);
    }
}

// The stability table's vertex-edge-rays case (the same grid and view with a denser medium and
// the automatic step bound), through `RunStabilityCase` as `tetcast stability` runs it. Its counts
// differ from the test above: the denser medium terminates some rays before the vertex that
// would lose them, and a ray lost after most of its opacity is in can stay within 2/255.
TEST(Bunyk, VertexAndEdgeRaysOfTheStabilityCase) {
  const std::map<std::tuple<std::string, std::string>, Pinned> pinned = {
      {{"float", "none"}, {2639, 2710}},    {{"double", "none"}, {2649, 2719}},
      {{"float", "useset"}, {1075, 923}},   {{"double", "useset"}, {524, 672}},
      {{"float", "perturb"}, {2686, 2720}}, {{"double", "perturb"}, {2687, 2732}},
  };
  for (const StabilityCase& c : StabilityCases()) {
    if (c.name != "vertex-edge-rays") continue;
    for (const std::string precision : {"float", "double"})
      for (const std::string strategy : {"none", "useset", "perturb"}) {
        SCOPED_TRACE(precision + " / " + strategy);
        const StabilityResult r = RunStabilityCase(c, "bunyk", {"precision=" + precision, "degenerate=" + strategy});
        ASSERT_TRUE(r.completed) << r.failure;
        EXPECT_GT(r.degenerate_events, 1000u);
        EXPECT_EQ(r.step_bounded, 0u);
        const uint64_t bad = static_cast<uint64_t>(std::llround(r.error.frac_over_2 * double(r.error.pixels)));
        EXPECT_GT(r.error.covered_by_reference, 10000u);
        const Pinned& p = pinned.at({precision, strategy});
        EXPECT_EQ(bad, p.bad_pixels);
        EXPECT_EQ(r.rays_lost, p.rays_lost);
        EXPECT_FALSE(r.agrees);
      }
    return;
  }
  FAIL() << "no vertex-edge-rays stability case";
}

}  // namespace
}  // namespace tetcast
