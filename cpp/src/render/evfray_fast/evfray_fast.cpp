// `evfray-fast`: a tuned EVF-Ray, beyond the thesis (docs/renderers.md, "evfray-fast").
//
// The same visible-face design as `evfray` (visible boundary faces rasterized, each covered
// pixel's ray walked tet to tet, a pixel's runs composited in depth order by the run compositor),
// with a different walk and different data:
//   - no face parameters at all (no computedFaces, no compFaceTet): the ray carries the three
//     2D edge functions of the face it entered by. Their values are the pixel's barycentric
//     weights in that face, so they also give the exit face's depth and scalar once it is known;
//   - the exit face is found with two (sometimes three) new edge functions, of the edges from the
//     tet's fourth vertex to the entry face's vertices (a decision tree over the three sectors
//     the lines through that vertex cut the entry face into); the fourth vertex is the XOR of the
//     tet's vertex ids with the entry face's (evfray_fast_model.h);
//   - every edge function is the cross product of its two vertices taken relative to the pixel,
//     which is exactly antisymmetric, and an exact zero is broken by the rasterizer's symbolic
//     perturbation of the pixel (+e, +e^2) (face_raster.h), so all tets around an edge see the
//     same side: the walk is watertight and needs no tolerance; a dividing line of zero length
//     (the fourth vertex straight behind a face vertex) has its limit case (the ray leaves by the
//     face that replaces that vertex);
//   - the transfer-function sample of a segment's exit is the next segment's entry sample, and
//     the thesis and psi integrators are called without a virtual call;
//   - the walk runs a batch of steps ahead of the integration, which colours the batch's
//     segments in vectorized passes (Walk);
//   - vertices and tets renumbered along a Morton curve, 20 bytes of connectivity per tet;
//   - on AVX2 builds in float, 16 rays walked at once on vector lanes (evfray_fast_lanes.h), with
//     the scalar walk's arithmetic lane by lane (scene key simd: off walks one ray at a time).
// Threads take groups of visible faces or image tiles (work_split) from a shared counter; each
// run's colour is computed by one thread from the same inputs, and the compositor orders a
// pixel's runs by depth, so the image does not depend on the thread count or the split.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.h"
#include "core/mul_add.h"
#include "core/parallel.h"
#include "integrate/psi_integrator.h"
#include "integrate/thesis_integrator.h"
#include "render/evfray_fast/evfray_fast_lanes.h"
#include "render/evfray_fast/evfray_fast_model.h"
#include "render/evfray_fast/evfray_fast_segment.h"
#include "render/frame/face_raster.h"
#include "render/frame/frame_part.h"
#include "render/frame/frame_memory_model.h"
#include "render/frame/ray_accumulator.h"
#include "render/frame/renderer.h"
#include "render/frame/screen_vertex.h"
#include "render/frame/tile_bins.h"
#include "render/vf/evfray_kernel.h"

namespace tetcast {
namespace evffast {
namespace {

// What the ablation study (configs/performance.yaml) switches off, from TETCAST_EVFFAST_ABLATE
// (comma-separated): "morton" keeps the mesh's own numbering, "depth-order" sorts the visible
// faces by depth as EVF-Ray does instead of taking them in curve order, "virtual" integrates
// through the Integrator interface, two transfer-function lookups a segment.
struct Variant {
  bool morton = true;
  bool curve_order = true;
  bool devirtualised = true;
  static Variant FromEnvironment() {
    Variant v;
    const char* s = std::getenv("TETCAST_EVFFAST_ABLATE");
    const std::string a = s ? s : "";
    auto has = [&](const char* w) { return (',' + a + ',').find(std::string(",") + w + ",") != std::string::npos; };
    v.morton = !has("morton");
    v.curve_order = !has("depth-order");
    v.devirtualised = !has("virtual");
    return v;
  }
};

// One per worker, cache-line aligned: side by side in one vector, two workers' counters would
// share a line that both cores write.
struct alignas(64) Counters {
  uint64_t crossings = 0, entries = 0, ties = 0, zero_length = 0, step_bound = 0, no_weight = 0;
  uint64_t lane_rounds = 0;  // rounds of the AVX2 lanes (evfray_fast_lanes.h); 0 for the scalar walk
  evf::Counters run;  // what the run output counts (re-entries)
};

template <typename Real>
class EvfRayFastRenderer final : public Renderer {
 public:
  explicit EvfRayFastRenderer(const RendererOptions& o) : options_(o), variant_(Variant::FromEnvironment()) {}
  std::string Name() const override { return "evfray-fast"; }

  void Prepare(const Mesh& mesh) override {
    if (!mesh.hexes.empty())
      throw RefusedError("evfray-fast renders tetrahedral meshes only (" + mesh.source + " has hexahedra)");
    mesh_ = &mesh;
    prepare_steps_.Clear();
    model_.Build(mesh, variant_.morton, prepare_steps_);
    verts_.assign(mesh.NumVertices(), {});
    ledger_.Set("vert_list", verts_.size() * sizeof(ScreenVertex<Real>));
    ledger_.Set("vertex_order", model_.old_vertex.size() * sizeof(uint32_t));
    ledger_.Set("tets_compact", model_.tets.size() * sizeof(CompactTet));
    ledger_.Set("boundary_faces", model_.boundary.size() * sizeof(BoundaryFace));
  }

  void Render(const FrameInput& frame, Image& image, FrameStats& stats) override {
    frame_ = &frame;
    FramePart* const part = options_.part;
    const int threads = part ? 1 : std::max(1, options_.threads);  // a process's part of a frame is one thread's
    width_ = frame.view.width;
    height_ = frame.view.height;
    Transform(frame);
    SelectVisible();
    workers_.assign(static_cast<std::size_t>(threads), {});
    const bool tiles = options_.work_split == WorkSplit::kImageTiles;
    out_.Reset(width_, height_, SharingOf(threads, tiles), part && !tiles ? part : nullptr);
    // The integrators whose segment depends on its two ends alone (Integrator::Form, as for
    // SegmentChain) get the inline maths; any other goes through the interface.
    const Integrator::EndForm form = variant_.devirtualised ? frame.integrator.Form() : Integrator::EndForm::kNone;
    if (form == Integrator::EndForm::kThesis) {
      TraceAll(threads, image, ThesisSegment{TfSampler(static_cast<const ThesisIntegrator&>(frame.integrator).Tf())});
    } else if (form == Integrator::EndForm::kPsi) {
      const IntegratorSpec& spec = frame.scene.integrator;
      TraceAll(threads, image,
               PsiSegment{TfSampler(static_cast<const PsiIntegrator&>(frame.integrator).Tf()),
                          &SharedPsiTable(spec.psi_table_size), spec.psi_nearest});
    } else {
      TraceAll(threads, image, VirtualSegment{&frame.integrator});
    }
    Collect(stats);
    out_.Finish(image, frame.scene.termination_opacity, stats, ledger_);
    ledger_.Set("visible_faces", visible_.size() * sizeof(uint32_t), true);
    if (tiles_.NumTiles()) ledger_.Set("tile_bins", tiles_.Bytes(), true);
  }

 private:
  static constexpr std::size_t kFacesPerGroup = 16;  // visible faces per task with threads

  void Transform(const FrameInput& frame) {
    const Mesh& m = *mesh_;
    for (std::size_t i = 0; i < verts_.size(); ++i) {
      const uint32_t o = model_.old_vertex[i];
      const Vec3 s = frame.view.ToScreen(m.points[o]);
      verts_[i] = {static_cast<Real>(s.x), static_cast<Real>(s.y), static_cast<Real>(s.z),
                   static_cast<Real>((m.scalars[o] - frame.scalar_offset) * frame.scalar_scale)};
    }
  }

  // The front-facing boundary faces (EVF-Ray's visibility test, evfray_kernel.h), in curve order
  // or, for the ablation, by depth.
  void SelectVisible() {
    visible_.clear();
    std::vector<float> depth;
    for (uint32_t i = 0; i < model_.boundary.size(); ++i) {
      const BoundaryFace& f = model_.boundary[i];
      const auto &a = verts_[f.v[0]], &b = verts_[f.v[1]], &c = verts_[f.v[2]];
      if ((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y) < 0) {
        visible_.push_back(i);
        if (!variant_.curve_order) depth.push_back(static_cast<float>(std::min({a.z, b.z, c.z})));
      }
    }
    if (!variant_.curve_order) {
      std::vector<uint32_t> order(visible_.size());
      for (uint32_t k = 0; k < order.size(); ++k) order[k] = k;
      std::sort(order.begin(), order.end(), [&](uint32_t x, uint32_t y) {
        return depth[x] != depth[y] ? depth[x] < depth[y] : visible_[x] < visible_[y];
      });
      std::vector<uint32_t> sorted(order.size());
      for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = visible_[order[k]];
      visible_.swap(sorted);
    }
  }

  // Every visible face, by one thread, or by `threads` taking groups of faces or image tiles
  // (options_.work_split) from a shared counter, each worker's rays walked on AVX2 lanes
  // (evfray_fast_lanes.h) where the build has them and the scene allows (simd), else one by one.
  template <typename Policy>
  void TraceAll(int threads, Image& image, const Policy& policy) {
#ifdef TETCAST_EVFFAST_LANES
    if constexpr (std::is_same_v<Real, float>) {
      if (options_.simd && FitsLanes(verts_.size(), model_.tets.size())) {
        using Lanes = LaneWalk<Policy, Counters, AddRun>;
        std::vector<Lanes> walks;
        walks.reserve(workers_.size());
        for (Counters& n : workers_)
          walks.emplace_back(model_.tets.data(), verts_.data(), frame_->length_scale,
                             frame_->scene.termination_opacity, frame_->max_steps_per_ray, policy, n,
                             AddRun{&out_, &image, &n.run});
        TraceWith(threads, walks);
        return;
      }
    }
#endif
    std::vector<ScalarWalk<Policy>> walks;
    for (Counters& n : workers_) walks.push_back({this, &policy, &n, &image});
    TraceWith(threads, walks);
  }

  // Takes each ended run into the frame's output (the lanes' Finish).
  struct AddRun {
    evf::RunOutput* out;
    Image* image;
    evf::Counters* run;
    void operator()(uint32_t pixel, const evf::RunResult& r, const RayAccumulator& acc) const {
      out->Add(*image, pixel, r, acc, *run);
    }
  };

  // The walk of one ray at a time, as soon as the rasterizer gives it (the lanes' interface:
  // Push a ray; Run what is waiting; Drain before the worker's item of work ends).
  template <typename Policy>
  struct ScalarWalk {
    EvfRayFastRenderer* self;
    const Policy* policy;
    Counters* n;
    Image* image;
    void Push(const RayStart<Real>& s) {
      RayAccumulator acc;
      const evf::RunResult r = self->Walk(s.tet, s.a, s.b, s.c, s.wa, s.wb, s.wc, s.px, s.py, s.z, s.t,
                                          self->frame_->max_steps_per_ray, *policy, acc, *n);
      self->out_.Add(*image, s.pixel, r, acc, n->run);
    }
    void Run() {}
    void Drain() {}
  };

  // TraceAll's split of the work, for either walk. A worker drains its walk at the end of each
  // item it takes (a group of faces, a tile), so that every run of an item is in the output when
  // the item ends (a tile's pixels are its worker's alone while it holds the tile).
  template <typename Walk>
  void TraceWith(int threads, std::vector<Walk>& walks) {
    const std::size_t n = visible_.size();
    const TileRect whole{0, 0, width_, height_};
    auto build_tiles = [&] {
      tiles_.Build(width_, height_, options_.tile_size, n, [&](std::size_t i) {
        const BoundaryFace& f = model_.boundary[visible_[i]];
        return ScreenBox(verts_[f.v[0]], verts_[f.v[1]], verts_[f.v[2]]);
      });
    };
    if (FramePart* const part = options_.part) {  // this process's items of a divided frame, on one thread
      if (options_.work_split == WorkSplit::kImageTiles) {
        build_tiles();
        RenderTilesOfPart(*part, tiles_, [&](uint32_t i, const TileRect& rect) {
          TraceFace(visible_[i], rect, workers_[0], walks[0]);
          walks[0].Drain();
        });
      } else {
        RenderGroupsOfPart(*part, n, [&](std::size_t i) {
          TraceFace(visible_[i], whole, workers_[0], walks[0]);
          if ((i + 1) % FramePart::kFacesPerGroup == 0 || i + 1 == n) walks[0].Drain();
          else walks[0].Run();
        });
      }
      return;
    }
    // The progress line of long frames counts visible faces (per group of them with threads); a
    // tile split shows the elapsed time only, its faces being cut by tiles.
    Progress* const progress = frame_->progress;
    if (progress && options_.work_split != WorkSplit::kImageTiles) progress->Start(n, "visible faces");
    if (threads == 1) {
      for (std::size_t i = 0; i < n; ++i) {
        TraceFace(visible_[i], whole, workers_[0], walks[0]);
        walks[0].Run();
        if (progress) progress->Add();
      }
      walks[0].Drain();
      return;
    }
    if (options_.work_split == WorkSplit::kImageTiles) {
      build_tiles();
      ParallelFor(tiles_.NumTiles(), threads, [&](std::size_t tile, int worker) {  // ForEachTileFace, drained per tile
        const TileRect rect = tiles_.Rect(tile);
        for (const uint32_t i : tiles_.Faces(tile)) {
          TraceFace(visible_[i], rect, workers_[worker], walks[worker]);
          walks[worker].Run();
        }
        walks[worker].Drain();
      });
      return;
    }
    ParallelFor((n + kFacesPerGroup - 1) / kFacesPerGroup, threads, [&](std::size_t g, int worker) {
      const std::size_t end = std::min(n, (g + 1) * kFacesPerGroup);
      for (std::size_t i = g * kFacesPerGroup; i < end; ++i) {
        TraceFace(visible_[i], whole, workers_[worker], walks[worker]);
        walks[worker].Run();
      }
      walks[worker].Drain();
      if (progress) progress->Add(end - g * kFacesPerGroup);
    });
  }

  // The oriented edge function E(u -> m) at the pixel, from u and m relative to the pixel
  // (AtPixel): u.x m.y - u.y m.x. Two products and a difference, not fused, so that E(m -> u) is
  // exactly -E(u -> m) and every tet around an edge sees the same value up to its sign: the walk
  // is watertight with no ordering of the ends (the build turns off the compiler's own
  // contraction, cmake/isa_level.cmake). Evaluating the edge from its lower id instead would be a
  // branch no predictor can learn; this form has 10 to 15% fewer instructions than that one
  // (docs/performance.md). An exact zero leaves the straight path (Zero).
  [[gnu::always_inline]] static Real Edge(const ScreenVertex<Real>& U, const ScreenVertex<Real>& M, Counters& n) {
    const Real e = U.x * M.y - U.y * M.x;
    if (e == 0) [[unlikely]] return Zero(U, M, n);
    return e;
  }
  // E = 0 exactly: a zero-length edge (u straight in front of or behind m: a fifth of the edges
  // on blunt, whose edges often run along the view) stays 0, counted apart; otherwise the pixel
  // lies on the edge's line and the perturbation (+e, +e^2) decides: the sign of -dy, else of dx.
  [[gnu::noinline]] static Real Zero(const ScreenVertex<Real>& U, const ScreenVertex<Real>& M, Counters& n) {
    const Real dx = M.x - U.x, dy = M.y - U.y;
    if (dx == 0 && dy == 0) {
      ++n.zero_length;
      return 0;
    }
    constexpr Real tiny = std::numeric_limits<Real>::min();
    ++n.ties;
    return dy != 0 ? (dy > 0 ? -tiny : tiny) : (dx > 0 ? tiny : -tiny);
  }
  // A vertex with its position relative to the pixel (px, py).
  [[gnu::always_inline]] static ScreenVertex<Real> AtPixel(ScreenVertex<Real> v, Real px, Real py) {
    v.x -= px;
    v.y -= py;
    return v;
  }

  // VF for one visible face: rasterize it within `rect` and hand the entry of every covered
  // pixel's ray to `walk`.
  template <typename Walk>
  void TraceFace(uint32_t face, const TileRect& rect, Counters& n, Walk& walk) {
    const BoundaryFace& f = model_.boundary[face];
    // The face is front-facing, i.e. negatively oriented in its stored order; (v0, v2, v1) is
    // positive: the pixel lies left of each of its edges.
    const uint32_t a = f.v[0], b = f.v[2], c = f.v[1];
    auto trace = [&](int ix, int iy) {
      const Real px = Real(ix), py = Real(iy);
      // The pixel's barycentric weights in the entry face: each vertex's is the edge function of
      // the opposite edge.
      const auto &A = verts_[a], &B = verts_[b], &C = verts_[c];
      const ScreenVertex<Real> Ap = AtPixel(A, px, py), Bp = AtPixel(B, px, py), Cp = AtPixel(C, px, py);
      Real wa = std::max(Real(0), Edge(Bp, Cp, n)), wb = std::max(Real(0), Edge(Cp, Ap, n));
      Real wc = std::max(Real(0), Edge(Ap, Bp, n));
      const Real sum = wa + wb + wc;
      Real z, t;
      if (sum > 0) {
        const Real inv = Real(1) / sum;
        z = (wa * A.z + wb * B.z + wc * C.z) * inv;
        t = (wa * A.t + wb * B.t + wc * C.t) * inv;
      } else {  // a pixel exactly on a vertex of a sliver face
        z = A.z, t = A.t, wa = 1;
      }
      ++n.entries;
      walk.Push(RayStart<Real>{f.tet, a, b, c, wa, wb, wc, px, py, z, t,
                               static_cast<uint32_t>(static_cast<std::size_t>(iy) * width_ + ix)});
    };
    RasterizeTriangleInRect(verts_[a], a, verts_[b], b, verts_[c], c, rect.x0, rect.y0, rect.x1, rect.y1, trace);
  }

  // One run: from the entry face (a, b, c) of `tet`, positively oriented around the pixel, with
  // weights wa, wb, wc, until the ray leaves the mesh.
  //
  // A step: d is the tet's fourth vertex. The lines from d to the face's vertices cut the face
  // into three sectors, the projections of the tet's other faces (evfray_kernel.h, CmpNxFc, has
  // the derivation); with s_k = E(d -> k), the ray leaves by the face that replaces a by d when
  // s_b > 0 > s_c, b when s_c > 0 > s_a, c when s_a > 0 > s_b. With the pixel inside the entry
  // face the three cannot share a sign, so two tests decide (a third when the face replacing a
  // wins, for its weights). The exit face is positive around the pixel again and its weights are
  // the kept edge's and the two just computed: nothing else is needed to interpolate its depth
  // and scalar. When d lies straight behind a vertex (s exactly 0: a line of zero length), the
  // ray leaves by the face that replaces that vertex, in the limit, with the same weights.
  //
  // The walk and the integration take turns over batches of kBatch steps: the walk goes ahead
  // and leaves each segment's exit scalar, length and depth in a small buffer; then the policy
  // colours the batch's segments (Colors, in passes over the batch that GCC vectorizes: the exp,
  // the gammas, the psi cells and reads) and they are composited in order. Each segment's
  // arithmetic and the compositing order are those of a walk that integrates as it goes, so the
  // image is the same bit for bit. What changes: segment by segment, the reorder window held
  // one step of the walk and one segment's integration, whose exp is a chain of 11 dependent
  // fused multiply-adds; now the segments are independent work, four to a vector. Measured on
  // peer-vfray at 512, one thread: -36% frame time on blunt and post, -20% on spx2
  // (docs/performance.md). A ray that becomes opaque mid-batch has walked up to kBatch - 1
  // steps too far: their counters (ties, zero-length edges) are counted, their steps are not.
  static constexpr int kBatch = kSegmentBatch;

  template <typename Policy>
  evf::RunResult Walk(uint32_t cur, uint32_t a, uint32_t b, uint32_t c, Real wa, Real wb, Real wc, Real px, Real py,
                      Real z_in, Real t_in, long limit, const Policy& policy, RayAccumulator& acc, Counters& n) const {
    evf::RunResult r;
    r.z0 = r.z1 = z_in;
    const double term = frame_->scene.termination_opacity;
    const double length_scale = frame_->length_scale;
    typename Policy::Sample s_in = policy.At(t_in);
    const CompactTet* tets = model_.tets.data();
    const ScreenVertex<Real>* verts = verts_.data();
    ScreenVertex<Real> A = AtPixel(verts[a], px, py), B = AtPixel(verts[b], px, py), C = AtPixel(verts[c], px, py);
    long steps = 0;
    // One batch: the segments' exit scalars, lengths and depths, and the step each ends.
    Real seg_t[kBatch], seg_z[kBatch];
    double seg_len[kBatch];
    long seg_step[kBatch];
    bool walking = true, at_bound = false;
    while (walking) {
      int segs = 0;
      for (unsigned i = 0; i < kBatch; ++i) {
        if (steps >= limit) [[unlikely]] {
          at_bound = true;
          walking = false;
          break;
        }
        const CompactTet& k = tets[cur];
        const uint32_t d = k.xr ^ a ^ b ^ c;
        const ScreenVertex<Real> P = AtPixel(verts[d], px, py);
        uint32_t drop;
        const Real sa = Edge(P, A, n);
        if (sa > 0) {
          const Real sb = Edge(P, B, n);
          if (sb < 0) {  // leaves by (a, b, d)
            drop = c, c = d, C = P;
            wa = -sb, wb = sa;
          } else if (sb > 0) {
            const Real sc = Edge(P, C, n);
            if (sc != 0) {  // leaves by (d, b, c)
              drop = a, a = d, A = P;
              wb = std::max(Real(0), -sc), wc = sb;
            } else {  // d straight behind c
              drop = c, c = d, C = P;
            }
          } else {  // d straight behind b
            drop = b, b = d, B = P;
          }
        } else if (sa < 0) {
          const Real sc = Edge(P, C, n);
          if (sc > 0) {  // leaves by (a, d, c)
            drop = b, b = d, B = P;
            wa = sc, wc = -sa;
          } else if (sc < 0) {
            const Real sb = Edge(P, B, n);
            if (sb != 0) {  // leaves by (d, b, c)
              drop = a, a = d, A = P;
              wb = -sc, wc = std::max(Real(0), sb);
            } else {
              drop = b, b = d, B = P;
            }
          } else {
            drop = c, c = d, C = P;
          }
        } else {  // d straight behind a
          drop = a, a = d, A = P;
        }
        const uint32_t next = k.nb[(a < drop) + (b < drop) + (c < drop)];
        if (next != kBoundary) __builtin_prefetch(&tets[next]);

        const Real sum = wa + wb + wc;
        Real z_out = z_in, t_out = t_in;
        if (sum > 0) [[likely]] {
          const Real inv = Real(1) / sum;
          z_out = MulAdd(wa, A.z, MulAdd(wb, B.z, wc * C.z)) * inv;
          t_out = MulAdd(wa, A.t, MulAdd(wb, B.t, wc * C.t)) * inv;
        } else {
          ++n.no_weight;
        }
        ++steps;
        // Rounding at a sliver can put the exit a hair before the entry: no segment, no step back.
        if (z_out > z_in) {
          seg_t[segs] = t_out;
          seg_z[segs] = z_out;
          seg_len[segs] = double(z_out - z_in) * length_scale;
          seg_step[segs] = steps;
          ++segs;
          z_in = z_out;
          t_in = t_out;
        }
        if (next == kBoundary) {
          walking = false;
          break;
        }
        cur = next;
      }
      ColorBatch color;
      policy.Colors(s_in, seg_t, seg_len, segs, color.c);
      for (int i = 0; i < segs; ++i) {
        Composite(acc, color.c[i]);
        r.z1 = seg_z[i];
        if (acc.Done(term)) {
          r.terminated = true;
          steps = seg_step[i];
          walking = at_bound = false;
          break;
        }
      }
    }
    if (at_bound) {
      ++n.step_bound;
      r.lost = true;
    }
    r.crossings = static_cast<uint32_t>(steps);
    n.crossings += static_cast<uint64_t>(steps);
    return r;
  }

  void Collect(FrameStats& st) {
    Counters t;
    for (const Counters& c : workers_) {
      t.crossings += c.crossings, t.entries += c.entries, t.ties += c.ties, t.zero_length += c.zero_length;
      t.step_bound += c.step_bound, t.no_weight += c.no_weight, t.run.reentries += c.run.reentries;
      t.lane_rounds += c.lane_rounds;
    }
    st.face_crossings += t.crossings;
    st.boundary_entries += t.entries;
    st.reentries += t.run.reentries;
    FrameStats::AddIfAny(st.degenerate, "perturbed", t.ties);
    FrameStats::AddIfAny(st.counters, "view_parallel_edges", t.zero_length);
    FrameStats::AddIfAny(st.degenerate, "step_bound", t.step_bound);
    FrameStats::AddIfAny(st.counters, "zero_weight_exits", t.no_weight);
    FrameStats::AddIfAny(st.counters, "lane_rounds", t.lane_rounds);
    st.counters["visible_faces"] += visible_.size();
    FrameStats::AddIfAny(st.counters, "zero_volume_reoriented", model_.zero_volume_reoriented);
  }

  RendererOptions options_;
  Variant variant_;
  const Mesh* mesh_ = nullptr;
  CompactModel model_;
  std::vector<ScreenVertex<Real>> verts_;
  std::vector<uint32_t> visible_;  // indices into model_.boundary
  TileBins tiles_;                 // WorkSplit::kImageTiles
  std::vector<Counters> workers_;
  evf::RunOutput out_;
  const FrameInput* frame_ = nullptr;
  int width_ = 0, height_ = 0;
};

}  // namespace
}  // namespace evffast

std::unique_ptr<Renderer> MakeEvfRayFastRenderer(const RendererOptions& o) {
  if (o.degenerate != DegenerateStrategy::kDefault && o.degenerate != DegenerateStrategy::kPerturb)
    throw RefusedError("evfray-fast resolves degenerate rays by symbolic perturbation only (degenerate: perturb)");
  if (o.face_subset > 0) throw RefusedError("evfray-fast does not implement the visible-face subset study");
  if (o.precision == Precision::kDouble) return std::make_unique<evffast::EvfRayFastRenderer<double>>(o);
  return std::make_unique<evffast::EvfRayFastRenderer<float>>(o);
}

// The vertices are transformed in place (vert_list is part of `prepared`) and no face parameters
// are kept: the only per-frame structure sized by the mesh is the list of visible faces, an index
// per boundary face at most (the general bound was 2.5x its tracked bytes on post at 512). Per
// pixel: EVF-Ray's four bits of ray flags and the run compositor.
FrameBytes EvfRayFastFrameBytes(const RendererOptions&, const ScreenFootprint& f, const MemoryLedger& prepared) {
  return {prepared.Peak("boundary_faces") / sizeof(evffast::BoundaryFace) * sizeof(uint32_t),
          RunCompositorFrameBytes(f, 0.5)};
}

}  // namespace tetcast
