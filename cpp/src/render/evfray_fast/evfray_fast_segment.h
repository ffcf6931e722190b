// How `evfray-fast` integrates a segment: the thesis and psi integrators' maths inline, with the
// transfer function sampled once per segment end (a segment's exit sample is the next one's
// entry sample), and a transfer-function evaluator without the division of the general one.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "core/mul_add.h"
#include "integrate/integrator.h"
#include "integrate/psi_integrator.h"
#include "integrate/thesis_integrator.h"
#include "render/frame/ray_accumulator.h"
#include "scene/transfer_function.h"

namespace tetcast::evffast {

// The transfer function as linear pieces with precomputed slopes, found through a uniform grid
// over [0, 1]: the same value as TransferFunction::Eval (same piece, same clamping, the later
// value at a step) up to the rounding of value + (t - t0) * slope instead of an interpolation
// weight.
class TfSampler {
 public:
  explicit TfSampler(const TransferFunction& tf) {
    const auto& p = tf.Points();
    const int n = static_cast<int>(p.size());
    constexpr double inf = std::numeric_limits<double>::infinity();
    // Piece k + 1 covers [p[k].t, p[k + 1].t); piece 0 is before the first point, piece n after the last.
    pieces_.push_back({0, n ? p[0].t : inf, n ? p[0].v : TfSample{}, {}});
    for (int k = 0; k < n; ++k) {
      Piece q{p[k].t, k + 1 < n ? p[k + 1].t : inf, p[k].v, {}};
      if (k + 1 < n && p[k + 1].t > p[k].t) {
        const double inv = 1 / (p[k + 1].t - p[k].t);
        q.slope = {(p[k + 1].v.r - p[k].v.r) * inv, (p[k + 1].v.g - p[k].v.g) * inv,
                   (p[k + 1].v.b - p[k].v.b) * inv, (p[k + 1].v.tau - p[k].v.tau) * inv};
      }
      pieces_.push_back(q);
    }
    grid_.resize(kGrid + 1);
    for (int c = 0; c <= kGrid; ++c) {
      const double t = double(c) / kGrid;
      int k = 0;
      while (pieces_[k].t_next <= t) ++k;
      grid_[c] = k;
    }
  }
  [[gnu::always_inline]] TfSample At(double t) const {
    t = TransferFunction::ClampUnit(t);  // minsd/maxsd; a NaN becomes 0
    const Piece* q = &pieces_[grid_[static_cast<int>(t * kGrid)]];
    while (q->t_next <= t) ++q;
    const double u = t - q->t0;
    return {MulAdd(u, q->slope.r, q->v.r), MulAdd(u, q->slope.g, q->v.g), MulAdd(u, q->slope.b, q->v.b),
            MulAdd(u, q->slope.tau, q->v.tau)};
  }

 private:
  struct Piece {
    double t0, t_next;  // the piece is [t0, t_next)
    TfSample v, slope;  // value at t0 and its derivative in t
  };
  static constexpr int kGrid = 1024;
  std::vector<Piece> pieces_;
  std::vector<int> grid_;
};

// exp(-x) = 2^-k exp(-r) with x = k ln2 + r, |r| <= ln2 / 2: the rounding sum kr = x log2(e) +
// 1.5 * 2^52 (k = kr - 1.5 * 2^52, and k is also kr's low mantissa bits) and exp(-r) by its
// Taylor polynomial to degree 11 (relative error < 1e-14); Horner's steps are fused
// multiply-adds on FMA builds. ExpMinus and ExpMinusNoBranch differ only in how they build 2^-k
// and cut off large x.
inline constexpr double kExpRound = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
struct ExpReduced {
  double kr;  // x log2(e) + kExpRound
  double p;   // exp(-r)
};
[[gnu::always_inline]] inline ExpReduced ExpMinusReduced(double x) {
  const double kr = MulAdd(x, 1.4426950408889634, kExpRound);
  const double k = kr - kExpRound;
  const double r = MulAdd(k, 1.9082149292705877e-10, MulAdd(k, 0.6931471803691238, -x));  // -x + k ln2, two parts
  double p = 1.0 / 39916800;
  p = MulAdd(p, r, 1.0 / 3628800);
  p = MulAdd(p, r, 1.0 / 362880);
  p = MulAdd(p, r, 1.0 / 40320);
  p = MulAdd(p, r, 1.0 / 5040);
  p = MulAdd(p, r, 1.0 / 720);
  p = MulAdd(p, r, 1.0 / 120);
  p = MulAdd(p, r, 1.0 / 24);
  p = MulAdd(p, r, 1.0 / 6);
  p = MulAdd(p, r, 0.5);
  p = MulAdd(p, r, 1.0);
  p = MulAdd(p, r, 1.0);
  return {kr, p};
}

// exp(-x) for x >= 0, inline (glibc's exp is a call and twice the instructions here), with 2^-k
// built in the exponent bits. Underflows to 0 beyond x = 700; NaN stays NaN.
[[gnu::always_inline]] inline double ExpMinus(double x) {
  if (!(x < 700)) return x == x ? 0.0 : x;
  const ExpReduced e = ExpMinusReduced(x);
  const int64_t bits = (int64_t(1023) - static_cast<int64_t>(e.kr - kExpRound)) << 52;
  double scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return e.p * scale;
}

// ExpMinus for a batch of segments: the same bits for every x < 700, a NaN for a NaN, computed
// without a branch and with 2^-k from integer arithmetic on the rounding sum's bits, so that GCC
// can vectorize a loop of it (AVX2 has no double -> int64 conversion). Past 700 the polynomial
// is computed and discarded.
[[gnu::always_inline]] inline double ExpMinusNoBranch(double x) {
  const auto [kr, p] = ExpMinusReduced(x);
  // Unsigned, so that the garbage k of a discarded x wraps instead of overflowing.
  const uint64_t ki = std::bit_cast<uint64_t>(kr) - std::bit_cast<uint64_t>(kExpRound);
  const double scale = std::bit_cast<double>((uint64_t(1023) - ki) << 52);
  const double e = p * scale;
  // 0 for 700 <= x <= +inf, else e (a NaN x gives a NaN e, as r is NaN). Decided on x's bits
  // (positive doubles order as their bits) and applied as a mask: GCC vectorizes neither a
  // floating-point comparison (it may trap) nor a select on one.
  const int64_t xi = std::bit_cast<int64_t>(x);
  const bool big = (xi >= std::bit_cast<int64_t>(700.0)) & (xi <= std::bit_cast<int64_t>(HUGE_VAL));
  const uint64_t keep = uint64_t(big) - 1;  // all ones unless big
  return std::bit_cast<double>(std::bit_cast<uint64_t>(e) & keep);
}

// How many segments a walk hands to a policy's Colors at a time (evfray_fast.cpp, Walk).
inline constexpr int kSegmentBatch = 32;

// A batch's colours, left uninitialized: SegmentColor's members start at 0, and zeroing 32 of
// them for every batch cost about 5 instructions a tet step.
struct ColorBatch {
  union {
    SegmentColor c[kSegmentBatch];
  };
  ColorBatch() {}
};

// RayAccumulator::Add, with fused multiply-adds on FMA builds. A free always-inline function, not
// a member beside Add: as a plain member it cost evfray-fast 13% more Ir on spx 128.
[[gnu::always_inline]] inline void Composite(RayAccumulator& acc, const SegmentColor& s) {
  const double w = 1 - acc.a;
  acc.r = MulAdd(w, s.r, acc.r);
  acc.g = MulAdd(w, s.g, acc.g);
  acc.b = MulAdd(w, s.b, acc.b);
  acc.a = MulAdd(w, s.a, acc.a);
}

// Segment policies: Sample is what is kept of a segment end. Forced inline: GCC otherwise calls
// PsiSegment::Segment out of line (about 35 instructions a step more on blunt; the frame time
// did not change measurably either way, docs/performance.md).
struct ThesisSegment {
  using Sample = TfSample;
  TfSampler tf;
  [[gnu::always_inline]] Sample At(double t) const { return tf.At(t); }
  [[gnu::always_inline]] SegmentColor Segment(const Sample& f, const Sample& b, double len) const {
    const double x = 0.5 * (f.tau + b.tau) * len;
    const double alpha = 1 - ExpMinus(x);  // alpha's absolute error stays ~1e-16, plenty for colour
    const double h = 0.5 * alpha;
    return {(f.r + b.r) * h, (f.g + b.g) * h, (f.b + b.b) * h, alpha};
  }
  // Segment for a batch, in passes as PsiSegment::Colors does (the exp pass is vectorized).
  template <typename T>
  [[gnu::always_inline]] void Colors(Sample& in, const T* t, const double* len, int n, SegmentColor* out) const {
    Sample s[kSegmentBatch + 1];
    double zeta[kSegmentBatch];
    s[0] = in;
    for (int i = 0; i < n; ++i) s[i + 1] = At(double(t[i]));
    in = s[n];
    for (int i = 0; i < n; ++i) zeta[i] = 0.5 * (s[i].tau + s[i + 1].tau) * len[i];
    for (int i = 0; i < n; ++i) zeta[i] = ExpMinusNoBranch(zeta[i]);
    for (int i = 0; i < n; ++i) {
      const double alpha = 1 - zeta[i];
      const double h = 0.5 * alpha;
      const Sample &f = s[i], &b = s[i + 1];
      out[i] = {(f.r + b.r) * h, (f.g + b.g) * h, (f.b + b.b) * h, alpha};
    }
  }
};

struct PsiSegment {
  using Sample = TfSample;
  TfSampler tf;
  const PsiTable* table;
  bool nearest;
  [[gnu::always_inline]] Sample At(double t) const { return tf.At(t); }
  [[gnu::always_inline]] SegmentColor Segment(const Sample& f, const Sample& b, double len) const {
    const double df = f.tau * len, db = b.tau * len;
    const double zeta = ExpMinus(0.5 * (df + db));
    const double alpha = 1 - zeta;
    if (!(alpha > 0)) return {};
    // gamma = d / (1 + d) of both ends with one division. Past 1e308 the product overflows: a
    // thin end's gamma then comes out 0 instead of d / (1 + d), which the table cannot tell apart
    // (the other end is opaque), and an opaque end's is NaN, which the table reads as 1.
    const double pf = 1 + df, pb = 1 + db, inv = 1 / (pf * pb);
    const double gf = df * pb * inv, gb = db * pf * inv;
    const double psi = nearest ? table->Nearest(gf, gb) : table->Bilinear(gf, gb);
    const double wf = 1 - psi, wb = psi - zeta;
    return {MulAdd(f.r, wf, b.r * wb), MulAdd(f.g, wf, b.g * wb), MulAdd(f.b, wf, b.b * wb), alpha};
  }
  // The colours of n <= kSegmentBatch consecutive segments of one ray (the first enters with
  // sample `in`, segment i leaves at scalar t[i] after len[i]), Segment's arithmetic for each,
  // in passes over the batch: the segments are independent, so the exp's chain of 11 fused
  // multiply-adds of one overlaps the others' (and GCC vectorizes the exp and gamma passes),
  // where segment by segment the reorder window held about two. `in` becomes the last exit.
  template <typename T>
  [[gnu::always_inline]] void Colors(Sample& in, const T* t, const double* len, int n, SegmentColor* out) const {
    Sample s[kSegmentBatch + 1];
    double df[kSegmentBatch], db[kSegmentBatch], zeta[kSegmentBatch], gf[kSegmentBatch], gb[kSegmentBatch];
    s[0] = in;
    for (int i = 0; i < n; ++i) s[i + 1] = At(double(t[i]));
    in = s[n];
    for (int i = 0; i < n; ++i) df[i] = s[i].tau * len[i], db[i] = s[i + 1].tau * len[i];
    for (int i = 0; i < n; ++i) zeta[i] = ExpMinusNoBranch(0.5 * (df[i] + db[i]));
    for (int i = 0; i < n; ++i) {
      const double pf = 1 + df[i], pb = 1 + db[i], inv = 1 / (pf * pb);
      gf[i] = df[i] * pb * inv, gb[i] = db[i] * pf * inv;
    }
    double psi[kSegmentBatch];
    if (nearest) {
      // PsiTable::Nearest in two passes: the cells (vectorized), then the reads.
      int cell[kSegmentBatch];
      for (int i = 0; i < n; ++i) cell[i] = table->NearestCell(gf[i], gb[i]);
      for (int i = 0; i < n; ++i) psi[i] = table->At(cell[i]);
    } else {
      for (int i = 0; i < n; ++i) psi[i] = table->Bilinear(gf[i], gb[i]);
    }
    for (int i = 0; i < n; ++i) {
      const double alpha = 1 - zeta[i];
      if (!(alpha > 0)) {
        out[i] = {};
        continue;
      }
      const double wf = 1 - psi[i], wb = psi[i] - zeta[i];
      const Sample &f = s[i], &b = s[i + 1];
      out[i] = {MulAdd(f.r, wf, b.r * wb), MulAdd(f.g, wf, b.g * wb), MulAdd(f.b, wf, b.b * wb), alpha};
    }
  }
};

// Anything else (linear; psi split at control points; the ablation's virtual call): the
// Integrator interface, two transfer-function lookups per segment inside it.
struct VirtualSegment {
  struct Sample {
    double t;
  };
  const Integrator* integ;
  Sample At(double t) const { return {t}; }
  SegmentColor Segment(const Sample& f, const Sample& b, double len) const { return integ->Segment(f.t, b.t, len); }
  template <typename T>
  void Colors(Sample& in, const T* t, const double* len, int n, SegmentColor* out) const {
    for (int i = 0; i < n; ++i) {
      const Sample s = At(double(t[i]));
      out[i] = Segment(in, s, len[i]);
      in = s;
    }
  }
};

}  // namespace tetcast::evffast
