// Which ray-segment integrator a scene asks for and with what settings (the integrators
// themselves are in integrate/integrator.h). A scene file names one; the scene layer checks the
// name when it reads the file, before anything is built.
#pragma once

#include <string>
#include <vector>

namespace tetcast {

struct IntegratorSpec {
  std::string name = "thesis";  // thesis | linear | psi
  int psi_table_size = 512;
  bool psi_nearest = false;        // nearest-entry lookup (as the authors' code) instead of bilinear
  bool psi_split_at_breakpoints = false;
};

// The names a spec may give, in the order messages list them.
inline std::vector<std::string> IntegratorNames() { return {"thesis", "linear", "psi"}; }

}  // namespace tetcast
