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

// Whether the screen point (px, py) is within `m` of the closed triangle abc (any orientation,
// degenerate ones included: then within `m` of its edges).
bool NearTriangle(const Vec3& a, const Vec3& b, const Vec3& c, double px, double py, double m) {
  auto cross = [&](const Vec3& u, const Vec3& v) { return (v.x - u.x) * (py - u.y) - (v.y - u.y) * (px - u.x); };
  const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  const double e0 = cross(a, b), e1 = cross(b, c), e2 = cross(c, a);
  if (area > 0 && e0 >= 0 && e1 >= 0 && e2 >= 0) return true;
  if (area < 0 && e0 <= 0 && e1 <= 0 && e2 <= 0) return true;
  auto near_segment = [&](const Vec3& u, const Vec3& v) {
    const double dx = v.x - u.x, dy = v.y - u.y, len2 = dx * dx + dy * dy;
    const double t = len2 > 0 ? std::clamp(((px - u.x) * dx + (py - u.y) * dy) / len2, 0.0, 1.0) : 0.0;
    const double qx = u.x + t * dx - px, qy = u.y + t * dy - py;
    return qx * qx + qy * qy <= m * m;
  };
  return near_segment(a, b) || near_segment(b, c) || near_segment(c, a);
}

// The face crossings a walk that follows its ray can make. A ray's line meets a convex tet in one
// segment, so the ray crosses each tet at most once, and only the tets whose projection (the union
// of its four projected faces) holds its pixel, the integer screen point; summed over the tets,
// that is the bound, reached by a frame where no ray terminates early. The projections are taken
// closed, with 1e-3 pixel of margin: rays exactly through vertices and edges count for every tet
// there, and the renderers' float screen coordinates are good to about 1e-5 pixel here. A walk
// abandoned at the step bound may have gone anywhere before: it adds the bound.
struct CrossingBound {
  uint64_t along_rays = 0;  // sum over tets of the pixels their projections hold
  long max_steps = 0;
  uint64_t For(const StabilityResult& r) const { return along_rays + r.step_bounded * uint64_t(max_steps); }
};

CrossingBound CrossingBoundOf(const StabilityCase& c) {
  const Mesh mesh = MakeSynthMesh(c.mesh.substr(6));
  const Scene scene = SceneFromYaml(c.scene, c.name);
  const auto integrator = MakeIntegrator(scene.integrator, scene.tf, scene.source);
  const FrameInput frame = MakeFrameInput(scene, mesh, *integrator);
  std::vector<Vec3> s(mesh.points.size());
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = frame.view.ToScreen(mesh.points[i]);
  CrossingBound b;
  b.max_steps = frame.max_steps_per_ray;
  const double m = 1e-3;
  for (const Tet& t : mesh.tets) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (int k = 0; k < 4; ++k) {
      const Vec3& p = s[t[k]];
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
    const int cx0 = int(std::max(0.0, std::ceil(x0 - m))), cx1 = int(std::min(frame.view.width - 1.0, std::floor(x1 + m)));
    const int cy0 = int(std::max(0.0, std::ceil(y0 - m))), cy1 = int(std::min(frame.view.height - 1.0, std::floor(y1 + m)));
    for (int y = cy0; y <= cy1; ++y)
      for (int x = cx0; x <= cx1; ++x) {
        const Vec3 &a = s[t[0]], &bb = s[t[1]], &cc = s[t[2]], &d = s[t[3]];
        b.along_rays += NearTriangle(bb, cc, d, x, y, m) || NearTriangle(a, cc, d, x, y, m) ||
                        NearTriangle(a, bb, d, x, y, m) || NearTriangle(a, bb, cc, x, y, m);
      }
  }
  return b;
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
      EXPECT_LE(r.face_crossings, bound.For(r))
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
