// The view-independent data of `evfray-fast` (beyond the thesis; docs/renderers.md): the mesh
// renumbered along a Morton curve and stored with compact connectivity.
//
// Per tet 20 bytes: the XOR of its four vertex ids and its four neighbours. A ray always knows
// the three vertices of the face it entered by, so the fourth is xr ^ a ^ b ^ c (the tet's vertex
// list itself is never needed, as in Aman et al. 2022). The neighbours are stored by rank: nb[k]
// is the tet across the face opposite the tet's k-th smallest vertex id, so the exit face's slot
// follows from the ids alone (no local face numbering, no "face back" search as EVF-Ray's FCBT).
//
// Renumbering: vertices and tets sorted by the Morton code of their position (tets by their
// centroid), so that tets a ray visits one after the other, and the rays of neighbouring pixels,
// touch nearby memory. The boundary faces keep their three vertex ids (outward order) since a
// visible face must be rasterized before any ray knows them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "measure/step_times.h"
#include "mesh/mesh.h"

namespace tetcast::evffast {

inline constexpr uint32_t kBoundary = 0xFFFFFFFFu;  // no neighbour: the face is on the boundary

struct CompactTet {
  uint32_t xr;     // v0 ^ v1 ^ v2 ^ v3 (renumbered vertex ids)
  uint32_t nb[4];  // nb[k]: across the face opposite the k-th smallest vertex id, or kBoundary
};
static_assert(sizeof(CompactTet) == 20);

struct BoundaryFace {
  uint32_t tet;   // renumbered tet
  uint32_t v[3];  // renumbered vertex ids in outward order: the face is visible when its
                  // projected signed area (evf::kFace convention) is negative
};

// Rank of vertex id x among the tet's four ids {a, b, c, d} (x is one of them): 0 for the smallest.
inline int RankAmong(uint32_t x, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  return (a < x) + (b < x) + (c < x) + (d < x);
}

struct CompactModel {
  std::vector<uint32_t> old_vertex;  // renumbered vertex -> the mesh's vertex
  std::vector<CompactTet> tets;      // renumbered tets
  std::vector<uint32_t> old_tet;     // renumbered tet -> the mesh's tet (tests and diagnostics)
  std::vector<BoundaryFace> boundary;
  std::size_t zero_volume_reoriented = 0;

  // Builds from a tets-only mesh. `morton`: renumber along the curve (else keep the mesh's order,
  // to measure what the order buys). Throws InputError for a tet sharing two faces with another.
  // Each step's time goes to `steps` (topology, morton order, compact tets, boundary faces).
  void Build(const Mesh& mesh, bool morton, StepTimes& steps);
  void Build(const Mesh& mesh, bool morton) {
    StepTimes untimed;
    Build(mesh, morton, untimed);
  }

  std::size_t Bytes() const {
    return old_vertex.size() * sizeof(uint32_t) + tets.size() * sizeof(CompactTet) +
           boundary.size() * sizeof(BoundaryFace);
  }
};

// 63-bit Morton code (21 bits per axis) of p inside the box [lo, lo + extent].
uint64_t MortonCode(const Vec3& p, const Vec3& lo, const Vec3& extent);

}  // namespace tetcast::evffast
