// Loading and saving meshes in any supported format, chosen by content and file extension.
#pragma once

#include <string>

#include "io/off_io.h"
#include "mesh/mesh.h"
#include "mesh/validate.h"

namespace tetcast {

struct LoadOptions {
  IndexBase index_base = IndexBase::kAuto;  // OFF only
  std::string scalar;                       // VTK array name; empty = first
};

// OFF (.off), VTK legacy (.vtk), tetcast binary (.tcm, detected by its magic), or "synth:NAME".
// The mesh is validated and oriented (ValidateAndOrient); its report goes to `report` if given.
// A mesh without cells is an InputError.
Mesh LoadMesh(const std::string& path, const LoadOptions& options = {},
              ValidationReport* report = nullptr);
// What LoadMesh does to a mesh once read, for a mesh made elsewhere (the Python package's arrays):
// a mesh without cells is an InputError naming mesh.source; then ValidateAndOrient.
void ValidateForRendering(Mesh& mesh, ValidationReport* report = nullptr);
// .off or .tcm by extension.
void SaveMesh(const Mesh& mesh, const std::string& path);

}  // namespace tetcast
