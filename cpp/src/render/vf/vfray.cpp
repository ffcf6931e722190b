// `vfray`: VF-Ray, the visible-face driven ray caster (Ribeiro et al., SIBGRAPI 2007; thesis
// chapter 5, pseudocode in figure 5.3).
//
// Preprocessing (view independent): the vertex array, the cell array (the mesh's), for each cell
// the neighbour through each face, the boundary faces, and the Use-set of each vertex when the
// degenerate strategy needs them. Per frame: transform the vertices, keep the boundary faces whose
// outward normal points towards the eye (the visible faces), sort them by depth, and for each one
// in that order:
//   project it; its pixels are its "visible set". For each pixel, intersect the ray with the
//   visible face and walk through the mesh: at each step the exit face of the current cell is
//   found with the thesis's inclusion test (traversal.h InclusionCandidates); the parameters of
//   each face the test needs are loaded from computedFaces, or computed and inserted if absent;
//   the segment is integrated and the ray goes on in the neighbour through the exit face, until
//   it leaves the mesh or saturates.
//   Then computedFaces is cleared.
// Insert and load are constant time: each cell has a slot per face holding the face's position in
// computedFaces, set for both cells of the face on insertion. Clearing resets only the slots of
// the faces in the list (each entry remembers its two cells), never the whole mesh, so every slot
// is empty again between visible faces and between frames.
//
// Beyond the thesis, for correctness:
// - A ray entering the mesh several times gets one run per visible face covering its pixel. The
//   depth order of the visible faces does not order a pixel's runs (a face sorted later can be in
//   front at that pixel), so runs go through the run compositor (render/frame/run_compositor.h), which
//   composites each pixel's runs in depth order. The authors' code overwrites instead.
// - Face parameters are computed from the face's vertices in ascending id order, so both cells of
//   a face, every worker and every tile get bit-identical planes: threads do not change the image.
// - The exit candidates are the faces the inclusion test reports that face away from the eye; the
//   front faces it also reports when the ray passes near an edge of the entry face are the entry
//   side, not exits. Depth and scalar at an exit are clamped to the face's vertex range, because a
//   nearly edge-on face's plane is ill-conditioned at the pixel.
//
// Degenerate rays (the test finds zero or several candidates: the ray is on a vertex or an edge)
// are counted by kind. Strategies: "useset" (published; the default): the cell the ray continues
// in is searched among the Use-sets of the current cell's vertices (traversal.h
// UseSetContinuation); "none": take the deepest exit candidate, and give the ray up if there is
// none; "perturb": decide the exit with the pixel moved by (7, 3) x epsilon and exact inclusion,
// keeping the real ray's depth and scalar.
//
// Memory. View independent: neighbours (16 B/cell), boundary faces (4 B each), Use-sets (when
// used), the cell slots (16 B/cell, one array per worker), and the mesh's cells and the
// transformed vertices. Per frame: the sorted visible faces, computedFaces at its longest (an entry
// is the 32-byte face record in float plus the two slot keys clearing needs: 40 B) and the run
// compositor. What grows with the image, and why:
//   - the run compositor: each pixel's first-run start depth (4 B/pixel), plus side lists for the
//     pixels that receive more than one run (those whose rays re-enter the mesh);
//   - ray_flags, 1 bit/pixel, kept only to count rays and re-entries exactly;
//   - computedFaces' peak grows with the pixels per visible face only until every face under the
//     visible face is crossed by some ray of its set; beyond that it depends on the mesh alone;
//   - in tile mode, the tile bins (an offset per tile, plus each visible face once per tile it
//     overlaps).
// The frame buffer (16 B/pixel) belongs to the caller and is not counted here.
//
// Threads: see WorkSplit in scene/scene.h (groups of visible faces, or image tiles).
#include "render/vf/vfray.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/parallel.h"
#include "integrate/segment_chain.h"
#include "mesh/topology.h"
#include "render/frame/by_cell_type.h"
#include "render/frame/face_params.h"
#include "render/frame/face_raster.h"
#include "render/frame/frame_part.h"
#include "render/frame/ray_accumulator.h"
#include "render/frame/run_compositor.h"
#include "render/frame/screen_vertex.h"
#include "render/frame/tile_bins.h"
#include "render/frame/traversal.h"

namespace tetcast {
namespace {

constexpr uint32_t kNone = UINT32_MAX;  // an empty slot; no cell across (a boundary face)

// Local corners of local face f, in LocalFaceVertices order (outward for a positive tet).
constexpr int kCorner[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

// Depths this many z tolerances apart are "the same point" of a ray (UseSetContinuation's slack).
constexpr int kDepthSlack = 16;

template <typename Real>
Real Clamp3(Real value, Real a, Real b, Real c) {
  return std::clamp(value, std::min({a, b, c}), std::max({a, b, c}));
}

template <typename Real>
class VfRayRenderer final : public Renderer {
 public:
  VfRayRenderer(const RendererOptions& o, VfRayOptions v) : options_(o), vf_(std::move(v)) {
    strategy_ = o.degenerate == DegenerateStrategy::kDefault ? DegenerateStrategy::kUseSet : o.degenerate;
    threads_ = o.part ? 1 : std::max(1, o.threads);  // a process's part of a frame is one thread's
    record_ = static_cast<bool>(vf_.on_pass);
  }
  std::string Name() const override { return "vfray"; }

  void Prepare(const Mesh& mesh) override {
    // A face is named by its key cell * 4 + local face, in 32 bits.
    if (mesh.NumTets() >= (std::size_t{1} << 30))
      throw RefusedError("vfray: meshes of 2^30 cells or more are not supported");
    mesh_ = &mesh;
    const std::size_t keys = 4 * mesh.NumTets();
    // For each face key, the key of the same face seen from the neighbouring cell: the neighbour
    // and the face's local index there in one word, so a step never searches the next cell.
    const auto nb = BuildNeighbours(mesh);
    across_.assign(keys, kNone);
    boundary_.clear();
    for (uint32_t c = 0; c < mesh.NumTets(); ++c)
      for (int f = 0; f < 4; ++f) {
        const int32_t n = nb[c][f];
        if (n == kNoCell) {
          boundary_.push_back(4 * c + f);
          continue;
        }
        for (int j = 0; j < 4; ++j)
          if (nb[n][j] == static_cast<int32_t>(c)) across_[4 * c + f] = 4 * static_cast<uint32_t>(n) + j;
      }
    if (strategy_ == DegenerateStrategy::kUseSet) use_sets_ = BuildUseSets(mesh);
    workers_.assign(threads_, Worker{});
    for (Worker& w : workers_) w.slots.assign(keys, kNone);

    ledger_.Set("vertices", mesh.NumVertices() * sizeof(ScreenVertex<Real>));
    ledger_.Set("cells", mesh.TetBytes());
    ledger_.Set("neighbours", across_.size() * sizeof(uint32_t));
    ledger_.Set("boundary_faces", boundary_.size() * sizeof(uint32_t));
    if (strategy_ == DegenerateStrategy::kUseSet) ledger_.Set("use_sets", use_sets_.Bytes());
    ledger_.Set("cell_face_slots", workers_.size() * keys * sizeof(uint32_t));
  }

  void Render(const FrameInput& frame, Image& image, FrameStats& stats) override {
    const Mesh& mesh = *mesh_;
    const int W = frame.view.width, H = frame.view.height;
    TransformVertices(mesh, frame, sv_);
    const Real depth_extent = DepthExtent(sv_);
    const Context ctx{frame, MakeTolerances<Real>(options_, depth_extent), W, image, threads_ > 1};

    // Visible faces: boundary faces seen from outside. The orientation is computed in double
    // exactly as the rasterizer computes it, so a face it would cover is never dropped here.
    visible_.clear();
    for (uint32_t key : boundary_) {
      const auto o = LocalFaceVertices(mesh.tets[key >> 2], key & 3);
      const auto &a = sv_[o[0]], &b = sv_[o[1]], &c = sv_[o[2]];
      const double area = (double(b.x) - a.x) * (double(c.y) - a.y) - (double(c.x) - a.x) * (double(b.y) - a.y);
      if (area < 0) visible_.push_back({a.z + b.z + c.z, key});
    }
    std::sort(visible_.begin(), visible_.end(), [](const VisibleFace& a, const VisibleFace& b) {
      return a.depth != b.depth ? a.depth < b.depth : a.key < b.key;
    });

    const bool tiles = options_.work_split == WorkSplit::kImageTiles;
    FramePart* const part = options_.part;
    compositor_.Reset(W, H, SharingOf(threads_, tiles), part && !tiles ? part : nullptr);
    ray_flags_.assign((static_cast<std::size_t>(W) * H + 63) / 64, 0);
    for (Worker& w : workers_) w.BeginFrame();

    const std::size_t n = visible_.size();
    if (!tiles && part) {
      RenderGroupsOfPart(*part, n, [&](std::size_t i) { Pass(workers_[0], ctx, visible_[i].key, 0, 0, W, H); });
    } else if (!tiles) {
      // Groups small enough to balance the load, large enough that hand-out costs nothing.
      const std::size_t group = threads_ == 1 ? std::max<std::size_t>(n, 1)
                                              : std::clamp<std::size_t>(n / (64 * threads_), 1, 256);
      ParallelFor((n + group - 1) / group, threads_, [&](std::size_t g, int worker) {
        for (std::size_t i = g * group; i < std::min(n, (g + 1) * group); ++i)
          Pass(workers_[worker], ctx, visible_[i].key, 0, 0, W, H);
      });
    } else {
      const int ts = std::max(1, options_.tile_size);
      tiles_.Build(W, H, ts, visible_.size(), [&](std::size_t i) {
        const auto o = LocalFaceVertices(mesh_->tets[visible_[i].key >> 2], visible_[i].key & 3);
        return ScreenBox(sv_[o[0]], sv_[o[1]], sv_[o[2]]);
      });
      auto tile_face = [&](uint32_t i, const TileRect& r, int worker) {
        Pass(workers_[worker], ctx, visible_[i].key, r.x0, r.y0, r.x1, r.y1);
      };
      if (part) RenderTilesOfPart(*part, tiles_, [&](uint32_t i, const TileRect& r) { tile_face(i, r, 0); });
      else ForEachTileFace(tiles_, threads_, tile_face);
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
    // Each worker's list at its longest: an upper bound on what was alive at once.
    ledger_.Set("computed_faces", peak_sum * sizeof(ComputedFace), true);
    ledger_.Set("run_compositor", compositor_.Bytes(), true);
    ledger_.Set("ray_flags", ray_flags_.size() * sizeof(uint64_t), true);
    if (tiles) ledger_.Set("tile_bins", tiles_.Bytes(), true);
  }

 private:
  struct ComputedFace {
    FaceParams<Real> params;
    uint32_t keys[2];  // the face as seen from each of its cells (kNone: boundary), to reset their slots
  };
  struct VisibleFace {
    Real depth;  // sum of the vertex depths
    uint32_t key;
  };
  // What a thread owns: its computedFaces, its cell slots and its counts.
  // Cache-line aligned: workers sit side by side in one vector and their counters change at every
  // step; unaligned, two workers' counters shared a line: 2 threads took 45% more CPU than 1.
  struct alignas(64) Worker {
    std::vector<uint32_t> slots;  // per face key: position in `faces`, or kNone
    std::vector<ComputedFace> faces;  // computedFaces
    std::vector<uint32_t> crossed;    // exit faces of the current pass, only for the observer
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
  // A visible face at the pixels of its set: its plane and the range its values may take.
  struct EntryFace {
    FaceParams<Real> params;
    Real z_lo, z_hi, t_lo, t_hi;
  };

  // One visible face over the pixels of [x_lo, x_hi) x [y_lo, y_hi): every ray of its visible set,
  // then computedFaces cleared.
  void Pass(Worker& w, const Context& c, uint32_t vf, int x_lo, int y_lo, int x_hi, int y_hi) {
    const uint32_t cell = vf >> 2;
    const int local = static_cast<int>(vf & 3);
    const auto o = LocalFaceVertices(mesh_->tets[cell], local);
    const auto &a = sv_[o[0]], &b = sv_[o[1]], &cc = sv_[o[2]];
    EntryFace entry{CanonicalParams(o[0], o[1], o[2]), std::min({a.z, b.z, cc.z}), std::max({a.z, b.z, cc.z}),
                    std::min({a.t, b.t, cc.t}), std::max({a.t, b.t, cc.t})};
    ++w.passes;
    RasterizeTriangleInRect(a, o[0], b, o[1], cc, o[2], x_lo, y_lo, x_hi, y_hi,
                            [&](int px, int py) { TraceRun(w, c, cell, local, entry, px, py); });
    w.peak = std::max(w.peak, w.faces.size());
    if (!record_) {
      ClearComputedFaces(w);
      return;
    }
    std::vector<uint32_t> computed;
    for (const ComputedFace& f : w.faces) computed.push_back(f.keys[0]);
    ClearComputedFaces(w);
    VfRayPass pass;
    pass.visible_face = vf;
    pass.computed = computed;
    pass.crossed = w.crossed;
    pass.list_size_after_clear = w.faces.size();
    pass.slots_in_use_after_clear = static_cast<std::size_t>(
        std::count_if(w.slots.begin(), w.slots.end(), [](uint32_t s) { return s != kNone; }));
    vf_.on_pass(pass);
    w.crossed.clear();
  }

  void ClearComputedFaces(Worker& w) const {
    for (const ComputedFace& f : w.faces) {
      w.slots[f.keys[0]] = kNone;
      if (f.keys[1] != kNone) w.slots[f.keys[1]] = kNone;
    }
    w.faces.clear();
  }

  FaceParams<Real> CanonicalParams(uint32_t a, uint32_t b, uint32_t c) const {
    if (a > b) std::swap(a, b);
    if (b > c) std::swap(b, c);
    if (a > b) std::swap(a, b);
    return ComputeFaceParams(sv_[a], sv_[b], sv_[c]);
  }

  // The exit test's accessor to the faces of one cell: loads or computes them, and remembers where
  // each one is in computedFaces.
  struct FaceLookup {
    const VfRayRenderer* self;
    Worker* w;
    uint32_t cell;
    uint32_t slot_of[4];
    const FaceParams<Real>& operator()(int f) {
      slot_of[f] = self->Lookup(*w, cell, f);
      return w->faces[slot_of[f]].params;
    }
  };

  // Position in computedFaces of local face f of `cell`, computing and inserting it if absent.
  uint32_t Lookup(Worker& w, uint32_t cell, int f) const {
    const uint32_t key = 4 * cell + f;
    uint32_t s = w.slots[key];
    if (s != kNone) {
      ++w.reused;
      return s;
    }
    ++w.computed;
    s = static_cast<uint32_t>(w.faces.size());
    const Tet& t = mesh_->tets[cell];
    const uint32_t other = across_[key];
    w.faces.push_back({CanonicalParams(t[kCorner[f][0]], t[kCorner[f][1]], t[kCorner[f][2]]), {key, other}});
    w.slots[key] = s;
    if (other != kNone) w.slots[other] = s;
    return s;
  }

  static bool BackFacing(const ScreenVertex<Real>* const v[4], int f) {
    const auto &a = *v[kCorner[f][0]], &b = *v[kCorner[f][1]], &c = *v[kCorner[f][2]];
    return (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y) > 0;
  }

  // Marks pixel p as reached by a ray; returns whether it already was.
  bool MarkEntered(std::size_t p, bool concurrent) {
    const uint64_t bit = uint64_t{1} << (p & 63);
    uint64_t& word = ray_flags_[p >> 6];
    if (concurrent) return std::atomic_ref<uint64_t>(word).fetch_or(bit, std::memory_order_relaxed) & bit;
    const bool was = word & bit;
    word |= bit;
    return was;
  }

  // The exit face decided for the ray moved by (7, 3) x epsilon, with exact inclusion: a generic
  // point lies inside exactly one exit face. -1 if that still does not decide.
  template <typename ParamsOf>
  int PerturbedExit(const ScreenVertex<Real>* const v[4], int in_local, Real x, Real y, Real z_in,
                    const Tolerances<Real>& tol, ParamsOf params_of) const {
    const Tolerances<Real> exact{Real(0), tol.z};
    int cand[4];
    Real cz[4];
    const int n = InclusionCandidates(v, in_local, x + tol.bary * Real(7), y + tol.bary * Real(3), z_in, exact,
                                      params_of, cand, cz);
    int found = -1, count = 0;
    for (int i = 0; i < n; ++i)
      if (BackFacing(v, cand[i]) && std::isfinite(cz[i])) found = cand[i], ++count;
    return count == 1 ? found : -1;
  }

  // One run: the ray of pixel (px, py) from visible face `in_local` of `cell` until it leaves the
  // mesh, saturates or is lost; then handed to the run compositor.
  void TraceRun(Worker& w, const Context& c, uint32_t cell, int in_local, const EntryFace& entry, int px, int py) {
    FrameStats& st = w.stats;
    const std::size_t p = static_cast<std::size_t>(py) * c.width + px;
    const Real x = Real(px), y = Real(py);
    Real z_in = std::clamp(entry.params.Z(x, y), entry.z_lo, entry.z_hi);
    Real t_in = std::clamp(entry.params.T(x, y), entry.t_lo, entry.t_hi);
    const Real z_first = z_in;
    ++st.boundary_entries;
    if (MarkEntered(p, c.concurrent)) ++st.reentries;
    else ++st.rays;

    const auto& tets = mesh_->tets;
    const double term = c.frame.scene.termination_opacity;
    RayAccumulator acc;
    SegmentChain chain(c.frame.integrator);
    int32_t prev = kNoCell;
    bool lost = false;
    for (long steps = 0;; ++steps) {
      if (steps >= c.frame.max_steps_per_ray) {
        ++st.degenerate["step_bound"];
        lost = true;
        break;
      }
      const Tet& t = tets[cell];
      const ScreenVertex<Real>* v[4] = {&sv_[t[0]], &sv_[t[1]], &sv_[t[2]], &sv_[t[3]]};
      FaceLookup lookup{this, &w, cell, {}};
      uint32_t* const slot_of = lookup.slot_of;
      // By reference: the exit test takes its accessor by value, and copying a lambda's captures
      // each step costs more than the lookups (store-forwarding stalls).
      const auto params_of = std::ref(lookup);
      // Integrates the segment up to local face f (whose parameters the test loaded).
      Real z_exit = 0, t_exit = 0;
      bool exit_known = false;  // z_exit, t_exit hold the exit (else: from the face's plane)
      auto advance_to = [&](int f) {
        const FaceParams<Real>& fp = w.faces[slot_of[f]].params;
        const auto &a = *v[kCorner[f][0]], &b = *v[kCorner[f][1]], &d = *v[kCorner[f][2]];
        const Real z = std::max(z_in, exit_known ? z_exit : Clamp3(fp.Z(x, y), a.z, b.z, d.z));
        const Real tt = exit_known ? t_exit : Clamp3(fp.T(x, y), a.t, b.t, d.t);
        ++st.face_crossings;
        if (z > z_in) acc.Add(chain.Segment(t_in, tt, double(z - z_in) * c.frame.length_scale));
        z_in = z;
        t_in = tt;
        if (record_) w.crossed.push_back(4 * cell + f);
        return acc.Done(term);
      };

      int cand[4];
      Real cz[4];
      const int n = InclusionCandidates(v, in_local, x, y, z_in, c.tol, params_of, cand, cz);
      // Exit candidates: the candidates facing away from the eye.
      int exit_face[4], exits = 0;
      Real z_lo = 0, z_hi = 0;
      for (int i = 0; i < n; ++i) {
        if (!BackFacing(v, cand[i]) || !std::isfinite(cz[i])) continue;
        z_lo = exits ? std::min(z_lo, cz[i]) : cz[i];
        z_hi = exits ? std::max(z_hi, cz[i]) : cz[i];
        exit_face[exits++] = cand[i];
      }

      int out = -1;
      if (n == 1 && exits == 1) {
        out = exit_face[0];
      } else if (exits == 0 && (out = InterpolatedExit(v, in_local, x, y, z_in, c.tol, z_exit, t_exit)) >= 0) {
        // A face seen nearly edge-on has an ill-conditioned plane, whose depth at the pixel can
        // fall before the entry and hide the real exit from the test; its vertices do not lie.
        ++st.degenerate["interpolated_exit"];
        exit_known = true;
        params_of(out);  // the exit face is in computedFaces like any other
      } else {
        if (n >= 2) ++st.degenerate[OnVertex(v, cand, n, x, y, c.tol.bary) ? "vertex" : "edge"];
        if (exits >= 1) out = MostInside(v, exit_face, exits, x, y);
        // One exit: the degeneracy was on the entry side. Exits at different depths: the pixel is
        // near their common edge in the image only (steep faces), not on an edge in space, and the
        // face that really contains it is the exit. Exits at one depth: the ray leaves the cell
        // through an edge or a vertex.
        const bool on_edge = exits >= 2 && z_hi - z_lo <= kDepthSlack * c.tol.z;
        if (exits == 0 || on_edge) {
          ++st.degenerate[exits == 0 ? "no_exit" : "multiple_exits"];
          if (strategy_ == DegenerateStrategy::kPerturb) {
            const int alt = PerturbedExit(v, in_local, x, y, z_in, c.tol, params_of);
            if (alt >= 0) out = alt, ++st.degenerate["perturbed"];
          } else if (strategy_ == DegenerateStrategy::kUseSet) {
            // Through an edge or vertex: integrate up to it, then search where the ray goes on.
            // No exit: it goes on from where it is.
            if (on_edge && advance_to(out)) {
              ++st.early_terminations;
              break;
            }
            const int32_t avoid[1] = {prev};
            const int32_t next =
                UseSetContinuation<Real>(cell, tets, sv_, use_sets_, x, y, z_in, c.tol, avoid, 1);
            if (next != kNoCell) {
              ++st.degenerate["useset_resolved"];
              prev = static_cast<int32_t>(cell);
              cell = static_cast<uint32_t>(next);
              in_local = -1;  // entered through an edge or vertex: every face may be the exit
              continue;
            }
            // No cell around goes on beyond this point. Every cell the ray could continue in
            // shares a vertex with this one (in a conforming mesh cells meet in common faces), so
            // the ray leaves the mesh here, which a boundary face through the point confirms (it
            // may belong to another cell: seen on blunt's fin and plate). Otherwise the search
            // failed and the ray is lost.
            if (OnBoundary(cell, x, y, z_in, c.tol)) break;
            ++st.degenerate["useset_failed"];
            lost = true;
            break;
          }
          // "none" (or a perturbation that did not decide) keeps the most inside exit.
          if (out < 0) {
            lost = true;
            break;
          }
        }
      }
      if (advance_to(out)) {
        ++st.early_terminations;
        break;
      }
      const uint32_t other = across_[4 * cell + out];
      if (other == kNone) break;  // left the mesh; a later entry is another visible face's run
      prev = static_cast<int32_t>(cell);
      cell = other >> 2;
      in_local = static_cast<int>(other & 3);
    }
    // Counted per run: a pixel that lost two runs would count twice (not seen in the tests).
    if (lost) ++st.rays_lost;
    compositor_.AddRun(c.image, p, z_first, z_in, acc);
  }

  // The exit test with depths interpolated from each face's vertices instead of its plane: of the
  // faces facing away from the eye that contain (x, y) and are not before z_in, the most inside
  // one, with the depth and scalar there. -1 if none.
  static int InterpolatedExit(const ScreenVertex<Real>* const v[4], int in_local, Real x, Real y, Real z_in,
                              const Tolerances<Real>& tol, Real& z_out, Real& t_out) {
    int best = -1;
    Real best_l = -std::numeric_limits<Real>::infinity();
    for (int f = 0; f < 4; ++f) {
      if (f == in_local || !BackFacing(v, f)) continue;
      const auto &a = *v[kCorner[f][0]], &b = *v[kCorner[f][1]], &c = *v[kCorner[f][2]];
      Real l[3];
      if (!Barycentric2D(a, b, c, x, y, l)) continue;
      const Real m = std::min({l[0], l[1], l[2]});
      const Real z = l[0] * a.z + l[1] * b.z + l[2] * c.z;
      if (m < -tol.bary || z < z_in - kDepthSlack * tol.z || m <= best_l) continue;
      best = f, best_l = m;
      z_out = z;
      t_out = l[0] * a.t + l[1] * b.t + l[2] * c.t;
    }
    return best;
  }

  // Whether (x, y) at depth z lies on a boundary face of a cell sharing a vertex with `cell`.
  bool OnBoundary(uint32_t cell, Real x, Real y, Real z, const Tolerances<Real>& tol) const {
    const Tet& ct = mesh_->tets[cell];
    for (int k = 0; k < 4; ++k)
      for (const uint32_t* q = use_sets_.RowBegin(ct[k]); q != use_sets_.RowEnd(ct[k]); ++q)
        for (int f = 0; f < 4; ++f) {
          if (across_[4 * *q + f] != kNone) continue;
          const Tet& t = mesh_->tets[*q];
          const auto &a = sv_[t[kCorner[f][0]]], &b = sv_[t[kCorner[f][1]]], &c = sv_[t[kCorner[f][2]]];
          Real l[3];
          if (!Barycentric2D(a, b, c, x, y, l) || l[0] < -tol.bary || l[1] < -tol.bary || l[2] < -tol.bary) continue;
          if (std::abs(l[0] * a.z + l[1] * b.z + l[2] * c.z - z) <= kDepthSlack * tol.z) return true;
        }
    return false;
  }

  // Of several exit faces, the one whose projection contains (x, y) the most (largest smallest
  // barycentric coordinate): the exact test would choose it.
  static int MostInside(const ScreenVertex<Real>* const v[4], const int face[4], int count, Real x, Real y) {
    int best = face[0];
    Real best_l = -std::numeric_limits<Real>::infinity();
    for (int i = 0; i < count && count > 1; ++i) {
      const int* k = kCorner[face[i]];
      Real l[3];
      if (!Barycentric2D(*v[k[0]], *v[k[1]], *v[k[2]], x, y, l)) continue;
      const Real m = std::min({l[0], l[1], l[2]});
      if (m > best_l) best_l = m, best = face[i];
    }
    return best;
  }

  static bool OnVertex(const ScreenVertex<Real>* const v[4], const int cand[4], int n, Real x, Real y, Real eps) {
    for (int i = 0; i < n; ++i) {
      const int* k = kCorner[cand[i]];
      if (ClassifyOnTriangle(*v[k[0]], *v[k[1]], *v[k[2]], x, y, eps) == Degeneracy::kVertex) return true;
    }
    return false;
  }

  RendererOptions options_;
  VfRayOptions vf_;
  DegenerateStrategy strategy_;
  int threads_ = 1;
  bool record_ = false;
  const Mesh* mesh_ = nullptr;
  std::vector<uint32_t> across_;    // per face key: the same face's key in the neighbour, or kNone
  std::vector<uint32_t> boundary_;  // keys of the boundary faces
  Csr use_sets_;
  std::vector<Worker> workers_;
  std::vector<ScreenVertex<Real>> sv_;
  std::vector<VisibleFace> visible_;
  RunCompositor compositor_;
  std::vector<uint64_t> ray_flags_;  // one bit per pixel: some run has started there
  TileBins tiles_;
};

}  // namespace

std::unique_ptr<Renderer> MakeVfRayRenderer(const RendererOptions& o, const VfRayOptions& v) {
  // Meshes with hexahedra go to the same algorithm on facets (render/vf/vfray_mixed.cpp).
  return std::make_unique<ByCellType>("vfray", [o, v]() -> std::unique_ptr<Renderer> {
    if (o.precision == Precision::kDouble) return std::make_unique<VfRayRenderer<double>>(o, v);
    return std::make_unique<VfRayRenderer<float>>(o, v);
  }, [o, v] { return MakeVfRayMixedRenderer(o, v); });
}

std::unique_ptr<Renderer> MakeVfRayRenderer(const RendererOptions& o) {
  return MakeVfRayRenderer(o, VfRayOptions{});
}

// One ray flag bit per pixel and the run compositor; on several threads the tile bins.
FrameBytes VfRayFrameBytes(const RendererOptions& o, const ScreenFootprint& f, const MemoryLedger& prepared) {
  FrameBytes b{MeshFrameBytes(prepared), RunCompositorFrameBytes(f, 1.0 / 8)};
  if (o.threads > 1) b.frame_pixels += BytesPerPixel(4.0 * std::max(1.0, f.depth_complexity) / 16, f.footprint_pixels);
  return b;
}

}  // namespace tetcast
