// The tets of a mesh divided into parts with METIS (built only where METIS is found: CMake's
// TETCAST_HAVE_METIS; Debian libmetis-dev).
//
// METIS partitions the mesh's dual graph: one vertex per tet, one edge per face two tets share,
// into parts of about equal tet counts with few shared faces (the partition interfaces, where a
// ray's run ends on one process and begins on another). A fixed seed makes the partition the same
// on every run.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mesh/mesh.h"

namespace tetcast {

struct TetPartition {
  std::vector<int32_t> part_of_tet;
  uint64_t cut_faces = 0;  // faces between tets of different parts
  std::string partitioner;  // what made it, for the manifest
};

// InputError for parts < 1 or more parts than tets (naming mesh.source); RefusedError for hexes.
TetPartition PartitionTets(const Mesh& mesh, int parts);

}  // namespace tetcast
