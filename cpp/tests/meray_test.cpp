// ME-Ray and EME-Ray beyond the registry-wide suites (renderers_test.cpp): ME-Ray's created faces
// (each crossed face made once, none other), EME-Ray's absence of stored faces, the ledger's
// bytes against a hand count, thread-count independence, the degenerate strategies and the step
// bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "mesh/synth.h"
#include "mesh/topology.h"
#include "render/frame/face_params.h"
#include "render/frame/pixel_entry_lists.h"
#include "render/frame/screen_vertex.h"
#include "render_test_util.h"

namespace tetcast {
namespace {

using testing::RenderMesh;
using testing::RenderResult;

uint64_t Counter(const FrameStats& s, const std::string& name) {
  const auto it = s.counters.find(name);
  return it == s.counters.end() ? 0 : it->second;
}

uint64_t Event(const FrameStats& s, const std::string& name) {
  const auto it = s.degenerate.find(name);
  return it == s.degenerate.end() ? 0 : it->second;
}

bool SameImage(const Image& a, const Image& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].r != b[i].r || a[i].g != b[i].g || a[i].b != b[i].b || a[i].a != b[i].a) return false;
  return true;
}

// A generic oblique view with no early termination, so every ray crosses every face on its line.
Scene ObliqueScene(int size, const std::string& extra = "") {
  return SceneFromYaml("camera: {azimuth: 23, elevation: 31}\nimage: {width: " + std::to_string(size) +
                           ", height: " + std::to_string(size) + "}\ntermination_opacity: 1\n" + extra,
                       "meray-oblique");
}

// The faces of `mesh` whose projection contains some pixel centre, counted independently of the
// walk: every face, every pixel of its bounding box, barycentric coordinates in double.
// `inside`: faces with a pixel inside by more than `margin`; `touched`: faces with a pixel within
// `margin` of them (the walk's inclusive tolerance may create those that only touch a ray).
struct CrossedFaces {
  std::size_t inside = 0, touched = 0;
};

CrossedFaces FacesContainingAPixel(const Mesh& mesh, const Scene& scene, double margin) {
  const auto integrator = MakeIntegrator(scene.integrator, scene.tf, "t");
  const View view = MakeFrameInput(scene, mesh, *integrator).view;
  CrossedFaces out;
  for (const auto& f : BuildFaceTable(mesh).vertices) {
    const Vec3 a = view.ToScreen(mesh.points[f[0]]), b = view.ToScreen(mesh.points[f[1]]),
               c = view.ToScreen(mesh.points[f[2]]);
    const double det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    if (det == 0) continue;
    double best = -1e300;  // the largest smallest-barycentric over the pixels
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x})))),
              x1 = std::min(view.width - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x})))),
              y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y})))),
              y1 = std::min(view.height - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double l1 = ((x - a.x) * (c.y - a.y) - (c.x - a.x) * (y - a.y)) / det;
        const double l2 = ((b.x - a.x) * (y - a.y) - (x - a.x) * (b.y - a.y)) / det;
        best = std::max(best, std::min({1 - l1 - l2, l1, l2}));
      }
    out.inside += best > margin;
    out.touched += best > -margin;
  }
  return out;
}

// ME-Ray creates a face the first time a ray crosses it and keeps it: faces_computed is the number
// of distinct faces the rays cross, and the created-face storage holds that many records. Exact in
// double (tolerance 1e-9: no pixel is that close to an edge here); in float the tolerance (1e-5)
// may add the few faces that only touch a ray.
TEST(MeRay, CreatesEachCrossedFaceExactlyOnce) {
  for (const std::string name : {"delaunay", "torus", "cavity", "box"})
    for (const std::string precision : {"double", "float"}) {
      SCOPED_TRACE(name + " / " + precision);
      const Mesh mesh = MakeSynthMesh(name);
      const Scene scene = ObliqueScene(48, "precision: " + precision + "\n");
      const RenderResult r = RenderMesh("meray", mesh, scene);
      const uint64_t computed = Counter(r.stats, "faces_computed");
      if (precision == "double") {
        const CrossedFaces crossed = FacesContainingAPixel(mesh, scene, 1e-7);
        ASSERT_EQ(crossed.inside, crossed.touched) << "the view must put no pixel on a face edge";
        EXPECT_EQ(r.stats.DegenerateTotal(), 0u);
        EXPECT_EQ(computed, crossed.inside);
        EXPECT_EQ(r.ledger.Peak("face_params"), crossed.inside * sizeof(FaceParams<double>));
      } else {
        const CrossedFaces crossed = FacesContainingAPixel(mesh, scene, 3e-5);
        EXPECT_GE(computed, crossed.inside);
        EXPECT_LE(computed, crossed.touched);
        EXPECT_EQ(r.ledger.Peak("face_params"), computed * sizeof(FaceParams<float>));
      }
      EXPECT_LT(computed, BuildFaceTable(mesh).NumFaces()) << "some faces must be left uncreated";
      // Each step looks up its exit face and, near an edge, the faces touching the ray; each entry
      // its entry face. Every look-up after a face's first is a reuse.
      EXPECT_GE(computed + Counter(r.stats, "faces_reused"), r.stats.face_crossings + r.stats.boundary_entries);
    }
}

// The two walk the same rays (same image, same steps, same events); ME-Ray computes each face once
// where EME-Ray recomputes it at every use, so EME-Ray's computations are ME-Ray's uses.
TEST(MeRayFamily, MeRayAndEmeRayWalkTheSameRays) {
  const Scene aligned = SceneFromYaml(
      "camera: {direction: [0, 0, -1], up: [0, 1, 0], framing: peer}\nimage: {width: 121, height: 121}\n"
      "max_steps_per_ray: 5000\n",
      "aligned-scene");
  for (const auto& [name, scene] : {std::pair{std::string("aligned"), aligned}, {"cshape", ObliqueScene(96)}}) {
    const Mesh mesh = MakeSynthMesh(name);
    const RenderResult me = RenderMesh("meray", mesh, scene);
    const RenderResult eme = RenderMesh("emeray", mesh, scene);
    EXPECT_TRUE(SameImage(me.image, eme.image)) << name;
    EXPECT_EQ(me.stats.face_crossings, eme.stats.face_crossings) << name;
    EXPECT_EQ(me.stats.degenerate, eme.stats.degenerate) << name;
    EXPECT_EQ(Counter(me.stats, "faces_computed") + Counter(me.stats, "faces_reused"),
              Counter(eme.stats, "faces_computed"))
        << name;
    EXPECT_LT(Counter(me.stats, "faces_computed"), Counter(eme.stats, "faces_computed")) << name;
  }
}

TEST(EmeRay, StoresNoFaceParameters) {
  const Mesh mesh = MakeSynthMesh("box");
  const RenderResult r = RenderMesh("emeray", mesh, ObliqueScene(64));
  const auto& e = r.ledger.Entries();
  EXPECT_EQ(e.count("face_params"), 0u);
  EXPECT_EQ(e.count("face_slots"), 0u);
  EXPECT_EQ(r.stats.counters.count("faces_reused"), 0u);
  EXPECT_GT(Counter(r.stats, "faces_computed"), r.stats.face_crossings) << "recomputed at every use";
  EXPECT_GT(e.count("pixel_lists"), 0u) << "EME-Ray keeps Bunyk's per-pixel lists";
}

// Two tets sharing the face (a, b, c) in the plane z = 0, apexes above and below inside it, seen
// from above: the three upper side faces are visible, each covered pixel has one list entry, and
// rays cross all 7 faces. Every byte count by hand.
Mesh TwoTets() {
  Mesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, 1}, {0.3, 0.3, -1}};
  m.scalars = {0, 1, 0.5, 0.2, 0.8};
  m.tets = {{0, 1, 2, 3}, {0, 1, 2, 4}};
  for (Tet& t : m.tets)
    if (TetVolume6(m, t) < 0) std::swap(t[0], t[1]);  // positive orientation
  m.source = "two-tets";
  return m;
}

template <typename Real>
void ExpectHandCountedBytes(const std::string& algorithm, const std::string& precision) {
  SCOPED_TRACE(algorithm + " / " + precision);
  const Mesh mesh = TwoTets();
  const Scene scene = SceneFromYaml("camera: {direction: [0, 0, -1], up: [0, 1, 0], margin: 0.1}\n"
                                    "image: {width: 40, height: 40}\nprecision: " + precision + "\n",
                                    "two-tets-scene");
  const RenderResult r = RenderMesh(algorithm, mesh, scene);
  const MemoryLedger& l = r.ledger;
  EXPECT_EQ(l.Peak("vertices"), 5 * 4 * sizeof(Real));  // x, y, z, t
  EXPECT_EQ(l.Peak("cells"), 2u * 16);                  // 4 vertex ids
  EXPECT_EQ(l.Peak("neighbours"), 2u * 16);             // 4 cell ids
  EXPECT_EQ(l.Peak("use_sets"), (6u + 8) * 4);          // 5 + 1 offsets; vertices 0-2 in 2 cells, 3-4 in 1
  EXPECT_EQ(l.Peak("boundary_faces"), 6u * 4);          // all faces but the shared one
  EXPECT_EQ(l.Peak("visible_faces"), 3u * 4);           // the upper tet's sides
  EXPECT_EQ(Counter(r.stats, "list_entries"), r.stats.rays) << "one entry per covered pixel";
  EXPECT_GT(r.stats.rays, 100u);
  const std::size_t entry = sizeof(Real) == 4 ? 8 : 16;  // face id and depth, padded to the depth's alignment
  // Offsets only over the footprint (the visible faces' bounding box, a pixel wider each way: 38 x 38
  // of the 40 x 40 image with this margin), so never fewer than the covered pixels nor the whole image.
  const std::size_t offset_bytes = l.Peak("pixel_lists") - r.stats.rays * entry;
  EXPECT_EQ(offset_bytes, (38u * 38 + 1) * 4);
  EXPECT_GE(offset_bytes, (r.stats.rays + 1) * 4);
  EXPECT_LT(offset_bytes, (40u * 40 + 1) * 4);
  if (algorithm == "meray") {
    EXPECT_EQ(Counter(r.stats, "faces_computed"), 7u);
    EXPECT_EQ(l.Peak("face_slots"), 2u * 4 * 4);
    EXPECT_EQ(l.Peak("face_params"), 7 * 8 * sizeof(Real));  // z0, t0, x0, y0 and 4 gradients
    EXPECT_EQ(l.Entries().size(), 9u);
  } else {
    EXPECT_EQ(l.Entries().size(), 7u);
  }
  static_assert(sizeof(FaceParams<Real>) == 8 * sizeof(Real) && sizeof(ScreenVertex<Real>) == 4 * sizeof(Real));
  static_assert(sizeof(PixelEntry<Real>) == (sizeof(Real) == 4 ? 8 : 16));
}

TEST(MeRayFamily, ByteCountsMatchAHandCountOnTwoTets) {
  ExpectHandCountedBytes<float>("meray", "float");
  ExpectHandCountedBytes<double>("meray", "double");
  ExpectHandCountedBytes<float>("emeray", "float");
  ExpectHandCountedBytes<double>("emeray", "double");
}

// Use-sets serve only the Use-set strategy, so the others do not build them.
TEST(MeRayFamily, BuildsUseSetsOnlyForTheUseSetStrategy) {
  const Mesh mesh = MakeSynthMesh("box");
  for (const std::string algorithm : {"meray", "emeray"}) {
    EXPECT_GT(RenderMesh(algorithm, mesh, ObliqueScene(16)).ledger.Peak("use_sets"), 0u) << algorithm;
    for (const std::string strategy : {"none", "perturb"})
      EXPECT_EQ(RenderMesh(algorithm, mesh, ObliqueScene(16, "degenerate: " + strategy + "\n")).ledger.Peak("use_sets"),
                0u)
          << algorithm << " / " << strategy;
  }
}

// Rows traced by several workers share ME-Ray's created faces: the image, the counts and the
// number of faces created are the same as with one thread.
TEST(MeRayFamily, ThreadsChangeNeitherTheImageNorTheCounts) {
  const Scene aligned = SceneFromYaml(
      "camera: {direction: [0, 0, -1], up: [0, 1, 0], framing: peer}\nimage: {width: 121, height: 121}\n"
      "max_steps_per_ray: 5000\n",
      "aligned-scene");
  for (const std::string algorithm : {"meray", "emeray"})
    for (const auto& [name, base] : {std::pair{std::string("aligned"), std::string("")}, {"torus", ""}, {"box", ""}}) {
      const Mesh mesh = MakeSynthMesh(name);
      auto scene_with = [&](int threads) {
        Scene s = name == "aligned" ? aligned : ObliqueScene(128, "extinction_scale: 3\n" + base);
        s.threads = threads;
        return s;
      };
      const RenderResult one = RenderMesh(algorithm, mesh, scene_with(1));
      for (int threads : {2, 5}) {
        SCOPED_TRACE(algorithm + " / " + name + " / " + std::to_string(threads) + " threads");
        const RenderResult many = RenderMesh(algorithm, mesh, scene_with(threads));
        EXPECT_TRUE(SameImage(one.image, many.image));
        EXPECT_EQ(one.stats.face_crossings, many.stats.face_crossings);
        EXPECT_EQ(one.stats.degenerate, many.stats.degenerate);
        EXPECT_EQ(one.stats.counters, many.stats.counters);
        EXPECT_EQ(one.ledger.Peak("face_params"), many.ledger.Peak("face_params"));
      }
    }
}

// The aligned grid seen along an axis puts rays through vertices and along edges. The published
// Use-set search and the perturbation both resolve every one of them (exact image, no ray lost);
// taking the candidate found as it comes loses the rays that reach a vertex with no face beyond.
// The counts are measured (float and double agree) and pinned so a change in them is noticed.
TEST(MeRayFamily, AlignedGridIsExactWithResolutionAndLosesRaysWithout) {
  const Mesh mesh = MakeSynthMesh("aligned");
  for (const std::string precision : {"float", "double"})
    for (const std::string strategy : {"useset", "perturb", "none"}) {
      const Scene scene = SceneFromYaml(
          "camera: {direction: [0, 0, -1], up: [0, 1, 0], framing: peer}\nimage: {width: 121, height: 121}\n"
          "max_steps_per_ray: 5000\nprecision: " + precision + "\ndegenerate: " + strategy + "\n",
          "aligned-scene");
      const RenderResult ref = RenderMesh("reference", mesh, scene);
      for (const std::string algorithm : {"meray", "emeray"}) {
        SCOPED_TRACE(algorithm + " / " + precision + " / " + strategy);
        const RenderResult got = RenderMesh(algorithm, mesh, scene);
        const ImageError e = CompareImages(got.image, ref.image, scene.background);
        const uint64_t bad = static_cast<uint64_t>(std::llround(e.frac_over_2 * e.pixels));
        EXPECT_EQ(Event(got.stats, "step_bound"), 0u);
        if (strategy == "none") {
          EXPECT_EQ(got.stats.rays_lost, 18u);
          EXPECT_EQ(bad, 36u);
        } else {
          EXPECT_EQ(got.stats.rays_lost, 0u);
          EXPECT_EQ(bad, 0u);
          EXPECT_LT(e.rmse, 0.01 / 255);
          EXPECT_GT(Event(got.stats, strategy == "useset" ? "useset_resolved" : "perturbed"), 1000u);
        }
      }
    }
}

// A walk longer than the step bound is abandoned: counted once as step_bound and once as lost.
TEST(MeRayFamily, StepBoundAbandonsLongWalks) {
  const Mesh mesh = MakeSynthMesh("box");
  for (const std::string algorithm : {"meray", "emeray"}) {
    const RenderResult r = RenderMesh(algorithm, mesh, ObliqueScene(48, "max_steps_per_ray: 4\n"));
    EXPECT_GT(r.stats.rays_lost, 0u) << algorithm;
    EXPECT_EQ(Event(r.stats, "step_bound"), r.stats.rays_lost) << algorithm << ": one entry per ray on the box";
    EXPECT_LE(r.stats.face_crossings, 4 * r.stats.boundary_entries) << algorithm;
  }
}

}  // namespace
}  // namespace tetcast
