// One ray's segments integrated in depth order, for the renderers' inner loops.
//
// A ray's walk integrates segment after segment, each starting where the last one ended, so the
// transfer function's value at a segment's entry is the one just computed for the previous
// segment's exit. Through the Integrator interface every segment costs a virtual call and two
// transfer-function evaluations; for the integrators whose segment depends only on the values at
// its two ends (thesis; psi without splitting at control points) the chain calls their formula
// directly and evaluates each end once, as the authors' code does. The colours are bit for bit
// those of Integrator::Segment: the same evaluation and the same formula, only fewer calls.
// Any other integrator (linear, split psi) goes through the interface unchanged.
#pragma once

#include <limits>

#include "integrate/integrator.h"
#include "integrate/psi_integrator.h"
#include "integrate/thesis_integrator.h"

namespace tetcast {

//
// kInlineEnds: each end's value is looked up first among the transfer function's flat cells
// (TransferFunction::EvalFlatCellsFirst, inline; the same bits as Eval) and the psi formula is
// inlined (PsiIntegrator::CombineInline). EVF-Ray's walk uses it; the other renderers keep the
// plain chain (SegmentChain), whose code it leaves as it was.
template <bool kInlineEnds = false>
class BasicSegmentChain {
 public:
  explicit BasicSegmentChain(const Integrator& integrator) : integrator_(integrator), form_(integrator.Form()) {
    if (form_ == Integrator::EndForm::kThesis) tf_ = &static_cast<const ThesisIntegrator&>(integrator).Tf();
    if (form_ == Integrator::EndForm::kPsi) {
      psi_ = &static_cast<const PsiIntegrator&>(integrator);
      tf_ = &psi_->Tf();
    }
  }

  // The segment from normalised scalar t_front to t_back, `length` length units long; what
  // Integrator::Segment returns for the same arguments.
  [[gnu::always_inline]] SegmentColor Segment(double t_front, double t_back, double length) {
    switch (form_) {
      case Integrator::EndForm::kThesis: {
        const TfSample f = Front(t_front);
        return ThesisIntegrator::Combine(f, Back(t_back), length);
      }
      case Integrator::EndForm::kPsi: {
        const TfSample f = Front(t_front);
        if constexpr (kInlineEnds) return psi_->CombineInline(f, Back(t_back), length);
        return psi_->Combine(f, Back(t_back), length);
      }
      case Integrator::EndForm::kNone:
        break;
    }
    return integrator_.Segment(t_front, t_back, length);
  }

 private:
  // The value at the entry: the last exit's when the walk continues from it, else the last
  // entry's when a walk restarts from the same point (Teste's pinned runs), else evaluated.
  // Exact equality: walks hand scalars on unchanged; a NaN never matches and is evaluated.
  [[gnu::always_inline]] TfSample Front(double t) {
    if (t == back_t_) return back_;
    if (t != front_t_) front_t_ = t, front_ = EvalTf(t);
    return front_;
  }
  [[gnu::always_inline]] const TfSample& Back(double t) {
    back_t_ = t;
    back_ = EvalTf(t);
    return back_;
  }
  [[gnu::always_inline]] TfSample EvalTf(double t) const {
    if constexpr (kInlineEnds) return tf_->EvalFlatCellsFirst(t);
    return tf_->Eval(t);
  }

  const Integrator& integrator_;
  Integrator::EndForm form_;
  const TransferFunction* tf_ = nullptr;
  const PsiIntegrator* psi_ = nullptr;
  double back_t_ = std::numeric_limits<double>::quiet_NaN(), front_t_ = back_t_;
  TfSample back_{}, front_{};
};

using SegmentChain = BasicSegmentChain<>;

}  // namespace tetcast
