// Partial pre-integration (Moreland and Angel 2004): colour and extinction taken linear between
// the segment's two ends, and the exponential integral Psi read from a table indexed by
// gamma = tau l / (1 + tau l) of each end. The table does not depend on the transfer function.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "integrate/integrator.h"

namespace tetcast {

class PsiTable {
 public:
  explicit PsiTable(int size);
  // Psi at (gamma_front, gamma_back), both in [0, 1]. A NaN gamma reads as 1: it comes from
  // d / (1 + d) with d infinite, an infinitely thick end (and std::clamp would keep it, to index
  // the table with INT_MIN).
  static double ClampGamma(double g) { return std::max(0.0, std::min(1.0, g)); }
  double Bilinear(double gf, double gb) const {
    const double x = ClampGamma(gf) * (n_ - 1), y = ClampGamma(gb) * (n_ - 1);
    const int i = std::min(static_cast<int>(x), n_ - 2), j = std::min(static_cast<int>(y), n_ - 2);
    const double u = x - i, v = y - j;
    const float* r0 = &table_[static_cast<std::size_t>(i) * n_ + j];
    const float* r1 = r0 + n_;
    return (1 - u) * ((1 - v) * r0[0] + v * r0[1]) + u * ((1 - v) * r1[0] + v * r1[1]);
  }
  double Nearest(double gf, double gb) const { return At(NearestCell(gf, gb)); }
  // Nearest's entry as a row-major cell i * size() + j, for callers that compute the cells of
  // many lookups first (sizes are at most 4096, so a cell fits an int). Round to nearest: the
  // clamped arguments are >= 0, so adding 0.5 and truncating does it.
  int NearestCell(double gf, double gb) const {
    const int i = static_cast<int>(ClampGamma(gf) * (n_ - 1) + 0.5);
    const int j = static_cast<int>(ClampGamma(gb) * (n_ - 1) + 0.5);
    return i * n_ + j;
  }
  float At(int cell) const { return table_[static_cast<std::size_t>(cell)]; }
  int size() const { return n_; }
  std::size_t Bytes() const { return table_.size() * sizeof(float); }

 private:
  int n_;
  std::vector<float> table_;  // row gf, column gb; float as in the authors' and VTK's tables
};

// The table of a given size, built once per process and shared (it does not depend on the
// transfer function, and building a 512 x 512 table takes a noticeable fraction of a second).
const PsiTable& SharedPsiTable(int size);

class PsiIntegrator final : public Integrator {
 public:
  PsiIntegrator(const TransferFunction& tf, const IntegratorSpec& spec);
  const char* Name() const override { return "psi"; }
  SegmentColor Segment(double t_front, double t_back, double length) const override;
  std::size_t Bytes() const override { return table_.Bytes(); }
  // One linear piece from the transfer function's values at its ends (public for renderers that
  // reuse a segment's back value as the next front value; valid when !SplitsAtBreakpoints()).
  // Out of line, as GCC compiled it before CombineInline existed: over a body that is only a call
  // to an always-inline function it inlined it into Bunyk's walk (+0.5% in the gate, though the
  // gate's scenes use the thesis integrator).
  [[gnu::noinline]] SegmentColor Combine(const TfSample& f, const TfSample& b, double length) const {
    return CombineInline(f, b, length);
  }
  // The same, forced inline (BasicSegmentChain<true>, EVF-Ray's walk): out of line, a fifth of
  // the call was overhead (saved registers, the colour returned through memory).
  [[gnu::always_inline]] SegmentColor CombineInline(const TfSample& f, const TfSample& b, double length) const {
    const double df = f.tau * length, db = b.tau * length;
    const double alpha = -std::expm1(-0.5 * (df + db));
    if (!(alpha > 0)) return {};
    const double gf = df / (1 + df), gb = db / (1 + db);
    const double psi = nearest_ ? table_.Nearest(gf, gb) : table_.Bilinear(gf, gb);
    const double zeta = 1 - alpha;
    const double wf = 1 - psi, wb = psi - zeta;
    return {f.r * wf + b.r * wb, f.g * wf + b.g * wb, f.b * wf + b.b * wb, alpha};
  }
  bool SplitsAtBreakpoints() const { return split_; }
  const TransferFunction& Tf() const { return tf_; }
  EndForm Form() const override { return split_ ? EndForm::kNone : EndForm::kPsi; }

 private:
  const TransferFunction& tf_;
  const PsiTable& table_;
  bool nearest_;
  bool split_;
};

}  // namespace tetcast
