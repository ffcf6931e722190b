// What `tetcast info --json` prints about a mesh (and the Python package's Mesh.info()): counts,
// bounds, scalar range, validation warnings and the bytes of every structure a renderer may build.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "mesh/mesh.h"
#include "mesh/validate.h"

namespace tetcast {

// `report` is what ValidateAndOrient returned for `mesh`; `path` is the "file" entry.
nlohmann::json MeshInfoJson(const Mesh& mesh, const ValidationReport& report, const std::string& path);

}  // namespace tetcast
