// The thesis's integrator (eq. 2.2 to 2.5): colour and extinction averaged over the two ends.
#pragma once

#include <cmath>

#include "integrate/integrator.h"

namespace tetcast {

class ThesisIntegrator final : public Integrator {
 public:
  explicit ThesisIntegrator(const TransferFunction& tf) : tf_(tf) {}
  const char* Name() const override { return "thesis"; }
  SegmentColor Segment(double t_front, double t_back, double length) const override {
    return Combine(tf_.Eval(t_front), tf_.Eval(t_back), length);
  }
  // The segment from the transfer function's values at its two ends (for renderers that reuse a
  // segment's back value as the next segment's front value).
  static SegmentColor Combine(const TfSample& f, const TfSample& b, double length) {
    const double alpha = -std::expm1(-0.5 * (f.tau + b.tau) * length);
    return {0.5 * (f.r + b.r) * alpha, 0.5 * (f.g + b.g) * alpha, 0.5 * (f.b + b.b) * alpha, alpha};
  }
  const TransferFunction& Tf() const { return tf_; }
  EndForm Form() const override { return EndForm::kThesis; }

 private:
  const TransferFunction& tf_;
};

}  // namespace tetcast
