#include "partition/mesh_part.h"

#include <limits>
#include <stdexcept>

#include "core/error.h"
#include "mesh/topology.h"

namespace tetcast {

std::vector<MeshPart> SplitMesh(const Mesh& mesh, const std::vector<int32_t>& part_of_tet, int parts) {
  if (parts < 1) throw std::logic_error("SplitMesh: parts < 1");
  if (part_of_tet.size() != mesh.NumTets()) throw std::logic_error("SplitMesh: one part per tet expected");
  if (mesh.NumHexes() > 0) throw RefusedError(mesh.source + ": meshes with hexahedra are not partitioned");
  const std::vector<std::array<int32_t, 4>> neighbours = BuildNeighbours(mesh);
  std::vector<MeshPart> out(static_cast<std::size_t>(parts));
  for (int p = 0; p < parts; ++p) {
    out[p].index = static_cast<uint32_t>(p), out[p].parts = static_cast<uint32_t>(parts);
    out[p].mesh.scalar_name = mesh.scalar_name;
  }
  constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
  for (std::size_t t = 0; t < mesh.NumTets(); ++t) {
    const int32_t p = part_of_tet[t];
    if (p < 0 || p >= parts) throw std::logic_error("SplitMesh: part index out of range");
    out[p].global_tets.push_back(static_cast<uint32_t>(t));
  }
  // Local vertex numbers in increasing global order: mark each part's vertices, then number them.
  std::vector<uint32_t> local(mesh.NumVertices(), kNone);
  for (MeshPart& part : out) {
    if (part.global_tets.empty())
      throw RefusedError(mesh.source + ": part " + std::to_string(part.index) + " of " + std::to_string(parts) +
                         " is empty: the partitioner could not give every part a tet; use fewer parts");
    std::vector<char> used(mesh.NumVertices(), 0);
    for (const uint32_t t : part.global_tets)
      for (const uint32_t v : mesh.tets[t]) used[v] = 1;
    for (std::size_t v = 0; v < used.size(); ++v)
      if (used[v]) {
        local[v] = static_cast<uint32_t>(part.global_vertices.size());
        part.global_vertices.push_back(static_cast<uint32_t>(v));
        part.mesh.points.push_back(mesh.points[v]);
        part.mesh.scalars.push_back(mesh.scalars[v]);
      }
    for (std::size_t lt = 0; lt < part.global_tets.size(); ++lt) {
      const uint32_t t = part.global_tets[lt];
      const Tet& g = mesh.tets[t];
      part.mesh.tets.push_back({local[g[0]], local[g[1]], local[g[2]], local[g[3]]});
      for (uint32_t f = 0; f < 4; ++f) {
        const int32_t n = neighbours[t][f];
        if (n != kNoCell && part_of_tet[static_cast<std::size_t>(n)] != static_cast<int32_t>(part.index))
          part.interfaces.push_back({static_cast<uint32_t>(lt), f, static_cast<uint32_t>(part_of_tet[n])});
      }
    }
  }
  return out;
}

}  // namespace tetcast
