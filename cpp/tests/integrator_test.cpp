// The integrators against analytic answers and against each other.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "integrate/exact_segment.h"
#include "integrate/integrator.h"
#include "integrate/psi_integrator.h"
#include "integrate/segment_chain.h"
#include "scene/transfer_function.h"

namespace tetcast {
namespace {

TransferFunction Constant(double r, double g, double b, double tau) {
  return TransferFunction({{0, {r, g, b, tau}}, {1, {r, g, b, tau}}}, "test");
}

// Brute-force emission-absorption integral with the scalar linear along the segment.
SegmentColor Numeric(const TransferFunction& tf, double t0, double t1, double len, int n = 200000) {
  SegmentColor acc;
  const double h = len / n;
  double depth = 0;
  for (int i = 0; i < n; ++i) {
    const double u = (i + 0.5) / n;
    const TfSample s = tf.Eval(t0 + (t1 - t0) * u);
    const double trans = std::exp(-depth - 0.5 * s.tau * h);
    acc.r += s.r * s.tau * h * trans;
    acc.g += s.g * s.tau * h * trans;
    acc.b += s.b * s.tau * h * trans;
    depth += s.tau * h;
  }
  acc.a = 1 - std::exp(-depth);
  return acc;
}

TEST(Integrators, ConstantMediumIsExactForEveryIntegrator) {
  const TransferFunction tf = Constant(0.8, 0.5, 0.2, 1.7);
  for (const std::string name : {"thesis", "linear", "psi"}) {
    IntegratorSpec spec;
    spec.name = name;
    const auto integ = MakeIntegrator(spec, tf, "test");
    for (double len : {1e-6, 0.01, 0.3, 1.0, 5.0}) {
      const SegmentColor c = integ->Segment(0.2, 0.9, len);
      const double alpha = 1 - std::exp(-1.7 * len);
      EXPECT_NEAR(c.a, alpha, 1e-12 * std::max(1.0, alpha)) << name << " len " << len;
      // psi reads Psi from a float table: still exact here, because with equal ends Psi's weight
      // cancels (C (1 - Psi) + C (Psi - zeta) = C (1 - zeta)).
      EXPECT_NEAR(c.r, 0.8 * alpha, 1e-6 * alpha) << name;
      EXPECT_NEAR(c.b, 0.2 * alpha, 1e-6 * alpha) << name;
    }
  }
}

TEST(Integrators, LinearMatchesBruteForceAcrossBreakpoints) {
  const TransferFunction tf = TransferFunction::Preset("rainbow", "test");
  IntegratorSpec spec;
  spec.name = "linear";
  const auto integ = MakeIntegrator(spec, tf, "test");
  for (auto [t0, t1, len] : {std::tuple{0.1, 0.9, 0.5}, {0.9, 0.1, 0.5}, {0.3, 0.35, 2.0}, {0.0, 1.0, 0.05},
                             {0.6, 0.7, 0.0}}) {
    const SegmentColor a = integ->Segment(t0, t1, len), b = Numeric(tf, t0, t1, len);
    EXPECT_NEAR(a.a, b.a, 1e-8);
    EXPECT_NEAR(a.r, b.r, 1e-8);
    EXPECT_NEAR(a.g, b.g, 1e-8);
    EXPECT_NEAR(a.b, b.b, 1e-8);
  }
}

TEST(Integrators, LinearHandlesStepsInTheTransferFunction) {
  const TransferFunction tf = TransferFunction::Preset("peer-vfray", "test");
  IntegratorSpec spec;
  spec.name = "linear";
  const auto integ = MakeIntegrator(spec, tf, "test");
  const SegmentColor a = integ->Segment(0.05, 0.95, 3.0), b = Numeric(tf, 0.05, 0.95, 3.0);
  EXPECT_NEAR(a.r, b.r, 1e-6);
  EXPECT_NEAR(a.g, b.g, 1e-6);
  EXPECT_NEAR(a.b, b.b, 1e-6);
}

TEST(Integrators, PsiAgreesWithExactLinearPiece) {
  // Without transfer-function breakpoints inside, psi differs from linear only by the table.
  const TransferFunction tf({{0, {1, 0, 0, 0.5}}, {1, {0, 0, 1, 6.0}}}, "test");
  IntegratorSpec lin, psi;
  lin.name = "linear";
  psi.name = "psi";
  const auto a = MakeIntegrator(lin, tf, "test"), b = MakeIntegrator(psi, tf, "test");
  for (auto [t0, t1, len] : {std::tuple{0.0, 1.0, 0.4}, {1.0, 0.0, 0.4}, {0.2, 0.7, 3.0}, {0.5, 0.55, 0.05}}) {
    const SegmentColor x = a->Segment(t0, t1, len), y = b->Segment(t0, t1, len);
    EXPECT_NEAR(x.r, y.r, 2e-3);
    EXPECT_NEAR(x.b, y.b, 2e-3);
    EXPECT_NEAR(x.a, y.a, 1e-12);
  }
  // And the thesis average is measurably worse on a strongly varying segment.
  IntegratorSpec th;
  const auto c = MakeIntegrator(th, tf, "test");
  const SegmentColor x = a->Segment(0.0, 1.0, 2.0), z = c->Segment(0.0, 1.0, 2.0);
  EXPECT_GT(std::abs(x.r - z.r), 0.02);
}

TEST(Integrators, ExpIntegralJLimits) {
  EXPECT_NEAR(ExpIntegralJ(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(ExpIntegralJ(2.0, 0), (1 - std::exp(-2.0)) / 2.0, 1e-14);
  EXPECT_NEAR(ExpIntegralJ(300.0, 0), 1.0 / 300.0, 1e-12);
  // b > 0 (back thicker): J = sqrt(pi)/2 erf(1) for a = 0, b = 1.
  EXPECT_NEAR(ExpIntegralJ(0, 1.0), std::sqrt(M_PI) / 2 * std::erf(1.0), 1e-14);
}

TEST(Integrators, UnknownNameIsAnError) {
  IntegratorSpec spec;
  spec.name = "nope";
  EXPECT_THROW(MakeIntegrator(spec, Constant(1, 1, 1, 1), "scene.yaml"), std::exception);
}

}  // namespace
}  // namespace tetcast

namespace tetcast {
namespace {

// The accelerated lookup must give exactly what a search over the sorted points gives, including
// at steps (two points at the same t: the value from the right) and at the ends.
bool SameBits(const SegmentColor& a, const SegmentColor& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The chain shortcut is only worth having if it changes nothing: every segment of a walk-like
// sequence (continuing from the last exit, restarting from the same entry as Teste does, jumping
// to a new entry, exactly on control points and steps, outside [0, 1], NaN) must be the bits of
// Integrator::Segment, for each integrator and psi variant.
TEST(SegmentChain, GivesTheBitsOfTheIntegratorOnEveryKindOfSequence) {
  const TransferFunction tf = TransferFunction::Preset("peer-vfray", "test");  // steps
  const TransferFunction ramp = TransferFunction::Preset("rainbow", "test");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.05, 1.05), len(0, 3);
  std::vector<double> specials = {0.0, 1.0, 0.25, 0.5, 0.75, -1.0, 2.0};
  for (const TfPoint& p : tf.Points()) specials.push_back(p.t);
  struct Case {
    const char* name;
    bool nearest, split;
    const TransferFunction* tf;
  };
  for (const Case c : {Case{"thesis", false, false, &tf}, Case{"thesis", false, false, &ramp}, Case{"psi", false, false, &tf},
                       Case{"psi", true, false, &tf}, Case{"psi", false, true, &tf}, Case{"linear", false, false, &ramp}}) {
    IntegratorSpec spec;
    spec.name = c.name;
    spec.psi_table_size = 64;
    spec.psi_nearest = c.nearest;
    spec.psi_split_at_breakpoints = c.split;
    const auto integ = MakeIntegrator(spec, *c.tf, "test");
    SegmentChain chain(*integ);
    BasicSegmentChain<true> inline_chain(*integ);  // EVF-Ray's: flat cells first, psi inline
    double t_in = 0.3, t_entry = t_in;
    int mismatches = 0, segments = 0;
    for (int i = 0; i < 4000; ++i) {
      const int kind = static_cast<int>(rng() % 10);
      double t_out = kind < 2 ? specials[rng() % specials.size()] : u(rng);
      if (i == 1234) t_out = std::nan("");
      const double l = kind == 9 ? 0.0 : len(rng);
      const SegmentColor want = integ->Segment(t_in, t_out, l);
      mismatches += !SameBits(chain.Segment(t_in, t_out, l), want);
      mismatches += !SameBits(inline_chain.Segment(t_in, t_out, l), want);
      ++segments;
      if (kind == 3) t_in = t_entry;                         // restart from the same entry
      else if (kind == 4) t_in = t_entry = u(rng);           // a new run
      else t_in = t_out;                                     // continue from the exit
    }
    EXPECT_EQ(mismatches, 0) << c.name << (c.nearest ? " nearest" : "") << (c.split ? " split" : "") << " over "
                             << segments << " segments";
  }
}

TEST(SegmentChain, UsesTheEndFormOnlyWhereTheSegmentDependsOnTheEndsAlone) {
  const TransferFunction tf = TransferFunction::Preset("rainbow", "test");
  IntegratorSpec spec;
  spec.psi_table_size = 16;
  spec.name = "thesis";
  EXPECT_EQ(MakeIntegrator(spec, tf, "test")->Form(), Integrator::EndForm::kThesis);
  spec.name = "psi";
  EXPECT_EQ(MakeIntegrator(spec, tf, "test")->Form(), Integrator::EndForm::kPsi);
  spec.psi_split_at_breakpoints = true;  // splits inside the segment: needs the interface
  EXPECT_EQ(MakeIntegrator(spec, tf, "test")->Form(), Integrator::EndForm::kNone);
  spec.name = "linear";
  EXPECT_EQ(MakeIntegrator(spec, tf, "test")->Form(), Integrator::EndForm::kNone);
}

// A NaN scalar (a degenerate face's interpolation) must read as t = 0, not index the lookup grid
// with INT_MIN as std::clamp let it.
TEST(TransferFunction, NaNReadsAsZero) {
  for (const std::string& name : TransferFunction::PresetNames()) {
    const TransferFunction tf = TransferFunction::Preset(name, "test");
    const TfSample a = tf.Eval(std::nan("")), b = tf.Eval(0);
    EXPECT_EQ(a.r, b.r) << name;
    EXPECT_EQ(a.tau, b.tau) << name;
    EXPECT_EQ(tf.EvalOnPiece(std::nan(""), 0.5).r, tf.EvalOnPiece(0, 0.5).r) << name;
  }
}

TEST(TransferFunction, GridLookupEqualsBinarySearch) {
  for (const std::string& name : TransferFunction::PresetNames()) {
    const TransferFunction tf = TransferFunction::Preset(name, "test");
    const auto& pts = tf.Points();
    auto reference = [&](double t) {
      const auto it = std::upper_bound(pts.begin(), pts.end(), t, [](double x, const TfPoint& p) { return x < p.t; });
      if (it == pts.begin()) return pts.front().v;
      if (it == pts.end()) return pts.back().v;
      const TfPoint& a = *(it - 1);
      const TfPoint& b = *it;
      const double w = (t - a.t) / (b.t - a.t);
      return TfSample{a.v.r + w * (b.v.r - a.v.r), a.v.g + w * (b.v.g - a.v.g), a.v.b + w * (b.v.b - a.v.b),
                      a.v.tau + w * (b.v.tau - a.v.tau)};
    };
    std::vector<double> ts;
    for (int i = 0; i <= 20000; ++i) ts.push_back(i / 20000.0);
    for (const auto& p : pts) ts.insert(ts.end(), {p.t, std::nextafter(p.t, 0.0), std::nextafter(p.t, 1.0)});
    for (double t : ts) {
      if (t < 0 || t > 1) continue;
      const TfSample a = tf.Eval(t), b = reference(t);
      ASSERT_EQ(a.r, b.r) << name << " t=" << t;
      ASSERT_EQ(a.g, b.g) << name << " t=" << t;
      ASSERT_EQ(a.tau, b.tau) << name << " t=" << t;
    }
  }
}

// EvalFlatCellsFirst reads a whole grid cell's value when the cell lies inside one flat piece (or
// before the first point or after the last), and goes to Eval otherwise. On random functions with flat and sloped pieces, steps, points on
// cell boundaries and inside cells, gaps before the first point and after the last, and signed
// zeros, it gives the formula's bits (every component, the sign of a zero included) at every t
// tried: a grid of t, every point, its neighbours and the cell boundaries around it.
TEST(TransferFunction, CellValuesAreTheFormulasBits) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0, 1);
  std::uniform_int_distribution<int> pick(0, 5);
  const double zeros[2] = {0.0, -0.0};
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<TfPoint> pts;
    double t = trial % 3 == 0 ? 0.0 : u(rng) * 0.2;
    TfSample v{u(rng), zeros[trial % 2], u(rng), u(rng) * 3};
    const int n = 1 + pick(rng) + pick(rng);
    for (int i = 0; i < n; ++i) {
      pts.push_back({t, v});
      const int kind = pick(rng);
      if (kind <= 1) v = {u(rng), zeros[i % 2], kind ? v.b : zeros[(i + 1) % 2], u(rng)};  // a slope or a step
      // the next point: on a cell boundary, at the same t (a step), or anywhere
      const double next = kind == 2 ? std::floor((t + u(rng) * 0.3) * 1024) / 1024 : kind == 3 ? t : t + u(rng) * 0.3;
      t = std::min(1.0, std::max(t, next));
    }
    const TransferFunction tf(pts, "test");
    auto reference = [&](double x) {
      const auto it = std::upper_bound(pts.begin(), pts.end(), x, [](double y, const TfPoint& p) { return y < p.t; });
      if (it == pts.begin()) return pts.front().v;
      if (it == pts.end()) return pts.back().v;
      const TfPoint& a = *(it - 1);
      const TfPoint& b = *it;
      const double w = (x - a.t) / (b.t - a.t);
      return TfSample{a.v.r + w * (b.v.r - a.v.r), a.v.g + w * (b.v.g - a.v.g), a.v.b + w * (b.v.b - a.v.b),
                      a.v.tau + w * (b.v.tau - a.v.tau)};
    };
    std::vector<double> ts;
    for (int i = 0; i <= 4096; ++i) ts.push_back(i / 4096.0 + u(rng) / 8192);
    for (const auto& p : pts) {
      const double cell = std::floor(p.t * 1024) / 1024;
      ts.insert(ts.end(), {p.t, std::nextafter(p.t, 0.0), std::nextafter(p.t, 1.0), cell, cell + 1.0 / 1024,
                           std::nextafter(cell, 0.0), std::nextafter(cell + 1.0 / 1024, 0.0)});
    }
    for (double x : ts) {
      if (!(x >= 0 && x <= 1)) continue;
      const TfSample a = tf.EvalFlatCellsFirst(x), b = reference(x);
      ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0)
          << "trial " << trial << " t=" << x << ": " << a.r << " " << a.g << " " << a.b << " " << a.tau << " vs "
          << b.r << " " << b.g << " " << b.b << " " << b.tau;
    }
  }
}

}  // namespace
}  // namespace tetcast
