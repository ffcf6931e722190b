// The cells of a mesh with hexahedra as the hex-capable ray casters (meray, emeray, vfray on such
// meshes) walk them: every cell is a closed polyhedron bounded by triangles, its "facets": the 4
// faces of a tet, the 12 halves of a hex's quads (mesh/hex.h: each quad cut along the diagonal
// through its lowest vertex id, the same cut seen from both of its cells). The thesis's VF-Ray
// "handles any convex cell; for hexahedral meshes each quadrilateral face is divided into two
// triangular faces and the same computation is done for each" (section 5.2), and so do ME-Ray
// and EME-Ray. A tetrahedral mesh never comes here: it keeps the renderers' own tet code.
//
// Facet keys number every (cell, facet) pair: tet c has keys 4c .. 4c+3, hex h (cell T + h, T
// tets) has 4T + 12h .. 4T + 12h + 11. A neighbour code names the cell across a face and, in its
// low 4 bits, the facet of that cell that is the same triangle (for a hex quad: the facet of our
// half 0; our half 1 is the other half, since the quad runs the other way round from the other
// side). Tets neighbour tets and hexes hexes (mesh/topology.h: faces match whole).
//
// The interpolation inside a cell, stated once for every hex-capable renderer and the reference:
// depth and scalar are linear on each facet (each quad's two triangles are two planes), and the
// scalar is linear along the ray between the point where it enters the cell and the point where
// it leaves it. A hex with folded quads can be non-convex; then a ray may leave it and come back:
// each piece between an entry facet and the next exit facet is a segment of its own.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/error.h"
#include "mesh/hex.h"
#include "mesh/topology.h"
#include "render/frame/face_params.h"
#include "render/frame/screen_vertex.h"
#include "render/frame/traversal.h"

namespace tetcast {

inline constexpr uint32_t kNoFacet = UINT32_MAX;

// Local corners of local face f of a tet, in LocalFaceVertices order (outward for a positive tet).
inline constexpr int kTetFacetCorner[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

struct MixedTopology {
  uint32_t num_tets = 0;
  uint32_t num_keys = 0;
  std::vector<std::array<uint32_t, 4>> tet_nb;  // neighbour code per face, or kNoFacet
  std::vector<std::array<uint32_t, 6>> hex_nb;  // per quad
  std::vector<uint32_t> boundary;               // facet keys of the boundary facets
  Csr use_sets;                                 // only if asked for

  bool IsTet(uint32_t cell) const { return cell < num_tets; }
  int NumFacets(uint32_t cell) const { return IsTet(cell) ? 4 : kHexFacets; }
  uint32_t Base(uint32_t cell) const { return IsTet(cell) ? 4 * cell : 4 * num_tets + 12 * (cell - num_tets); }
  uint32_t Key(uint32_t cell, int f) const { return Base(cell) + static_cast<uint32_t>(f); }
  void Split(uint32_t key, uint32_t& cell, int& f) const {
    if (key < 4 * num_tets) {
      cell = key >> 2, f = static_cast<int>(key & 3);
    } else {
      const uint32_t r = key - 4 * num_tets;
      cell = num_tets + r / 12, f = static_cast<int>(r % 12);
    }
  }
  // The cell across facet f of `cell` and the same triangle's facet there; false at the boundary.
  bool Across(uint32_t cell, int f, uint32_t& next, int& next_f) const {
    const uint32_t code = IsTet(cell) ? tet_nb[cell][f] : hex_nb[cell - num_tets][f >> 1];
    if (code == kNoFacet) return false;
    next = code >> 4;
    next_f = IsTet(cell) ? static_cast<int>(code & 15) : static_cast<int>((code & 15) ^ (f & 1));
    return true;
  }
  uint32_t AcrossKey(uint32_t cell, int f) const {
    uint32_t n;
    int nf;
    return Across(cell, f, n, nf) ? Key(n, nf) : kNoFacet;
  }
  std::size_t NeighbourBytes() const {
    return tet_nb.size() * sizeof(tet_nb[0]) + hex_nb.size() * sizeof(hex_nb[0]);
  }
};

// Builds the neighbour codes and the boundary facets (and the Use-sets when asked). Refuses (as
// `algorithm`) meshes of 2^28 cells or more, whose codes would not fit 32 bits.
MixedTopology BuildMixedTopology(const Mesh& mesh, bool use_sets, const std::string& algorithm);

// The vertex ids of a cell (4 or 8); returns how many.
inline int CellVertexIds(const Mesh& mesh, uint32_t cell, uint32_t ids[8]) {
  if (cell < mesh.NumTets()) {
    const Tet& t = mesh.tets[cell];
    std::copy(t.begin(), t.end(), ids);
    return 4;
  }
  const Hex& h = mesh.hexes[cell - mesh.NumTets()];
  std::copy(h.begin(), h.end(), ids);
  return 8;
}

// The vertex ids of facet f of a cell, outward.
inline std::array<uint32_t, 3> FacetVertices(const Mesh& mesh, uint32_t cell, int f) {
  if (cell < mesh.NumTets()) return LocalFaceVertices(mesh.tets[cell], f);
  return HexFacetVertices(mesh.hexes[cell - mesh.NumTets()], f);
}

inline std::array<uint32_t, 3> SortedIds(std::array<uint32_t, 3> k) {
  if (k[0] > k[1]) std::swap(k[0], k[1]);
  if (k[1] > k[2]) std::swap(k[1], k[2]);
  if (k[0] > k[1]) std::swap(k[0], k[1]);
  return k;
}

// One cell seen from the screen for one step: its facets' screen vertices, outward.
template <typename Real>
struct CellFacets {
  int n = 0;                                // 4 or 12
  const ScreenVertex<Real>* v[kHexFacets][3];
  uint32_t id[kHexFacets][3];

  void Load(const Mesh& mesh, const std::vector<ScreenVertex<Real>>& sv, uint32_t cell) {
    if (cell < mesh.NumTets()) {
      const Tet& t = mesh.tets[cell];
      n = 4;
      for (int f = 0; f < 4; ++f)
        for (int k = 0; k < 3; ++k) id[f][k] = t[kTetFacetCorner[f][k]];
    } else {
      const Hex& h = mesh.hexes[cell - mesh.NumTets()];
      n = kHexFacets;
      for (int q = 0; q < kHexQuads; ++q) {
        const auto c = HexQuad(h, q);
        id[2 * q][0] = c[0], id[2 * q][1] = c[1], id[2 * q][2] = c[2];
        id[2 * q + 1][0] = c[0], id[2 * q + 1][1] = c[2], id[2 * q + 1][2] = c[3];
      }
    }
    for (int f = 0; f < n; ++f)
      for (int k = 0; k < 3; ++k) v[f][k] = &sv[id[f][k]];
  }
  // Twice the projected signed area: negative for a facet the ray enters by (front-facing).
  Real Area(int f) const {
    const auto &a = *v[f][0], &b = *v[f][1], &c = *v[f][2];
    return (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
  }
  Real ZLo(int f) const { return std::min({v[f][0]->z, v[f][1]->z, v[f][2]->z}); }
  Real ZHi(int f) const { return std::max({v[f][0]->z, v[f][1]->z, v[f][2]->z}); }
  Real TLo(int f) const { return std::min({v[f][0]->t, v[f][1]->t, v[f][2]->t}); }
  Real THi(int f) const { return std::max({v[f][0]->t, v[f][1]->t, v[f][2]->t}); }
  // Two facets are halves of one quad (a ray through their common diagonal goes on into the same
  // cell whichever it takes: no degenerate event).
  bool SameQuad(int f, int g) const { return n == kHexFacets && (f >> 1) == (g >> 1); }
};

// Face parameters of a facet from its vertices in ascending id order, so that both cells of a
// face, every worker and every tile get bit-identical planes.
template <typename Real>
FaceParams<Real> CanonicalFacetParams(const std::vector<ScreenVertex<Real>>& sv, std::array<uint32_t, 3> ids) {
  const auto k = SortedIds(ids);
  return ComputeFaceParams(sv[k[0]], sv[k[1]], sv[k[2]]);
}

template <typename Real>
struct ExitCandidate {
  int facet;
  Real z, t;
  Real inside;  // smallest barycentric coordinate of the pixel in the facet (>= 0: inside)
};

// The exit candidates of a step: facets other than `entry` that face away from the eye, contain
// (x, y) up to `eps` (barycentric) and lie beyond the entry: not before z_in by more than tol.z,
// or, after a hop through an edge or vertex (entry < 0), beyond it by more than tol.z. Depth and
// scalar come from the facet's parameters (params_of(f)), or, with `interpolated`, from its
// vertices (for a nearly edge-on facet, whose plane is ill-conditioned at the pixel). Both are
// clamped to the facet's vertex range. Returns how many (at most 12).
template <typename Real, typename ParamsOf>
int ExitCandidates(const CellFacets<Real>& c, int entry, Real x, Real y, Real z_in, Real eps,
                   const Tolerances<Real>& tol, bool interpolated, ParamsOf&& params_of,
                   ExitCandidate<Real> out[kHexFacets]) {
  int n = 0;
  for (int f = 0; f < c.n; ++f) {
    if (f == entry || !(c.Area(f) > 0)) continue;
    Real l[3];
    if (!Barycentric2D(*c.v[f][0], *c.v[f][1], *c.v[f][2], x, y, l)) continue;
    const Real inside = std::min({l[0], l[1], l[2]});
    if (inside < -eps) continue;
    Real z, t;
    if (interpolated) {
      z = l[0] * c.v[f][0]->z + l[1] * c.v[f][1]->z + l[2] * c.v[f][2]->z;
      t = l[0] * c.v[f][0]->t + l[1] * c.v[f][1]->t + l[2] * c.v[f][2]->t;
    } else {
      const FaceParams<Real>& p = params_of(f);
      z = p.Z(x, y), t = p.T(x, y);
    }
    if (!std::isfinite(z)) continue;
    z = std::clamp(z, c.ZLo(f), c.ZHi(f));
    t = std::clamp(t, c.TLo(f), c.THi(f));
    if (entry >= 0 ? !(z >= z_in - tol.z) : !(z > z_in + tol.z)) continue;
    out[n++] = {f, z, t, inside};
  }
  return n;
}

enum class ExitKind { kRegular, kNoExit, kOnEdge };

// Decides the exit among the candidates: the nearest exit, since a non-convex cell can have later
// ones (the ray comes back in). Candidates within `slack` of the nearest depth are one point of
// the ray: one of them, or two halves of one quad, is a regular exit; several faces there mean
// the ray leaves by an edge or a vertex (kOnEdge; `chosen` is then the most inside of them, for
// the strategies that go on with one). A nearest candidate that contains the pixel only within
// the tolerance while a farther one really contains it is a steep face seen near its edge in the
// image only, not in space (as in tet VF-Ray): the one that contains the pixel is the exit.
template <typename Real>
ExitKind DecideExit(const CellFacets<Real>& c, const ExitCandidate<Real>* cand, int n, Real slack, int& chosen) {
  chosen = -1;
  if (n == 0) return ExitKind::kNoExit;
  int nearest = 0;
  for (int i = 1; i < n; ++i)
    if (cand[i].z < cand[nearest].z) nearest = i;
  int group = 0, best = -1;
  bool one_quad = true;
  for (int i = 0; i < n; ++i) {
    if (cand[i].z > cand[nearest].z + slack) continue;
    ++group;
    if (!c.SameQuad(cand[i].facet, cand[nearest].facet)) one_quad = false;
    if (best < 0 || cand[i].inside > cand[best].inside) best = i;
  }
  if (group >= 2 && !one_quad) {
    chosen = best;
    return ExitKind::kOnEdge;
  }
  if (cand[best].inside < 0) {
    // Only near the image edge of the nearest exit: a farther candidate that contains the pixel wins.
    for (int i = 0; i < n; ++i)
      if (cand[i].inside >= 0 && cand[i].z > cand[nearest].z + slack && (chosen < 0 || cand[i].z < cand[chosen].z))
        chosen = i;
    if (chosen >= 0) return ExitKind::kRegular;
  }
  chosen = best;
  return ExitKind::kRegular;
}

// Depth interval of the ray (x, y) through a cell from its vertices: the facets whose projection
// contains the pixel (up to eps) give the entry (nearest) and the exit (farthest).
template <typename Real>
bool CellDepthRange(const CellFacets<Real>& c, Real x, Real y, Real eps, Real& zmin, Real& tmin, Real& zmax,
                    Real& tmax) {
  auto face_of = [&](int f) { return std::array{c.v[f][0], c.v[f][1], c.v[f][2]}; };
  return DepthRangeOverTriangles<Real>(c.n, face_of, x, y, eps, zmin, tmin, zmax, tmax);
}

// The Use-set resolution of a vertex or edge hit in a mesh with hexes (the tet version is
// traversal.h UseSetContinuation): among the cells sharing a vertex with `cell`, the one whose
// depth interval at the pixel starts at z (within `slack`) and reaches farthest beyond it.
// `avoid`: a cell the ray has just left. Returns the cell or kNoFacet.
template <typename Real>
uint32_t MixedUseSetContinuation(const Mesh& mesh, const MixedTopology& topo, const std::vector<ScreenVertex<Real>>& sv,
                                 uint32_t cell, uint32_t avoid, Real x, Real y, Real z, const Tolerances<Real>& tol,
                                 Real slack) {
  uint32_t best = kNoFacet;
  Real best_far = -std::numeric_limits<Real>::infinity();
  uint32_t ids[8];
  const int nv = CellVertexIds(mesh, cell, ids);
  CellFacets<Real> other;
  for (int k = 0; k < nv; ++k)
    for (const uint32_t* c = topo.use_sets.RowBegin(ids[k]); c != topo.use_sets.RowEnd(ids[k]); ++c) {
      if (*c == cell || *c == avoid) continue;
      other.Load(mesh, sv, *c);
      Real zmin, tmin, zmax, tmax;
      if (!CellDepthRange(other, x, y, tol.bary, zmin, tmin, zmax, tmax)) continue;
      if (zmin <= z + slack && zmin >= z - slack && zmax > z + tol.z && zmax > best_far) {
        best_far = zmax;
        best = *c;
      }
    }
  return best;
}

// Whether (x, y) at depth z lies on a boundary facet of a cell sharing a vertex with `cell`: a ray
// that no cell continues leaves the mesh there (rather than being lost).
template <typename Real>
bool MixedOnBoundary(const Mesh& mesh, const MixedTopology& topo, const std::vector<ScreenVertex<Real>>& sv,
                     uint32_t cell, Real x, Real y, Real z, const Tolerances<Real>& tol, Real slack) {
  uint32_t ids[8];
  const int nv = CellVertexIds(mesh, cell, ids);
  CellFacets<Real> other;
  for (int k = 0; k < nv; ++k)
    for (const uint32_t* c = topo.use_sets.RowBegin(ids[k]); c != topo.use_sets.RowEnd(ids[k]); ++c) {
      other.Load(mesh, sv, *c);
      for (int f = 0; f < other.n; ++f) {
        if (topo.AcrossKey(*c, f) != kNoFacet) continue;
        const auto &a = *other.v[f][0], &b = *other.v[f][1], &d = *other.v[f][2];
        Real l[3];
        if (!Barycentric2D(a, b, d, x, y, l) || l[0] < -tol.bary || l[1] < -tol.bary || l[2] < -tol.bary) continue;
        if (std::abs(l[0] * a.z + l[1] * b.z + l[2] * d.z - z) <= slack) return true;
      }
    }
  return false;
}

// The pixel moved off an edge or vertex of the current cell, for the perturbation strategy: a few
// tolerance widths of the cell's projected size, in a direction parallel to no grid line or
// diagonal (as ME-Ray's tet walk does).
template <typename Real>
void MixedPerturbedPixel(const CellFacets<Real>& c, Real x, Real y, const Tolerances<Real>& tol, Real& px, Real& py) {
  Real lo_x = c.v[0][0]->x, hi_x = lo_x, lo_y = c.v[0][0]->y, hi_y = lo_y;
  for (int f = 0; f < c.n; ++f)
    for (int k = 0; k < 3; ++k) {
      lo_x = std::min(lo_x, c.v[f][k]->x), hi_x = std::max(hi_x, c.v[f][k]->x);
      lo_y = std::min(lo_y, c.v[f][k]->y), hi_y = std::max(hi_y, c.v[f][k]->y);
    }
  const Real d = Real(8) * tol.bary * std::max(hi_x - lo_x, hi_y - lo_y);
  px = x + d * Real(0.9396926), py = y + d * Real(0.3420201);  // 20 degrees
}

// The perturbation strategy's exit from a cell entered through facet `in_f`: decided with the pixel
// moved off the edge (MixedPerturbedPixel); on a regular exit, its facet and the real ray's depth
// and scalar there. False when even the moved pixel finds no regular exit. ME-Ray's and VF-Ray's
// walks on mixed meshes both take it.
template <typename Real, typename ParamsOf>
bool MixedPerturbedExit(const CellFacets<Real>& c, int in_f, Real x, Real y, Real z_in, const Tolerances<Real>& tol,
                        Real slack, ParamsOf& params_of, int& out, Real& z_out, Real& t_out) {
  Real qx, qy;
  MixedPerturbedPixel(c, x, y, tol, qx, qy);
  ExitCandidate<Real> pc[kHexFacets];
  const int m = ExitCandidates(c, in_f, qx, qy, z_in, Real(0), tol, false, params_of, pc);
  int pch;
  if (DecideExit(c, pc, m, slack, pch) != ExitKind::kRegular) return false;
  out = pc[pch].facet;
  const auto& fp = params_of(out);  // the depth is the real ray's
  z_out = std::clamp(fp.Z(x, y), c.ZLo(out), c.ZHi(out));
  t_out = std::clamp(fp.T(x, y), c.TLo(out), c.THi(out));
  return true;
}

}  // namespace tetcast
