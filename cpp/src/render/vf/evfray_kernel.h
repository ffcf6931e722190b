// EVF-Ray's kernel (thesis chapter 6), shared by `evfray` and its cache-study twin `evfray-teste`
// (chapter 8). The two differ only in where a ray goes after a step: EVF-Ray follows conTet to
// the next tet, Teste stays in its entry tet for as many steps as the real ray takes.
//
// Data (view independent, Model::Build):
//   vertList        the vertices in screen space (x, y, z, t), 16 B in float, refilled each frame;
//   tetList, conTet one 32-byte record per tet: its 4 vertex ids and, per local face, the tet on
//                   the other side (the tet itself on the boundary). Interleaved, as the authors'
//                   CPU port stores them, so a step reads one cache line of connectivity; the
//                   ledger still reports the two lists separately;
//   externalFaces   every boundary face as tet * 4 + local face;
//   compFaceTet     per worker, per tet and local face, the position of the face in
//                   computedFaces, or -1;
//   computedFaces   per worker, the parameters of the faces the rays of the current visible face
//                   have crossed; emptied after each visible face (only the slots it touched in
//                   compFaceTet are reset).
// Per frame: transform the vertices, select the visible boundary faces, sort them by depth, then
// for each one (VF): project it, walk the ray of every pixel it covers, clear computedFaces.
//
// The steps are small functions named after the thesis's profile (section 8.2; hardware.md):
// TFIZ, PVF, CZS, CmpNxFc, CmT, RdFc, CmpFc, RGB, FCBT, ClnBf; BBox, CVFC and CPxInF are the
// bounding box, edge set-up and per-pixel edge tests of RasterizeTriangle (face_raster.h); VF is
// Kernel::VF. TETCAST_EVF_STEP forces them inline (GCC otherwise keeps CmpNxFc out of line, 8%
// slower); a cache-study build defines it as [[gnu::noinline]] to get one Callgrind entry per
// function without restructuring.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/parallel.h"
#include "integrate/segment_chain.h"
#include "measure/frame_stats.h"
#include "mesh/topology.h"
#include "mesh/validate.h"
#include "render/frame/face_params.h"
#include "render/frame/face_raster.h"
#include "render/frame/frame_part.h"
#include "render/frame/ray_accumulator.h"
#include "render/frame/renderer.h"
#include "render/frame/run_compositor.h"
#include "render/frame/screen_vertex.h"
#include "render/frame/tile_bins.h"
#include "render/frame/traversal.h"

#ifndef TETCAST_EVF_STEP
#define TETCAST_EVF_STEP [[gnu::always_inline]]
#endif
// VF (per visible face) and the ray walk: left to the compiler by default, kept out of line in the
// cache-study build so that VF's own cost (VFSelf) is what is not in the named steps.
#ifndef TETCAST_EVF_CORE
#define TETCAST_EVF_CORE
#endif

namespace tetcast::evf {

// Local face i (opposite local vertex i), outward for a positively oriented tet. Must equal
// LocalFaceVertices (mesh/topology.h); Model::Build checks that it does.
inline constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

struct alignas(32) TetRecord {
  uint32_t v[4];    // tetList
  uint32_t con[4];  // conTet
};

// ---------------------------------------------------------------------------------------------
// The view-independent structures.
template <typename Real>
struct Model {
  const Mesh* mesh = nullptr;
  std::vector<ScreenVertex<Real>> vert_list;
  std::vector<TetRecord> tets;
  std::vector<uint32_t> external_faces;
  Csr use_sets;  // only for the "useset" strategy
  std::size_t zero_volume_reoriented = 0;

  void Build(const Mesh& m, bool with_use_sets) {
    mesh = &m;
    for (int i = 0; i < 4; ++i) {
      const auto lf = LocalFaceVertices(Tet{0, 1, 2, 3}, i);
      for (int k = 0; k < 3; ++k)
        if (lf[k] != static_cast<uint32_t>(kFace[i][k]))
          throw std::logic_error("evfray: kFace disagrees with LocalFaceVertices");
    }
    const auto nb = BuildNeighbours(m);
    const uint32_t n = static_cast<uint32_t>(m.NumTets());
    tets.resize(n);
    for (uint32_t t = 0; t < n; ++t)
      for (int i = 0; i < 4; ++i) {
        tets[t].v[i] = m.tets[t][i];
        tets[t].con[i] = nb[t][i] == kNoCell ? t : static_cast<uint32_t>(nb[t][i]);
      }
    OrientZeroVolumeTets();
    external_faces.clear();
    for (uint32_t t = 0; t < n; ++t)
      for (int i = 0; i < 4; ++i) {
        const uint32_t o = tets[t].con[i];
        if (o == t) {
          external_faces.push_back(t * 4 + static_cast<uint32_t>(i));
          continue;
        }
        // FCBT finds the face back to t by the unique position of t in the neighbour's conTet;
        // only a duplicated tetrahedron could break that.
        for (int j = i + 1; j < 4; ++j)
          if (tets[t].con[j] == o)
            throw InputError(m.source, "tet " + std::to_string(t),
                             "shares two faces with tet " + std::to_string(o) + " (duplicated tetrahedron)");
      }
    use_sets = with_use_sets ? BuildUseSets(m) : Csr{};
    vert_list.assign(m.NumVertices(), {});
  }

 private:
  // The visibility test and the face orientations assume every tet is positively oriented.
  // ValidateAndOrient cannot orient a zero-volume tet by its volume (blunt has 77 on its plate);
  // orient each one like its neighbours instead (a shared face appears with opposite vertex
  // order in two consistently oriented tets), so its boundary faces face the right way.
  void OrientZeroVolumeTets() {
    const uint32_t n = static_cast<uint32_t>(tets.size());
    std::vector<uint32_t> pending;
    std::vector<uint8_t> settled(n, 1);
    for (uint32_t t = 0; t < n; ++t)
      if (IsZeroVolume(*mesh, mesh->tets[t])) pending.push_back(t), settled[t] = 0;
    for (bool progress = true; progress && !pending.empty();) {
      progress = false;
      for (std::size_t k = 0; k < pending.size();) {
        const uint32_t t = pending[k];
        int flip = -1;
        for (int i = 0; i < 4 && flip < 0; ++i) {
          const uint32_t o = tets[t].con[i];
          if (o == t || !settled[o]) continue;
          int j = 0;
          while (j < 4 && tets[o].con[j] != t) ++j;
          if (j == 4) continue;
          const uint32_t a[3] = {tets[t].v[kFace[i][0]], tets[t].v[kFace[i][1]], tets[t].v[kFace[i][2]]};
          const uint32_t b[3] = {tets[o].v[kFace[j][0]], tets[o].v[kFace[j][1]], tets[o].v[kFace[j][2]]};
          int at = 0;
          while (at < 3 && b[at] != a[0]) ++at;
          // Consistent when o lists the face as (a0, a2, a1) up to rotation.
          flip = (at < 3 && b[(at + 1) % 3] == a[2]) ? 0 : 1;
        }
        if (flip < 0) {
          ++k;
          continue;
        }
        if (flip) {
          // Swapping local vertices 2 and 3 swaps local faces 2 and 3 with them.
          std::swap(tets[t].v[2], tets[t].v[3]);
          std::swap(tets[t].con[2], tets[t].con[3]);
          ++zero_volume_reoriented;
        }
        settled[t] = 1;
        pending[k] = pending.back();
        pending.pop_back();
        progress = true;
      }
    }
  }
};

// ---------------------------------------------------------------------------------------------
// Per-worker state: the thesis's compFaceTet and computedFaces, and the counters of its work.
struct Counters {
  uint64_t face_crossings = 0, boundary_entries = 0, reentries = 0, faces_computed = 0, faces_reused = 0;
  uint64_t edge = 0, vertex = 0, perturbed = 0, no_exit = 0, step_bound = 0;
  uint64_t useset_resolved = 0, useset_failed = 0, edge_on_exit = 0;
};

template <typename Real>
// Cache-line aligned: workers sit side by side in one vector and their counters change at every
// step; unaligned, two workers' counters share a line and the cores fight over it.
struct alignas(64) Worker {
  std::vector<int32_t> comp_face_tet;            // compFaceTet: 4 slots per tet
  std::vector<FaceParams<Real>> computed_faces;  // computedFaces
  std::vector<uint32_t> computed_slots;          // the compFaceTet slot of each computed face
  std::size_t peak_faces = 0;                    // longest computedFaces of the frame
  Counters n;

  void Allocate(std::size_t num_tets) { comp_face_tet.assign(num_tets * 4, -1); }
  // Bytes of one computed face: its parameters and the slot that ClnBf resets.
  static constexpr std::size_t kFaceBytes = sizeof(FaceParams<Real>) + sizeof(uint32_t);
};

// What one run (one entry into the mesh of one pixel's ray) did.
struct RunResult {
  uint32_t crossings = 0;  // faces crossed = segments integrated
  double z0 = 0, z1 = 0;   // depth range of the run
  bool lost = false, terminated = false;
};

// The visible faces of the frame, in depth order.
struct VisibleFace {
  float depth;    // nearest vertex
  uint32_t face;  // tet * 4 + local face
};

// ---------------------------------------------------------------------------------------------
// The steps of the walk (thesis section 8.2 names).

// The exit decision of CmpNxFc: the local face, how many dividing lines it needed that pass
// through the pixel (1: the ray crosses an edge, 2 or 3: a vertex), and whether it perturbed.
struct ExitChoice {
  int local = -1;
  int near = 0;
  bool perturbed = false;
};

// CmpNxFc's full decision, in one pass: every line's sign, nearness and symbolic side; the lines
// near the pixel are set aside ("certain" signs); if the rest do not decide, the ray passes through
// an edge or a vertex and the degenerate strategy decides. CmpNxFc calls it for the steps its
// signs alone do not settle; out of line: rare, and it keeps the common step's code short.
template <typename Real>
[[gnu::noinline]] ExitChoice CmpNxFcDegenerate(const TetRecord& tet, const ScreenVertex<Real>* vert_list, int entry,
                                               Real px, Real py, Real eps, DegenerateStrategy strategy) {
  const int* f = kFace[entry];
  const ScreenVertex<Real>& P = vert_list[tet.v[entry]];
  const ScreenVertex<Real>&A = vert_list[tet.v[f[0]]], &B = vert_list[tet.v[f[1]]], &C = vert_list[tet.v[f[2]]];
  const bool ccw = (B.x - A.x) * (C.y - A.y) - (C.x - A.x) * (B.y - A.y) > 0;
  int sign[3], symbolic[3], certain[3];
  int near = 0;
  bool is_near[3];
  for (int j = 0; j < 3; ++j) {
    const int m = f[j];
    const bool p_low = tet.v[entry] < tet.v[m];
    const ScreenVertex<Real>& V = vert_list[tet.v[m]];
    const ScreenVertex<Real>& lo = p_low ? P : V;
    const ScreenVertex<Real>& hi = p_low ? V : P;
    const Real dx = hi.x - lo.x, dy = hi.y - lo.y;
    const Real e = dx * (py - lo.y) - dy * (px - lo.x);
    // t = orientation of (a, b, c) times the edge function of P -> m.
    const bool flip = p_low != ccw;
    const Real t = flip ? -e : e;
    sign[j] = (t > 0) - (t < 0);
    const Real len2 = dx * dx + dy * dy;
    // A line of zero length (m straight behind P) decides nothing: the face it would bound is
    // seen edge-on.
    is_near[j] = len2 > 0 && std::abs(e) <= eps * len2;
    near += is_near[j];
    const int s = dy != 0 ? (dy > 0 ? -1 : 1) : (dx > 0 ? 1 : -1);
    symbolic[j] = len2 > 0 ? (flip ? -s : s) : 0;
    certain[j] = is_near[j] ? 0 : sign[j];
  }
  auto pick = [](const int s[3]) {
    for (int j = 0; j < 3; ++j)
      if (s[(j + 1) % 3] > 0 && s[(j + 2) % 3] < 0) return j;
    return -1;
  };
  ExitChoice c;
  int j = pick(certain);
  if (j >= 0) {
    c.local = f[j];
    return c;
  }
  // The lines clear of the pixel do not decide: the ray passes through an edge or a vertex.
  c.near = near;
  if (strategy == DegenerateStrategy::kNone) {
    j = pick(sign);
  } else if (strategy == DegenerateStrategy::kPerturb) {
    int resolved[3];
    for (int k = 0; k < 3; ++k) resolved[k] = is_near[k] ? symbolic[k] : sign[k];
    j = pick(resolved);
    c.perturbed = j >= 0 && near > 0;
    // The perturbation can push the pixel across the entry face's own edge when a dividing line
    // lies along it (P straight behind an entry vertex, as on blunt's and post's collapsed
    // cells): the pixel is inside the entry face, so then the computed sides stand.
    if (j < 0) j = pick(sign);
  } else {
    j = near > 0 ? -1 : pick(sign);
  }
  c.local = j >= 0 ? f[j] : -1;
  return c;
}

// CmpNxFc: the face the ray through (px, py) leaves the tet by, having entered it through local
// face `entry`, by projecting the opposite vertex P onto the entry face. In screen space that
// projection is P's own (x, y). The segments from P to the entry face's vertices a, b, c cut the
// entry triangle into three sub-triangles, which are the projections of the tet's other three
// faces; the ray leaves by the face whose sub-triangle holds the pixel: the face opposite a when
// the pixel lies between the lines P-b and P-c, and so on. Derivation: with barycentrics l of the
// pixel and m of P in (a, b, c), the ray's point in the tet has weights l_k - w m_k on a, b, c
// and w on P, growing from w = 0; it leaves when the first weight reaches 0, i.e. by the face
// opposite the k with the smallest l_k / m_k among m_k > 0. Comparing l_a / m_a with l_b / m_b is
// the sign of l_a m_b - l_b m_a, which is the side of the pixel of the line P-c (over the
// triangle's area): so three 2D edge functions decide, no face parameters are needed, and the
// rule holds wherever P projects (inside or outside the entry triangle).
//
// Each line is evaluated as the edge function of the mesh edge in canonical (vertex id) order, so
// every tet around an edge sees the same value and neighbouring tets cannot disagree about the
// side the ray passes on (such disagreement is how a walk loops around the tets sharing an edge,
// as the authors' code can). A line closer to the pixel than eps times the edge's projected
// length is a degenerate ray (through that edge; two or three lines: through P): with "perturb"
// the pixel is moved by
// (+e, +e^2), e -> 0, for that decision only (the rasterizer's tie-break, face_raster.h), so the
// side is the sign of the edge's derivative along that direction; "none" takes the computed
// signs as they are; "useset" reports the event and lets the walk search the Use-sets.
//
// The common step pays only for what decides it: first the three signs alone; if they pick a
// face j, only the two lines that decided it (the ones next to j) are tested for nearness, and if
// neither is near, that face is the answer: those two signs are then certain ones, and no earlier
// j can be picked by certain signs that the plain signs did not pick first. Any other step takes
// the full decision (CmpNxFcDegenerate), which computes the same lines again. Same arithmetic, same
// answers as the one pass alone.
template <typename Real>
TETCAST_EVF_STEP inline ExitChoice CmpNxFc(const TetRecord& tet, const ScreenVertex<Real>* vert_list, int entry, Real px,
                                           Real py, Real eps, DegenerateStrategy strategy) {
  const int* f = kFace[entry];
  const ScreenVertex<Real>& P = vert_list[tet.v[entry]];
  const ScreenVertex<Real>&A = vert_list[tet.v[f[0]]], &B = vert_list[tet.v[f[1]]], &C = vert_list[tet.v[f[2]]];
  const bool ccw = (B.x - A.x) * (C.y - A.y) - (C.x - A.x) * (B.y - A.y) > 0;
  Real dx[3], dy[3], e[3];
  bool pos[3], neg[3];
  for (int j = 0; j < 3; ++j) {
    const int m = f[j];
    const bool p_low = tet.v[entry] < tet.v[m];
    const ScreenVertex<Real>& V = vert_list[tet.v[m]];
    const ScreenVertex<Real>& lo = p_low ? P : V;
    const ScreenVertex<Real>& hi = p_low ? V : P;
    dx[j] = hi.x - lo.x, dy[j] = hi.y - lo.y;
    e[j] = dx[j] * (py - lo.y) - dy[j] * (px - lo.x);
    const Real t = p_low != ccw ? -e[j] : e[j];
    pos[j] = t > 0;
    neg[j] = t < 0;
  }
  auto is_near = [&](int j) {
    const Real len2 = dx[j] * dx[j] + dy[j] * dy[j];
    return len2 > 0 && std::abs(e[j]) <= eps * len2;
  };
  const int by_sign = (pos[1] && neg[2]) ? 0 : (pos[2] && neg[0]) ? 1 : (pos[0] && neg[1]) ? 2 : -1;
  if (by_sign >= 0 && !is_near((by_sign + 1) % 3) && !is_near((by_sign + 2) % 3)) {
    ExitChoice c;
    c.local = f[by_sign];
    return c;
  }
  return CmpNxFcDegenerate(tet, vert_list, entry, px, py, eps, strategy);
}

// CmT: the test inside VF for whether the face is already in computedFaces.
template <typename Real>
TETCAST_EVF_STEP inline int32_t CmT(const Worker<Real>& w, uint32_t slot) {
  return w.comp_face_tet[slot];
}

// RdFc: read an already computed face.
template <typename Real>
TETCAST_EVF_STEP inline FaceParams<Real> RdFc(Worker<Real>& w, int32_t pos) {
  ++w.n.faces_reused;
  return w.computed_faces[static_cast<std::size_t>(pos)];
}

// CmpFc: compute a face not yet computed, append it to computedFaces and record its position
// in compFaceTet. Only the exit side's slot is written: rays are parallel, so every ray crosses
// a face from the same side, and the entry side's slot would never be read.
template <typename Real>
TETCAST_EVF_STEP inline FaceParams<Real> CmpFc(Worker<Real>& w, uint32_t slot, const TetRecord& tet,
                                               const ScreenVertex<Real>* vert_list, int local) {
  const int* f = kFace[local];
  const FaceParams<Real> p = ComputeFaceParams(vert_list[tet.v[f[0]]], vert_list[tet.v[f[1]]], vert_list[tet.v[f[2]]]);
  w.comp_face_tet[slot] = static_cast<int32_t>(w.computed_faces.size());
  w.computed_faces.push_back(p);
  w.computed_slots.push_back(slot);
  ++w.n.faces_computed;
  return p;
}

// FCBT: the local face of `next` that leads back to `cur` (its unique position in next's conTet).
TETCAST_EVF_STEP inline int FCBT(const TetRecord& next, uint32_t cur) {
  return (next.con[1] == cur) + 2 * (next.con[2] == cur) + 3 * (next.con[3] == cur);
}

// RGB: composite the segment from depth z_in to z_in + dz (the chain reuses the last exit's
// transfer-function value as this entry's).
// The chain type is named, not a template parameter: the cache-study's step names match RGB<float>.
template <typename Real>
TETCAST_EVF_STEP inline void RGB(RayAccumulator& acc, BasicSegmentChain</*kInlineEnds=*/true>& chain,
                                 double length_scale, Real t_in, Real t_out, Real dz) {
  if (dz > 0) acc.Add(chain.Segment(t_in, t_out, double(dz) * length_scale));
}

// ClnBf: empty computedFaces, resetting only the compFaceTet slots it used.
template <typename Real>
TETCAST_EVF_STEP inline void ClnBf(Worker<Real>& w) {
  w.peak_faces = std::max(w.peak_faces, w.computed_faces.size());
  for (uint32_t s : w.computed_slots) w.comp_face_tet[s] = -1;
  w.computed_faces.clear();
  w.computed_slots.clear();
}

// The visible face being projected: its tet, local face, vertices and interpolation parameters.
template <typename Real>
struct VisibleFaceSetup {
  uint32_t tet;
  int local;
  uint32_t id[3];
  const ScreenVertex<Real>* v[3];
  FaceParams<Real> params;
};

// PVF: the projected vertices of the visible face (vertList is already in screen space).
template <typename Real>
TETCAST_EVF_STEP inline void PVF(const Model<Real>& m, VisibleFaceSetup<Real>& s) {
  const TetRecord& t = m.tets[s.tet];
  for (int k = 0; k < 3; ++k) {
    s.id[k] = t.v[kFace[s.local][k]];
    s.v[k] = &m.vert_list[s.id[k]];
  }
}

// TFIZ: read the visible face's tet and face ids and compute its interpolation parameters.
template <typename Real>
TETCAST_EVF_STEP inline VisibleFaceSetup<Real> TFIZ(const Model<Real>& m, uint32_t face) {
  VisibleFaceSetup<Real> s;
  s.tet = face >> 2;
  s.local = static_cast<int>(face & 3);
  PVF(m, s);
  s.params = ComputeFaceParams(*s.v[0], *s.v[1], *s.v[2]);
  return s;
}

// CZS: depth and scalar of the pixel on the visible face.
template <typename Real>
TETCAST_EVF_STEP inline void CZS(const FaceParams<Real>& p, Real px, Real py, Real& z, Real& t) {
  z = p.Z(px, py);
  t = p.T(px, py);
}

// ---------------------------------------------------------------------------------------------
// Per-pixel bookkeeping for FrameStats (rays, re-entries, lost and early-terminated rays are
// counted per pixel, but a pixel's runs come from different visible faces): 4 bits a pixel.
class RayFlags {
 public:
  enum : uint32_t { kEntered = 1, kLost = 2, kTerminated = 4 };
  void Reset(std::size_t pixels, bool concurrent) {
    words_.assign((pixels + 7) / 8, 0);
    concurrent_ = concurrent;
  }
  // Sets bits of pixel p; returns the bits it had.
  uint32_t Set(std::size_t p, uint32_t bits) {
    const unsigned shift = static_cast<unsigned>(p % 8) * 4;
    uint32_t& w = words_[p / 8];
    uint32_t old;
    if (concurrent_) {
      old = std::atomic_ref<uint32_t>(w).fetch_or(bits << shift, std::memory_order_relaxed);
    } else {
      old = w;
      w |= bits << shift;
    }
    return (old >> shift) & 15u;
  }
  void Tally(FrameStats& st) const {
    for (uint32_t w : words_)
      for (unsigned s = 0; s < 32; s += 4) {
        const uint32_t b = (w >> s) & 15u;
        st.rays += (b & kEntered) != 0;
        st.rays_lost += (b & kLost) != 0;
        st.early_terminations += (b & kTerminated) != 0;
      }
  }
  std::size_t Bytes() const { return words_.size() * sizeof(uint32_t); }

 private:
  std::vector<uint32_t> words_;
  bool concurrent_ = false;
};

// ---------------------------------------------------------------------------------------------
// The kernel: model, frame set-up, workers, and VF (the rendering core).
template <typename Real>
class Kernel {
 public:
  static constexpr std::size_t kFacesPerGroup = 16;  // visible faces per task with threads

  void Prepare(const Mesh& mesh, const RendererOptions& o) {
    options_ = o;
    strategy_ = o.degenerate == DegenerateStrategy::kDefault ? DegenerateStrategy::kPerturb : o.degenerate;
    model_.Build(mesh, strategy_ == DegenerateStrategy::kUseSet);
    workers_.assign(1, {});
    workers_[0].Allocate(mesh.NumTets());
  }

  // The view-dependent set-up: vertList in screen space, the visible faces in depth order.
  void BeginFrame(const FrameInput& frame) {
    frame_ = &frame;
    TransformVertices(*model_.mesh, frame, model_.vert_list);
    tol_ = MakeTolerances<Real>(options_, DepthExtent(model_.vert_list));
    width_ = frame.view.width;
    height_ = frame.view.height;
    // The thesis's test: a boundary face is visible when the depth at which its plane meets the
    // ray through the opposite vertex P is smaller than P's own depth (the tet lies behind the
    // face). That difference is z(P) - z_face(P) = V6 / A, with V6 the tet's signed volume
    // (times 6, negative here: face normals point out of a positive tet) and A the face's signed
    // projected area; so the test is exactly A < 0, "front-facing", which is what is evaluated:
    // it needs no division and treats zero-volume tets like their neighbours.
    visible_.clear();
    for (uint32_t face : model_.external_faces) {
      const auto [pa, pb, pc] = FaceVertices(face);
      const auto &a = *pa, &b = *pb, &c = *pc;
      if ((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y) < 0)
        visible_.push_back({static_cast<float>(std::min({a.z, b.z, c.z})), face});
    }
    std::sort(visible_.begin(), visible_.end(), [](const VisibleFace& x, const VisibleFace& y) {
      return x.depth != y.depth ? x.depth < y.depth : x.face < y.face;
    });
    if (!subset_.empty())
      visible_.erase(std::remove_if(visible_.begin(), visible_.end(),
                                    [&](const VisibleFace& v) { return !std::binary_search(subset_.begin(), subset_.end(), v.face); }),
                     visible_.end());
  }

  // The thesis's small-scale measurement (section 8.2): only `count` visible faces, the first in
  // depth order whose rays each cross at most `max_crossings` faces, found with a normal EVF-Ray
  // pass over the whole frame (untimed: call it from PrepareFrame). Later frames trace only those.
  void SelectSubset(const FrameInput& frame, int threads, std::size_t count, long max_crossings) {
    subset_.clear();
    BeginFrame(frame);
    std::vector<uint32_t> worst(visible_.size(), 0), runs(visible_.size(), 0);
    TraceAll<false>(
        threads, WorkSplit::kVisibleFaces, [&](std::size_t, uint32_t) { return frame.max_steps_per_ray; },
        [&](int, std::size_t face, uint32_t, std::size_t, const RunResult& r, const RayAccumulator&) {
          worst[face] = std::max(worst[face], r.crossings);  // one worker per face: no race
          ++runs[face];
        });
    FrameStats discard;
    CollectStats(discard);
    for (std::size_t i = 0; i < visible_.size() && subset_.size() < count; ++i)
      if (runs[i] > 0 && worst[i] <= max_crossings) subset_.push_back(visible_[i].face);
    std::sort(subset_.begin(), subset_.end());
  }
  std::size_t SubsetSize() const { return subset_.size(); }

  // VF for visible face i within the pixels of `rect`: project it, walk each covered pixel's ray
  // (steps_of(i, run) bounds or, for Teste, fixes its steps), hand each run to sink(i, run, pixel,
  // result, accumulator), then clear computedFaces. on_step(slot) sees each face crossed (tests).
  template <bool kPinned, typename StepsOf, typename Sink, typename OnStep>
  TETCAST_EVF_CORE void VF(std::size_t i, const TileRect& rect, Worker<Real>& w, StepsOf&& steps_of, Sink&& sink,
                           OnStep&& on_step) {
    const VisibleFaceSetup<Real> s = TFIZ(model_, visible_[i].face);
    uint32_t run = 0;
    // BBox, CVFC, CPxInF.
    auto trace = [&](int px, int py) {
      const Real x = Real(px), y = Real(py);
      Real z, t;
      CZS(s.params, x, y, z, t);
      RayAccumulator acc;
      const RunResult r = Walk<kPinned>(w, s.tet, s.local, x, y, z, t, steps_of(i, run), acc, on_step);
      ++w.n.boundary_entries;
      w.n.face_crossings += r.crossings;
      sink(i, run, static_cast<std::size_t>(py) * width_ + px, r, acc);
      ++run;
    };
    RasterizeTriangleInRect(*s.v[0], s.id[0], *s.v[1], s.id[1], *s.v[2], s.id[2], rect.x0, rect.y0, rect.x1, rect.y1,
                            trace);
    ClnBf(w);
  }

  // VF over every visible face, with `threads` workers taking, as they go, groups of faces
  // (WorkSplit::kVisibleFaces) or image tiles (kImageTiles: a face cut by tiles is one VF per
  // tile, and the run index counts within the tile). Sink(worker, face, run, pixel, result, acc).
  template <bool kPinned, typename StepsOf, typename Sink>
  void TraceAll(int threads, WorkSplit split, StepsOf&& steps_of, Sink&& sink) {
    threads = std::max(1, threads);
    EnsureWorkers(threads);
    auto no_step = [](uint32_t) {};
    const std::size_t n = visible_.size();
    const TileRect image{0, 0, width_, height_};
    auto vf = [&](std::size_t i, const TileRect& rect, int worker) {
      VF<kPinned>(i, rect, workers_[worker], steps_of,
                  [&](std::size_t f, uint32_t r, std::size_t p, const RunResult& res, const RayAccumulator& a) {
                    sink(worker, f, r, p, res, a);
                  },
                  no_step);
    };
    auto build_tiles = [&] {
      tiles_.Build(width_, height_, options_.tile_size, n, [&](std::size_t i) {
        const auto [a, b, c] = FaceVertices(visible_[i].face);
        return ScreenBox(*a, *b, *c);
      });
    };
    if (FramePart* const part = options_.part) {  // this process's items of a divided frame, on one thread
      if (split == WorkSplit::kImageTiles) {
        build_tiles();
        RenderTilesOfPart(*part, tiles_, [&](uint32_t i, const TileRect& rect) { vf(i, rect, 0); });
      } else {
        RenderGroupsOfPart(*part, n, [&](std::size_t i) { vf(i, image, 0); });
      }
      return;
    }
    // The progress line of long frames counts visible faces (per group of them with threads); a
    // tile split shows the elapsed time only, its faces being cut by tiles.
    Progress* const progress = frame_->progress;
    if (progress && split != WorkSplit::kImageTiles) progress->Start(n, "visible faces");
    if (threads == 1) {
      for (std::size_t i = 0; i < n; ++i) {
        vf(i, image, 0);
        if (progress) progress->Add();
      }
      return;
    }
    if (split == WorkSplit::kImageTiles) {
      build_tiles();
      ForEachTileFace(tiles_, threads, [&](uint32_t i, const TileRect& rect, int worker) { vf(i, rect, worker); });
      return;
    }
    const std::size_t groups = (n + kFacesPerGroup - 1) / kFacesPerGroup;
    ParallelFor(groups, threads, [&](std::size_t g, int worker) {
      const std::size_t end = std::min(n, (g + 1) * kFacesPerGroup);
      for (std::size_t i = g * kFacesPerGroup; i < end; ++i) vf(i, image, worker);
      if (progress) progress->Add(end - g * kFacesPerGroup);
    });
  }

  // Moves the workers' counters into `st` (and the frame's peak list length).
  void CollectStats(FrameStats& st) {
    Counters t;
    peak_faces_total_ = 0;
    std::size_t peak = 0;
    for (auto& w : workers_) {
      const Counters& c = w.n;
      t.face_crossings += c.face_crossings, t.boundary_entries += c.boundary_entries, t.reentries += c.reentries;
      t.faces_computed += c.faces_computed, t.faces_reused += c.faces_reused;
      t.edge += c.edge, t.vertex += c.vertex, t.perturbed += c.perturbed, t.no_exit += c.no_exit;
      t.step_bound += c.step_bound, t.useset_resolved += c.useset_resolved, t.useset_failed += c.useset_failed;
      t.edge_on_exit += c.edge_on_exit;
      peak = std::max(peak, w.peak_faces);
      peak_faces_total_ += w.peak_faces;
      w.n = {};
      w.peak_faces = 0;
    }
    st.face_crossings += t.face_crossings;
    st.boundary_entries += t.boundary_entries;
    st.reentries += t.reentries;
    FrameStats::AddIfAny(st.degenerate, "edge", t.edge);
    FrameStats::AddIfAny(st.degenerate, "vertex", t.vertex);
    FrameStats::AddIfAny(st.degenerate, "perturbed", t.perturbed);
    FrameStats::AddIfAny(st.degenerate, "no_exit", t.no_exit);
    FrameStats::AddIfAny(st.degenerate, "step_bound", t.step_bound);
    FrameStats::AddIfAny(st.degenerate, "useset_resolved", t.useset_resolved);
    FrameStats::AddIfAny(st.degenerate, "useset_failed", t.useset_failed);
    st.counters["faces_computed"] += t.faces_computed;
    st.counters["faces_reused"] += t.faces_reused;
    st.counters["visible_faces"] += visible_.size();
    st.counters["peak_computed_faces"] = std::max<uint64_t>(st.counters["peak_computed_faces"], peak);
    st.counters["perturbations"] += t.perturbed;
    FrameStats::AddIfAny(st.counters, "edge_on_exits", t.edge_on_exit);
    FrameStats::AddIfAny(st.counters, "zero_volume_reoriented", model_.zero_volume_reoriented);
  }

  // The structures' bytes (per-frame ones after a frame).
  void ReportMemory(MemoryLedger& ledger) const {
    const std::size_t nt = model_.tets.size();
    ledger.Set("vert_list", model_.vert_list.size() * sizeof(ScreenVertex<Real>));
    ledger.Set("tet_list", nt * sizeof(TetRecord::v));
    ledger.Set("con_tet", nt * sizeof(TetRecord::con));
    ledger.Set("external_faces", model_.external_faces.size() * sizeof(uint32_t));
    ledger.Set("comp_face_tet", workers_.size() * nt * 4 * sizeof(int32_t));
    if (strategy_ == DegenerateStrategy::kUseSet) ledger.Set("use_sets", model_.use_sets.Bytes());
  }
  void ReportFrameMemory(MemoryLedger& ledger) const {
    ledger.Set("visible_faces", visible_.size() * sizeof(VisibleFace), true);
    if (tiles_.NumTiles()) ledger.Set("tile_bins", tiles_.Bytes(), true);
    // Each worker's own list at its longest (their sum bounds what coexists).
    ledger.NotePeak("computed_faces", peak_faces_total_ * Worker<Real>::kFaceBytes);
  }

  std::size_t NumVisible() const { return visible_.size(); }
  const std::vector<VisibleFace>& Visible() const { return visible_; }
  const Model<Real>& GetModel() const { return model_; }
  Worker<Real>& GetWorker(int i) { return workers_[static_cast<std::size_t>(i)]; }
  DegenerateStrategy Strategy() const { return strategy_; }
  int Width() const { return width_; }
  int Height() const { return height_; }

 private:
  // The screen vertices of face `face` (tet * 4 + local), in the face's stored order.
  std::array<const ScreenVertex<Real>*, 3> FaceVertices(uint32_t face) const {
    const TetRecord& t = model_.tets[face >> 2];
    const int* f = kFace[face & 3];
    return {&model_.vert_list[t.v[f[0]]], &model_.vert_list[t.v[f[1]]], &model_.vert_list[t.v[f[2]]]};
  }

  void EnsureWorkers(int threads) {
    while (workers_.size() < static_cast<std::size_t>(threads)) {
      workers_.emplace_back();
      workers_.back().Allocate(model_.tets.size());
    }
  }

  // The entry face of a tet (vertices v) for the ray at (px, py) reaching depth z: among the faces whose
  // projection holds the pixel (inclusive by eps), the one whose depth there is nearest z.
  int EntryFaceAt(const ScreenVertex<Real>* const v[4], Real px, Real py, Real z) const {
    int best = -1;
    Real best_d = std::numeric_limits<Real>::infinity();
    for (int f = 0; f < 4; ++f) {
      Real l[3];
      const auto &a = *v[kFace[f][0]], &b = *v[kFace[f][1]], &c = *v[kFace[f][2]];
      if (!Barycentric2D(a, b, c, px, py, l)) continue;
      if (l[0] < -tol_.bary || l[1] < -tol_.bary || l[2] < -tol_.bary) continue;
      const Real d = std::abs(l[0] * a.z + l[1] * b.z + l[2] * c.z - z);
      if (d < best_d) best_d = d, best = f;
    }
    return best;
  }

  // One run: from the visible face's tet into the mesh until the ray leaves it (EVF-Ray), or
  // `limit` steps in the entry tet (Teste, kPinned).
  template <bool kPinned, typename OnStep>
  TETCAST_EVF_CORE RunResult Walk(Worker<Real>& w, uint32_t tet, int entry, Real px, Real py, Real z0, Real t0, long limit,
                 RayAccumulator& acc, OnStep&& on_step) {
    RunResult r;
    r.z0 = r.z1 = z0;
    uint32_t cur = tet;
    int in = entry;
    int32_t prev = kNoCell;
    Real z_in = z0, t_in = t0;
    const double term = frame_->scene.termination_opacity;
    const double length_scale = frame_->length_scale;
    // Loop invariants held in locals: the integrator's calls out of line (expm1) would otherwise
    // make the compiler reload each from the kernel at every step.
    const ScreenVertex<Real>* const vl = model_.vert_list.data();
    const TetRecord* const tets = model_.tets.data();
    const Real eps = tol_.bary;
    const DegenerateStrategy strategy = strategy_;
    BasicSegmentChain</*kInlineEnds=*/true> chain(frame_->integrator);
    for (long step = 0;; ++step) {
      if (step >= limit) {
        if (!kPinned) {
          ++w.n.step_bound;
          r.lost = true;
        }
        break;
      }
      const TetRecord& T = tets[cur];
      const ExitChoice c = CmpNxFc(T, vl, in, px, py, eps, strategy);
      if (c.near) ++(c.near >= 2 ? w.n.vertex : w.n.edge);
      Real z_out, t_out;
      uint32_t next = cur;
      int next_in = in;
      if (c.local >= 0) {
        if (c.perturbed) ++w.n.perturbed;
        const uint32_t slot = cur * 4 + static_cast<uint32_t>(c.local);
        on_step(slot);
        const int32_t pos = CmT(w, slot);
        const FaceParams<Real> fp = pos >= 0 ? RdFc(w, pos) : CmpFc(w, slot, T, vl, c.local);
        z_out = fp.Z(px, py);
        t_out = fp.T(px, py);
        if (fp.EdgeOn()) ++w.n.edge_on_exit;
        if (!kPinned) {
          next = T.con[c.local];
          if (next != cur) {
            const TetRecord& N = tets[next];
            next_in = FCBT(N, cur);
            // Start the next tet's vertex and compFaceTet reads now, so that they overlap the
            // segment's integration instead of stalling the next CmpNxFc.
            for (int k = 0; k < 4; ++k) __builtin_prefetch(&vl[N.v[k]]);
            __builtin_prefetch(&w.comp_face_tet[static_cast<std::size_t>(next) * 4]);
          }
        }
      } else if (strategy == DegenerateStrategy::kUseSet && c.near) {
        // The Use-set alternative: leave by the far end of this tet at the pixel and search the
        // tets around the vertex or edge for the one the ray continues in.
        const ScreenVertex<Real>* v[4] = {&vl[T.v[0]], &vl[T.v[1]], &vl[T.v[2]], &vl[T.v[3]]};
        Real zmin, tmin;
        if (!TetDepthRange(v, px, py, tol_.bary, zmin, tmin, z_out, t_out)) z_out = z_in, t_out = t_in;
        if (!kPinned) {
          const int32_t avoid[1] = {prev};
          const int32_t nx = UseSetContinuation<Real>(cur, model_.mesh->tets, model_.vert_list, model_.use_sets, px,
                                                      py, std::max(z_out, z_in), tol_, avoid, 1);
          if (nx == kNoCell) {
            ++w.n.useset_failed;  // nothing continues the ray: it leaves the mesh here
          } else {
            const TetRecord& N = model_.tets[static_cast<uint32_t>(nx)];
            const ScreenVertex<Real>* nv[4] = {&model_.vert_list[N.v[0]], &model_.vert_list[N.v[1]],
                                               &model_.vert_list[N.v[2]], &model_.vert_list[N.v[3]]};
            next_in = EntryFaceAt(nv, px, py, std::max(z_out, z_in));
            if (next_in < 0) {
              ++w.n.useset_failed;
            } else {
              ++w.n.useset_resolved;
              next = static_cast<uint32_t>(nx);
            }
          }
        }
      } else {
        ++w.n.no_exit;
        r.lost = true;
        break;
      }
      // Rounding near an edge can put the exit a hair before the entry: no segment, no step back.
      if (!(z_out > z_in)) z_out = z_in, t_out = t_in;
      ++r.crossings;  // the worker's face_crossings add the run's count once it ends (VF)
      RGB(acc, chain, length_scale, t_in, t_out, z_out - z_in);
      r.z1 = z_out;
      if constexpr (kPinned) continue;  // Teste: back into the entry tet, through the same face
      if (acc.Done(term)) {
        r.terminated = true;
        break;
      }
      if (next == cur) break;  // a boundary face: the run ends
      prev = static_cast<int32_t>(cur);
      cur = next;
      in = next_in;
      z_in = z_out;
      t_in = t_out;
    }
    return r;
  }

  RendererOptions options_;
  DegenerateStrategy strategy_ = DegenerateStrategy::kPerturb;
  Model<Real> model_;
  std::vector<Worker<Real>> workers_;
  const FrameInput* frame_ = nullptr;
  Tolerances<Real> tol_{};
  int width_ = 0, height_ = 0;
  std::vector<VisibleFace> visible_;
  TileBins tiles_;                // WorkSplit::kImageTiles
  std::vector<uint32_t> subset_;  // SelectSubset: the faces (tet * 4 + local) to trace, sorted
  std::size_t peak_faces_total_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Where runs go: the run compositor (depth-ordered compositing of a pixel's runs, which VF
// delivers in visible-face order) and the per-pixel flags for the frame's counts.
class RunOutput {
 public:
  // The flags are atomic with any sharing: a word holds 8 pixels, which two tiles can split.
  // With a `sink` (a frame divided by groups of visible faces), runs go there (frame_part.h).
  void Reset(int width, int height, RunSharing sharing, RunSink* sink = nullptr) {
    compositor_.Reset(width, height, sharing, sink);
    flags_.Reset(static_cast<std::size_t>(width) * height, sharing != RunSharing::kOneThread);
  }
  void Add(Image& image, std::size_t p, const RunResult& r, const RayAccumulator& acc, Counters& n) {
    const uint32_t bits =
        RayFlags::kEntered | (r.lost ? RayFlags::kLost : 0u) | (r.terminated ? RayFlags::kTerminated : 0u);
    if (flags_.Set(p, bits) & RayFlags::kEntered) ++n.reentries;
    compositor_.AddRun(image, p, r.z0, r.z1, acc);
  }
  void Finish(Image& image, double termination_opacity, FrameStats& st, MemoryLedger& ledger) {
    compositor_.Resolve(image, termination_opacity);
    flags_.Tally(st);
    st.counters["spilled_pixels"] += compositor_.SpilledPixels();
    ledger.Set("run_compositor", compositor_.Bytes(), true);
    ledger.Set("ray_flags", flags_.Bytes(), true);
  }

 private:
  RunCompositor compositor_;
  RayFlags flags_;
};

}  // namespace tetcast::evf
