#include "render/frame/mixed_cells.h"

#include <string>

namespace tetcast {

MixedTopology BuildMixedTopology(const Mesh& mesh, bool use_sets, const std::string& algorithm) {
  // A neighbour code is the cell number shifted by 4 bits, and facet keys count 12 per hex.
  if (mesh.NumCells() >= (std::size_t{1} << 28) || 4 * mesh.NumTets() + 12 * mesh.NumHexes() >= UINT32_MAX)
    throw RefusedError(algorithm + ": meshes of 2^28 cells or more are not supported");
  MixedTopology topo;
  const auto nt = static_cast<uint32_t>(mesh.NumTets());
  topo.num_tets = nt;
  topo.num_keys = static_cast<uint32_t>(4 * mesh.NumTets() + 12 * mesh.NumHexes());

  if (nt > 0) {
    const auto nb = BuildNeighbours(mesh);
    topo.tet_nb.resize(nt);
    for (uint32_t t = 0; t < nt; ++t)
      for (int f = 0; f < 4; ++f) {
        const int32_t n = nb[t][f];
        uint32_t code = kNoFacet;
        if (n != kNoCell)
          for (int j = 0; j < 4; ++j)
            if (nb[n][j] == static_cast<int32_t>(t)) code = (static_cast<uint32_t>(n) << 4) | static_cast<uint32_t>(j);
        topo.tet_nb[t][f] = code;
      }
  }
  if (!mesh.hexes.empty()) {
    const QuadTable quads = BuildQuadTable(mesh);
    topo.hex_nb.resize(mesh.NumHexes());
    for (uint32_t h = 0; h < mesh.NumHexes(); ++h)
      for (int q = 0; q < kHexQuads; ++q) {
        const uint32_t id = quads.hex_faces[h][q];
        const auto& cells = quads.cells[id];
        uint32_t code = kNoFacet;
        if (cells[1] != kNoCell) {
          const uint32_t other = static_cast<uint32_t>(cells[0]) == nt + h ? cells[1] : cells[0];
          const uint32_t oh = other - nt;
          int oq = 0;
          while (quads.hex_faces[oh][oq] != id) ++oq;
          // Which half of the neighbour's quad is our half 0: the one with the same vertices.
          const auto ours = SortedIds(QuadHalf(HexQuad(mesh.hexes[h], q), 0));
          const auto theirs = SortedIds(QuadHalf(HexQuad(mesh.hexes[oh], oq), 0));
          code = (other << 4) | static_cast<uint32_t>(2 * oq + (ours == theirs ? 0 : 1));
        }
        topo.hex_nb[h][q] = code;
      }
  }
  for (uint32_t c = 0; c < mesh.NumCells(); ++c)
    for (int f = 0; f < topo.NumFacets(c); ++f)
      if (topo.AcrossKey(c, f) == kNoFacet) topo.boundary.push_back(topo.Key(c, f));
  topo.boundary.shrink_to_fit();
  if (use_sets) topo.use_sets = BuildUseSets(mesh);
  return topo;
}

}  // namespace tetcast
