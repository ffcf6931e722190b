// EVF-Ray and Teste beyond the registry-wide suites (renderers_test.cpp): the opposite-vertex exit
// rule against plane intersections, the visibility rule, computedFaces' life cycle, byte counts,
// the perturbation on the aligned grid, threads, and Teste's crossing counts against EVF-Ray's.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "io/mesh_io.h"
#include "io/plot3d.h"
#include "mesh/structured_grid.h"
#include "mesh/synth.h"
#include "mesh/validate.h"
#include "render/vf/evfray_kernel.h"
#include "render_test_util.h"
#include "test_data.h"

namespace tetcast {
namespace {

using testing::ExpectAgreement;
using testing::RenderMesh;
using testing::RenderResult;

uint64_t Get(const std::map<std::string, uint64_t>& m, const std::string& k) {
  const auto it = m.find(k);
  return it == m.end() ? 0 : it->second;
}

Scene SyntheticScene(int size, const std::string& extra = "") {
  return SceneFromYaml("camera: {azimuth: 25, elevation: 35}\nimage: {width: " + std::to_string(size) +
                           ", height: " + std::to_string(size) + "}\nextinction_scale: 3\n" + extra,
                       "evfray-test-scene");
}

Scene AlignedScene(const std::string& extra = "") {
  return SceneFromYaml(
      "camera: {direction: [0, 0, -1], up: [0, 1, 0], framing: peer}\nimage: {width: 121, height: 121}\n"
      "max_steps_per_ray: 5000\n" + extra,
      "aligned-scene");
}

// A random positively oriented tet in screen-like coordinates.
template <typename Real>
std::array<ScreenVertex<Real>, 4> RandomTet(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 10);
  for (;;) {
    std::array<ScreenVertex<Real>, 4> v;
    for (auto& p : v) p = {Real(u(rng)), Real(u(rng)), Real(u(rng)), Real(u(rng) / 10)};
    const double ax = v[1].x - v[0].x, ay = v[1].y - v[0].y, az = v[1].z - v[0].z;
    const double bx = v[2].x - v[0].x, by = v[2].y - v[0].y, bz = v[2].z - v[0].z;
    const double cx = v[3].x - v[0].x, cy = v[3].y - v[0].y, cz = v[3].z - v[0].z;
    const double vol = ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
    if (std::abs(vol) < 1) continue;  // keep clear of slivers: this test is about the rule
    if (vol < 0) std::swap(v[2], v[3]);
    return v;
  }
}

// The exit face by the opposite vertex's projection (CmpNxFc) is the face the ray really leaves
// by: the other face whose projection holds the pixel, deeper than the entry.
TEST(evfray, OppositeVertexProjectionFindsThePlaneExit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 10);
  int checked = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const auto v = RandomTet<double>(rng);
    evf::TetRecord rec{{0, 1, 2, 3}, {0, 0, 0, 0}};
    std::shuffle(rec.v, rec.v + 4, rng);  // vertex ids decide the canonical edge order only
    std::array<ScreenVertex<double>, 4> vl;  // the vertex list: local vertex k is vertex rec.v[k]
    for (int k = 0; k < 4; ++k) vl[rec.v[k]] = v[k];
    for (int entry = 0; entry < 4; ++entry) {
      const int* f = evf::kFace[entry];
      const double area = (v[f[1]].x - v[f[0]].x) * (v[f[2]].y - v[f[0]].y) -
                          (v[f[2]].x - v[f[0]].x) * (v[f[1]].y - v[f[0]].y);
      if (area >= 0) continue;  // only front-facing faces are entered
      // A pixel strictly inside the entry face.
      double l[3] = {u(rng) + 0.01, u(rng) + 0.01, u(rng) + 0.01};
      const double sum = l[0] + l[1] + l[2];
      const double px = (l[0] * v[f[0]].x + l[1] * v[f[1]].x + l[2] * v[f[2]].x) / sum;
      const double py = (l[0] * v[f[0]].y + l[1] * v[f[1]].y + l[2] * v[f[2]].y) / sum;
      const double z_in = ComputeFaceParams(v[f[0]], v[f[1]], v[f[2]]).Z(px, py);
      int truth = -1;
      double z_truth = 0;
      for (int g = 0; g < 4; ++g) {
        if (g == entry) continue;
        const int* h = evf::kFace[g];
        double m[3];
        if (!Barycentric2D(v[h[0]], v[h[1]], v[h[2]], px, py, m) || std::min({m[0], m[1], m[2]}) < 0) continue;
        truth = g;
        z_truth = ComputeFaceParams(v[h[0]], v[h[1]], v[h[2]]).Z(px, py);
      }
      ASSERT_GE(truth, 0);
      ASSERT_GT(z_truth, z_in);
      const evf::ExitChoice c = evf::CmpNxFc(rec, vl.data(), entry, px, py, 1e-9, DegenerateStrategy::kPerturb);
      EXPECT_EQ(c.local, truth) << "trial " << trial << " entry " << entry;
      EXPECT_EQ(c.near, 0);
      ++checked;
    }
  }
  EXPECT_GT(checked, 4000);
}

// CmpNxFc decides in two passes (signs first, the full decision only when they do not settle it).
// This is the one-pass decision it replaced, kept as the specification: every line's sign,
// nearness and symbolic side, then the certain signs, then the degenerate strategy.
template <typename Real>
evf::ExitChoice OnePassExit(const evf::TetRecord& tet, const ScreenVertex<Real>* const v[4], int entry, Real px,
                            Real py, Real eps, DegenerateStrategy strategy) {
  const int* f = evf::kFace[entry];
  const ScreenVertex<Real>& P = *v[entry];
  const ScreenVertex<Real>&A = *v[f[0]], &B = *v[f[1]], &C = *v[f[2]];
  const bool ccw = (B.x - A.x) * (C.y - A.y) - (C.x - A.x) * (B.y - A.y) > 0;
  int sign[3], symbolic[3], certain[3], near = 0;
  bool is_near[3];
  for (int j = 0; j < 3; ++j) {
    const int m = f[j];
    const bool p_low = tet.v[entry] < tet.v[m];
    const ScreenVertex<Real>& lo = p_low ? P : *v[m];
    const ScreenVertex<Real>& hi = p_low ? *v[m] : P;
    const Real dx = hi.x - lo.x, dy = hi.y - lo.y;
    const Real e = dx * (py - lo.y) - dy * (px - lo.x);
    const bool flip = p_low != ccw;
    const Real t = flip ? -e : e;
    sign[j] = (t > 0) - (t < 0);
    const Real len2 = dx * dx + dy * dy;
    is_near[j] = len2 > 0 && std::abs(e) <= eps * len2;
    near += is_near[j];
    const int s = dy != 0 ? (dy > 0 ? -1 : 1) : (dx > 0 ? 1 : -1);
    symbolic[j] = len2 > 0 ? (flip ? -s : s) : 0;
    certain[j] = is_near[j] ? 0 : sign[j];
  }
  auto pick = [](const int s[3]) {
    for (int j = 0; j < 3; ++j)
      if (s[(j + 1) % 3] > 0 && s[(j + 2) % 3] < 0) return j;
    return -1;
  };
  evf::ExitChoice c;
  int j = pick(certain);
  if (j >= 0) {
    c.local = f[j];
    return c;
  }
  c.near = near;
  if (strategy == DegenerateStrategy::kNone) {
    j = pick(sign);
  } else if (strategy == DegenerateStrategy::kPerturb) {
    int resolved[3];
    for (int k = 0; k < 3; ++k) resolved[k] = is_near[k] ? symbolic[k] : sign[k];
    j = pick(resolved);
    c.perturbed = j >= 0 && near > 0;
    if (j < 0) j = pick(sign);
  } else {
    j = near > 0 ? -1 : pick(sign);
  }
  c.local = j >= 0 ? f[j] : -1;
  return c;
}

// On a coarse grid (vertices and pixels on small integers: exact zeros, collinear vertices,
// repeated projections, zero-length lines, pixels on edges and vertices) and on random points with
// pixels near the lines, the two-pass decision gives what the one-pass one gives, for every
// strategy, entry face, vertex-id order and both precisions.
template <typename Real>
void ExpectTwoPassExitIsOnePass(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> grid(0, 3);
  std::uniform_real_distribution<double> u(0, 4);
  const DegenerateStrategy strategies[3] = {DegenerateStrategy::kPerturb, DegenerateStrategy::kNone,
                                            DegenerateStrategy::kUseSet};
  long degenerate = 0, compared = 0;
  for (int trial = 0; trial < 6000; ++trial) {
    const bool coarse = trial % 2 == 0;
    std::array<ScreenVertex<Real>, 4> v;
    for (auto& p : v)
      p = coarse ? ScreenVertex<Real>{Real(grid(rng)), Real(grid(rng)), Real(grid(rng)), 0}
                 : ScreenVertex<Real>{Real(u(rng)), Real(u(rng)), Real(u(rng)), 0};
    const ScreenVertex<Real>* pv[4] = {&v[0], &v[1], &v[2], &v[3]};
    evf::TetRecord rec{{0, 1, 2, 3}, {0, 0, 0, 0}};
    std::shuffle(rec.v, rec.v + 4, rng);
    std::array<ScreenVertex<Real>, 4> vl;
    for (int k = 0; k < 4; ++k) vl[rec.v[k]] = v[k];
    // A pixel on the grid, or on the line between P and another vertex, moved by a hair.
    const int a = grid(rng), b = (a + 1 + grid(rng) % 3) % 4;
    const double w = u(rng) / 4, hair = coarse ? 0 : (u(rng) - 2) * 1e-7;
    const Real px = coarse ? Real(grid(rng)) : Real(v[a].x + w * (v[b].x - v[a].x) + hair);
    const Real py = coarse ? Real(grid(rng)) : Real(v[a].y + w * (v[b].y - v[a].y) - hair);
    for (int entry = 0; entry < 4; ++entry)
      for (const Real eps : {Real(0), Real(1e-5), Real(1e-2)})
        for (const DegenerateStrategy st : strategies) {
          const evf::ExitChoice want = OnePassExit(rec, pv, entry, px, py, eps, st);
          const evf::ExitChoice got = evf::CmpNxFc(rec, vl.data(), entry, px, py, eps, st);
          ASSERT_EQ(got.local, want.local) << "trial " << trial << " entry " << entry << " eps " << eps;
          ASSERT_EQ(got.near, want.near) << "trial " << trial << " entry " << entry << " eps " << eps;
          ASSERT_EQ(got.perturbed, want.perturbed) << "trial " << trial << " entry " << entry;
          degenerate += want.near > 0 || want.local < 0;
          ++compared;
        }
  }
  EXPECT_GT(degenerate, compared / 20);  // the degenerate paths are exercised, not only the common one
}

TEST(evfray, TwoPassExitDecisionIsTheOnePassOne) {
  ExpectTwoPassExitIsOnePass<float>(3);
  ExpectTwoPassExitIsOnePass<double>(5);
}

// The thesis's visibility test (the face plane meets the ray through the opposite vertex before
// that vertex) is the front-facing test the kernel evaluates.
TEST(evfray, ThesisDepthTestIsFrontFacing) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 2000; ++trial) {
    const auto v = RandomTet<double>(rng);
    for (int i = 0; i < 4; ++i) {
      const int* f = evf::kFace[i];
      const FaceParams<double> p = ComputeFaceParams(v[f[0]], v[f[1]], v[f[2]]);
      if (p.EdgeOn()) continue;
      const bool thesis = p.Z(v[i].x, v[i].y) < v[i].z;
      const double area = (v[f[1]].x - v[f[0]].x) * (v[f[2]].y - v[f[0]].y) -
                          (v[f[2]].x - v[f[0]].x) * (v[f[1]].y - v[f[0]].y);
      EXPECT_EQ(thesis, area < 0) << trial << " " << i;
    }
  }
}

// Runs EVF-Ray's kernel over a frame and returns each run's crossing count by visible face.
template <bool kPinned>
std::vector<std::vector<uint32_t>> KernelRunCounts(evf::Kernel<float>& k, const FrameInput& frame, int threads,
                                                   const std::vector<std::vector<uint32_t>>* pinned_counts) {
  k.BeginFrame(frame);
  std::vector<std::vector<uint32_t>> counts(k.NumVisible());
  k.template TraceAll<kPinned>(
      threads, WorkSplit::kVisibleFaces,
      [&](std::size_t f, uint32_t run) -> long {
        if (!pinned_counts) return frame.max_steps_per_ray;
        return (*pinned_counts)[f].at(run);
      },
      [&](int, std::size_t f, uint32_t run, std::size_t, const evf::RunResult& r, const RayAccumulator&) {
        EXPECT_EQ(run, counts[f].size());
        counts[f].push_back(r.crossings);
      });
  FrameStats discard;
  k.CollectStats(discard);
  return counts;
}

// Teste repeats each run's entry step exactly as often as the real ray crosses faces: per run, per
// visible face and in total, its iteration counts are EVF-Ray's.
TEST(evfray, TestePerRunCrossingCountsEqualEvfRays) {
  for (const std::string name : {"torus", "cavity", "delaunay", "box"}) {
    const Mesh mesh = MakeSynthMesh(name);
    const Scene scene = SyntheticScene(96);
    const auto integrator = MakeIntegrator(scene.integrator, scene.tf, "t");
    const FrameInput frame = MakeFrameInput(scene, mesh, *integrator);
    for (int threads : {1, 2}) {
      evf::Kernel<float> k;
      RendererOptions o = RendererOptions::FromScene(scene);
      k.Prepare(mesh, o);
      const auto real = KernelRunCounts<false>(k, frame, threads, nullptr);
      const auto teste = KernelRunCounts<true>(k, frame, threads, &real);
      ASSERT_EQ(real.size(), teste.size()) << name;
      uint64_t total = 0;
      for (std::size_t f = 0; f < real.size(); ++f) {
        ASSERT_EQ(real[f], teste[f]) << name << " visible face " << f;
        for (uint32_t c : real[f]) total += c;
      }
      EXPECT_GT(total, real.size()) << name;
    }
  }
}

// Through the registry: the same frame counts (crossings, rays, entries) for both renderers, with
// one and two threads; only the image differs.
TEST(evfray, TesteFrameCountsEqualEvfRaysAndTheImageIsWrong) {
  std::vector<std::pair<std::string, Mesh>> meshes;
  for (const std::string name : {"torus", "cshape", "delaunay"}) meshes.emplace_back(name, MakeSynthMesh(name));
  if (const std::string spx = testing::OptionalDataFile("spx/spx.vtk"); !spx.empty()) meshes.emplace_back("spx", LoadMesh(spx));
  for (const auto& [name, mesh] : meshes)
    for (const std::string threads : {"1", "2"}) {
      const Scene scene = SyntheticScene(128, "threads: " + threads + "\n");
      const RenderResult evf = RenderMesh("evfray", mesh, scene);
      const RenderResult teste = RenderMesh("evfray-teste", mesh, scene);
      SCOPED_TRACE(name + " threads " + threads);
      EXPECT_GT(evf.stats.face_crossings, 0u);
      EXPECT_EQ(teste.stats.face_crossings, evf.stats.face_crossings);
      EXPECT_EQ(teste.stats.rays, evf.stats.rays);
      EXPECT_EQ(teste.stats.boundary_entries, evf.stats.boundary_entries);
      EXPECT_EQ(teste.stats.reentries, evf.stats.reentries);
      EXPECT_EQ(teste.stats.counters.at("visible_faces"), evf.stats.counters.at("visible_faces"));
      EXPECT_EQ(teste.stats.rays_lost, 0u);
      // Pinned to the entry tet, Teste computes at most three faces per visible face.
      EXPECT_LE(teste.stats.counters.at("faces_computed"), 3 * evf.stats.counters.at("visible_faces"));
      EXPECT_GT(teste.ledger.Peak("teste_counts"), 0u);
      const ImageError e = CompareImages(teste.image, evf.image, scene.background);
      EXPECT_GT(e.rmse, 1.0 / 255) << "Teste's image is meant to be wrong";
    }
}

// computedFaces holds the faces of one visible face's rays only: after each visible face the list
// is empty and every compFaceTet slot is -1 again; each face crossed is computed once per visible
// face and reused by the other rays.
TEST(evfray, ComputedFacesAreClearedAfterEachVisibleFace) {
  const Mesh mesh = MakeSynthMesh("cavity");
  const Scene scene = SyntheticScene(128);
  const auto integrator = MakeIntegrator(scene.integrator, scene.tf, "t");
  const FrameInput frame = MakeFrameInput(scene, mesh, *integrator);
  evf::Kernel<float> k;
  k.Prepare(mesh, RendererOptions::FromScene(scene));
  k.BeginFrame(frame);
  evf::Worker<float>& w = k.GetWorker(0);
  ASSERT_GT(k.NumVisible(), 10u);
  uint64_t all_distinct = 0, all_steps = 0;
  std::size_t longest = 0;
  for (std::size_t i = 0; i < k.NumVisible(); ++i) {
    std::set<uint32_t> slots;
    uint64_t steps = 0;
    const uint64_t computed0 = w.n.faces_computed, reused0 = w.n.faces_reused;
    k.template VF<false>(
        i, TileRect{0, 0, k.Width(), k.Height()}, w, [&](std::size_t, uint32_t) { return frame.max_steps_per_ray; },
        [](std::size_t, uint32_t, std::size_t, const evf::RunResult&, const RayAccumulator&) {},
        [&](uint32_t slot) { slots.insert(slot), ++steps; });
    EXPECT_TRUE(w.computed_faces.empty()) << i;
    EXPECT_TRUE(w.computed_slots.empty()) << i;
    EXPECT_EQ(w.n.faces_computed - computed0, slots.size()) << "visible face " << i;
    EXPECT_EQ(w.n.faces_reused - reused0, steps - slots.size()) << "visible face " << i;
    longest = std::max(longest, slots.size());
    all_distinct += slots.size(), all_steps += steps;
  }
  for (int32_t s : w.comp_face_tet) ASSERT_EQ(s, -1);
  EXPECT_EQ(w.peak_faces, longest);
  EXPECT_GT(all_steps, 2 * all_distinct) << "neighbouring rays must share faces";
}

// The ledger on a mesh small enough to count by hand: two tets sharing one face, seen so that the
// rays through the shared face cross it.
TEST(evfray, ByteCountsOnTwoTetsByHand) {
  Mesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  m.scalars = {0, 0.25, 0.5, 0.75, 1};
  m.tets = {{0, 1, 2, 3}, {1, 2, 3, 4}};
  m.source = "two-tets";
  ValidateAndOrient(m);
  for (const std::string precision : {"float", "double"}) {
    const int size = 40;
    const Scene scene = SceneFromYaml("camera: {azimuth: 20, elevation: 30}\nimage: {width: 40, height: 40}\n"
                                      "precision: " + precision + "\n",
                                      "two-tets");
    const RenderResult r = RenderMesh("evfray", m, scene);
    const std::size_t real = precision == "float" ? 4 : 8;
    SCOPED_TRACE(precision);
    EXPECT_EQ(r.ledger.Peak("vert_list"), 5 * 4 * real);  // x, y, z, s per vertex
    EXPECT_EQ(r.ledger.Peak("tet_list"), 2u * 16);        // 4 vertex ids per tet
    EXPECT_EQ(r.ledger.Peak("con_tet"), 2u * 16);         // 4 neighbours per tet
    EXPECT_EQ(r.ledger.Peak("external_faces"), 6u * 4);   // 8 faces, one shared
    EXPECT_EQ(r.ledger.Peak("comp_face_tet"), 2u * 16);   // 4 positions per tet, one worker
    const uint64_t visible = r.stats.counters.at("visible_faces");
    EXPECT_GE(visible, 2u);
    EXPECT_LE(visible, 4u);
    EXPECT_EQ(r.ledger.Peak("visible_faces"), visible * 8);  // depth key and face
    // computedFaces holds the faces the rays of one visible face leave tets by: the shared face and
    // the back-facing boundary faces behind it, at most 1 + 4 of the 6; each entry is 8 parameters
    // (4 or 8 bytes each) and its compFaceTet slot.
    const uint64_t peak = r.stats.counters.at("peak_computed_faces");
    EXPECT_GE(peak, 2u);
    EXPECT_LE(peak, 5u);
    EXPECT_EQ(r.ledger.Peak("computed_faces"), peak * (8 * real + 4));
    // One 4-byte start depth per pixel of the one (40 x 40) compositor tile and its pointer, no
    // pixel with two runs (the union is convex); 4 bits of flags.
    EXPECT_EQ(r.stats.counters.at("spilled_pixels"), 0u);
    EXPECT_EQ(r.ledger.Peak("run_compositor"), std::size_t(size) * size * 4 + sizeof(float*));
    EXPECT_EQ(r.ledger.Peak("ray_flags"), std::size_t(size) * size / 2);
    EXPECT_EQ(r.ledger.Entries().count("use_sets"), 0u) << "Use-sets are built only for the useset strategy";
  }
  const RenderResult t = RenderMesh("evfray-teste", m, SyntheticScene(40));
  const RenderResult e = RenderMesh("evfray", m, SyntheticScene(40));
  // Teste adds its count list: one offset per visible face plus one, one count per run.
  EXPECT_EQ(t.ledger.Peak("teste_counts"), (e.stats.counters.at("visible_faces") + 1 + e.stats.boundary_entries) * 4);
  const RenderResult u = RenderMesh("evfray", m, SyntheticScene(40, "degenerate: useset\n"));
  EXPECT_GT(u.ledger.Peak("use_sets"), 0u);
}

// Rays exactly through vertices and along edges: the perturbation decides each one and loses none,
// the image agrees with the reference, and no walk needs the step bound.
TEST(evfray, PerturbationResolvesTheAlignedGridWithoutLosingRays) {
  const Mesh mesh = MakeSynthMesh("aligned");
  for (const std::string precision : {"float", "double"}) {
    const Scene scene = AlignedScene("precision: " + precision + "\n");
    const RenderResult ref = RenderMesh("reference", mesh, scene);
    const RenderResult got = RenderMesh("evfray", mesh, scene);
    SCOPED_TRACE(precision);
    EXPECT_GT(got.stats.rays, 10000u);
    EXPECT_GT(Get(got.stats.degenerate, "perturbed"), 1000u);
    EXPECT_EQ(Get(got.stats.degenerate, "no_exit"), 0u);
    EXPECT_EQ(Get(got.stats.degenerate, "step_bound"), 0u);
    EXPECT_EQ(got.stats.rays_lost, 0u);
    EXPECT_EQ(got.stats.rays, ref.stats.rays);
    ExpectAgreement(got, ref, scene, "aligned grid");
  }
}

// The other strategies on the same grid: "none" takes the computed signs, which on exact ties
// decide nothing, so those rays are lost (not EVF-Ray's published choice: recorded only, its
// image is not a claim); "useset" searches the Use-sets, which resolves every vertex and edge hit
// here, so its image must agree with the reference and no ray may be lost.
TEST(evfray, OtherStrategiesOnTheAlignedGrid) {
  const Mesh mesh = MakeSynthMesh("aligned");
  const RenderResult none = RenderMesh("evfray", mesh, AlignedScene("degenerate: none\n"));
  EXPECT_GT(Get(none.stats.degenerate, "edge") + Get(none.stats.degenerate, "vertex"), 0u);
  EXPECT_EQ(Get(none.stats.degenerate, "perturbed"), 0u);
  RecordProperty("none_rays_lost", std::to_string(none.stats.rays_lost));
  const Scene us = AlignedScene("degenerate: useset\n");
  const RenderResult ref = RenderMesh("reference", mesh, us);
  const RenderResult useset = RenderMesh("evfray", mesh, us);
  EXPECT_GT(Get(useset.stats.degenerate, "useset_resolved"), 1000u);
  EXPECT_EQ(Get(useset.stats.degenerate, "step_bound"), 0u);
  // (useset_failed is not a failure here: it counts rays that reach the grid's back face at a
  // vertex or an edge, where no tet continues them because they leave the mesh.)
  EXPECT_EQ(useset.stats.rays_lost, 0u);
  EXPECT_EQ(useset.stats.rays, ref.stats.rays);
  ExpectAgreement(useset, ref, us, "aligned grid, useset");
}

// With threads, visible-face groups are handed out dynamically and each worker has its own
// compFaceTet and computedFaces: the same counts, and an image within the agreement criteria of
// the single-threaded one (runs may reach the compositor in another order).
TEST(evfray, FourThreadsAgreeWithOne) {
  std::vector<std::pair<std::string, Mesh>> meshes;
  for (const std::string name : {"torus", "cavity"}) meshes.emplace_back(name, MakeSynthMesh(name));
  if (const std::string spx = testing::OptionalDataFile("spx/spx.vtk"); !spx.empty()) meshes.emplace_back("spx", LoadMesh(spx));
  for (const auto& [name, mesh] : meshes) {
    const Scene one = SyntheticScene(160);
    const Scene four = SyntheticScene(160, "threads: 4\n");
    const RenderResult a = RenderMesh("evfray", mesh, one);
    const RenderResult b = RenderMesh("evfray", mesh, four);
    SCOPED_TRACE(name);
    EXPECT_EQ(b.stats.face_crossings, a.stats.face_crossings);
    EXPECT_EQ(b.stats.rays, a.stats.rays);
    EXPECT_EQ(b.stats.reentries, a.stats.reentries);
    EXPECT_EQ(b.ledger.Peak("comp_face_tet"), 4 * a.ledger.Peak("comp_face_tet"));
    ExpectAgreement(b, a, one, name + " 4 threads vs 1");
  }
}

// With image tiles, each tile takes its visible faces in depth order, as one thread does, and no
// two workers share a pixel: the image of one thread bit for bit, with the same counts.
TEST(evfray, ImageTilesGiveTheImageOfOneThread) {
  for (const std::string name : {"torus", "cavity", "delaunay"}) {
    const Mesh mesh = MakeSynthMesh(name);
    const RenderResult one = RenderMesh("evfray", mesh, SyntheticScene(128));
    for (const std::string threads : {"2", "3"}) {
      const Scene tiles =
          SyntheticScene(128, "threads: " + threads + "\nwork_split: {mode: image-tiles, tile_size: 16}\n");
      const RenderResult got = RenderMesh("evfray", mesh, tiles);
      SCOPED_TRACE(name + " tiles x" + threads);
      EXPECT_EQ(got.stats.face_crossings, one.stats.face_crossings);
      EXPECT_EQ(got.stats.rays, one.stats.rays);
      EXPECT_EQ(got.stats.reentries, one.stats.reentries);
      EXPECT_GT(got.ledger.Peak("tile_bins"), 0u);
      ASSERT_EQ(got.image.size(), one.image.size());
      std::size_t differing = 0;
      for (std::size_t p = 0; p < one.image.size(); ++p)
        differing += got.image[p].r != one.image[p].r || got.image[p].g != one.image[p].g ||
                     got.image[p].b != one.image[p].b || got.image[p].a != one.image[p].a;
      EXPECT_EQ(differing, 0u);
    }
  }
}

// Double precision meets the agreement criteria too (the registry suites run float).
TEST(evfray, DoubleAgreesWithReferenceOnSyntheticMeshes) {
  for (const std::string name : {"cavity", "cshape", "torus", "delaunay"}) {
    const Mesh mesh = MakeSynthMesh(name);
    const Scene scene = SyntheticScene(128, "precision: double\n");
    const RenderResult ref = RenderMesh("reference", mesh, scene);
    const RenderResult got = RenderMesh("evfray", mesh, scene);
    ExpectAgreement(got, ref, scene, name);
    EXPECT_EQ(got.stats.rays_lost, 0u) << name;
  }
}

// Blunt's 77 zero-volume tets cannot be oriented by their volume; EVF-Ray orients them like their
// neighbours so that its front-facing test holds on the plate, and loses no ray there.
TEST(evfray, BluntZeroVolumeTetsAreOrientedAndNoRayIsLost) {
  TETCAST_REQUIRE_DATA(x, "bluntfin/bluntfinxyz.bin");
  TETCAST_REQUIRE_DATA(q, "bluntfin/bluntfinq.bin");
  const Mesh blunt = TetrahedralizeGrid(MakePlot3dGrid(x, q, "density"));
  const Scene scene = SceneFromYaml("camera: {azimuth: 30, elevation: 20}\nimage: {width: 192, height: 192}\n"
                                    "extinction_scale: 8\n",
                                    "dataset-scene");
  const RenderResult got = RenderMesh("evfray", blunt, scene);
  EXPECT_GT(Get(got.stats.counters, "zero_volume_reoriented"), 0u);
  EXPECT_EQ(got.stats.rays_lost, 0u);
  EXPECT_EQ(Get(got.stats.degenerate, "no_exit"), 0u);
}

}  // namespace
}  // namespace tetcast
