// VF-Ray on meshes with hexahedra (render/vf/vfray.cpp is VF-Ray on tetrahedral meshes, which never
// come here). The thesis's VF-Ray "handles any convex cell" by intersecting each quadrilateral
// face as two triangles (section 5.2): this is vfray.cpp's algorithm on the facets of
// render/frame/mixed_cells.h.
//
// Preprocessing: the vertex and cell arrays (tets and hexes), each cell's face neighbours (4 codes
// per tet, 6 per hex), the boundary facets, the Use-sets when the strategy needs them, and the
// cell slots (one per facet key and worker: a facet's position in computedFaces). Per frame: the
// visible facets (boundary facets seen from outside) sorted by depth; for each one, its pixels'
// rays are walked through the mesh, each step's exit found among the current cell's facets
// (mixed_cells.h ExitCandidates, DecideExit: the nearest exit, since a hex with folded quads can
// be non-convex), each facet's parameters loaded from computedFaces or computed and inserted;
// then computedFaces is cleared (only the slots of its entries are reset). Runs go through the run
// compositor; degenerate rays are handled by the strategy as in vfray.cpp (useset by default,
// none, perturb), with the same event names.
//
// Memory, as vfray.cpp reports it: neighbours (16 B per tet, 24 B per hex), boundary facets (4 B
// each), Use-sets, cell slots (4 B per facet key and worker: 16 B per tet, 48 B per hex),
// cells and transformed vertices; per frame the visible facets, computedFaces at its longest (40 B
// an entry), the run compositor and the ray flags (and the tile bins in tile mode).
// The pass observer of VfRayOptions is not called here (its tests are on tetrahedral meshes).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/parallel.h"
#include "integrate/segment_chain.h"
#include "render/frame/face_raster.h"
#include "render/frame/mixed_cells.h"
#include "render/frame/ray_accumulator.h"
#include "render/frame/run_compositor.h"
#include "render/frame/tile_bins.h"
#include "render/vf/vfray.h"

namespace tetcast {
namespace {

constexpr uint32_t kEmpty = UINT32_MAX;  // an empty cell slot
constexpr int kDepthSlack = 16;          // depths this many z tolerances apart are one point

template <typename Real>
class VfRayMixedRenderer final : public Renderer {
 public:
  VfRayMixedRenderer(const RendererOptions& o, VfRayOptions v) : options_(o), vf_(std::move(v)) {
    strategy_ = o.degenerate == DegenerateStrategy::kDefault ? DegenerateStrategy::kUseSet : o.degenerate;
    threads_ = std::max(1, o.threads);
  }
  std::string Name() const override { return "vfray"; }

  void Prepare(const Mesh& mesh) override {
    mesh_ = &mesh;
    topo_ = BuildMixedTopology(mesh, strategy_ == DegenerateStrategy::kUseSet, Name());
    workers_.assign(threads_, Worker{});
    for (Worker& w : workers_) w.slots.assign(topo_.num_keys, kEmpty);
    ledger_.Set("vertices", mesh.NumVertices() * sizeof(ScreenVertex<Real>));
    ledger_.Set("cells", mesh.TetBytes() + mesh.HexBytes());
    ledger_.Set("neighbours", topo_.NeighbourBytes());
    ledger_.Set("boundary_faces", topo_.boundary.size() * sizeof(uint32_t));
    if (strategy_ == DegenerateStrategy::kUseSet) ledger_.Set("use_sets", topo_.use_sets.Bytes());
    ledger_.Set("cell_face_slots", workers_.size() * std::size_t{topo_.num_keys} * sizeof(uint32_t));
  }

  void Render(const FrameInput& frame, Image& image, FrameStats& stats) override {
    const Mesh& mesh = *mesh_;
    const int W = frame.view.width, H = frame.view.height;
    TransformVertices(mesh, frame, sv_);
    const Real depth_extent = DepthExtent(sv_);
    const Context ctx{frame, MakeTolerances<Real>(options_, depth_extent), W, image, threads_ > 1};

    // Visible facets: oriented in double exactly as the rasterizer decides coverage.
    visible_.clear();
    for (uint32_t key : topo_.boundary) {
      const auto o = KeyVertices(key);
      const auto &a = sv_[o[0]], &b = sv_[o[1]], &c = sv_[o[2]];
      const double area = (double(b.x) - a.x) * (double(c.y) - a.y) - (double(c.x) - a.x) * (double(b.y) - a.y);
      if (area < 0) visible_.push_back({a.z + b.z + c.z, key});
    }
    std::sort(visible_.begin(), visible_.end(), [](const VisibleFace& a, const VisibleFace& b) {
      return a.depth != b.depth ? a.depth < b.depth : a.key < b.key;
    });

    const bool tiles = options_.work_split == WorkSplit::kImageTiles;
    compositor_.Reset(W, H, SharingOf(threads_, tiles));
    ray_flags_.assign((static_cast<std::size_t>(W) * H + 63) / 64, 0);
    for (Worker& w : workers_) w.BeginFrame();

    const std::size_t n = visible_.size();
    if (!tiles) {
      const std::size_t group = threads_ == 1 ? std::max<std::size_t>(n, 1)
                                              : std::clamp<std::size_t>(n / (64 * threads_), 1, 256);
      ParallelFor((n + group - 1) / group, threads_, [&](std::size_t g, int worker) {
        for (std::size_t i = g * group; i < std::min(n, (g + 1) * group); ++i)
          Pass(workers_[worker], ctx, visible_[i].key, 0, 0, W, H);
      });
    } else {
      const int ts = std::max(1, options_.tile_size);
      tiles_.Build(W, H, ts, visible_.size(), [&](std::size_t i) {
        const auto o = KeyVertices(visible_[i].key);
        return ScreenBox(sv_[o[0]], sv_[o[1]], sv_[o[2]]);
      });
      ForEachTileFace(tiles_, threads_, [&](uint32_t i, const TileRect& r, int worker) {
        Pass(workers_[worker], ctx, visible_[i].key, r.x0, r.y0, r.x1, r.y1);
      });
    }
    compositor_.Resolve(image, frame.scene.termination_opacity);

    uint64_t computed = 0, reused = 0, passes = 0;
    std::size_t peak = 0, peak_sum = 0;
    for (const Worker& w : workers_) {
      stats.Merge(w.stats);
      computed += w.computed, reused += w.reused, passes += w.passes;
      peak = std::max(peak, w.peak);
      peak_sum += w.peak;
    }
    stats.counters["faces_computed"] += computed;
    stats.counters["faces_reused"] += reused;
    stats.counters["visible_faces"] += n;
    stats.counters["visible_face_passes"] += passes;
    stats.counters["computed_faces_peak"] = std::max<uint64_t>(stats.counters["computed_faces_peak"], peak);
    stats.counters["spilled_pixels"] += compositor_.SpilledPixels();
    stats.counters["spilled_runs"] += compositor_.SpilledRuns();

    ledger_.Set("visible_faces", n * sizeof(VisibleFace), true);
    ledger_.Set("computed_faces", peak_sum * sizeof(ComputedFace), true);
    ledger_.Set("run_compositor", compositor_.Bytes(), true);
    ledger_.Set("ray_flags", ray_flags_.size() * sizeof(uint64_t), true);
    if (tiles) ledger_.Set("tile_bins", tiles_.Bytes(), true);
  }

 private:
  struct ComputedFace {
    FaceParams<Real> params;
    uint32_t keys[2];  // the facet as seen from each of its cells (kNoFacet: boundary), to reset their slots
  };
  struct VisibleFace {
    Real depth;  // sum of the vertex depths
    uint32_t key;
  };
  // Cache-line aligned: workers sit side by side in one vector and their counters change at every
  // step; unaligned, two workers' counters share a line and the cores fight over it.
  struct alignas(64) Worker {
    std::vector<uint32_t> slots;      // per facet key: position in `faces`, or kEmpty
    std::vector<ComputedFace> faces;  // computedFaces
    FrameStats stats;
    uint64_t computed = 0, reused = 0, passes = 0;
    std::size_t peak = 0;
    void BeginFrame() {
      stats = FrameStats{};
      computed = reused = passes = 0;
      peak = 0;
    }
  };
  struct Context {
    const FrameInput& frame;
    Tolerances<Real> tol;
    int width;
    Image& image;
    bool concurrent;
  };

  std::array<uint32_t, 3> KeyVertices(uint32_t key) const {
    uint32_t cell;
    int f;
    topo_.Split(key, cell, f);
    return FacetVertices(*mesh_, cell, f);
  }

  void Pass(Worker& w, const Context& c, uint32_t vf, int x_lo, int y_lo, int x_hi, int y_hi) {
    uint32_t cell;
    int local;
    topo_.Split(vf, cell, local);
    const auto o = FacetVertices(*mesh_, cell, local);
    const auto &a = sv_[o[0]], &b = sv_[o[1]], &cc = sv_[o[2]];
    const FaceParams<Real> entry = CanonicalFacetParams(sv_, o);
    const Real z_lo = std::min({a.z, b.z, cc.z}), z_hi = std::max({a.z, b.z, cc.z});
    const Real t_lo = std::min({a.t, b.t, cc.t}), t_hi = std::max({a.t, b.t, cc.t});
    ++w.passes;
    RasterizeTriangleInRect(a, o[0], b, o[1], cc, o[2], x_lo, y_lo, x_hi, y_hi, [&](int px, int py) {
      const Real x = Real(px), y = Real(py);
      TraceRun(w, c, cell, local, std::clamp(entry.Z(x, y), z_lo, z_hi), std::clamp(entry.T(x, y), t_lo, t_hi), px, py);
    });
    w.peak = std::max(w.peak, w.faces.size());
    for (const ComputedFace& f : w.faces) {
      w.slots[f.keys[0]] = kEmpty;
      if (f.keys[1] != kNoFacet) w.slots[f.keys[1]] = kEmpty;
    }
    w.faces.clear();
  }

  // Facet f of `cell` from computedFaces, computed and inserted if absent.
  const FaceParams<Real>& Lookup(Worker& w, uint32_t cell, int f) const {
    const uint32_t key = topo_.Key(cell, f);
    uint32_t s = w.slots[key];
    if (s != kEmpty) {
      ++w.reused;
      return w.faces[s].params;
    }
    ++w.computed;
    s = static_cast<uint32_t>(w.faces.size());
    const uint32_t other = topo_.AcrossKey(cell, f);
    w.faces.push_back({CanonicalFacetParams(sv_, FacetVertices(*mesh_, cell, f)), {key, other}});
    w.slots[key] = s;
    if (other != kNoFacet) w.slots[other] = s;
    return w.faces[s].params;
  }

  bool MarkEntered(std::size_t p, bool concurrent) {
    const uint64_t bit = uint64_t{1} << (p & 63);
    uint64_t& word = ray_flags_[p >> 6];
    if (concurrent) return std::atomic_ref<uint64_t>(word).fetch_or(bit, std::memory_order_relaxed) & bit;
    const bool was = word & bit;
    word |= bit;
    return was;
  }

  static bool OnVertex(const CellFacets<Real>& c, const ExitCandidate<Real>* cand, int n, Real x, Real y, Real eps) {
    for (int i = 0; i < n; ++i) {
      const int f = cand[i].facet;
      if (ClassifyOnTriangle(*c.v[f][0], *c.v[f][1], *c.v[f][2], x, y, eps) == Degeneracy::kVertex) return true;
    }
    return false;
  }

  // The exit test of one step among the cell's facets: the candidates (n of them) and the kind
  // of exit, `ch` the chosen candidate. With no exit it tries again with depths from the facets'
  // vertices: a face seen nearly edge-on has an ill-conditioned plane, whose depth at the pixel
  // can fall before the entry and hide the real exit from the test; its vertices do not lie.
  template <typename ParamsOf>
  static ExitKind StepExit(const CellFacets<Real>& cf, int in_f, Real x, Real y, Real z_in,
                           const Tolerances<Real>& tol, Real slack, ParamsOf& params_of,
                           ExitCandidate<Real> cand[kHexFacets], int& n, int& ch, FrameStats& st) {
    n = ExitCandidates(cf, in_f, x, y, z_in, tol.bary, tol, false, params_of, cand);
    ExitKind kind = DecideExit(cf, cand, n, slack, ch);
    if (kind != ExitKind::kNoExit) return kind;
    n = ExitCandidates(cf, in_f, x, y, z_in, tol.bary, tol, true, params_of, cand);
    kind = DecideExit(cf, cand, n, slack, ch);
    if (kind == ExitKind::kRegular) {
      ++st.degenerate["interpolated_exit"];
      params_of(cand[ch].facet);  // the exit facet is in computedFaces like any other
    }
    return kind;
  }

  // One run: the ray of pixel (px, py) from visible facet `in_f` of `cell` until it leaves the
  // mesh, saturates or is lost; then handed to the run compositor.
  void TraceRun(Worker& w, const Context& c, uint32_t cell, int in_f, Real z_in, Real t_in, int px, int py) {
    FrameStats& st = w.stats;
    const std::size_t p = static_cast<std::size_t>(py) * c.width + px;
    const Real x = Real(px), y = Real(py);
    const Real z_first = z_in;
    const Real slack = kDepthSlack * c.tol.z;
    ++st.boundary_entries;
    if (MarkEntered(p, c.concurrent)) ++st.reentries;
    else ++st.rays;

    const Mesh& mesh = *mesh_;
    const double term = c.frame.scene.termination_opacity;
    RayAccumulator acc;
    SegmentChain chain(c.frame.integrator);
    uint32_t prev = kNoFacet;
    bool lost = false;
    CellFacets<Real> cf;
    ExitCandidate<Real> cand[kHexFacets];
    auto integrate_to = [&](Real z, Real t) {
      z = std::max(z, z_in);
      ++st.face_crossings;
      if (z > z_in) acc.Add(chain.Segment(t_in, t, double(z - z_in) * c.frame.length_scale));
      z_in = z;
      t_in = t;
      return acc.Done(term);
    };
    for (long steps = 0;; ++steps) {
      if (steps >= c.frame.max_steps_per_ray) {
        ++st.degenerate["step_bound"];
        lost = true;
        break;
      }
      cf.Load(mesh, sv_, cell);
      auto params_of = [&](int f) -> const FaceParams<Real>& { return Lookup(w, cell, f); };
      int n, ch;
      const ExitKind kind = StepExit(cf, in_f, x, y, z_in, c.tol, slack, params_of, cand, n, ch, st);
      int out = kind == ExitKind::kRegular ? cand[ch].facet : -1;
      Real z_out = out >= 0 ? cand[ch].z : Real(0), t_out = out >= 0 ? cand[ch].t : Real(0);
      if (kind != ExitKind::kRegular) {
        if (n >= 2) ++st.degenerate[OnVertex(cf, cand, n, x, y, c.tol.bary) ? "vertex" : "edge"];
        ++st.degenerate[kind == ExitKind::kNoExit ? "no_exit" : "multiple_exits"];
        if (strategy_ == DegenerateStrategy::kPerturb) {
          if (MixedPerturbedExit(cf, in_f, x, y, z_in, c.tol, slack, params_of, out, z_out, t_out))
            ++st.degenerate["perturbed"];
        } else if (strategy_ == DegenerateStrategy::kUseSet) {
          // Through an edge or vertex: integrate up to it, then search where the ray goes on.
          if (kind == ExitKind::kOnEdge && integrate_to(cand[ch].z, cand[ch].t)) {
            ++st.early_terminations;
            break;
          }
          const uint32_t next = MixedUseSetContinuation(mesh, topo_, sv_, cell, prev, x, y, z_in, c.tol, slack);
          if (next != kNoFacet) {
            ++st.degenerate["useset_resolved"];
            prev = cell;
            cell = next;
            in_f = -1;  // entered through an edge or vertex: every facet may be the exit
            continue;
          }
          // No cell around goes on beyond this point: the ray leaves the mesh here if a boundary
          // facet passes through it; otherwise the search failed and the ray is lost.
          if (MixedOnBoundary(mesh, topo_, sv_, cell, x, y, z_in, c.tol, slack)) break;
          ++st.degenerate["useset_failed"];
          lost = true;
          break;
        }
        if (out < 0) {
          if (kind == ExitKind::kNoExit) {
            lost = true;
            break;
          }
          out = cand[ch].facet, z_out = cand[ch].z, t_out = cand[ch].t;  // "none": the most inside
        }
      }
      if (integrate_to(z_out, t_out)) {
        ++st.early_terminations;
        break;
      }
      uint32_t next;
      int next_f;
      if (!topo_.Across(cell, out, next, next_f)) break;  // left the mesh; a later entry is another run
      prev = cell;
      cell = next;
      in_f = next_f;
    }
    if (lost) ++st.rays_lost;
    compositor_.AddRun(c.image, p, z_first, z_in, acc);
  }

  RendererOptions options_;
  VfRayOptions vf_;
  DegenerateStrategy strategy_;
  int threads_ = 1;
  const Mesh* mesh_ = nullptr;
  MixedTopology topo_;
  std::vector<Worker> workers_;
  std::vector<ScreenVertex<Real>> sv_;
  std::vector<VisibleFace> visible_;
  RunCompositor compositor_;
  std::vector<uint64_t> ray_flags_;
  TileBins tiles_;
};

}  // namespace

std::unique_ptr<Renderer> MakeVfRayMixedRenderer(const RendererOptions& o, const VfRayOptions& v) {
  if (o.precision == Precision::kDouble) return std::make_unique<VfRayMixedRenderer<double>>(o, v);
  return std::make_unique<VfRayMixedRenderer<float>>(o, v);
}

}  // namespace tetcast
