// VTK legacy ASCII unstructured grids (file versions 2.0 to 5.1) holding tetrahedra and hexahedra.
//
// The point scalar is the first SCALARS array of POINT_DATA, or the one named by `scalar_name`;
// failing that, a 1-component POINT_DATA FIELD array (first, or named) is used.
// Cells other than tetrahedra (VTK type 10) and hexahedra (type 12, VTK's vertex order is
// tetcast's) are rejected with the type named.
//
// WriteVtkLegacy writes the same format (ASCII, file version 4.2: what VTK's own reader and
// ParaView read, and what this reader reads back), so that VTK-based peers render tetcast's meshes.
#pragma once

#include <string>

#include "mesh/mesh.h"

namespace tetcast {

Mesh ReadVtkLegacy(const std::string& path, const std::string& scalar_name = "");
Mesh ParseVtkLegacy(const std::string& text, const std::string& name,
                    const std::string& scalar_name = "");

// Points with round-trip precision, tets (type 10) then hexes (type 12), the scalar as a
// SCALARS array named by the mesh's scalar name. Written atomically: no file under `path` on failure.
void WriteVtkLegacy(const Mesh& mesh, const std::string& path);

}  // namespace tetcast
