// The ME-Ray family (Pina, Bentes and Farias; thesis 4.1.2 ME-Ray and 4.1.3 EME-Ray): the one
// walk both renderers share, on tetrahedral meshes and on meshes with hexahedra. It is a template
// over two policies:
//   Cells      how the walk sees the mesh's cells: MeRayTetCells (meray_tet_cells.h, the thesis's
//              algorithm, what the thesis tables and the instruction gate measure) or
//              MeRayMixedCells (meray_mixed_cells.h: tets and hexes bounded by triangular facets);
//   FaceSource where a face's parameters come from: ME-Ray (meray.cpp, created_faces.h) creates
//              a face the first time a ray needs it and keeps it for the frame; EME-Ray
//              (emeray.cpp) stores no face and recomputes the parameters at every use.
//
// Preprocessing: the vertex list, the cell list, each cell's face neighbours (the cells sharing a
// face with it), the boundary faces (they give the visible faces) and, for the Use-set strategy,
// each vertex's Use-set (the cells incident to it). There is no face table: a face is named by a
// cell and a local face index, and boundary faces are packed in one 32-bit code.
//
// Per frame: transform the vertices, find the visible (front-facing) boundary faces, project them
// into per-pixel entry lists in depth order (as Bunyk, render/frame/pixel_entry_lists.h), and walk each
// pixel's ray from cell to face neighbour. The exit test is the policy's (Cells::Step: for tets
// the thesis's inclusion test), and what follows it is written here once. On leaving the mesh the
// ray resumes at the next deeper entry of its pixel's list.
//
// Degenerate rays (thesis 5.3): the ray leaves by an edge or a vertex (several exits at one
// depth) or no exit is found. Then, by strategy:
//   useset  (published, the default): integrate this cell up to the exit depth and search the
//           cells of the current cell's vertices' Use-sets for the one the ray continues in
//           (Cells::Continuation); if none does, the ray has left the mesh there and resumes
//           from its pixel list;
//   perturb: repeat the exit test with the pixel moved off the edge (by a few tolerance widths
//           of the current cell), take the unique face found, evaluated at the real pixel;
//   none:   take the candidate the exit test offers; with no candidate the ray is lost.
// Events are counted as docs/renderers.md says: `edge` / `vertex` (hit classification of the
// candidates), `no_exit`, `multiple_exits`, `useset_resolved`, `useset_failed`, `perturbed`,
// `step_bound`; a ray abandoned for any reason counts once in rays_lost.
//
// FaceSource provides:
//   static constexpr const char* kName;        the registry name
//   static constexpr bool kKeepsFaces;         whether faces are reused (reports faces_reused)
//   void Prepare(const Cells&, MemoryLedger&);           view-independent part of its storage
//   void BeginFrame(int workers);                        forget the previous frame's faces
//   FaceParams<Real> Get(uint32_t cell, int f, int worker, FaceCounters&, Compute compute);
//                                               the parameters of face f of `cell`; compute()
//                                               makes them; safe from several workers
//
// Cells provides Prepare(mesh, use_sets, algorithm, ledger), Boundary(), NumKeys(), Key(cell, f),
// AcrossKey(cell, f), Split(code, cell, f), OutwardFace(code), SortedFace(cell, f),
// EntryT(...), Step(..., then), Continuation(...) and Across(cell, f, next, next_f); its step
// view (TetStep, MixedStep) kind, interpolated, Out(), OutZ(), EdgeZ(), EdgeT(), ExitT(out),
// NotBefore(z_out, z_in), CountHitKind(stats) and Perturbed(out, z_out).
//   void EndFrame(MemoryLedger&);                        report the frame's peak
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "integrate/segment_chain.h"
#include "render/frame/mixed_cells.h"
#include "render/frame/face_params.h"
#include "render/frame/pixel_entry_lists.h"
#include "render/frame/ray_accumulator.h"
#include "render/frame/renderer.h"
#include "render/frame/screen_vertex.h"
#include "render/frame/traversal.h"

namespace tetcast {

// Counts of face-parameter work, kept per worker (no map look-ups on the hot path).
struct FaceCounters {
  uint64_t computed = 0;
  uint64_t reused = 0;
};

template <typename Real, typename Cells, typename FaceSource>
class MeRayFamilyRenderer final : public Renderer {
 public:
  explicit MeRayFamilyRenderer(const RendererOptions& o) : options_(o) {
    strategy_ = o.degenerate == DegenerateStrategy::kDefault ? DegenerateStrategy::kUseSet : o.degenerate;
  }
  std::string Name() const override { return FaceSource::kName; }

  void Prepare(const Mesh& mesh) override {
    mesh_ = &mesh;
    cells_.Prepare(mesh, strategy_ == DegenerateStrategy::kUseSet, Name(), ledger_);
    faces_.Prepare(cells_, ledger_);
    ledger_.Set("vertices", mesh.NumVertices() * sizeof(ScreenVertex<Real>));
  }

  void Render(const FrameInput& frame, Image& image, FrameStats& stats) override {
    TransformVertices(*mesh_, frame, sv_);
    FindVisibleFaces();
    ProjectVisibleFaces(frame.view.width, frame.view.height, stats);

    const Real depth_extent = DepthExtent(sv_);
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

 private:
  // One worker's counts, on its own cache lines (they are incremented at every step).
  struct alignas(64) Worker {
    FrameStats stats;
    FaceCounters faces;
  };

  // Visibility: the boundary faces the rays enter the mesh by (2D area negative for the outward
  // order, docs/renderers.md).
  void FindVisibleFaces() {
    visible_.clear();
    for (uint32_t code : cells_.Boundary()) {
      const auto o = cells_.OutwardFace(code);
      const auto &a = sv_[o[0]], &b = sv_[o[1]], &c = sv_[o[2]];
      if ((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y) < 0) visible_.push_back(code);
    }
    ledger_.Set("visible_faces", visible_.size() * sizeof(uint32_t), true);
  }

  // Projection: the visible faces into per-pixel entry lists in depth order. The list depths need
  // each visible face's plane once: the fill pass visits a face's pixels together, so one face of
  // parameters on the stack is enough (no stored faces here).
  void ProjectVisibleFaces(int W, int H, FrameStats& stats) {
    uint32_t held = UINT32_MAX;
    FaceParams<Real> held_params{};
    BuildPixelEntryLists<Real>(
        visible_, W, H,
        [&](uint32_t code, uint32_t id[3], const ScreenVertex<Real>* v[3]) {
          uint32_t cell;
          int f;
          cells_.Split(code, cell, f);
          const auto k = cells_.SortedFace(cell, f);
          for (int i = 0; i < 3; ++i) id[i] = k[i], v[i] = &sv_[k[i]];
        },
        [&](uint32_t code, int px, int py) {
          if (code != held) {
            uint32_t cell;
            int f;
            cells_.Split(code, cell, f);
            held = code, held_params = ComputeFace(cell, f);
          }
          return held_params.Z(Real(px), Real(py));
        },
        lists_);
    ledger_.Set("pixel_lists", lists_.Bytes(), true);
    stats.counters["list_entries"] += lists_.entries.size();
    stats.counters["visible_faces"] += visible_.size();
  }

  FaceParams<Real> ComputeFace(uint32_t cell, int f) const {
    const auto k = cells_.SortedFace(cell, f);
    return ComputeFaceParams(sv_[k[0]], sv_[k[1]], sv_[k[2]]);
  }

  FaceParams<Real> Face(uint32_t cell, int f, int worker, Worker& w) {
    return faces_.Get(cell, f, worker, w.faces, [&] { return ComputeFace(cell, f); });
  }

  // Traversal and compositing of one pixel's ray: from each entry of its list not yet passed, cell
  // to face neighbour until the ray leaves the mesh, integrating a segment per cell.
  void TracePixel(const FrameInput& frame, const Tolerances<Real>& tol, int px, int py, int worker, Image& image,
                  Worker& w) {
    const Mesh& mesh = *mesh_;
    TraceEntryList(lists_, frame, tol.z, px, py, image, w.stats,
                   [&](const PixelEntry<Real>& entry, RayAccumulator& acc, SegmentChain& chain, Real& z_done) {
                     return WalkFromEntry(frame, tol, mesh, entry, Real(px), Real(py), worker, w, acc, chain, z_done);
                   });
  }

  // The walk from one entry of the pixel's list: each step asks the cell policy for the exit,
  // resolves a degenerate one by the strategy, integrates the cell's segment and crosses to the
  // neighbour, until the ray leaves the mesh or saturates (false) or is lost (true). Inlined
  // into TracePixel, as it was written there.
  [[gnu::always_inline]] bool WalkFromEntry(const FrameInput& frame, const Tolerances<Real>& tol, const Mesh& mesh,
                                            const PixelEntry<Real>& entry, Real x, Real y, int worker, Worker& w,
                                            RayAccumulator& acc, SegmentChain& chain, Real& z_done) {
    FrameStats& st = w.stats;
    const Real slack = tol.z * 16;  // "the same depth" for faces meeting at an edge (as UseSetContinuation)
    const double term = frame.scene.termination_opacity;
    uint32_t cell;
    int in_f;
    cells_.Split(entry.face, cell, in_f);
    Real z_in = entry.z, t_in = Cells::EntryT(mesh, sv_, Face(cell, in_f, worker, w), cell, in_f, x, y);
    uint32_t prev = kNoFacet;
    enum class Then { kStep, kLeft, kLost };  // what follows a step: the next one, or the ray's end
    for (long steps = 0;; ++steps) {
      if (steps >= frame.max_steps_per_ray) {
        ++st.degenerate["step_bound"];
        return true;
      }
      auto face = [&](int f) { return Face(cell, f, worker, w); };
      const Then then = cells_.Step(mesh, sv_, cell, in_f, x, y, z_in, tol, slack, face, [&](auto& d) -> Then {
        if (d.interpolated) ++st.degenerate["interpolated_exit"];
        int out = d.kind == ExitKind::kRegular ? d.Out() : -1;  // the face the ray leaves by
        Real z_out = d.kind == ExitKind::kRegular ? d.OutZ() : Real(0);
        if (d.kind != ExitKind::kRegular) {
          d.CountHitKind(st);
          ++st.degenerate[d.kind == ExitKind::kNoExit ? "no_exit" : "multiple_exits"];
          if (strategy_ == DegenerateStrategy::kUseSet) {
            // Leaving by an edge or vertex: this cell's segment ends at the common depth; with no
            // face beyond, the cell does not continue the ray and the search starts where we are.
            Real z_at = z_in, t_at = t_in;
            if (d.kind == ExitKind::kOnEdge) {
              z_at = d.EdgeZ();
              t_at = d.EdgeT();
              ++st.face_crossings;
              if (z_at > z_in) acc.Add(chain.Segment(t_in, t_at, double(z_at - z_in) * frame.length_scale));
              z_done = z_at;
              if (acc.Done(term)) {
                ++st.early_terminations;
                return Then::kLeft;
              }
            }
            const uint32_t next = cells_.Continuation(cell, prev, sv_, x, y, z_at, tol, slack);
            if (next == kNoFacet) {
              // No cell goes on from here: the ray has left the mesh by this edge or vertex.
              ++st.degenerate["useset_failed"];
              return Then::kLeft;
            }
            ++st.degenerate["useset_resolved"];
            prev = cell;
            cell = next;
            in_f = -1;
            z_in = z_at;
            t_in = t_at;
            return Then::kStep;
          }
          if (strategy_ == DegenerateStrategy::kPerturb && d.Perturbed(out, z_out)) ++st.degenerate["perturbed"];
          if (out < 0) {
            if (d.kind == ExitKind::kNoExit) return Then::kLost;  // nowhere to go
            out = d.Out();
            z_out = d.OutZ();
          }
        }
        const Real t_out = d.ExitT(out);
        z_out = d.NotBefore(z_out, z_in);
        ++st.face_crossings;
        if (z_out > z_in) acc.Add(chain.Segment(t_in, t_out, double(z_out - z_in) * frame.length_scale));
        z_done = z_out;
        if (acc.Done(term)) {
          ++st.early_terminations;
          return Then::kLeft;
        }
        uint32_t next;
        int next_f;
        if (!cells_.Across(cell, out, next, next_f)) return Then::kLeft;  // left the mesh: resume from the pixel list
        prev = cell;
        cell = next;
        in_f = next_f;
        z_in = z_out;
        t_in = t_out;
        return Then::kStep;
      });
      if (then != Then::kStep) return then == Then::kLost;
    }
  }

  RendererOptions options_;
  DegenerateStrategy strategy_;
  const Mesh* mesh_ = nullptr;
  Cells cells_;
  FaceSource faces_;
  std::vector<ScreenVertex<Real>> sv_;
  std::vector<uint32_t> visible_;
  PixelEntryLists<Real> lists_;
};

}  // namespace tetcast
