// Every registered renderer against analytic answers and against the reference renderer.
//
// The suites are parameterized over the registry, so a renderer added to it is tested here
// without further code. `evfray-teste` renders a wrong image on purpose and is checked elsewhere;
// the reference itself is in the analytic suites (it cannot be compared with itself).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "io/mesh_io.h"
#include "io/plot3d.h"
#include "mesh/refine.h"
#include "mesh/structured_grid.h"
#include "mesh/synth.h"
#include "render_test_util.h"
#include "test_data.h"

namespace tetcast {
namespace {

using testing::ExpectAgreement;
using testing::RenderMesh;
using testing::RenderResult;

std::vector<std::string> RenderersUnderTest() {
  std::vector<std::string> names;
  for (const auto& r : Renderers())
    if (r.name != "reference" && r.name != "evfray-teste" && IsAvailable(r.name)) names.push_back(r.name);
  return names;
}

std::string ParamName(const ::testing::TestParamInfo<std::string>& info) {
  std::string s = info.param;
  for (char& c : s)
    if (c == '-') c = '_';
  return s;
}

// A scene seen along -z (eye on +z), white medium of constant extinction, world length units.
Scene AxisScene(int size, double tau, const std::string& extra = "") {
  return SceneFromYaml("camera: {azimuth: 0, elevation: 0, framing: fit, margin: 0.05}\n"
                       "image: {width: " + std::to_string(size) + ", height: " + std::to_string(size) + "}\n"
                       "transfer_function: {points: [[0, 1, 0.5, 0.25, " + std::to_string(tau) + "], [1, 1, 0.5, 0.25, " +
                           std::to_string(tau) + "]]}\n"
                       "length_unit: world\ntermination_opacity: 1\n" + extra,
                       "axis-scene");
}

class EveryRenderer : public ::testing::TestWithParam<std::string> {};

// The analytic answers hold for the reference too: it is the yardstick of every agreement test,
// so it is checked against the exact opacity itself, at every integrator, like the others.
class EveryRendererAndReference : public ::testing::TestWithParam<std::string> {};

std::vector<std::string> RenderersAndReference() {
  std::vector<std::string> names = {"reference"};
  for (const std::string& n : RenderersUnderTest()) names.push_back(n);
  return names;
}

// A homogeneous slab seen face-on: every pixel inside its footprint has opacity 1 - exp(-tau L).
TEST_P(EveryRendererAndReference, HomogeneousSlabHasAnalyticOpacity) {
  const Mesh slab = MakeSynthMesh("slab");  // 4 x 4 x 0.5, constant scalar
  for (const std::string integ : {"thesis", "linear", "psi"}) {
    const Scene scene = AxisScene(64, 1.3, "integrator: " + integ + "\n");
    const RenderResult r = RenderMesh(GetParam(), slab, scene);
    const double alpha = 1 - std::exp(-1.3 * 0.5);
    const auto integrator = MakeIntegrator(scene.integrator, scene.tf, "t");
    const View view = MakeFrameInput(scene, slab, *integrator).view;
    int inside = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        const Vec3 w = view.ToWorld({double(x), double(y), 0});
        const bool in = w.x > 1e-3 && w.x < 4 - 1e-3 && w.y > 1e-3 && w.y < 4 - 1e-3;
        const bool out = w.x < -1e-3 || w.x > 4 + 1e-3 || w.y < -1e-3 || w.y > 4 + 1e-3;
        const Pixel& p = r.image.At(x, y);
        if (in) {
          ++inside;
          ASSERT_NEAR(p.a, alpha, 2e-6) << integ << " pixel " << x << "," << y;
          ASSERT_NEAR(p.r, alpha, 2e-6) << integ;
          ASSERT_NEAR(p.g, 0.5 * alpha, 2e-6) << integ;
        } else if (out) {
          ASSERT_EQ(p.a, 0.0f) << integ << " pixel " << x << "," << y << " outside the slab";
        }
      }
    EXPECT_GT(inside, 2000) << integ;
  }
}

// A unit cube of constant scalar seen obliquely: the opacity follows the chord length of each ray,
// with every integrator (a constant scalar makes each of them exact).
TEST_P(EveryRendererAndReference, ObliqueCubeFollowsChordLength) {
  const Mesh cube = MakeSynthMesh("cube");
  for (const std::string integ : {"thesis", "linear", "psi"}) {
    const Scene scene = SceneFromYaml(
        "camera: {azimuth: 33, elevation: 21, margin: 0.05}\nimage: {width: 48, height: 48}\n"
        "transfer_function: {points: [[0, 1, 1, 1, 2.0], [1, 1, 1, 1, 2.0]]}\nlength_unit: world\n"
        "termination_opacity: 1\nintegrator: " + integ + "\n",
        "cube-scene");
    const RenderResult r = RenderMesh(GetParam(), cube, scene);
    const auto integrator = MakeIntegrator(scene.integrator, scene.tf, "t");
    const View view = MakeFrameInput(scene, cube, *integrator).view;
    int checked = 0;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 48; ++x) {
        // Chord of the ray through the pixel with the box [0, 1]^3 (slab method).
        const Vec3 o = view.ToWorld({double(x), double(y), -10}), d = view.forward;
        double t0 = -1e300, t1 = 1e300;
        for (int k = 0; k < 3; ++k) {
          const double a = (0 - o[k]) / d[k], b = (1 - o[k]) / d[k];
          t0 = std::max(t0, std::min(a, b));
          t1 = std::min(t1, std::max(a, b));
        }
        const double chord = std::max(0.0, t1 - t0);
        if (chord < 1e-3 && chord > 0) continue;  // grazing the silhouette: coverage is a tie-break
        EXPECT_NEAR(r.image.At(x, y).a, 1 - std::exp(-2.0 * chord), 5e-6) << integ << " pixel " << x << "," << y;
        checked += chord > 0;
      }
    EXPECT_GT(checked, 48 * 48 / 3) << "the cube must cover a good part of the image";
  }
}

// Agreement with the reference on the synthetic meshes: holes, non-convex parts, irregular cells.
TEST_P(EveryRenderer, AgreesWithReferenceOnSyntheticMeshes) {
  for (const std::string name : {"box", "cavity", "cshape", "torus", "delaunay", "onetet"}) {
    const Mesh mesh = MakeSynthMesh(name);
    for (const std::string integ : {"thesis", "linear", "psi"}) {
      const Scene scene = SceneFromYaml("camera: {azimuth: 25, elevation: 35}\nimage: {width: 128, height: 128}\n"
                                        "extinction_scale: 3\nintegrator: " + integ + "\n",
                                        "synthetic-scene");
      const RenderResult ref = RenderMesh("reference", mesh, scene);
      const RenderResult got = RenderMesh(GetParam(), mesh, scene);
      ExpectAgreement(got, ref, scene, name + " / " + integ);
      EXPECT_EQ(got.stats.rays_lost, 0u) << name;
    }
  }
}

// Rays that leave the mesh and re-enter must composite the segments in depth order: seen
// edge-on, the torus and the cavity make every central ray enter twice.
TEST_P(EveryRenderer, ReentryIsCompositedInDepthOrder) {
  for (const std::string name : {"torus", "cavity", "cshape"}) {
    const Mesh mesh = MakeSynthMesh(name);
    const Scene scene = SceneFromYaml(
        "camera: {azimuth: 90, elevation: 10}\nimage: {width: 96, height: 96}\nextinction_scale: 4\n"
        "termination_opacity: 1\n",
        "reentry-scene");
    const RenderResult ref = RenderMesh("reference", mesh, scene);
    ASSERT_GT(ref.stats.reentries, 100u) << name << ": the view must make rays re-enter";
    const RenderResult got = RenderMesh(GetParam(), mesh, scene);
    ExpectAgreement(got, ref, scene, name);
  }
}

// What a published algorithm is known to get wrong on the aligned grid below, with its default
// (published) degenerate strategy: the pixels off by more than 2/255 and the rays lost, measured.
// Only Bunyk is here: as published it does not resolve degenerate rays (ALGORITHMS.md, "Known
// weakness: some degenerate cases are not resolved (pixels go missing)"). A ray that reaches a
// vertex or an edge of the grid with no face plane strictly beyond it has nowhere to go and is
// lost, and each lost ray is one wrong pixel. Every other renderer resolves these rays (Use-sets,
// perturbation, or no walk at all in ZSweep) and must agree with the reference.
struct KnownDegenerateFailure {
  uint64_t bad_pixels, rays_lost;
};
const std::map<std::string, KnownDegenerateFailure>& PublishedDegenerateFailures() {
  static const std::map<std::string, KnownDegenerateFailure> known = {{"bunyk", {2736, 2736}}};
  return known;
}

// Rays exactly through vertices and along edges (an axis-aligned grid seen along an axis, with
// pixel centres on the grid lines): no crash, no endless walk, the events counted, and the image
// right except for a published algorithm's known, pinned failure.
TEST_P(EveryRenderer, DegenerateRaysTerminateAndAreCounted) {
  const Mesh mesh = MakeSynthMesh("aligned");  // 6 x 6 x 6 unit cubes
  const Scene scene = SceneFromYaml(
      "camera: {direction: [0, 0, -1], up: [0, 1, 0], framing: peer}\nimage: {width: 121, height: 121}\n"
      "max_steps_per_ray: 5000\n",
      "aligned-scene");
  const RenderResult ref = RenderMesh("reference", mesh, scene);
  const RenderResult got = RenderMesh(GetParam(), mesh, scene);
  EXPECT_GT(got.stats.rays, 10000u);
  EXPECT_GT(got.stats.DegenerateTotal(), 0u) << "this view must produce degenerate events";
  const auto& known = PublishedDegenerateFailures();
  if (const auto it = known.find(GetParam()); it != known.end()) {
    ExpectAgreement(got, ref, scene, "aligned grid, published strategy", it->second.bad_pixels);
    EXPECT_EQ(got.stats.rays_lost, it->second.rays_lost);
  } else {
    ExpectAgreement(got, ref, scene, "aligned grid");
    EXPECT_EQ(got.stats.rays_lost, 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryRenderer, ::testing::ValuesIn(RenderersUnderTest()), ParamName);
INSTANTIATE_TEST_SUITE_P(Registry, EveryRendererAndReference, ::testing::ValuesIn(RenderersAndReference()), ParamName);

// The public datasets at 128 to 256 pixels.
class EveryRendererOnDatasets : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryRendererOnDatasets, AgreesWithReferenceOnBluntAndSpx) {
  TETCAST_REQUIRE_DATA(x, "bluntfin/bluntfinxyz.bin");
  TETCAST_REQUIRE_DATA(q, "bluntfin/bluntfinq.bin");
  TETCAST_REQUIRE_DATA(spx, "spx/spx.vtk");
  const Mesh blunt = TetrahedralizeGrid(MakePlot3dGrid(x, q, "density"));
  const Mesh small_spx = LoadMesh(spx);
  for (const auto& [mesh, name, size] : {std::tuple{&blunt, "blunt", 192}, {&small_spx, "spx", 256}}) {
    const Scene scene = SceneFromYaml("camera: {azimuth: 30, elevation: 20}\nimage: {width: " +
                                          std::to_string(size) + ", height: " + std::to_string(size) +
                                          "}\nextinction_scale: 8\n",
                                      "dataset-scene");
    const RenderResult ref = RenderMesh("reference", *mesh, scene);
    const RenderResult got = RenderMesh(GetParam(), *mesh, scene);
    ExpectAgreement(got, ref, scene, name);
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryRendererOnDatasets, ::testing::ValuesIn(RenderersUnderTest()), ParamName);

TEST(Reference, SlabOpacityIsExactInDouble) {
  const Mesh slab = MakeSynthMesh("slab");
  const Scene scene = AxisScene(32, 0.7);
  const RenderResult r = RenderMesh("reference", slab, scene);
  const Pixel& p = r.image.At(16, 16);
  EXPECT_NEAR(p.a, 1 - std::exp(-0.7 * 0.5), 1e-7);
  // Every interior ray crosses exactly the tets of one hex column: 5 tets split, 2-4 segments.
  EXPECT_GT(r.stats.face_crossings, r.stats.rays);
}

}  // namespace
}  // namespace tetcast
