// The mesh object the module hands to Python: the core's Mesh with what was learned making it.
#pragma once

#include <string>

#include "mesh/mesh.h"
#include "mesh/validate.h"

namespace tetcast::python {

struct BoundMesh {
  Mesh mesh;
  ValidationReport report;  // for info()
  std::string sha256;       // the file's, as the CLI records it; for arrays, of the cells' bytes
  std::string path;         // the file it was read from; empty for arrays
};

}  // namespace tetcast::python
