// ME-Ray and EME-Ray on meshes with hexahedra (render/meray/meray_walk.h is the same family on
// tetrahedral meshes, which never come here). The algorithm is the tet walk's, on the cells of
// render/frame/mixed_cells.h: every cell is bounded by triangular facets (a hex quad is two of them), a
// face's parameters are those of one facet, and the exit test is the inclusion test over the
// current cell's facets.
//
// Preprocessing: the vertex and cell lists (tets and hexes), each cell's face neighbours (4 codes
// per tet, 6 per hex: one per quad, for both of its halves), the boundary facets and, for the
// Use-set strategy, each vertex's Use-set (the tets and hexes incident to it). Per frame: the
// visible (front-facing) boundary facets are projected into per-pixel entry lists in depth order
// and each pixel's ray walks from cell to face neighbour, resuming at its next deeper entry when
// it leaves the mesh.
//
// The exit (mixed_cells.h ExitCandidates, DecideExit): of the facets facing away from the eye
// that contain the pixel beyond the entry, the nearest; a hex whose quads fold can be non-convex
// and have a later exit, where the ray comes back in through one of its front facets. The two
// halves of a quad at their common diagonal lead into the same cell and are not a degenerate
// event. Several facets at the nearest depth, or none (also after retrying with depths
// interpolated from the facets' vertices, as the tet VF-Ray does for ill-conditioned planes), are
// a vertex or edge hit, handled by the strategy as in the tet walk: useset (default) integrates up
// to the hit and searches the cells of the current cell's vertices' Use-sets; perturb decides with
// the pixel moved off the edge; none takes the most inside candidate. Events and counters have
// the tet walk's names (docs/renderers.md), plus `interpolated_exit`.
//
// FaceStore has the tet walk's FaceSource interface with facets: Prepare(const MixedTopology&,
// MemoryLedger&), BeginFrame(workers), Get(cell, facet, worker, FaceCounters&, compute),
// EndFrame(MemoryLedger&), kName, kKeepsFaces.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "integrate/segment_chain.h"
#include "render/frame/mixed_cells.h"
#include "render/frame/pixel_entry_lists.h"
#include "render/frame/ray_accumulator.h"
#include "render/meray/meray_walk.h"

namespace tetcast {

template <typename Real, typename FaceStore>
class MeRayMixedRenderer final : public Renderer {
 public:
  explicit MeRayMixedRenderer(const RendererOptions& o) : options_(o) {
    strategy_ = o.degenerate == DegenerateStrategy::kDefault ? DegenerateStrategy::kUseSet : o.degenerate;
  }
  std::string Name() const override { return FaceStore::kName; }

  void Prepare(const Mesh& mesh) override {
    mesh_ = &mesh;
    topo_ = BuildMixedTopology(mesh, strategy_ == DegenerateStrategy::kUseSet, Name());
    faces_.Prepare(topo_, ledger_);
    ledger_.Set("vertices", mesh.NumVertices() * sizeof(ScreenVertex<Real>));
    ledger_.Set("cells", mesh.TetBytes() + mesh.HexBytes());
    ledger_.Set("neighbours", topo_.NeighbourBytes());
    ledger_.Set("boundary_faces", topo_.boundary.size() * sizeof(uint32_t));
    if (strategy_ == DegenerateStrategy::kUseSet) ledger_.Set("use_sets", topo_.use_sets.Bytes());
  }

  void Render(const FrameInput& frame, Image& image, FrameStats& stats) override {
    const Mesh& mesh = *mesh_;
    const int W = frame.view.width, H = frame.view.height;
    TransformVertices(mesh, frame, sv_);

    visible_.clear();
    for (uint32_t key : topo_.boundary) {
      uint32_t cell;
      int f;
      topo_.Split(key, cell, f);
      const auto o = FacetVertices(mesh, cell, f);
      const auto &a = sv_[o[0]], &b = sv_[o[1]], &c = sv_[o[2]];
      if ((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y) < 0) visible_.push_back(key);
    }
    ledger_.Set("visible_faces", visible_.size() * sizeof(uint32_t), true);

    uint32_t held = UINT32_MAX;
    FaceParams<Real> held_params{};
    BuildPixelEntryLists<Real>(
        visible_, W, H,
        [&](uint32_t key, uint32_t id[3], const ScreenVertex<Real>* v[3]) {
          const auto k = SortedIds(KeyVertices(key));
          for (int i = 0; i < 3; ++i) id[i] = k[i], v[i] = &sv_[k[i]];
        },
        [&](uint32_t key, int px, int py) {
          if (key != held) held = key, held_params = CanonicalFacetParams(sv_, KeyVertices(key));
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
    if (FaceStore::kKeepsFaces) stats.counters["faces_reused"] += faces.reused;
    faces_.EndFrame(ledger_);
  }

 private:
  struct alignas(64) Worker {
    FrameStats stats;
    FaceCounters faces;
  };

  std::array<uint32_t, 3> KeyVertices(uint32_t key) const {
    uint32_t cell;
    int f;
    topo_.Split(key, cell, f);
    return FacetVertices(*mesh_, cell, f);
  }

  // Counts the hit kind of a degenerate step from its candidates: a vertex if some candidate has
  // the pixel on a vertex, else an edge if some has it on an edge.
  void CountHitKind(const CellFacets<Real>& c, const ExitCandidate<Real>* cand, int n, Real x, Real y,
                    const Tolerances<Real>& tol, FrameStats& st) const {
    Degeneracy worst = Degeneracy::kNone;
    for (int i = 0; i < n; ++i) {
      const int f = cand[i].facet;
      const Degeneracy d = ClassifyOnTriangle(*c.v[f][0], *c.v[f][1], *c.v[f][2], x, y, tol.bary);
      if (d == Degeneracy::kVertex || (d == Degeneracy::kEdge && worst == Degeneracy::kNone)) worst = d;
    }
    if (worst != Degeneracy::kNone) ++st.degenerate[worst == Degeneracy::kEdge ? "edge" : "vertex"];
  }

  void TracePixel(const FrameInput& frame, const Tolerances<Real>& tol, int px, int py, int worker, Image& image,
                  Worker& w) {
    FrameStats& st = w.stats;
    uint32_t begin, end;
    lists_.Range(px, py, begin, end);
    if (begin == end) return;
    ++st.rays;
    const Real x = Real(px), y = Real(py);
    const Real slack = tol.z * 16;  // "the same depth" (as UseSetContinuation)
    const Mesh& mesh = *mesh_;
    RayAccumulator acc;
    SegmentChain chain(frame.integrator);
    const double term = frame.scene.termination_opacity;
    Real z_done = -std::numeric_limits<Real>::infinity();
    bool lost = false, first = true;
    CellFacets<Real> c;
    ExitCandidate<Real> cand[kHexFacets];
    for (uint32_t e = begin; e < end && !acc.Done(term); ++e) {
      const PixelEntry<Real>& entry = lists_.entries[e];
      if (entry.z < z_done - tol.z) continue;  // an entry the walk already passed
      ++st.boundary_entries;
      if (!first) ++st.reentries;
      first = false;
      uint32_t cell;
      int in_f;
      topo_.Split(entry.face, cell, in_f);
      c.Load(mesh, sv_, cell);
      Real z_in = entry.z;
      Real t_in = std::clamp(Face(cell, in_f, worker, w).T(x, y), c.TLo(in_f), c.THi(in_f));
      uint32_t prev = kNoFacet;
      for (long steps = 0;; ++steps) {
        if (steps >= frame.max_steps_per_ray) {
          ++st.degenerate["step_bound"];
          lost = true;
          break;
        }
        if (steps > 0) c.Load(mesh, sv_, cell);
        auto params_of = [&](int f) { return Face(cell, f, worker, w); };
        int n = ExitCandidates(c, in_f, x, y, z_in, tol.bary, tol, false, params_of, cand);
        int ch;
        ExitKind kind = DecideExit(c, cand, n, slack, ch);
        if (kind == ExitKind::kNoExit) {
          // A nearly edge-on facet's plane can put the exit before the entry; its vertices do not.
          n = ExitCandidates(c, in_f, x, y, z_in, tol.bary, tol, true, params_of, cand);
          kind = DecideExit(c, cand, n, slack, ch);
          if (kind == ExitKind::kRegular) ++st.degenerate["interpolated_exit"];
        }
        int out = kind == ExitKind::kRegular ? cand[ch].facet : -1;
        Real z_out = out >= 0 ? cand[ch].z : Real(0), t_out = out >= 0 ? cand[ch].t : Real(0);
        if (kind != ExitKind::kRegular) {
          CountHitKind(c, cand, n, x, y, tol, st);
          ++st.degenerate[kind == ExitKind::kNoExit ? "no_exit" : "multiple_exits"];
          if (strategy_ == DegenerateStrategy::kUseSet) {
            // Through an edge or vertex: integrate up to it; with no exit, search from here.
            Real z_at = z_in, t_at = t_in;
            if (kind == ExitKind::kOnEdge) {
              z_at = std::max(z_in, cand[ch].z), t_at = cand[ch].t;
              ++st.face_crossings;
              if (z_at > z_in) acc.Add(chain.Segment(t_in, t_at, double(z_at - z_in) * frame.length_scale));
              z_done = z_at;
              if (acc.Done(term)) {
                ++st.early_terminations;
                break;
              }
            }
            const uint32_t next = MixedUseSetContinuation(mesh, topo_, sv_, cell, prev, x, y, z_at, tol, slack);
            if (next == kNoFacet) {
              ++st.degenerate["useset_failed"];  // no cell goes on: the ray left the mesh here
              break;
            }
            ++st.degenerate["useset_resolved"];
            prev = cell;
            cell = next;
            in_f = -1;
            z_in = z_at;
            t_in = t_at;
            continue;
          }
          if (strategy_ == DegenerateStrategy::kPerturb) {
            Real qx, qy;
            MixedPerturbedPixel(c, x, y, tol, qx, qy);
            ExitCandidate<Real> pc[kHexFacets];
            const int m = ExitCandidates(c, in_f, qx, qy, z_in, Real(0), tol, false, params_of, pc);
            int pch;
            if (DecideExit(c, pc, m, slack, pch) == ExitKind::kRegular) {
              out = pc[pch].facet;
              const FaceParams<Real> fp = params_of(out);  // the depth is the real ray's
              z_out = std::clamp(fp.Z(x, y), c.ZLo(out), c.ZHi(out));
              t_out = std::clamp(fp.T(x, y), c.TLo(out), c.THi(out));
              ++st.degenerate["perturbed"];
            }
          }
          if (out < 0) {
            if (kind == ExitKind::kNoExit) {  // nowhere to go
              lost = true;
              break;
            }
            out = cand[ch].facet, z_out = cand[ch].z, t_out = cand[ch].t;
          }
        }
        z_out = std::max(z_out, z_in);
        ++st.face_crossings;
        if (z_out > z_in) acc.Add(chain.Segment(t_in, t_out, double(z_out - z_in) * frame.length_scale));
        z_done = z_out;
        if (acc.Done(term)) {
          ++st.early_terminations;
          break;
        }
        uint32_t next;
        int next_f;
        if (!topo_.Across(cell, out, next, next_f)) break;  // left the mesh: resume from the pixel list
        prev = cell;
        cell = next;
        in_f = next_f;
        z_in = z_out;
        t_in = t_out;
      }
    }
    if (lost) ++st.rays_lost;
    image[static_cast<std::size_t>(py) * frame.view.width + px] = acc.ToPixel();
  }

  FaceParams<Real> Face(uint32_t cell, int f, int worker, Worker& w) {
    return faces_.Get(cell, f, worker, w.faces,
                      [&] { return CanonicalFacetParams(sv_, FacetVertices(*mesh_, cell, f)); });
  }

  RendererOptions options_;
  DegenerateStrategy strategy_;
  const Mesh* mesh_ = nullptr;
  MixedTopology topo_;
  FaceStore faces_;
  std::vector<ScreenVertex<Real>> sv_;
  std::vector<uint32_t> visible_;
  PixelEntryLists<Real> lists_;
};

}  // namespace tetcast
