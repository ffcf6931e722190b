#include "partition/metis_partition.h"

#include <metis.h>

#include <limits>
#include <stdexcept>

#include "core/error.h"
#include "mesh/topology.h"

namespace tetcast {

TetPartition PartitionTets(const Mesh& mesh, int parts) {
  if (parts < 1) throw InputError(mesh.source, "--parts", "must be at least 1, not " + std::to_string(parts));
  if (mesh.NumHexes() > 0) throw RefusedError(mesh.source + ": meshes with hexahedra are not partitioned");
  if (static_cast<std::size_t>(parts) > mesh.NumTets())
    throw InputError(mesh.source, "--parts", std::to_string(parts) + " parts, but the mesh has only " +
                                                 std::to_string(mesh.NumTets()) + " tets: use at most that many");
  if (mesh.NumTets() > static_cast<std::size_t>(std::numeric_limits<idx_t>::max()) / 4)
    throw RefusedError(mesh.source + ": too many tets for METIS's 32-bit indices");
  TetPartition out;
  out.partitioner = "METIS " + std::to_string(METIS_VER_MAJOR) + "." + std::to_string(METIS_VER_MINOR) + "." +
                    std::to_string(METIS_VER_SUBMINOR) + " PartGraphKway on the tets' dual graph, seed 1";
  out.part_of_tet.assign(mesh.NumTets(), 0);
  const std::vector<std::array<int32_t, 4>> neighbours = BuildNeighbours(mesh);
  if (parts == 1) return out;  // METIS is not asked for one part

  std::vector<idx_t> xadj(mesh.NumTets() + 1, 0), adjncy;
  adjncy.reserve(mesh.NumTets() * 4);
  for (std::size_t t = 0; t < mesh.NumTets(); ++t) {
    for (const int32_t n : neighbours[t])
      if (n != kNoCell) adjncy.push_back(static_cast<idx_t>(n));
    xadj[t + 1] = static_cast<idx_t>(adjncy.size());
  }
  idx_t vertices = static_cast<idx_t>(mesh.NumTets()), constraints = 1, nparts = parts, cut = 0;
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_SEED] = 1;
  options[METIS_OPTION_NUMBERING] = 0;
  std::vector<idx_t> part(mesh.NumTets(), 0);
  const int status = METIS_PartGraphKway(&vertices, &constraints, xadj.data(), adjncy.data(), nullptr, nullptr,
                                         nullptr, &nparts, nullptr, nullptr, options, &cut, part.data());
  if (status != METIS_OK)
    throw std::runtime_error("METIS_PartGraphKway failed on " + mesh.source + " (status " + std::to_string(status) + ")");
  for (std::size_t t = 0; t < part.size(); ++t) out.part_of_tet[t] = static_cast<int32_t>(part[t]);
  out.cut_faces = static_cast<uint64_t>(cut);
  return out;
}

}  // namespace tetcast
