// `zsweep`: Farias, Mitchell and Silva's ZSweep (VVS 2000), cell projection by a sweep plane.
//
// Preprocessing: the unique faces (vertex triples, with a bit saying which are boundary faces)
// and, for each vertex, the faces incident to it. The VVS paper phrases the sweep with each
// vertex's use set of cells and takes "special care to avoid double projection of internal
// faces"; Farias's dissertation (its parallel chapter), the thesis's own description ("for each
// vertex swept, the algorithm projects all the faces incident to it") and VTK's port keep the
// faces incident to each vertex instead, which is what tetcast does: a face is then projected
// exactly once, by the first of its vertices the sweep reaches, guarded by a projected flag.
//
// Per frame: transform the vertices, sort them by depth and sweep a plane front to back. When the
// plane reaches a vertex, every not yet projected face incident to it is rasterized
// (watertight, render/frame/face_raster.h) and each covered pixel gets an entry (depth, scalar) in its
// depth-sorted list (render/zsweep/sorted_pixel_lists.h). The z-target decides when to composite, as
// the paper does: it starts at the largest depth among the neighbours of the first vertex; when
// the sweep reaches a vertex beyond it, every list is composited up to the z-target and the new
// z-target is the largest depth among the neighbours of that vertex. Compositing up to z is exact
// once the sweep has passed z: a face not yet projected has all its vertices, hence all its
// points, beyond the sweep plane.
//
// Pairing the entries of a pixel into cell segments: consecutive entries bound the ray's chord
// through one cell, except across a gap between the boundary face where the ray leaves the mesh
// and the boundary face where it re-enters (meshes with holes, non-convex meshes). The pixel
// keeps the parity of the boundary entries it has consumed: odd means inside. Parity rather than
// the faces' orientation, because it needs no orientation of zero-volume cells and does not
// depend on the order of entries at equal depth; watertight coverage makes every ray cross each
// closed tet surface an even number of times, so the boundary entries of a pixel always pair up.
// Orientation only orders a boundary exit before a coincident re-entry (a seam of duplicated
// points, as in post), so that each side's segment ends and starts with its own scalar. Faces
// seen exactly edge-on cover no pixel (their neighbours tile the screen without them) and are
// counted as "edge_on".
// A pixel still inside the mesh after its last entry has an entry that cannot be paired
// ("unpaired", and the ray counts as lost).
//
// Each pixel's colour is a RayAccumulator (double) held between z-targets, composited front to
// back, with early termination (the pixel's list is freed and later entries are not stored).
//
// Counters: faces_projected (faces rasterized: not edge-on and spanning an image row),
// list_entries (entries inserted; list_entries_freed must equal it at the end of the frame),
// list_entries_peak (entries alive at once), z_targets (compositing passes before the final one),
// segments (cell segments integrated, as face_crossings). Memory: pixel_lists is the entry pool
// at its high-water mark plus both ends of every list; frame_accumulators the per-pixel colour
// and state kept between z-targets.
//
// Hexahedra (mesh/hex.h): each quad is projected as its two halves, cut along the diagonal
// through its lowest vertex id, which both of its cells share; a hex is then the polyhedron of its
// 12 facets, and consecutive entries of a pixel bound the ray's stretch through one cell as for
// tets, so the scalar is linear along the ray between consecutive facet crossings (the
// interpolation of render/frame/mixed_cells.h and the reference, docs/hex.md). A non-convex hex just
// gives more entries. A tetrahedral mesh builds exactly the faces it did.
//
// Threads: the image is cut into horizontal bands, each swept independently (its own projected
// flags and its own entry pool) and handed out dynamically. A pixel's segments and their order
// do not depend on the band split, and the accumulators are double throughout, so the image is
// bit-identical to one thread's.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/parallel.h"
#include "integrate/segment_chain.h"
#include "mesh/hex.h"
#include "mesh/topology.h"
#include "render/frame/face_params.h"
#include "render/frame/face_raster.h"
#include "render/frame/frame_memory_model.h"
#include "render/frame/ray_accumulator.h"
#include "render/frame/renderer.h"
#include "render/zsweep/sorted_pixel_lists.h"
#include "render/zsweep/zsweep.h"

namespace tetcast {
namespace {

// Per-pixel state bits.
constexpr uint8_t kInside = 1;   // odd number of boundary entries consumed: the head is inside
constexpr uint8_t kEntered = 2;  // the ray has entered the mesh at least once
constexpr uint8_t kDone = 4;     // early termination: no more entries are stored
constexpr uint8_t kPending = 8;  // in its band's list of pixels with two or more entries

template <typename Real>
class ZSweepRenderer final : public Renderer {
 public:
  ZSweepRenderer(const RendererOptions& o, const ZSweepOptions& z) : options_(o), zsweep_(z) {}
  std::string Name() const override { return "zsweep"; }

  void Prepare(const Mesh& mesh) override {
    mesh_ = &mesh;
    FaceTable table = BuildFaceTable(mesh);
    // A boundary face keeps its vertices in its cell's outward order, so that its projected area
    // says whether the ray enters or leaves the mesh through it (coverage does not depend on the
    // order: the rasterizer orders edges by vertex id).
    for (uint32_t c = 0; c < mesh.NumTets(); ++c)
      for (int i = 0; i < 4; ++i)
        if (const uint32_t f = table.tet_faces[c][i]; table.IsBoundary(f))
          table.vertices[f] = LocalFaceVertices(mesh.tets[c], i);
    table.tet_faces.clear();
    table.tet_faces.shrink_to_fit();
    if (!mesh.hexes.empty()) AppendQuadHalves(mesh, table);
    vertex_faces_ = BuildVertexFaces(mesh, table);
    const std::size_t nf = table.NumFaces();
    boundary_.assign((nf + 63) / 64, 0);
    for (uint32_t f = 0; f < nf; ++f)
      if (table.IsBoundary(f)) boundary_[f >> 6] |= uint64_t{1} << (f & 63);
    face_vertices_ = std::move(table.vertices);
    ledger_.Set("vertices", mesh.NumVertices() * sizeof(ScreenVertex<Real>));
    ledger_.Set("faces", face_vertices_.size() * sizeof(face_vertices_[0]) + boundary_.size() * sizeof(uint64_t));
    ledger_.Set("vertex_faces", vertex_faces_.Bytes());
  }

  void Render(const FrameInput& frame, Image& image, FrameStats& stats) override {
    const Mesh& mesh = *mesh_;
    const int W = frame.view.width, H = frame.view.height;
    TransformVertices(mesh, frame, sv_);
    // Coplanar faces' depths at a pixel agree to a few ulps of the depths (see the lists' header).
    const Real depth_extent = DepthExtent(sv_);
    tie_z_ = 16 * std::numeric_limits<Real>::epsilon() * std::max(depth_extent, Real(1e-30));

    // The event list: vertices that belong to some face, by depth (ties by id, for a fixed order).
    sorted_.clear();
    sorted_.reserve(mesh.NumVertices());
    for (uint32_t v = 0; v < mesh.NumVertices(); ++v)
      if (vertex_faces_.RowSize(v) > 0) sorted_.push_back({sv_[v].z, v});
    std::sort(sorted_.begin(), sorted_.end(), [](const SweepVertex& a, const SweepVertex& b) {
      return a.z < b.z || (a.z == b.z && a.v < b.v);
    });
    ledger_.Set("sorted_vertices", sorted_.size() * sizeof(SweepVertex), true);

    BuildZTargets();
    ledger_.Set("z_targets", z_targets_.size() * sizeof(ZTarget), true);
    stats.counters["z_targets"] += z_targets_.size();

    const std::size_t npix = static_cast<std::size_t>(W) * H;
    acc_.assign(npix, RayAccumulator{});
    state_.assign(npix, 0);
    ledger_.Set("frame_accumulators", npix * (sizeof(RayAccumulator) + sizeof(uint8_t)), true);

    const int threads = std::max(1, options_.threads);
    // One band for one thread; with more, several bands per thread so that the dynamic hand-out
    // can balance bands of unequal cost. Each band re-sweeps all vertices, so not too many.
    const int wanted = options_.zsweep_bands > 0 ? options_.zsweep_bands : threads == 1 ? 1 : 4 * threads;
    const int bands = std::max(1, std::min(H, wanted));
    if (static_cast<int>(workers_.size()) < threads) workers_.resize(threads);
    for (auto& w : workers_) w.peak_list_bytes = w.peak_entries = w.pending_peak = 0;
    std::vector<FrameStats> ws(threads);
    ParallelFor(static_cast<std::size_t>(bands), threads, [&](std::size_t band, int worker) {
      const int y0 = static_cast<int>(static_cast<long>(H) * band / bands);
      const int y1 = static_cast<int>(static_cast<long>(H) * (band + 1) / bands);
      SweepBand(frame, y0, y1, image, workers_[worker], ws[worker]);
    });
    for (const auto& w : ws) {
      stats.Merge(w);
      stats.counters["segments"] += w.face_crossings;  // the cell segments integrated
    }

    // Per-worker structures are alive at once, so their peaks add up.
    std::size_t list_bytes = 0, entries = 0, flag_bytes = 0, pending_bytes = 0;
    for (int w = 0; w < threads; ++w) {
      list_bytes += workers_[w].peak_list_bytes;
      entries += workers_[w].peak_entries;
      flag_bytes += workers_[w].projected.size() * sizeof(uint64_t);
      pending_bytes += workers_[w].pending_peak * sizeof(uint32_t);
    }
    ledger_.NotePeak("pixel_lists", list_bytes);
    ledger_.NotePeak("pending_pixels", pending_bytes);
    ledger_.Set("projected_flags", flag_bytes, true);
    stats.counters["list_entries_peak"] = std::max<uint64_t>(stats.counters["list_entries_peak"], entries);
  }

 private:
  struct SweepVertex {
    Real z;
    uint32_t v;
  };
  // Composite up to `z` just before the sweep processes sorted_[index].
  struct ZTarget {
    uint32_t index;
    Real z;
  };
  // Cache-line aligned: workers sit side by side in one vector and their counters change at every
  // step; unaligned, two workers' counters share a line and the cores fight over it.
  struct alignas(64) Worker {
    SortedPixelLists<Real> lists;
    std::vector<uint64_t> projected;  // one bit per face
    std::vector<uint32_t> pending;    // band pixels whose list holds two or more entries
    std::size_t peak_list_bytes = 0, peak_entries = 0, pending_peak = 0;
  };

  using Kind = typename SortedPixelLists<Real>::Kind;

  // The two halves of every quad of the hexes, after the tets' faces, with the quad's cells. A
  // quad's vertices are outward for its first cell, so a boundary quad's halves face out.
  static void AppendQuadHalves(const Mesh& mesh, FaceTable& table) {
    const QuadTable quads = BuildQuadTable(mesh);
    table.vertices.reserve(table.vertices.size() + 2 * quads.NumFaces());
    table.cells.reserve(table.cells.size() + 2 * quads.NumFaces());
    for (uint32_t q = 0; q < quads.NumFaces(); ++q)
      for (int h = 0; h < 2; ++h) {
        table.vertices.push_back(QuadHalf(quads.vertices[q], h));
        table.cells.push_back(quads.cells[q]);
      }
  }

  bool IsBoundary(uint32_t f) const { return (boundary_[f >> 6] >> (f & 63)) & 1; }

  // Largest depth among the vertices that share a face with v (v included).
  Real NeighbourMax(uint32_t v) const {
    Real m = sv_[v].z;
    for (const uint32_t* f = vertex_faces_.RowBegin(v); f != vertex_faces_.RowEnd(v); ++f)
      for (uint32_t u : face_vertices_[*f]) m = std::max(m, sv_[u].z);
    return m;
  }

  // The paper's z-target rule, evaluated once per frame so that every band follows the same
  // schedule: a list of (vertex position in the sweep, depth to composite up to).
  void BuildZTargets() {
    z_targets_.clear();
    if (sorted_.empty() || !zsweep_.z_targets) return;
    Real target = NeighbourMax(sorted_[0].v);
    for (std::size_t i = 1; i < sorted_.size(); ++i) {
      if (sorted_[i].z > target) {
        z_targets_.push_back({static_cast<uint32_t>(i), target});
        target = std::max(sorted_[i].z, NeighbourMax(sorted_[i].v));
      }
    }
  }

  void SweepBand(const FrameInput& frame, int y0, int y1, Image& image, Worker& w, FrameStats& st) {
    const int W = frame.view.width, H = frame.view.height;
    const std::size_t base = static_cast<std::size_t>(y0) * W;
    w.lists.Reset(static_cast<std::size_t>(y1 - y0) * W, tie_z_);
    w.projected.assign((face_vertices_.size() + 63) / 64, 0);
    w.pending.clear();
    std::size_t next_target = 0;
    uint64_t projected_here = 0, edge_on = 0;

    for (std::size_t i = 0; i < sorted_.size(); ++i) {
      if (next_target < z_targets_.size() && z_targets_[next_target].index == i) {
        Composite(frame, z_targets_[next_target].z, base, w, st);
        ++next_target;
      }
      const uint32_t v = sorted_[i].v;
      for (const uint32_t* fp = vertex_faces_.RowBegin(v); fp != vertex_faces_.RowEnd(v); ++fp) {
        const uint32_t f = *fp;
        uint64_t& word = w.projected[f >> 6];
        const uint64_t bit = uint64_t{1} << (f & 63);
        if (word & bit) continue;
        word |= bit;
        const auto& id = face_vertices_[f];
        const ScreenVertex<Real>&a = sv_[id[0]], &b = sv_[id[1]], &c = sv_[id[2]];
        // Rows the face can cover; a face is counted by the band holding its first image row.
        const double ylo = std::ceil(std::min({double(a.y), double(b.y), double(c.y)}));
        const double yhi = std::floor(std::max({double(a.y), double(b.y), double(c.y)}));
        const double first_row = std::max(ylo, 0.0);
        if (yhi < y0 || ylo > y1 - 1 || first_row > yhi || first_row >= H) continue;
        const bool counts_here = first_row >= y0 && first_row < y1;
        const double area = (double(b.x) - a.x) * (double(c.y) - a.y) - (double(c.x) - a.x) * (double(b.y) - a.y);
        if (area == 0) {
          edge_on += counts_here;
          continue;
        }
        projected_here += counts_here;
        // Outward order for boundary faces: negative area means the ray enters the mesh here.
        const Kind kind = !IsBoundary(f) ? Kind::kInterior : area < 0 ? Kind::kEntry : Kind::kExit;
        ProjectFace(f, kind, a, b, c, y0, y1, W, base, w);
      }
    }
    Composite(frame, std::numeric_limits<Real>::infinity(), base, w, st);
    Flush(y1, base, image, w, st);

    st.counters["faces_projected"] += projected_here;
    if (edge_on) st.degenerate["edge_on"] += edge_on;
    st.counters["list_entries"] += w.lists.Inserted();
    st.counters["list_entries_freed"] += w.lists.Freed();
    w.peak_list_bytes = std::max(w.peak_list_bytes, w.lists.PeakBytes());
    w.peak_entries = std::max(w.peak_entries, w.lists.PeakEntries());
  }

  // Rasterizes face f into the band's lists: one entry per covered pixel of the band.
  void ProjectFace(uint32_t f, Kind kind, const ScreenVertex<Real>& a, const ScreenVertex<Real>& b,
                   const ScreenVertex<Real>& c, int y0, int y1, int W, std::size_t base, Worker& w) {
    const auto& id = face_vertices_[f];
    FaceParams<Real> fp = ComputeFaceParams(a, b, c);
    if (fp.EdgeOn()) {
      // A sliver whose area vanishes in Real but not in double (the rasterizer's precision):
      // take its plane from double so that its pixels still get finite depths.
      const auto d = [](const ScreenVertex<Real>& s) { return ScreenVertex<double>{s.x, s.y, s.z, s.t}; };
      const FaceParams<double> p = ComputeFaceParams(d(a), d(b), d(c));
      fp = {Real(p.x0), Real(p.y0), Real(p.z0), Real(p.t0), Real(p.zx), Real(p.zy), Real(p.tx), Real(p.ty)};
    }
    // A point of the triangle lies between its vertices in depth and scalar: clamping removes
    // the rounding of the plane evaluation, so no entry lands in front of the sweep plane (which
    // would put it before entries already composited).
    const Real zlo = std::min({a.z, b.z, c.z}), zhi = std::max({a.z, b.z, c.z});
    const Real tlo = std::min({a.t, b.t, c.t}), thi = std::max({a.t, b.t, c.t});
    RasterizeTriangleInRect(a, id[0], b, id[1], c, id[2], 0, y0, W, y1, [&](int px, int py) {
      const std::size_t p = static_cast<std::size_t>(py) * W + px;
      if (state_[p] & kDone) return;
      const Real x = Real(px), y = Real(py);
      const Real z = std::clamp(fp.Z(x, y), zlo, zhi), t = std::clamp(fp.T(x, y), tlo, thi);
      if (w.lists.Insert(p - base, z, t, kind) && !(state_[p] & kPending)) {
        state_[p] |= kPending;
        w.pending.push_back(static_cast<uint32_t>(p - base));
      }
    });
  }

  // Composites every pending pixel of the band up to depth z; pixels left with fewer than two
  // entries leave the pending list.
  void Composite(const FrameInput& frame, Real z, std::size_t base, Worker& w, FrameStats& st) {
    w.pending_peak = std::max(w.pending_peak, w.pending.size());
    std::size_t kept = 0;
    // One chain for the whole pass: its cached end is keyed by the scalar, so it is right across
    // pixels too, and the integrator's form is looked up once rather than per pixel.
    SegmentChain chain(frame.integrator);
    for (const uint32_t q : w.pending) {
      const std::size_t p = base + q;
      ConsumeUpTo(frame, chain, q, p, z, w.lists, st);
      const uint32_t h = w.lists.Head(q);
      if (!(state_[p] & kDone) && h != SortedPixelLists<Real>::kNil &&
          w.lists.At(h).Next() != SortedPixelLists<Real>::kNil)
        w.pending[kept++] = q;
      else
        state_[p] &= static_cast<uint8_t>(~kPending);
    }
    w.pending.resize(kept);
  }

  // Consumes the entries of list q (pixel p) pairwise while the second entry is at depth <= z:
  // each consumed pair that lies inside the mesh is a cell segment, integrated and composited.
  void ConsumeUpTo(const FrameInput& frame, SegmentChain& chain, std::size_t q, std::size_t p, Real z,
                   SortedPixelLists<Real>& lists, FrameStats& st) {
    using Lists = SortedPixelLists<Real>;
    if (lists.Head(q) == Lists::kNil) return;
    RayAccumulator& acc = acc_[p];
    uint8_t s = state_[p];
    const double term = frame.scene.termination_opacity;
    for (uint32_t cur; (cur = lists.Head(q)) != Lists::kNil;) {
      const auto& e = lists.At(cur);
      const uint32_t next = e.Next();
      if (next == Lists::kNil) break;
      const auto& n = lists.At(next);
      if (n.z > z) break;
      const bool was_inside = s & kInside;
      const bool inside = was_inside != e.Boundary();
      if (inside && !was_inside) {
        ++st.boundary_entries;
        if (s & kEntered) ++st.reentries;
        else ++st.rays;
        s |= kEntered;
      }
      s = inside ? (s | kInside) : (s & static_cast<uint8_t>(~kInside));
      if (inside && n.z > e.z) {
        ++st.face_crossings;
        acc.Add(chain.Segment(double(e.t), double(n.t), double(n.z - e.z) * frame.length_scale));
      }
      lists.PopFront(q);
      if (acc.Done(term)) {
        ++st.early_terminations;
        lists.Clear(q);
        state_[p] = static_cast<uint8_t>(s | kDone);
        return;
      }
    }
    state_[p] = s;
  }

  // End of the sweep: every list holds at most its last entry, which must take the ray out of
  // the mesh. Writes the band's pixels.
  void Flush(int y1, std::size_t base, Image& image, Worker& w, FrameStats& st) {
    using Lists = SortedPixelLists<Real>;
    const int W = static_cast<int>(image.width());
    for (std::size_t p = base; p < static_cast<std::size_t>(y1) * W; ++p) {
      const std::size_t q = p - base;
      const uint32_t h = w.lists.Head(q);
      if (h != Lists::kNil) {
        const bool inside = ((state_[p] & kInside) != 0) != w.lists.At(h).Boundary();
        if (inside) {
          // The ray is inside the mesh after its last face: an entry without a partner.
          ++st.degenerate["unpaired"];
          ++st.rays_lost;
        }
        w.lists.Clear(q);
      }
      if (state_[p] & kEntered) image[p] = acc_[p].ToPixel();
    }
  }

  RendererOptions options_;
  ZSweepOptions zsweep_;
  const Mesh* mesh_ = nullptr;
  std::vector<std::array<uint32_t, 3>> face_vertices_;  // unique faces; boundary ones outward
  std::vector<uint64_t> boundary_;                      // one bit per face
  Csr vertex_faces_;                                    // faces incident to each vertex
  std::vector<ScreenVertex<Real>> sv_;
  Real tie_z_ = 0;
  std::vector<SweepVertex> sorted_;
  std::vector<ZTarget> z_targets_;
  std::vector<RayAccumulator> acc_;
  std::vector<uint8_t> state_;
  std::vector<Worker> workers_;
};

}  // namespace

std::unique_ptr<Renderer> MakeZSweepRenderer(const RendererOptions& o, const ZSweepOptions& z) {
  if (o.precision == Precision::kDouble) return std::make_unique<ZSweepRenderer<double>>(o, z);
  return std::make_unique<ZSweepRenderer<float>>(o, z);
}

std::unique_ptr<Renderer> MakeZSweepRenderer(const RendererOptions& o) { return MakeZSweepRenderer(o, {}); }

namespace {

// Double accumulators and a state byte per pixel, the lists' head and tail, and the pooled list
// entries: the faces projected ahead of the sweep, at most a ray's faces (tets crossed + 2).
template <typename Real>
std::size_t ZSweepPixelBytes(const ScreenFootprint& f) {
  using Lists = SortedPixelLists<Real>;
  const double depth = std::max(1.0, f.depth_complexity);
  return BytesPerPixel(sizeof(RayAccumulator) + 1 + 2 * sizeof(uint32_t), f.image_pixels) +
         BytesPerPixel((depth + 2) * sizeof(typename Lists::Entry), f.footprint_pixels);
}

}  // namespace

FrameBytes ZSweepFrameBytes(const RendererOptions& o, const ScreenFootprint& f, const MemoryLedger& prepared) {
  return {MeshFrameBytes(prepared),
          o.precision == Precision::kDouble ? ZSweepPixelBytes<double>(f) : ZSweepPixelBytes<float>(f)};
}

}  // namespace tetcast
