// Building blocks shared by the ray casters' walks through the mesh.
//
// One tolerance policy for all of them (Tolerances), the three published ways to find the face a
// ray leaves a tet by, and the degenerate-ray machinery:
//   - NearestPlaneBeyond   (Bunyk): the face whose plane the ray meets first beyond the entry;
//   - InclusionCandidates  (ME-Ray, EME-Ray, VF-Ray): the faces whose projection contains the
//                          pixel and that lie beyond the entry (thesis section 5.3); zero or
//                          several candidates mean the ray hit a vertex or an edge;
//   - EVF-Ray's opposite-vertex test lives in evfray.cpp;
//   - UseSetContinuation: resolve a vertex/edge hit by searching the cells that share a vertex
//                         with the current one (Pina et al., thesis section 5.3).
// Local face i of a tet is the face opposite its local vertex i (mesh/topology.h).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "mesh/topology.h"
#include "render/frame/face_params.h"
#include "render/frame/renderer.h"

namespace tetcast {

// How close counts as "on" an edge (barycentric, dimensionless) and as "the same depth"
// (world units). The defaults scale with the precision; the scene's degenerate.epsilon overrides
// the barycentric one.
template <typename Real>
struct Tolerances {
  Real bary;
  Real z;
};

template <typename Real>
Tolerances<Real> MakeTolerances(const RendererOptions& o, double depth_extent) {
  const bool is_float = sizeof(Real) == sizeof(float);
  const double bary = o.degenerate_epsilon > 0 ? o.degenerate_epsilon : (is_float ? 1e-5 : 1e-9);
  // A few units in the last place of the largest depth: "beyond" must not swallow the thin cells
  // of boundary layers (blunt's are 7e-4 thick).
  const double z = 2 * std::numeric_limits<Real>::epsilon() * std::max(depth_extent, 1e-30);
  return {static_cast<Real>(bary), static_cast<Real>(z)};
}

enum class Degeneracy { kNone, kEdge, kVertex };

// Where (px, py) lies on the projected triangle (a, b, c): on an edge when one barycentric
// coordinate is within eps of 0, on a vertex when two are.
template <typename Real>
Degeneracy ClassifyOnTriangle(const ScreenVertex<Real>& a, const ScreenVertex<Real>& b, const ScreenVertex<Real>& c,
                              Real px, Real py, Real eps, int* opposite = nullptr) {
  Real l[3];
  if (!Barycentric2D(a, b, c, px, py, l)) return Degeneracy::kEdge;  // edge-on face
  int n = 0, last = -1, other = -1;
  for (int i = 0; i < 3; ++i)
    if (std::abs(l[i]) <= eps) ++n, last = i;
    else other = i;
  if (opposite) *opposite = n == 1 ? last : other;
  return n == 0 ? Degeneracy::kNone : (n == 1 ? Degeneracy::kEdge : Degeneracy::kVertex);
}

// Bunyk's exit test: among the tet's faces other than `entry_local`, the one whose plane gives
// the smallest depth beyond z_in + tol at (px, py). Returns the local face or -1.
template <typename Real, typename ParamsOf>
int NearestPlaneBeyond(int entry_local, Real px, Real py, Real z_in, Real tol, ParamsOf params_of, Real& z_out,
                       Real& t_out) {
  int best = -1;
  Real best_z = std::numeric_limits<Real>::infinity();
  for (int f = 0; f < 4; ++f) {
    if (f == entry_local) continue;
    const FaceParams<Real>& p = params_of(f);
    if (p.EdgeOn()) continue;
    const Real z = p.Z(px, py);
    if (z > z_in + tol && z < best_z) best_z = z, best = f;
  }
  if (best >= 0) {
    z_out = best_z;
    t_out = params_of(best).T(px, py);
  }
  return best;
}

// The thesis's exit test (section 5.3): faces other than `entry_local` whose projected triangle
// contains (px, py) (inclusive by eps) and whose depth there is not before z_in (by more than
// tol). Writes up to 4 candidates (local face, depth) and returns how many; exactly one is the
// regular case, zero or several mean the ray is on a vertex or an edge.
// Never inlined, as GCC chose for every walk that calls it: a walk restructured around it (a cell
// policy, say) can otherwise tip GCC into inlining it, which moved ME-Ray's instruction count by
// several percent, a change the thesis tables and the instruction gate would read as the method's.
template <typename Real, typename ParamsOf>
[[gnu::noinline]] int InclusionCandidates(const ScreenVertex<Real>* const v[4], int entry_local, Real px, Real py, Real z_in,
                        const Tolerances<Real>& tol, ParamsOf params_of, int out_face[4], Real out_z[4]) {
  static constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  int n = 0;
  for (int f = 0; f < 4; ++f) {
    if (f == entry_local) continue;
    Real l[3];
    if (!Barycentric2D(*v[kFace[f][0]], *v[kFace[f][1]], *v[kFace[f][2]], px, py, l)) continue;
    if (l[0] < -tol.bary || l[1] < -tol.bary || l[2] < -tol.bary) continue;
    const Real z = params_of(f).Z(px, py);
    if (!(z >= z_in - tol.z)) continue;
    out_face[n] = f;
    out_z[n] = z;
    ++n;
  }
  return n;
}

// Depth interval of the ray (px, py) through a convex cell bounded by `faces` triangles, computed
// from their vertices: the triangles whose projection contains the pixel (inclusive by eps) give
// entry (min) and exit (max). face_of(f) returns triangle f's three screen vertices.
template <typename Real, typename FaceOf>
bool DepthRangeOverTriangles(int faces, FaceOf face_of, Real px, Real py, Real eps, Real& zmin, Real& tmin,
                             Real& zmax, Real& tmax) {
  int hits = 0;
  zmin = std::numeric_limits<Real>::infinity();
  zmax = -zmin;
  for (int f = 0; f < faces; ++f) {
    const auto [pa, pb, pc] = face_of(f);
    const ScreenVertex<Real>&a = *pa, &b = *pb, &c = *pc;
    Real l[3];
    if (!Barycentric2D(a, b, c, px, py, l)) continue;
    if (l[0] < -eps || l[1] < -eps || l[2] < -eps) continue;
    const Real z = l[0] * a.z + l[1] * b.z + l[2] * c.z, t = l[0] * a.t + l[1] * b.t + l[2] * c.t;
    if (z < zmin) zmin = z, tmin = t;
    if (z > zmax) zmax = z, tmax = t;
    ++hits;
  }
  return hits >= 2;
}

// The same for a tet (its four faces).
template <typename Real>
bool TetDepthRange(const ScreenVertex<Real>* const v[4], Real px, Real py, Real eps, Real& zmin, Real& tmin,
                   Real& zmax, Real& tmax) {
  static constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  auto face_of = [&](int f) { return std::array{v[kFace[f][0]], v[kFace[f][1]], v[kFace[f][2]]}; };
  return DepthRangeOverTriangles<Real>(4, face_of, px, py, eps, zmin, tmin, zmax, tmax);
}

// After a ray reached depth z at (px, py) on a vertex or edge of tet `cell`, finds the cell it
// continues in: among the cells sharing a vertex with `cell` (its vertices' Use-sets), the one
// whose depth interval at the pixel starts at z and extends beyond it. `avoid` lists cells the
// ray has just left (so it cannot bounce back). Returns the cell or kNoCell (the ray leaves the
// mesh here).
template <typename Real>
int32_t UseSetContinuation(uint32_t cell, const std::vector<Tet>& tets, const std::vector<ScreenVertex<Real>>& sv,
                           const Csr& use_sets, Real px, Real py, Real z, const Tolerances<Real>& tol,
                           const int32_t* avoid, int n_avoid) {
  int32_t best = kNoCell;
  Real best_far = -std::numeric_limits<Real>::infinity();
  const Tet& ct = tets[cell];
  for (int k = 0; k < 4; ++k) {
    for (const uint32_t* c = use_sets.RowBegin(ct[k]); c != use_sets.RowEnd(ct[k]); ++c) {
      if (*c == cell || std::find(avoid, avoid + n_avoid, static_cast<int32_t>(*c)) != avoid + n_avoid) continue;
      const Tet& t = tets[*c];
      const ScreenVertex<Real>* v[4] = {&sv[t[0]], &sv[t[1]], &sv[t[2]], &sv[t[3]]};
      Real zmin, tmin, zmax, tmax;
      if (!TetDepthRange(v, px, py, tol.bary, zmin, tmin, zmax, tmax)) continue;
      // Starts where we are (within tolerance) and goes somewhere: the farthest-reaching one is
      // the one the ray really passes through (others only touch it at the vertex or edge).
      const Real slack = tol.z * 16;
      if (zmin <= z + slack && zmin >= z - slack && zmax > z + tol.z && zmax > best_far) {
        best_far = zmax;
        best = static_cast<int32_t>(*c);
      }
    }
  }
  return best;
}

}  // namespace tetcast
