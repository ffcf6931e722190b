// The ME-Ray family (Pina, Bentes and Farias; thesis 4.1.2 ME-Ray and 4.1.3 EME-Ray): everything
// the two renderers share. They differ in one point only, where a face's parameters come from,
// and that is the `FaceSource` template parameter:
//   ME-Ray  (meray.cpp)  creates a face the first time a ray needs it and keeps it for the frame;
//   EME-Ray (emeray.cpp) stores no face and recomputes the parameters at every use.
//
// Preprocessing: the vertex list, the cell list, each cell's face neighbours (the cells sharing a
// face with it), the boundary faces (they give the visible faces) and, for the Use-set strategy,
// each vertex's Use-set (the cells incident to it). There is no face table: a face is named by a
// cell and a local face index, and boundary faces are packed as cell * 4 + local.
//
// Per frame: transform the vertices, find the visible (front-facing) boundary faces, project them
// into per-pixel entry lists in depth order (as Bunyk, render/frame/pixel_entry_lists.h), and walk each
// pixel's ray from cell to face neighbour. The exit face is the thesis's inclusion test
// (traversal.h InclusionCandidates): the faces of the current cell, other than the entry face,
// whose projection contains the pixel beyond the current depth. On leaving the mesh the ray
// resumes at the next deeper entry of its pixel's list.
//
// Degenerate rays (thesis 5.3). Several candidates can mean two different things:
//   - some of them only touch the point where the ray came in (it entered near an edge of the
//     entry face): the candidates at the farthest depth are the exits, and if that is one face
//     the step is regular;
//   - several faces at the farthest depth, or no face at all: the ray leaves by an edge or a
//     vertex. Then, by strategy:
//       useset  (published, the default): integrate this cell up to the exit depth and search the
//               cells of the current cell's vertices' Use-sets for the one the ray continues in
//               (traversal.h UseSetContinuation); if none does, the ray has left the mesh there
//               and resumes from its pixel list;
//       perturb: repeat the inclusion test with the pixel moved off the edge (by a few tolerance
//               widths of the current cell), take the unique face found, evaluated at the real
//               pixel;
//       none:   take the first farthest candidate; with no candidate the ray is lost.
// Events are counted as docs/renderers.md says: `edge` / `vertex` (hit classification of the
// candidates), `no_exit`, `multiple_exits`, `useset_resolved`, `useset_failed`, `perturbed`,
// `step_bound`; a ray abandoned for any reason counts once in rays_lost.
//
// FaceSource provides:
//   static constexpr const char* kName;        the registry name
//   static constexpr bool kKeepsFaces;         whether faces are reused (reports faces_reused)
//   void Prepare(const MeRayTopology&, MemoryLedger&);   view-independent part of its storage
//   void BeginFrame(int workers);                        forget the previous frame's faces
//   FaceParams<Real> Get(uint32_t cell, int local, int worker, FaceCounters&, Compute compute);
//                                               the parameters of local face `local` of `cell`;
//                                               compute() makes them; safe from several workers
//   void EndFrame(MemoryLedger&);                        report the frame's peak
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "integrate/segment_chain.h"
#include "mesh/topology.h"
#include "render/frame/face_params.h"
#include "render/frame/pixel_entry_lists.h"
#include "render/frame/ray_accumulator.h"
#include "render/frame/renderer.h"
#include "render/frame/screen_vertex.h"
#include "render/frame/traversal.h"

namespace tetcast {

// What ME-Ray and EME-Ray build at preprocessing besides the mesh's own vertex and cell lists.
struct MeRayTopology {
  std::vector<std::array<int32_t, 4>> neighbours;  // cell across local face i, or kNoCell
  Csr use_sets;                                     // empty unless the strategy is useset
  std::vector<uint32_t> boundary;                   // boundary faces as cell * 4 + local
};

// Counts of face-parameter work, kept per worker (no map look-ups on the hot path).
struct FaceCounters {
  uint64_t computed = 0;
  uint64_t reused = 0;
};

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

template <typename Real, typename FaceSource>
class MeRayFamilyRenderer final : public Renderer {
 public:
  explicit MeRayFamilyRenderer(const RendererOptions& o) : options_(o) {
    strategy_ = o.degenerate == DegenerateStrategy::kDefault ? DegenerateStrategy::kUseSet : o.degenerate;
  }
  std::string Name() const override { return FaceSource::kName; }

  void Prepare(const Mesh& mesh) override {
    // Boundary faces are packed as cell * 4 + local in 32 bits.
    if (mesh.NumTets() >= (std::size_t{1} << 30))
      throw RefusedError(Name() + ": meshes of 2^30 cells or more are not supported");
    mesh_ = &mesh;
    topo_.neighbours = BuildNeighbours(mesh);
    topo_.boundary.clear();
    for (uint32_t t = 0; t < mesh.NumTets(); ++t)
      for (int i = 0; i < 4; ++i)
        if (topo_.neighbours[t][i] == kNoCell) topo_.boundary.push_back(t * 4 + static_cast<uint32_t>(i));
    topo_.boundary.shrink_to_fit();
    if (strategy_ == DegenerateStrategy::kUseSet) topo_.use_sets = BuildUseSets(mesh);
    faces_.Prepare(topo_, ledger_);
    ledger_.Set("vertices", mesh.NumVertices() * sizeof(ScreenVertex<Real>));
    ledger_.Set("cells", mesh.NumTets() * sizeof(Tet));
    ledger_.Set("neighbours", topo_.neighbours.size() * sizeof(topo_.neighbours[0]));
    ledger_.Set("boundary_faces", topo_.boundary.size() * sizeof(uint32_t));
    if (strategy_ == DegenerateStrategy::kUseSet) ledger_.Set("use_sets", topo_.use_sets.Bytes());
  }

  void Render(const FrameInput& frame, Image& image, FrameStats& stats) override {
    const Mesh& mesh = *mesh_;
    const int W = frame.view.width, H = frame.view.height;
    TransformVertices(mesh, frame, sv_);

    // Visible boundary faces: the ray enters the cell through them (2D area negative for the
    // outward order, docs/renderers.md).
    visible_.clear();
    for (uint32_t code : topo_.boundary) {
      const auto o = LocalFaceVertices(mesh.tets[code >> 2], static_cast<int>(code & 3));
      const auto &a = sv_[o[0]], &b = sv_[o[1]], &c = sv_[o[2]];
      if ((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y) < 0) visible_.push_back(code);
    }
    ledger_.Set("visible_faces", visible_.size() * sizeof(uint32_t), true);

    // The list depths need each visible face's plane once: the fill pass visits a face's pixels
    // together, so one face of parameters on the stack is enough (no stored faces here).
    uint32_t held = UINT32_MAX;
    FaceParams<Real> held_params{};
    BuildPixelEntryLists<Real>(
        visible_, W, H,
        [&](uint32_t code, uint32_t id[3], const ScreenVertex<Real>* v[3]) {
          const auto k = SortedLocalFace(mesh.tets[code >> 2], static_cast<int>(code & 3));
          for (int i = 0; i < 3; ++i) id[i] = k[i], v[i] = &sv_[k[i]];
        },
        [&](uint32_t code, int px, int py) {
          if (code != held) held = code, held_params = ComputeFace(code >> 2, static_cast<int>(code & 3));
          return held_params.Z(Real(px), Real(py));
        },
        lists_);
    ledger_.Set("pixel_lists", lists_.Bytes(), true);
    stats.counters["list_entries"] += lists_.entries.size();
    stats.counters["visible_faces"] += visible_.size();

    Real depth_extent = 0;
    for (const auto& v : sv_) depth_extent = std::max(depth_extent, std::abs(v.z));
    const Tolerances<Real> tol = MakeTolerances<Real>(options_, depth_extent);
    const int threads = std::max(1, options_.threads);
    faces_.BeginFrame(threads);
    std::vector<Worker> workers(threads);
    ForEachFootprintPixel(lists_, threads,
                          [&](int px, int py, int w) { TracePixel(frame, tol, px, py, w, image, workers[w]); });
    FaceCounters faces;
    for (const Worker& w : workers) {
      stats.Merge(w.stats);
      faces.computed += w.faces.computed;
      faces.reused += w.faces.reused;
    }
    stats.counters["faces_computed"] += faces.computed;
    if (FaceSource::kKeepsFaces) stats.counters["faces_reused"] += faces.reused;
    faces_.EndFrame(ledger_);
  }

  // For tests: the preprocessing structures.
  const MeRayTopology& Topology() const { return topo_; }

 private:
  // One worker's counts, on its own cache lines (they are incremented at every step).
  struct alignas(64) Worker {
    FrameStats stats;
    FaceCounters faces;
  };

  FaceParams<Real> ComputeFace(uint32_t cell, int local) const {
    const auto k = SortedLocalFace(mesh_->tets[cell], local);
    return ComputeFaceParams(sv_[k[0]], sv_[k[1]], sv_[k[2]]);
  }

  FaceParams<Real> Face(uint32_t cell, int local, int worker, Worker& w) {
    return faces_.Get(cell, local, worker, w.faces, [&] { return ComputeFace(cell, local); });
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

  // Counts the hit kind of a degenerate step: a vertex if some candidate face has the pixel on a
  // vertex, else an edge if some has it on an edge.
  void CountHitKind(const Tet& tet, const int cand[4], int n, Real x, Real y, const Tolerances<Real>& tol,
                    FrameStats& st) const {
    Degeneracy worst = Degeneracy::kNone;
    for (int i = 0; i < n; ++i) {
      const auto k = SortedLocalFace(tet, cand[i]);
      const Degeneracy d = ClassifyOnTriangle(sv_[k[0]], sv_[k[1]], sv_[k[2]], x, y, tol.bary);
      if (d == Degeneracy::kVertex || (d == Degeneracy::kEdge && worst == Degeneracy::kNone)) worst = d;
    }
    if (worst != Degeneracy::kNone) ++st.degenerate[worst == Degeneracy::kEdge ? "edge" : "vertex"];
  }

  // The pixel moved off an edge or vertex of `tet` for the perturbation strategy: a few tolerance
  // widths of the cell's projected size, in a direction parallel to no grid line or diagonal.
  void PerturbedPixel(const ScreenVertex<Real>* const v[4], Real x, Real y, const Tolerances<Real>& tol, Real& px,
                      Real& py) const {
    Real lo_x = v[0]->x, hi_x = v[0]->x, lo_y = v[0]->y, hi_y = v[0]->y;
    for (int i = 1; i < 4; ++i) {
      lo_x = std::min(lo_x, v[i]->x), hi_x = std::max(hi_x, v[i]->x);
      lo_y = std::min(lo_y, v[i]->y), hi_y = std::max(hi_y, v[i]->y);
    }
    const Real d = Real(8) * tol.bary * std::max(hi_x - lo_x, hi_y - lo_y);
    px = x + d * Real(0.9396926), py = y + d * Real(0.3420201);  // 20 degrees
  }

  void TracePixel(const FrameInput& frame, const Tolerances<Real>& tol, int px, int py, int worker, Image& image,
                  Worker& w) {
    FrameStats& st = w.stats;
    uint32_t begin, end;
    lists_.Range(px, py, begin, end);
    if (begin == end) return;
    ++st.rays;
    const Real x = Real(px), y = Real(py);
    const Real slack = tol.z * 16;  // "the same depth" for faces meeting at an edge (as UseSetContinuation)
    const auto& tets = mesh_->tets;
    const auto& nb = topo_.neighbours;
    RayAccumulator acc;
    SegmentChain chain(frame.integrator);
    const double term = frame.scene.termination_opacity;
    Real z_done = -std::numeric_limits<Real>::infinity();  // depth the ray has reached
    bool lost = false, first = true;
    for (uint32_t e = begin; e < end && !acc.Done(term); ++e) {
      const PixelEntry<Real>& entry = lists_.entries[e];
      if (entry.z < z_done - tol.z) continue;  // an entry the walk already passed
      ++st.boundary_entries;
      if (!first) ++st.reentries;
      first = false;
      uint32_t cell = entry.face >> 2;
      int in_local = static_cast<int>(entry.face & 3);
      Real z_in = entry.z, t_in = Face(cell, in_local, worker, w).T(x, y);
      int32_t prev = kNoCell;
      for (long steps = 0;; ++steps) {
        if (steps >= frame.max_steps_per_ray) {
          ++st.degenerate["step_bound"];
          lost = true;
          break;
        }
        const Tet& tet = tets[cell];
        const ScreenVertex<Real>* v[4] = {&sv_[tet[0]], &sv_[tet[1]], &sv_[tet[2]], &sv_[tet[3]]};
        FaceParams<Real> fp[4];  // the candidates' parameters, for this step only
        auto params_of = [&](int f) -> const FaceParams<Real>& {
          fp[f] = Face(cell, f, worker, w);
          return fp[f];
        };
        int cand[4];
        Real cz[4];
        int n = InclusionCandidates(v, in_local, x, y, z_in, tol, params_of, cand, cz);
        if (in_local < 0) n = DropEntrySide(cand, cz, n, z_in, tol.z);
        int touched[4];  // every face the ray touches beyond the entry, for the hit classification
        const int all = n;
        std::copy(cand, cand + n, touched);
        n = KeepFarthest(cand, cz, n, slack);

        int out = n == 1 ? cand[0] : -1;  // the local face the ray leaves by
        Real z_out = n == 1 ? cz[0] : Real(0);
        if (n != 1) {
          CountHitKind(tet, touched, all, x, y, tol, st);
          ++st.degenerate[n == 0 ? "no_exit" : "multiple_exits"];
          if (strategy_ == DegenerateStrategy::kUseSet) {
            // Leaving by an edge or vertex: this cell's segment ends at the common depth; with no
            // face beyond, the cell does not continue the ray and the search starts where we are.
            Real z_at = z_in, t_at = t_in;
            if (n >= 2) {
              z_at = cz[0];
              t_at = fp[cand[0]].T(x, y);
              ++st.face_crossings;
              if (z_at > z_in) acc.Add(chain.Segment(t_in, t_at, double(z_at - z_in) * frame.length_scale));
              z_done = z_at;
              if (acc.Done(term)) {
                ++st.early_terminations;
                break;
              }
            }
            const int32_t avoid[1] = {prev};
            const int32_t next =
                UseSetContinuation<Real>(cell, tets, sv_, topo_.use_sets, x, y, z_at, tol, avoid, 1);
            if (next == kNoCell) {
              // No cell goes on from here: the ray has left the mesh by this edge or vertex.
              ++st.degenerate["useset_failed"];
              break;
            }
            ++st.degenerate["useset_resolved"];
            prev = static_cast<int32_t>(cell);
            cell = static_cast<uint32_t>(next);
            in_local = -1;
            z_in = z_at;
            t_in = t_at;
            continue;
          }
          if (strategy_ == DegenerateStrategy::kPerturb) {
            Real qx, qy;
            PerturbedPixel(v, x, y, tol, qx, qy);
            int pc[4];
            Real pz[4];
            int m = InclusionCandidates(v, in_local, qx, qy, z_in, tol, params_of, pc, pz);
            if (in_local < 0) m = DropEntrySide(pc, pz, m, z_in, tol.z);
            m = KeepFarthest(pc, pz, m, slack);
            if (m == 1) {
              out = pc[0];
              z_out = fp[out].Z(x, y);  // the depth is the real ray's
              ++st.degenerate["perturbed"];
            }
          }
          if (out < 0) {
            if (n == 0) {  // nowhere to go
              lost = true;
              break;
            }
            out = cand[0];
            z_out = cz[0];
          }
        }
        const Real t_out = fp[out].T(x, y);
        ++st.face_crossings;
        if (z_out > z_in) acc.Add(chain.Segment(t_in, t_out, double(z_out - z_in) * frame.length_scale));
        z_done = z_out;
        if (acc.Done(term)) {
          ++st.early_terminations;
          break;
        }
        const int32_t next = nb[cell][out];
        if (next == kNoCell) break;  // left the mesh: resume from the pixel list
        prev = static_cast<int32_t>(cell);
        in_local = LocalFaceTowards(nb[next], cell);
        cell = static_cast<uint32_t>(next);
        z_in = z_out;
        t_in = t_out;
      }
    }
    if (lost) ++st.rays_lost;
    image[static_cast<std::size_t>(py) * frame.view.width + px] = acc.ToPixel();
  }

  RendererOptions options_;
  DegenerateStrategy strategy_;
  const Mesh* mesh_ = nullptr;
  MeRayTopology topo_;
  FaceSource faces_;
  std::vector<ScreenVertex<Real>> sv_;
  std::vector<uint32_t> visible_;
  PixelEntryLists<Real> lists_;
};

}  // namespace tetcast
