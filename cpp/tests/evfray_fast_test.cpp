// evfray-fast's own parts: the compact model (XOR vertex recovery, rank-indexed neighbours, the
// renumbering), the inline transfer-function sampler and exp, threads and the ablation variants
// giving the image of one thread, and the refusal of options it does not implement. Agreement
// with the reference renderer is in renderers_test.cpp (it iterates the registry).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <random>
#include <set>

#include "core/error.h"
#include "integrate/psi_integrator.h"
#include "mesh/synth.h"
#include "mesh/topology.h"
#include "render/evfray_fast/evfray_fast_model.h"
#include "render/evfray_fast/evfray_fast_segment.h"
#include "render/frame/registry.h"
#include "render_test_util.h"

namespace tetcast {
namespace {

using testing::RenderMesh;
using testing::RenderResult;

// The mesh's tet `old` with vertex ids in the renumbering.
std::set<uint32_t> RenumberedVertices(const Mesh& mesh, const evffast::CompactModel& m, uint32_t old) {
  std::vector<uint32_t> new_of_old(m.old_vertex.size());
  for (uint32_t i = 0; i < m.old_vertex.size(); ++i) new_of_old[m.old_vertex[i]] = i;
  std::set<uint32_t> s;
  for (uint32_t v : mesh.tets[old]) s.insert(new_of_old[v]);
  return s;
}

TEST(EvfRayFastModel, XorRecoversTheFourthVertexAndNeighboursAreIndexedByRank) {
  for (const std::string name : {"cavity", "torus", "delaunay"}) {
    SCOPED_TRACE(name);
    const Mesh mesh = MakeSynthMesh(name);
    for (const bool morton : {false, true}) {
      evffast::CompactModel m;
      m.Build(mesh, morton);
      ASSERT_EQ(m.tets.size(), mesh.NumTets());
      std::vector<uint32_t> sorted_v = m.old_vertex, sorted_t = m.old_tet;
      std::sort(sorted_v.begin(), sorted_v.end());
      std::sort(sorted_t.begin(), sorted_t.end());
      for (uint32_t i = 0; i < sorted_v.size(); ++i) ASSERT_EQ(sorted_v[i], i) << "vertex order is a permutation";
      for (uint32_t i = 0; i < sorted_t.size(); ++i) ASSERT_EQ(sorted_t[i], i) << "tet order is a permutation";
      std::size_t boundary_slots = 0;
      for (uint32_t t = 0; t < m.tets.size(); ++t) {
        const std::set<uint32_t> v = RenumberedVertices(mesh, m, m.old_tet[t]);
        const std::vector<uint32_t> ids(v.begin(), v.end());  // ascending: ids[k] has rank k
        ASSERT_EQ(ids.size(), 4u);
        // Any three vertices and xr give the fourth.
        for (int k = 0; k < 4; ++k) {
          uint32_t x = m.tets[t].xr;
          for (int j = 0; j < 4; ++j)
            if (j != k) x ^= ids[j];
          EXPECT_EQ(x, ids[k]);
        }
        for (int k = 0; k < 4; ++k) {
          const uint32_t n = m.tets[t].nb[k];
          if (n == evffast::kBoundary) {
            ++boundary_slots;
            continue;
          }
          // The neighbour through the face opposite ids[k] holds the other three, not ids[k].
          const std::set<uint32_t> nv = RenumberedVertices(mesh, m, m.old_tet[n]);
          for (int j = 0; j < 4; ++j) EXPECT_EQ(nv.count(ids[j]), j == k ? 0u : 1u) << "tet " << t << " slot " << k;
        }
      }
      EXPECT_EQ(boundary_slots, m.boundary.size());
      for (const auto& f : m.boundary) {
        const std::set<uint32_t> v = RenumberedVertices(mesh, m, m.old_tet[f.tet]);
        for (uint32_t id : f.v) EXPECT_EQ(v.count(id), 1u);
      }
    }
  }
}

TEST(EvfRayFastModel, MortonOrderKeepsConsecutiveTetsClose) {
  const Mesh mesh = MakeSynthMesh("delaunay");
  auto mean_gap = [&](bool morton) {
    evffast::CompactModel m;
    m.Build(mesh, morton);
    double sum = 0;
    std::size_t n = 0;
    for (uint32_t t = 0; t < m.tets.size(); ++t)
      for (uint32_t nb : m.tets[t].nb)
        if (nb != evffast::kBoundary) sum += std::abs(double(nb) - double(t)), ++n;
    return sum / double(n);
  };
  // Neighbours sit closer in memory along the curve than in the generator's order.
  EXPECT_LT(mean_gap(true), 0.5 * mean_gap(false));
}

// A run on a large mesh reports where its preparation went: the steps in the order they run,
// each timed once, a second Prepare replacing the first's record rather than adding to it.
TEST(EvfRayFastModel, PrepareReportsItsStepsInOrder) {
  const Mesh mesh = MakeSynthMesh("delaunay");
  auto renderer = MakeRenderer("evfray-fast", RendererOptions{});
  for (int round = 0; round < 2; ++round) {
    renderer->Prepare(mesh);
    std::vector<std::string> names;
    for (const StepTimes::Step& s : renderer->PrepareSteps().Steps()) {
      names.push_back(s.name);
      EXPECT_GE(s.seconds, 0.0) << s.name;
    }
    EXPECT_EQ(names, (std::vector<std::string>{"topology", "morton order", "compact tets", "boundary faces"}));
  }
  // Renderers that do not time their steps report none.
  auto plain = MakeRenderer("bunyk", RendererOptions{});
  plain->Prepare(mesh);
  EXPECT_TRUE(plain->PrepareSteps().Steps().empty());
}

TEST(EvfRayFastModel, MortonCodeInterleavesAxes) {
  const Vec3 lo{0, 0, 0}, ext{1, 1, 1};
  EXPECT_EQ(evffast::MortonCode({0, 0, 0}, lo, ext), 0u);
  const uint64_t x = evffast::MortonCode({1, 0, 0}, lo, ext), y = evffast::MortonCode({0, 1, 0}, lo, ext);
  const uint64_t z = evffast::MortonCode({0, 0, 1}, lo, ext);
  EXPECT_EQ(x & (y | z), 0u);
  EXPECT_EQ(x << 1, y);
  EXPECT_EQ(x << 2, z);
  EXPECT_LT(evffast::MortonCode({0.49, 0.49, 0.49}, lo, ext), evffast::MortonCode({0.51, 0, 0}, lo, ext));
}

TEST(EvfRayFastSegment, SamplerMatchesTheTransferFunction) {
  for (const std::string& preset : TransferFunction::PresetNames()) {
    const TransferFunction tf = TransferFunction::Preset(preset, "test");
    const evffast::TfSampler s(tf);
    for (int i = -20; i <= 10020; ++i) {
      const double t = i / 10000.0;
      const TfSample a = tf.Eval(t), b = s.At(t);
      EXPECT_NEAR(a.r, b.r, 1e-12) << preset << " t=" << t;
      EXPECT_NEAR(a.g, b.g, 1e-12) << preset << " t=" << t;
      EXPECT_NEAR(a.b, b.b, 1e-12) << preset << " t=" << t;
      EXPECT_NEAR(a.tau, b.tau, 1e-12 * std::max(1.0, a.tau)) << preset << " t=" << t;
    }
    // Exactly on every control point (the steps take the later value).
    for (const TfPoint& p : tf.Points()) EXPECT_NEAR(tf.Eval(p.t).r, s.At(p.t).r, 1e-12) << preset;
  }
}

// Near the top of the double range the one-division gammas' product overflows and an opaque
// end's gamma is NaN, which std::clamp kept and the psi table was then indexed with (a crash).
// The general integrator is the yardstick.
TEST(EvfRayFastSegment, PsiGammasSurviveOverflow) {
  const TransferFunction tf = TransferFunction::Preset("rainbow", "test");
  IntegratorSpec spec;
  spec.name = "psi";
  spec.psi_table_size = 64;
  const auto integ = MakeIntegrator(spec, tf, "test");
  const auto& psi = static_cast<const PsiIntegrator&>(*integ);
  const evffast::PsiSegment seg{evffast::TfSampler(tf), &SharedPsiTable(64), false};
  const TfSample f{0.9, 0.2, 0.1, 0.5}, b{0.1, 0.3, 0.8, 1.5e308};
  for (const double len : {1.0, 1e10, 1e300}) {
    const SegmentColor want = psi.Combine(f, b, len), got = seg.Segment(f, b, len);
    EXPECT_NEAR(got.r, want.r, 1e-12) << len;
    EXPECT_NEAR(got.g, want.g, 1e-12) << len;
    EXPECT_NEAR(got.b, want.b, 1e-12) << len;
    EXPECT_EQ(got.a, 1.0) << len;
    EXPECT_TRUE(std::isfinite(got.r) && std::isfinite(want.r)) << len;
  }
  // Both ends infinitely thick: the table's corner, no NaN.
  const TfSample g{0.9, 0.2, 0.1, 1e308};
  const SegmentColor w = psi.Combine(g, g, 1e10), x = seg.Segment(g, g, 1e10);
  EXPECT_NEAR(x.r, w.r, 1e-12);
  EXPECT_TRUE(std::isfinite(w.r));
}

TEST(EvfRayFastSegment, InlineExpIsAccurate) {
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = i * 0.0035;  // [0, 700)
    worst = std::max(worst, std::abs(evffast::ExpMinus(x) / std::exp(-x) - 1));
  }
  EXPECT_LT(worst, 1e-13);
  EXPECT_EQ(evffast::ExpMinus(0), 1.0);
  EXPECT_EQ(evffast::ExpMinus(800), 0.0);
  EXPECT_TRUE(std::isnan(evffast::ExpMinus(std::nan(""))));
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The batch's exp is ExpMinus bit for bit below 700, 0 from 700 to +inf, and a NaN for a NaN.
TEST(EvfRayFastSegment, BatchExpIsTheInlineExpBitForBit) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 700);
  for (int i = 0; i < 200000; ++i) {
    const double x = i < 100000 ? u(rng) : (i - 100000) * 7e-3;
    ASSERT_TRUE(SameBits(evffast::ExpMinusNoBranch(x), evffast::ExpMinus(x))) << x;
  }
  for (const double x : {-0.0, -1e-300, -0.5, 1e-320, 699.9999999999999})
    EXPECT_TRUE(SameBits(evffast::ExpMinusNoBranch(x), evffast::ExpMinus(x))) << x;
  for (const double x : {700.0, 700.5, 745.2, 1e10, 1e300, HUGE_VAL}) EXPECT_EQ(evffast::ExpMinusNoBranch(x), 0.0) << x;
  EXPECT_TRUE(std::isnan(evffast::ExpMinusNoBranch(std::nan(""))));
  EXPECT_TRUE(std::isnan(evffast::ExpMinusNoBranch(-std::nan(""))));
}

// Colors (the walk hands segments over in batches) gives each segment the bits Segment gives it
// alone, for every batch length, with scalars outside [0, 1], NaN scalars, zero, tiny and huge
// lengths, on the thesis and the psi maths (nearest and bilinear).
TEST(EvfRayFastSegment, BatchColorsAreTheSegmentsBitForBit) {
  const TransferFunction tf = TransferFunction::Preset("rainbow", "test");
  const evffast::ThesisSegment thesis{evffast::TfSampler(tf)};
  const evffast::PsiSegment nearest{evffast::TfSampler(tf), &SharedPsiTable(64), true};
  const evffast::PsiSegment bilinear{evffast::TfSampler(tf), &SharedPsiTable(64), false};
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-0.1, 1.1), l(0, 3);
  auto check = [&](const auto& policy, const char* what) {
    std::size_t checked = 0;
    for (int trial = 0; trial < 400; ++trial) {
      const int n = 1 + trial % evffast::kSegmentBatch;
      float t[evffast::kSegmentBatch];
      double len[evffast::kSegmentBatch];
      for (int i = 0; i < n; ++i) {
        t[i] = static_cast<float>(u(rng));
        const int kind = static_cast<int>(rng() % 16);
        len[i] = kind == 0 ? 0.0 : kind == 1 ? 1e-300 : kind == 2 ? 1e300 : kind == 3 ? 700.0 : l(rng);
        if (kind == 4) t[i] = std::nanf("");
      }
      const TfSample first = policy.At(u(rng));
      TfSample in = first;
      SegmentColor got[evffast::kSegmentBatch];
      policy.Colors(in, t, len, n, got);
      TfSample prev = first;
      for (int i = 0; i < n; ++i, ++checked) {
        const TfSample out = policy.At(double(t[i]));
        const SegmentColor want = policy.Segment(prev, out, len[i]);
        prev = out;
        ASSERT_TRUE(SameBits(got[i].r, want.r) && SameBits(got[i].g, want.g) && SameBits(got[i].b, want.b) &&
                    (SameBits(got[i].a, want.a) || (std::isnan(got[i].a) && std::isnan(want.a))))
            << what << " trial " << trial << " segment " << i << " of " << n << ": t " << t[i] << " len " << len[i]
            << " got a " << got[i].a << " want a " << want.a;
      }
      EXPECT_TRUE(SameBits(in.r, prev.r) && SameBits(in.tau, prev.tau)) << what << ": the last exit is the next entry";
    }
    EXPECT_GT(checked, 6000u) << what;
  };
  check(thesis, "thesis");
  check(nearest, "psi nearest");
  check(bilinear, "psi bilinear");
}

Scene ReentryScene(int threads, const std::string& extra = "") {
  return SceneFromYaml("camera: {azimuth: 90, elevation: 10}\nimage: {width: 96, height: 96}\nextinction_scale: 4\n"
                       "integrator: psi\nthreads: " + std::to_string(threads) + "\n" + extra,
                       "reentry-scene");
}

void ExpectSameImage(const Image& a, const Image& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size());
  std::size_t differing = 0;
  for (std::size_t p = 0; p < a.size(); ++p)
    differing += a[p].r != b[p].r || a[p].g != b[p].g || a[p].b != b[p].b || a[p].a != b[p].a;
  EXPECT_EQ(differing, 0u) << what;
}

TEST(EvfRayFast, ThreadsGiveTheImageOfOneThreadBitForBit) {
  for (const std::string name : {"cavity", "torus", "delaunay"}) {
    const Mesh mesh = MakeSynthMesh(name);
    const RenderResult one = RenderMesh("evfray-fast", mesh, ReentryScene(1));
    ASSERT_GT(one.stats.rays, 1000u);
    // Both work splits; 16-pixel tiles, so at 96 pixels many faces are cut by tiles.
    for (const std::string split : {"visible-faces", "image-tiles"}) {
      for (const int threads : {2, 3}) {
        const Scene scene = ReentryScene(threads, "work_split: {mode: " + split + ", tile_size: 16}\n");
        const RenderResult many = RenderMesh("evfray-fast", mesh, scene);
        ExpectSameImage(one.image, many.image, name + " " + split + " with " + std::to_string(threads) + " threads");
        EXPECT_EQ(one.stats.face_crossings, many.stats.face_crossings);
        EXPECT_EQ(one.stats.rays, many.stats.rays);
        EXPECT_EQ(one.stats.reentries, many.stats.reentries);
        EXPECT_EQ(many.ledger.Peak("tile_bins") > 0, split == "image-tiles");
      }
    }
  }
}

TEST(EvfRayFast, WalksTheSameCellsAsEvfRay) {
  // Both decide exits by exact edge functions (EVF-Ray's from the lower vertex id, evfray-fast's
  // relative to the pixel, so their last bits differ); EVF-Ray perturbs within a tolerance of a
  // line where evfray-fast takes the computed side, so a few near-degenerate rays may differ.
  const Mesh mesh = MakeSynthMesh("delaunay");
  const Scene scene = ReentryScene(1);
  const RenderResult fast = RenderMesh("evfray-fast", mesh, scene), evf = RenderMesh("evfray", mesh, scene);
  EXPECT_NEAR(double(fast.stats.face_crossings), double(evf.stats.face_crossings), 1e-4 * evf.stats.face_crossings);
  EXPECT_EQ(fast.stats.rays, evf.stats.rays);
  EXPECT_EQ(fast.stats.rays_lost, 0u);
}

// The walk runs up to a batch of steps ahead of the integration. A ray that becomes opaque
// mid-batch must count the steps of a walk that stops there, and composite nothing after it.
TEST(EvfRayFast, EarlyTerminationMidBatchCountsOnlyTheStepsIntegrated) {
  const Mesh mesh = MakeSynthMesh("delaunay");
  const Scene scene = ReentryScene(1, "termination_opacity: 0.4\n");
  const RenderResult fast = RenderMesh("evfray-fast", mesh, scene), evf = RenderMesh("evfray", mesh, scene);
  const RenderResult whole = RenderMesh("evfray-fast", mesh, ReentryScene(1));
  ASSERT_GT(fast.stats.early_terminations, fast.stats.rays / 4);
  // Walking on past the opaque point would add up to a batch of steps for each terminated ray.
  EXPECT_LT(double(fast.stats.face_crossings), 0.9 * double(whole.stats.face_crossings));
  EXPECT_NEAR(double(fast.stats.face_crossings), double(evf.stats.face_crossings), 1e-4 * evf.stats.face_crossings);
  EXPECT_EQ(fast.stats.early_terminations, evf.stats.early_terminations);
  ExpectAgreement(fast, RenderMesh("reference", mesh, scene), scene, "termination at 0.4");
}

TEST(EvfRayFast, AblationVariantsRenderTheSameImage) {
  const Mesh mesh = MakeSynthMesh("cavity");
  const Scene scene = ReentryScene(1);
  const RenderResult base = RenderMesh("evfray-fast", mesh, scene);
  for (const char* variant : {"morton", "depth-order", "virtual", "morton,depth-order,virtual"}) {
    setenv("TETCAST_EVFFAST_ABLATE", variant, 1);
    const RenderResult r = RenderMesh("evfray-fast", mesh, scene);
    unsetenv("TETCAST_EVFFAST_ABLATE");
    EXPECT_EQ(r.stats.face_crossings, base.stats.face_crossings) << variant;
    // Different numbering or integration path: equal within rounding, not bit for bit.
    const ImageError e = CompareImages(r.image, base.image, scene.background);
    EXPECT_LT(e.max_error * 255, 0.01) << variant;
  }
}

// The walk's watertightness where it is hardest: an axis-aligned grid seen along an axis, with
// pixel centres on the grid lines, so that rays pass exactly through vertices and along faces
// (exact zeros broken by the perturbation) and every vertical edge projects to a point (zero-length
// dividing lines). An edge function that were not exactly antisymmetric would let a ray slip
// between two tets or turn back: lost rays, or a wrong image.
TEST(EvfRayFast, AlignedGridTiesAndPointEdgesLoseNoRays) {
  const Mesh mesh = MakeSynthMesh("aligned");
  for (const std::string precision : {"float", "double"}) {
    const Scene scene = SceneFromYaml(
        "camera: {direction: [0, 0, -1], up: [0, 1, 0], framing: peer}\nimage: {width: 121, height: 121}\n"
        "max_steps_per_ray: 5000\nprecision: " + precision + "\n",
        "aligned-scene");
    const RenderResult ref = RenderMesh("reference", mesh, scene);
    const RenderResult got = RenderMesh("evfray-fast", mesh, scene);
    SCOPED_TRACE(precision);
    EXPECT_GT(got.stats.rays, 10000u);
    EXPECT_GT(got.stats.degenerate.count("perturbed") ? got.stats.degenerate.at("perturbed") : 0u, 1000u);
    EXPECT_GT(got.stats.counters.count("view_parallel_edges") ? got.stats.counters.at("view_parallel_edges") : 0u, 1000u);
    EXPECT_EQ(got.stats.degenerate.count("step_bound"), 0u);
    EXPECT_EQ(got.stats.rays_lost, 0u);
    EXPECT_EQ(got.stats.rays, ref.stats.rays);
    ExpectAgreement(got, ref, scene, "aligned grid");
  }
}

TEST(EvfRayFast, CountsStepBoundAsLostRays) {
  const Mesh mesh = MakeSynthMesh("delaunay");
  Scene scene = ReentryScene(1);
  scene.max_steps_per_ray = 2;
  const RenderResult r = RenderMesh("evfray-fast", mesh, scene);
  EXPECT_GT(r.stats.rays_lost, 0u);
  // A pixel's ray can lose several runs (one per entry into the mesh).
  EXPECT_LE(r.stats.rays_lost, r.stats.degenerate.at("step_bound"));
}

TEST(EvfRayFast, RefusesWhatItDoesNotImplement) {
  RendererOptions o;
  o.degenerate = DegenerateStrategy::kUseSet;
  EXPECT_THROW(MakeRenderer("evfray-fast", o), RefusedError);
  o.degenerate = DegenerateStrategy::kNone;
  EXPECT_THROW(MakeRenderer("evfray-fast", o), RefusedError);
  o.degenerate = DegenerateStrategy::kPerturb;
  EXPECT_NO_THROW(MakeRenderer("evfray-fast", o));
}

}  // namespace
}  // namespace tetcast
