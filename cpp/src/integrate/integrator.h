// Ray-segment integrators: the colour and opacity one segment inside one cell adds to a ray.
//
// One model for all of them: along the ray the medium emits C(s) tau(s) and absorbs tau(s)
// (tau: extinction per length unit), with the scalar s linear along a segment, and C, tau given
// by the transfer function. Integrators differ only in how they approximate that integral:
//   thesis  C and tau averaged over the two ends (thesis eq. 2.2 to 2.5): cheap, approximate;
//   linear  exact for piecewise-linear C and tau: the segment is split where the transfer function
//           has control points and each piece is integrated exactly (to double precision);
//   psi     partial pre-integration (Moreland and Angel 2004): C and tau linear between the two
//           ends, the exponential integral read from a Psi(gamma_front, gamma_back) table.
// Every integrator returns premultiplied colour, composited front to back by the caller.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "scene/integrator_spec.h"
#include "scene/transfer_function.h"

namespace tetcast {

struct SegmentColor {
  double r = 0, g = 0, b = 0, a = 0;  // premultiplied by a
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual const char* Name() const = 0;
  // A segment of `length` length units from normalised scalar t_front (the end nearer the eye)
  // to t_back.
  virtual SegmentColor Segment(double t_front, double t_back, double length) const = 0;
  // Bytes of tables the integrator holds (the Psi table).
  virtual std::size_t Bytes() const { return 0; }
  // Whether a segment is a function of the transfer function's values at its two ends only, and
  // of which formula: then a ray's consecutive segments can share the end between them and skip
  // the virtual call (SegmentChain, integrate/segment_chain.h).
  enum class EndForm { kNone, kThesis, kPsi };
  virtual EndForm Form() const { return EndForm::kNone; }
};

// Throws InputError (naming `context`) for an unknown name or a bad table size.
std::unique_ptr<Integrator> MakeIntegrator(const IntegratorSpec& spec, const TransferFunction& tf,
                                           const std::string& context);

}  // namespace tetcast
