// How the ME-Ray family's walk (meray_walk.h) sees a mesh with hexahedra: the cells of
// render/frame/mixed_cells.h, every one bounded by triangular facets (a hex quad is two of them).
// A face is named by a cell and a facet, boundary facets by their facet key, and a face's
// parameters are those of one facet. The tet policy (meray_tet_cells.h) has the same interface.
//
// The exit (mixed_cells.h ExitCandidates, DecideExit): of the facets facing away from the eye
// that contain the pixel beyond the entry, the nearest; a hex whose quads fold can be non-convex
// and have a later exit, where the ray comes back in through one of its front facets. The two
// halves of a quad at their common diagonal lead into the same cell and are not a degenerate
// event. Several facets at the nearest depth (kOnEdge), or none (also after retrying with depths
// interpolated from the facets' vertices, as the tet VF-Ray does for ill-conditioned planes,
// counted as `interpolated_exit`; kNoExit) are a vertex or edge hit, for the walk's strategy.
// Depths and scalars are clamped to the facet's vertex range.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "measure/memory_ledger.h"
#include "render/frame/face_params.h"
#include "render/frame/mixed_cells.h"
#include "render/frame/screen_vertex.h"
#include "render/frame/traversal.h"

namespace tetcast {

template <typename Real, typename ParamsOf>
struct MixedStep;

template <typename Real>
class MeRayMixedCells {
 public:
  void Prepare(const Mesh& mesh, bool use_sets, const std::string& algorithm, MemoryLedger& ledger) {
    mesh_ = &mesh;
    topo_ = BuildMixedTopology(mesh, use_sets, algorithm);
    ledger.Set("cells", mesh.TetBytes() + mesh.HexBytes());
    ledger.Set("neighbours", topo_.NeighbourBytes());
    ledger.Set("boundary_faces", topo_.boundary.size() * sizeof(uint32_t));
    if (use_sets) ledger.Set("use_sets", topo_.use_sets.Bytes());
  }

  const std::vector<uint32_t>& Boundary() const { return topo_.boundary; }

  std::size_t NumKeys() const { return topo_.num_keys; }
  std::size_t Key(uint32_t cell, int f) const { return topo_.Key(cell, f); }
  std::size_t AcrossKey(uint32_t cell, int f) const {
    const uint32_t k = topo_.AcrossKey(cell, f);
    return k == kNoFacet ? SIZE_MAX : k;
  }

  void Split(uint32_t key, uint32_t& cell, int& f) const { topo_.Split(key, cell, f); }
  std::array<uint32_t, 3> OutwardFace(uint32_t key) const {
    uint32_t cell;
    int f;
    topo_.Split(key, cell, f);
    return FacetVertices(*mesh_, cell, f);
  }
  std::array<uint32_t, 3> SortedFace(uint32_t cell, int f) const { return SortedIds(FacetVertices(*mesh_, cell, f)); }

  // The entry scalar, clamped to the entry facet's vertex range.
  static Real EntryT(const Mesh& mesh, const std::vector<ScreenVertex<Real>>& sv, const FaceParams<Real>& entry,
                     uint32_t cell, int in_f, Real x, Real y) {
    const auto k = FacetVertices(mesh, cell, in_f);
    const Real t = entry.T(x, y);
    return std::clamp(t, std::min({sv[k[0]].t, sv[k[1]].t, sv[k[2]].t}), std::max({sv[k[0]].t, sv[k[1]].t, sv[k[2]].t}));
  }

  // One step (the tet policy's Step has the same contract): the exit among the cell's facets.
  template <typename FaceOf, typename Then>
  auto Step(const Mesh& mesh, const std::vector<ScreenVertex<Real>>& sv, uint32_t cell, int in_f, Real x, Real y,
            Real z_in, const Tolerances<Real>& tol, Real slack, FaceOf face, Then then) const {
    CellFacets<Real> c;
    c.Load(mesh, sv, cell);
    ExitCandidate<Real> cand[kHexFacets];
    auto params_of = [&](int f) { return face(f); };
    int n = ExitCandidates(c, in_f, x, y, z_in, tol.bary, tol, false, params_of, cand);
    int ch;
    ExitKind kind = DecideExit(c, cand, n, slack, ch);
    bool interpolated = false;
    if (kind == ExitKind::kNoExit) {
      // A nearly edge-on facet's plane can put the exit before the entry; its vertices do not.
      n = ExitCandidates(c, in_f, x, y, z_in, tol.bary, tol, true, params_of, cand);
      kind = DecideExit(c, cand, n, slack, ch);
      interpolated = kind == ExitKind::kRegular;
    }
    MixedStep<Real, decltype(params_of)> d{kind, interpolated, c, cand, n, ch, ch >= 0 ? cand[ch].t : Real(0),
                                           params_of, in_f, x, y, z_in, tol, slack};
    return then(d);
  }

  uint32_t Continuation(uint32_t cell, uint32_t prev, const std::vector<ScreenVertex<Real>>& sv, Real x, Real y, Real z,
                        const Tolerances<Real>& tol, Real slack) const {
    return MixedUseSetContinuation(*mesh_, topo_, sv, cell, prev, x, y, z, tol, slack);
  }

  bool Across(uint32_t cell, int f, uint32_t& next, int& next_f) const { return topo_.Across(cell, f, next, next_f); }

 private:
  const Mesh* mesh_ = nullptr;
  MixedTopology topo_;
};

// What one step of the mixed walk found (the tet walk's TetStep has the same interface).
template <typename Real, typename ParamsOf>
struct MixedStep {
  ExitKind kind;
  bool interpolated;  // decided from the facets' vertices: counted as `interpolated_exit`
  const CellFacets<Real>& c;
  const ExitCandidate<Real>* cand;
  int n;       // how many candidates
  int chosen;  // index into them, -1 for none
  Real t;      // the scalar where the ray leaves (the perturbation strategy replaces it)
  const ParamsOf& params_of;
  int in_f;
  Real x, y, z_in;
  const Tolerances<Real>& tol;
  Real slack;

  int Out() const { return cand[chosen].facet; }
  Real OutZ() const { return cand[chosen].z; }
  Real EdgeZ() const { return std::max(z_in, cand[chosen].z); }
  Real EdgeT() const { return cand[chosen].t; }
  Real ExitT(int) const { return t; }
  static Real NotBefore(Real z_out, Real z_in) { return std::max(z_out, z_in); }

  // Counts the hit kind of a degenerate step from its candidates: a vertex if some candidate has
  // the pixel on a vertex, else an edge if some has it on an edge.
  void CountHitKind(FrameStats& st) const {
    Degeneracy worst = Degeneracy::kNone;
    for (int i = 0; i < n; ++i) {
      const auto& v = c.v[cand[i].facet];
      const Degeneracy d = ClassifyOnTriangle(*v[0], *v[1], *v[2], x, y, tol.bary);
      if (d == Degeneracy::kVertex || (d == Degeneracy::kEdge && worst == Degeneracy::kNone)) worst = d;
    }
    if (worst != Degeneracy::kNone) ++st.degenerate[worst == Degeneracy::kEdge ? "edge" : "vertex"];
  }

  bool Perturbed(int& out, Real& z_out) {
    return MixedPerturbedExit(c, in_f, x, y, z_in, tol, slack, params_of, out, z_out, t);
  }
};

}  // namespace tetcast
