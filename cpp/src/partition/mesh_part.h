// One part of a tetrahedral mesh divided between processes (tetcast-mpi's mesh-parts division,
// docs/cluster.md): a mesh of its own, with what the part needs to know of the whole.
//
// The part's mesh holds its tets and the vertices they use, numbered locally. A face it shares
// with another part (a partition interface) has one tet in the part, so in the part's own mesh it
// is a boundary face like the mesh's: a renderer given the part needs no notion of interfaces. A
// ray leaving the part through one ends its run there, and the part behind begins another run at
// the same face, which faces the eye from that side; the runs of a pixel are composited by depth
// on the process that owns the pixel. The interfaces are listed all the same (which local face,
// which neighbouring part), with the global ids of the part's vertices and tets, so that a part
// can be traced back to the source mesh and its interfaces checked without it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mesh/mesh.h"

namespace tetcast {

struct InterfaceFace {
  uint32_t tet;             // local tet
  uint32_t face;            // its local face (opposite local vertex `face`, mesh/topology.h)
  uint32_t neighbour_part;  // the part holding the tet on the other side
};

struct MeshPart {
  uint32_t index = 0, parts = 1;
  Mesh mesh;
  std::vector<uint32_t> global_vertices;  // per local vertex: its index in the source mesh
  std::vector<uint32_t> global_tets;      // per local tet: its index in the source mesh
  std::vector<InterfaceFace> interfaces;  // ordered by local tet, then face
};

// Splits `mesh` by part_of_tet (one part index in [0, parts) per tet). Local tets keep the source
// order, local vertices the order of their global ids. Throws RefusedError if a part is empty.
std::vector<MeshPart> SplitMesh(const Mesh& mesh, const std::vector<int32_t>& part_of_tet, int parts);

}  // namespace tetcast
