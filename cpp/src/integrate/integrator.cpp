#include "integrate/integrator.h"

#include "core/error.h"
#include "integrate/linear_integrator.h"
#include "integrate/psi_integrator.h"
#include "integrate/thesis_integrator.h"

namespace tetcast {

std::unique_ptr<Integrator> MakeIntegrator(const IntegratorSpec& spec, const TransferFunction& tf,
                                           const std::string& context) {
  if (spec.name == "thesis") return std::make_unique<ThesisIntegrator>(tf);
  if (spec.name == "linear") return std::make_unique<LinearIntegrator>(tf);
  if (spec.name == "psi") {
    if (spec.psi_table_size < 2 || spec.psi_table_size > 4096)
      throw InputError(context, "integrator", "psi table size must be in [2, 4096]");
    return std::make_unique<PsiIntegrator>(tf, spec);
  }
  throw InputError(context, "integrator", "unknown integrator '" + spec.name + "'; known: thesis, linear, psi");
}

}  // namespace tetcast
