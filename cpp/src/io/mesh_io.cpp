#include "io/mesh_io.h"

#include <algorithm>
#include <cctype>

#include "core/error.h"
#include "io/binary_mesh.h"
#include "io/file_bytes.h"
#include "io/vtk_legacy.h"
#include "mesh/synth.h"

namespace tetcast {
namespace {

std::string LowerExtension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

}  // namespace

namespace {

Mesh ReadAnyFormat(const std::string& path, const LoadOptions& options) {
  if (path.rfind("synth:", 0) == 0) return MakeSynthMesh(path.substr(6));
  // Opening first means a missing file or a directory is reported as such, not as an unknown
  // format; the first bytes then identify the formats that carry a magic, whatever the name.
  const std::string head = ReadFilePrefix(path, 64);
  if (LooksLikeBinaryMesh(path)) return ReadBinaryMesh(path);
  const std::string ext = LowerExtension(path);
  if (ext == "vtk" || head.rfind("# vtk DataFile", 0) == 0) return ReadVtkLegacy(path, options.scalar);
  if (ext == "off" || ext == "toff") return ReadOff(path, options.index_base);
  if (ext == "tcm") return ReadBinaryMesh(path);  // reports the bad magic
  throw InputError(path, "", "unknown mesh format (expected .off, .vtk or .tcm; PLOT3D grids are "
                             "converted with 'tetcast mesh plot3d')");
}

}  // namespace

Mesh LoadMesh(const std::string& path, const LoadOptions& options, ValidationReport* report) {
  Mesh mesh = ReadAnyFormat(path, options);
  if (mesh.source.empty()) mesh.source = path;
  ValidateForRendering(mesh, report);
  return mesh;
}

void ValidateForRendering(Mesh& mesh, ValidationReport* report) {
  // Readers accept an empty mesh (it is well-formed), but every command would then work on
  // nothing: almost surely a wrong file, e.g. a VTK surface written with zero cells.
  if (mesh.tets.empty() && mesh.hexes.empty())
    throw InputError(mesh.source, "", "has no tetrahedra and no hexahedra (" + std::to_string(mesh.points.size()) +
                                          " vertices); there is nothing to render");
  const ValidationReport r = ValidateAndOrient(mesh);
  if (report) *report = r;
}

void SaveMesh(const Mesh& mesh, const std::string& path) {
  const std::string ext = LowerExtension(path);
  if (ext == "off") return WriteOff(mesh, path);
  if (ext == "tcm") return WriteBinaryMesh(mesh, path);
  if (ext == "vtk") return WriteVtkLegacy(mesh, path);
  throw InputError(path, "", "unknown output format (use .off, .tcm or .vtk)");
}

}  // namespace tetcast
