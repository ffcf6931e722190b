// The refusal of the renderers whose method is tetrahedral by design (EVF-Ray's opposite-vertex
// exit test, Bunyk's per-tet face lists) when a mesh has hexahedra: a clear message naming the
// mesh and the ways out, instead of an image that silently leaves the hexes out.
#pragma once

#include <string>

#include "core/error.h"
#include "mesh/mesh.h"

namespace tetcast {

inline void RefuseHexahedra(const Mesh& mesh, const std::string& algorithm, const std::string& why) {
  if (mesh.hexes.empty()) return;
  const std::string name = mesh.source.empty() ? std::string("(unnamed mesh)") : mesh.source;
  throw RefusedError(algorithm + ": mesh '" + name + "' has " + std::to_string(mesh.NumHexes()) +
                     " hexahedra, and " + why +
                     ". Render it with meray, emeray, vfray, zsweep or reference, or split it into tets: "
                     "`tetcast mesh convert " + name + " --split-hexes -o OUT.tcm` (12 tets around each hex's "
                     "centre), or for a PLOT3D grid `tetcast mesh plot3d GRID Q --cells tets` (the thesis's "
                     "5 tets per hex)");
}

}  // namespace tetcast
