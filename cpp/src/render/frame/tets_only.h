// The refusal of the renderers whose method is tetrahedral by design (EVF-Ray's opposite-vertex
// exit test, Bunyk's per-tet face lists) when a mesh has hexahedra: a clear message naming the
// mesh and the ways out, instead of an image that silently leaves the hexes out.
#pragma once

#include <string>
#include <vector>

#include "core/error.h"
#include "mesh/mesh.h"
#include "render/frame/registry.h"

namespace tetcast {

// "a, b or c": the registered renderers that render hexahedra.
inline std::string HexCapableRenderers() {
  std::vector<std::string> names;
  for (const RendererInfo& r : Renderers())
    if (r.renders_hexahedra) names.push_back(r.name);
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i)
    list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return list;
}

inline void RefuseHexahedra(const Mesh& mesh, const std::string& algorithm, const std::string& why) {
  if (mesh.hexes.empty()) return;
  const std::string name = mesh.source.empty() ? std::string("(unnamed mesh)") : mesh.source;
  throw RefusedError(algorithm + ": mesh '" + name + "' has " + std::to_string(mesh.NumHexes()) +
                     " hexahedra, and " + why +
                     ". Render it with " + HexCapableRenderers() + ", or split it into tets: "
                     "`tetcast mesh convert " + name + " --split-hexes -o OUT.tcm` (12 tets around each hex's "
                     "centre), or for a PLOT3D grid `tetcast mesh plot3d GRID Q --cells tets` (the thesis's "
                     "5 tets per hex)");
}

}  // namespace tetcast
