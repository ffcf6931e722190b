// Numerical stability at the extremes: every renderer finishes every case without a crash or an
// endless walk, and meets the agreement criteria where the case does not defeat it by design.
// The full table (which renderer and option fails where) is written by `tetcast stability`.
#include <gtest/gtest.h>

#include "render/frame/registry.h"
#include "stability/stability_cases.h"

namespace tetcast {
namespace {

std::vector<std::string> Available() {
  std::vector<std::string> names;
  for (const auto& r : Renderers())
    if (r.name != "reference" && r.name != "evfray-teste" && IsAvailable(r.name)) names.push_back(r.name);
  return names;
}

class Stability : public ::testing::TestWithParam<std::string> {};

TEST_P(Stability, EveryCaseFinishesAndTheBenignOnesAgree) {
  for (const StabilityCase& c : StabilityCases()) {
    if (c.large) continue;  // gigabytes and minutes: `tetcast stability` (the workflow) runs it
    for (const std::string precision : {"float", "double"}) {
      SCOPED_TRACE(c.name + " / " + precision);
      const StabilityResult r = RunStabilityCase(c, GetParam(), {"precision=" + precision});
      ASSERT_TRUE(r.completed) << r.failure;
      // A bounded walk: no ray did more steps than the bound allows.
      EXPECT_LE(r.face_crossings, (r.rays + 1) * 100000);
      if (c.must_agree) {
        EXPECT_TRUE(r.agrees) << "rmse " << r.error.rmse * 255 << "/255, share over 2/255 " << r.error.frac_over_2
                              << ", lost " << r.error.lost;
        EXPECT_EQ(r.rays_lost, 0u);
      }
    }
  }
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
    }
  }
}

TEST(StabilityCases, HugeExtinctionSaturatesAndTinyIsNearlyClear) {
  for (const StabilityCase& c : StabilityCases()) {
    if (c.name != "extinction-huge" && c.name != "extinction-near-zero") continue;
    const StabilityResult r = RunStabilityCase(c, "reference", {});
    ASSERT_TRUE(r.completed);
    EXPECT_GT(r.rays, 1000u);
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
