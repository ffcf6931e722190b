// How the ME-Ray family's walk (meray_walk.h) sees a tetrahedral mesh: the thesis's algorithm, the
// code the thesis tables and the instruction gate measure. The walk is written once over a cell
// policy; this is the policy for tets, and meray_mixed_cells.h the one for meshes with hexahedra.
//
// A face is named by a cell and its local face index (the face opposite local vertex i), and
// boundary faces are packed as cell * 4 + local. The exit of a step is the thesis's inclusion test
// (traversal.h InclusionCandidates): the faces of the current cell, other than the entry face,
// whose projection contains the pixel beyond the current depth. Several candidates can mean two
// different things:
//   - some of them only touch the point where the ray came in (it entered near an edge of the
//     entry face): the candidates at the farthest depth are the exits, and if that is one face
//     the step is regular;
//   - several faces at the farthest depth (kOnEdge), or no face at all (kNoExit): the ray leaves
//     by an edge or a vertex, and the walk's strategy decides.
//
// Every step function is forced inline: the walk must compile to the code it compiled to when it
// was written for tets alone (the thesis tables and the instruction gate measure that code). The
// step's arrays are locals of Step, which hands the walk's code a view of them (TetStep): with
// the arrays in a struct of the walk's instead, GCC allocated registers differently and the walk
// ran 1.5% fewer instructions than the code the tables were measured with.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "measure/memory_ledger.h"
#include "mesh/topology.h"
#include "render/frame/face_params.h"
#include "render/frame/mixed_cells.h"
#include "render/frame/screen_vertex.h"
#include "render/frame/traversal.h"

#define TETCAST_STEP [[gnu::always_inline]] inline

namespace tetcast {

// The local index, in a cell with face neighbours `nb`, of the face it shares with `cell`; -1 if
// none (the walk then treats the entry face as unknown).
inline int LocalFaceTowards(const std::array<int32_t, 4>& nb, uint32_t cell) {
  for (int j = 0; j < 4; ++j)
    if (nb[j] == static_cast<int32_t>(cell)) return j;
  return -1;
}

// The vertex ids of local face `local` of t (the three other than t[local]), ascending. Faces are
// always computed and rasterized from this order, so a face's parameters do not depend on which
// of its two cells (or which thread) made them: images are identical for any thread count.
inline std::array<uint32_t, 3> SortedLocalFace(const Tet& t, int local) {
  std::array<uint32_t, 3> k{};
  for (int i = 0, n = 0; i < 4; ++i)
    if (i != local) k[n++] = t[i];
  if (k[0] > k[1]) std::swap(k[0], k[1]);
  if (k[1] > k[2]) std::swap(k[1], k[2]);
  if (k[0] > k[1]) std::swap(k[0], k[1]);
  return k;
}

template <typename Real, typename ParamsOf>
struct TetStep;

template <typename Real>
class MeRayTetCells {
 public:
  void Prepare(const Mesh& mesh, bool use_sets, const std::string& algorithm, MemoryLedger& ledger) {
    // Boundary faces are packed as cell * 4 + local in 32 bits.
    if (mesh.NumTets() >= (std::size_t{1} << 30))
      throw RefusedError(algorithm + ": meshes of 2^30 cells or more are not supported");
    mesh_ = &mesh;
    neighbours_ = BuildNeighbours(mesh);
    boundary_.clear();
    for (uint32_t t = 0; t < mesh.NumTets(); ++t)
      for (int i = 0; i < 4; ++i)
        if (neighbours_[t][i] == kNoCell) boundary_.push_back(t * 4 + static_cast<uint32_t>(i));
    boundary_.shrink_to_fit();
    use_sets_ = use_sets ? BuildUseSets(mesh) : Csr{};
    ledger.Set("cells", mesh.NumTets() * sizeof(Tet));
    ledger.Set("neighbours", neighbours_.size() * sizeof(neighbours_[0]));
    ledger.Set("boundary_faces", boundary_.size() * sizeof(uint32_t));
    if (use_sets) ledger.Set("use_sets", use_sets_.Bytes());
  }

  const std::vector<uint32_t>& Boundary() const { return boundary_; }

  // Face keys, one per (cell, local face), for the face stores' slots.
  std::size_t NumKeys() const { return neighbours_.size() * 4; }
  TETCAST_STEP static std::size_t Key(uint32_t cell, int f) { return static_cast<std::size_t>(cell) * 4 + f; }
  // The key of the same face seen from the cell across, or SIZE_MAX at the boundary.
  std::size_t AcrossKey(uint32_t cell, int f) const {
    const int32_t across = neighbours_[cell][f];
    if (across == kNoCell) return SIZE_MAX;
    return Key(static_cast<uint32_t>(across), LocalFaceTowards(neighbours_[across], cell));
  }

  TETCAST_STEP static void Split(uint32_t code, uint32_t& cell, int& f) {
    cell = code >> 2;
    f = static_cast<int>(code & 3);
  }
  // A boundary face's vertex ids, outward.
  TETCAST_STEP std::array<uint32_t, 3> OutwardFace(uint32_t code) const {
    return LocalFaceVertices(mesh_->tets[code >> 2], static_cast<int>(code & 3));
  }
  TETCAST_STEP std::array<uint32_t, 3> SortedFace(uint32_t cell, int f) const {
    return SortedLocalFace(mesh_->tets[cell], f);
  }

  // The scalar where the ray enters a cell by face `in_f`, from the face's parameters.
  TETCAST_STEP static Real EntryT(const Mesh&, const std::vector<ScreenVertex<Real>>&, const FaceParams<Real>& entry,
                                  uint32_t, int, Real x, Real y) {
    return entry.T(x, y);
  }

  // One step of the walk in `cell`, entered by face `in_f` (-1: unknown) at depth z_in: the exit
  // test, whose outcome (a TetStep) is handed to `then`, the walk's code for what follows; returns
  // what `then` returns. The step's arrays are locals here, so that once inlined they are the
  // walk's own locals, as they were when the walk was written for tets alone. face(f) gives the
  // parameters of the cell's face f. `mesh` is the walk's, held in a register for the ray.
  template <typename FaceOf, typename Then>
  TETCAST_STEP auto Step(const Mesh& mesh, const std::vector<ScreenVertex<Real>>& sv, uint32_t cell, int in_f, Real x,
                         Real y, Real z_in, const Tolerances<Real>& tol, Real slack, FaceOf face, Then then) const {
    const Tet& tet = mesh.tets[cell];
    const ScreenVertex<Real>* v[4] = {&sv[tet[0]], &sv[tet[1]], &sv[tet[2]], &sv[tet[3]]};
    FaceParams<Real> fp[4];  // the candidates' parameters, for this step only
    // `face` is copied into the closure, so that a look-up reaches the walk's captures directly.
    auto params_of = [&fp, face](int f) -> const FaceParams<Real>& {
      fp[f] = face(f);
      return fp[f];
    };
    int cand[4];
    Real cz[4];
    int n = InclusionCandidates(v, in_f, x, y, z_in, tol, params_of, cand, cz);
    if (in_f < 0) n = DropEntrySide(cand, cz, n, z_in, tol.z);
    int touched[4];  // every face the ray touches beyond the entry, for the hit classification
    const int all = n;
    std::copy(cand, cand + n, touched);
    n = KeepFarthest(cand, cz, n, slack);
    TetStep<Real, decltype(params_of)> d{
        n == 1 ? ExitKind::kRegular : (n == 0 ? ExitKind::kNoExit : ExitKind::kOnEdge),
        *this, tet, sv, v, fp, cand, cz, touched, all, params_of, in_f, x, y, z_in, tol, slack};
    return then(d);
  }

  // The Use-set strategy's search for the cell the ray continues in after an edge or vertex hit
  // at depth z (traversal.h UseSetContinuation), not going back to `prev`; kNoFacet if none.
  uint32_t Continuation(uint32_t cell, uint32_t prev, const std::vector<ScreenVertex<Real>>& sv, Real x, Real y, Real z,
                        const Tolerances<Real>& tol, Real) const {
    const int32_t avoid[1] = {static_cast<int32_t>(prev)};
    return static_cast<uint32_t>(UseSetContinuation<Real>(cell, mesh_->tets, sv, use_sets_, x, y, z, tol, avoid, 1));
  }

  // Keeps the candidates at the farthest depth (within `slack`): the others only touch the point
  // the ray came in by. Returns how many are kept (compacted to the front).
  static int KeepFarthest(int cand[4], Real cz[4], int n, Real slack) {
    if (n < 2) return n;
    const Real far = *std::max_element(cz, cz + n);
    int kept = 0;
    for (int i = 0; i < n; ++i)
      if (cz[i] >= far - slack) cand[kept] = cand[i], cz[kept] = cz[i], ++kept;
    return kept;
  }

  // After a Use-set hop the entry face is unknown: drops the faces at the entry depth (the ones
  // the ray came in by through the vertex or edge).
  static int DropEntrySide(int cand[4], Real cz[4], int n, Real z_in, Real tol_z) {
    int kept = 0;
    for (int i = 0; i < n; ++i)
      if (cz[i] > z_in + tol_z) cand[kept] = cand[i], cz[kept] = cz[i], ++kept;
    return kept;
  }

  // The pixel moved off an edge or vertex of the cell for the perturbation strategy: a few
  // tolerance widths of the cell's projected size, in a direction parallel to no grid line or
  // diagonal.
  static void PerturbedPixel(const ScreenVertex<Real>* const v[4], Real x, Real y, const Tolerances<Real>& tol,
                             Real& px, Real& py) {
    Real lo_x = v[0]->x, hi_x = v[0]->x, lo_y = v[0]->y, hi_y = v[0]->y;
    for (int i = 1; i < 4; ++i) {
      lo_x = std::min(lo_x, v[i]->x), hi_x = std::max(hi_x, v[i]->x);
      lo_y = std::min(lo_y, v[i]->y), hi_y = std::max(hi_y, v[i]->y);
    }
    const Real d = Real(8) * tol.bary * std::max(hi_x - lo_x, hi_y - lo_y);
    px = x + d * Real(0.9396926), py = y + d * Real(0.3420201);  // 20 degrees
  }

  // The cell across face f of `cell` and the same face's local index there; false at the boundary.
  TETCAST_STEP bool Across(uint32_t cell, int f, uint32_t& next, int& next_f) const {
    const int32_t n = neighbours_[cell][f];
    if (n == kNoCell) return false;
    next_f = LocalFaceTowards(neighbours_[n], cell);
    next = static_cast<uint32_t>(n);
    return true;
  }


 private:
  const Mesh* mesh_ = nullptr;
  std::vector<std::array<int32_t, 4>> neighbours_;  // cell across local face i, or kNoCell
  Csr use_sets_;                                     // empty unless the strategy is useset
  std::vector<uint32_t> boundary_;                   // boundary faces as cell * 4 + local
};

// What one step of the tet walk found, as the walk's code after the exit test sees it: the
// outcome, and the exit face, its depth and scalar, read from the step's arrays where needed.
template <typename Real, typename ParamsOf>
struct TetStep {
  static constexpr bool interpolated = false;  // the tet walk decides from the planes only
  ExitKind kind;
  const MeRayTetCells<Real>& cells;
  const Tet& tet;
  const std::vector<ScreenVertex<Real>>& sv;
  const ScreenVertex<Real>* const* v;
  const FaceParams<Real>* fp;
  const int* cand;
  const Real* cz;
  const int* touched;
  int all;
  const ParamsOf& params_of;
  int in_f;
  Real x, y, z_in;
  const Tolerances<Real>& tol;
  Real slack;

  // The face the ray leaves by and its depth: the exit of a regular step, the candidate a
  // strategy without resolution goes on with otherwise.
  TETCAST_STEP int Out() const { return cand[0]; }
  TETCAST_STEP Real OutZ() const { return cz[0]; }
  // Where an edge or vertex exit leaves the cell: the common depth and the scalar there.
  TETCAST_STEP Real EdgeZ() const { return cz[0]; }
  TETCAST_STEP Real EdgeT() const { return fp[cand[0]].T(x, y); }
  // The scalar where the ray leaves by face `out`, and its depth, not before the entry's.
  TETCAST_STEP Real ExitT(int out) const { return fp[out].T(x, y); }
  TETCAST_STEP static Real NotBefore(Real z_out, Real) { return z_out; }

  // Counts the hit kind of a degenerate step: a vertex if some candidate face has the pixel on a
  // vertex, else an edge if some has it on an edge.
  void CountHitKind(FrameStats& st) const {
    Degeneracy worst = Degeneracy::kNone;
    for (int i = 0; i < all; ++i) {
      const auto k = SortedLocalFace(tet, touched[i]);
      const Degeneracy d = ClassifyOnTriangle(sv[k[0]], sv[k[1]], sv[k[2]], x, y, tol.bary);
      if (d == Degeneracy::kVertex || (d == Degeneracy::kEdge && worst == Degeneracy::kNone)) worst = d;
    }
    if (worst != Degeneracy::kNone) ++st.degenerate[worst == Degeneracy::kEdge ? "edge" : "vertex"];
  }

  // The perturbation strategy: the exit test again with the pixel moved off the edge; on a unique
  // face, `out` and its depth at the real pixel.
  bool Perturbed(int& out, Real& z_out) const {
    Real qx, qy;
    MeRayTetCells<Real>::PerturbedPixel(v, x, y, tol, qx, qy);
    int pc[4];
    Real pz[4];
    int m = InclusionCandidates(v, in_f, qx, qy, z_in, tol, params_of, pc, pz);
    if (in_f < 0) m = MeRayTetCells<Real>::DropEntrySide(pc, pz, m, z_in, tol.z);
    m = MeRayTetCells<Real>::KeepFarthest(pc, pz, m, slack);
    if (m != 1) return false;
    out = pc[0];
    z_out = fp[out].Z(x, y);  // the depth is the real ray's
    return true;
  }
};

}  // namespace tetcast
