// `reference`: the ground truth every other renderer is checked against.
//
// Independent of the adjacency walk the ray casters use: for each pixel it finds every
// tetrahedron whose projection covers the pixel (through a per-frame 2D tile index over the tets'
// projected bounding boxes, exact for orthographic rays), computes the entry and exit depth and
// scalar of the ray in that tet, sorts the segments by depth and integrates them in order.
//
// Watertight by construction: a face covers a pixel when the pixel lies inside its projected
// triangle, decided by edge functions evaluated with each edge's vertices in canonical (index)
// order, so two faces sharing an edge get exactly opposite values; a pixel exactly on an edge is
// given to one side by a fixed symbolic perturbation of the pixel. So each tet the ray crosses
// yields exactly one entry and one exit, and neighbouring tets agree on the face between them.
// Double precision throughout.
//
// Hexahedra (mesh/hex.h) are the closed polyhedra bounded by their 12 facets, each quad cut along
// the diagonal through its lowest vertex id, which is the cut its neighbour makes too. Depth and
// scalar are linear on each facet, and the scalar is linear along the ray between consecutive
// facet crossings of the cell: the interpolation every hex-capable renderer uses
// (render/frame/mixed_cells.h, docs/hex.md). The ray's crossings of a hex's facets, sorted by depth,
// pair up (entry, exit), (entry, exit), ...: one segment for a convex hex, more for a hex whose
// bent quads make it non-convex. The same canonical edge functions make the count even.
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/parallel.h"
#include "mesh/hex.h"
#include "mesh/topology.h"
#include "render/frame/frame_memory_model.h"
#include "render/frame/perf_injection.h"
#include "render/frame/ray_accumulator.h"
#include "render/frame/renderer.h"

namespace tetcast {
namespace {

constexpr int kTile = 8;  // pixels per tile side

struct ScreenPoint {
  double x, y, z, t;  // screen position, depth, normalised scalar
};

struct Segment {
  double z0, t0, z1, t1;
};

// Edge function of the canonical edge (lo, hi) at p: twice the signed area of (lo, hi, p). When
// it is exactly zero, the pixel is perturbed by (+e, +e^2): the sign is then that of the
// derivative along the perturbation, which is never zero for a non-degenerate edge.
inline double EdgeValue(const ScreenPoint& lo, const ScreenPoint& hi, double px, double py, bool& tie) {
  const double dx = hi.x - lo.x, dy = hi.y - lo.y;
  const double e = dx * (py - lo.y) - dy * (px - lo.x);
  if (e != 0) return e;
  tie = true;
  // d/de of dx (py + e^2 - lo.y) - dy (px + e - lo.x) at e = 0: -dy, then dx at second order.
  // Only the sign matters; the magnitude is tiny so the barycentric weight stays ~0.
  constexpr double kTiny = 1e-300;
  if (dy != 0) return dy > 0 ? -kTiny : kTiny;
  return dx > 0 ? kTiny : -kTiny;
}

class ReferenceRenderer final : public Renderer {
 public:
  explicit ReferenceRenderer(const RendererOptions& o) : options_(o) {}
  std::string Name() const override { return "reference"; }

  void Prepare(const Mesh& mesh) override {
    mesh_ = &mesh;
    ledger_.Set("vertices", mesh.VertexBytes());
    ledger_.Set("tets", mesh.TetBytes());
    if (!mesh.hexes.empty()) ledger_.Set("hexes", mesh.HexBytes());
  }

  void Render(const FrameInput& frame, Image& image, FrameStats& stats) override {
    const int W = frame.view.width, H = frame.view.height;
    const std::vector<ScreenPoint> sp = ProjectVertices(frame);
    const TileIndex index = BuildTileIndex(sp, W, H);

    // Threads as asked (1 by default): the perf gate needs a deterministic single thread, and the
    // workflow asks for all cores when it renders references.
    const int threads = std::max(1, options_.threads);
    std::vector<FrameStats> worker_stats(threads);
    const double term = frame.scene.termination_opacity;
    const auto num_tets = static_cast<uint32_t>(mesh_->NumTets());
    ParallelFor(static_cast<std::size_t>(index.tw) * index.th, threads, [&](std::size_t tile, int worker) {
      TraceTile(frame, sp, index, term, num_tets, W, H, tile, image, worker_stats[worker]);
    });
    for (const auto& w : worker_stats) stats.Merge(w);
  }

 private:
  // Cells (tets, then hexes numbered from NumTets()) binned by the 8 x 8 pixel tiles their
  // projected bounding box touches: tile i's cells are items[offsets[i] .. offsets[i + 1]).
  struct TileIndex {
    int tw, th;  // tiles across and down
    std::vector<uint32_t> offsets, items;
  };

  // Projection: every vertex to the screen, with its normalised scalar.
  std::vector<ScreenPoint> ProjectVertices(const FrameInput& frame) {
    const Mesh& mesh = *mesh_;
    std::vector<ScreenPoint> sp(mesh.NumVertices());
    for (std::size_t i = 0; i < sp.size(); ++i) {
      const Vec3 s = frame.view.ToScreen(mesh.points[i]);
      sp[i] = {s.x, s.y, s.z, (mesh.scalars[i] - frame.scalar_offset) * frame.scalar_scale};
    }
    ledger_.Set("screen_vertices", sp.size() * sizeof(ScreenPoint), true);
    return sp;
  }

  // Visibility, per tile: the tile index of the frame (counted, then filled).
  TileIndex BuildTileIndex(const std::vector<ScreenPoint>& sp, int W, int H) {
    const Mesh& mesh = *mesh_;
    TileIndex index;
    const int tw = index.tw = (W + kTile - 1) / kTile, th = index.th = (H + kTile - 1) / kTile;
    std::vector<uint32_t>& offsets = index.offsets;
    offsets.assign(static_cast<std::size_t>(tw) * th + 1, 0);
    auto tile_range = [&](const auto& t, int& x0, int& x1, int& y0, int& y1) {
      double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
      for (uint32_t v : t) {
        xmin = std::min(xmin, sp[v].x), xmax = std::max(xmax, sp[v].x);
        ymin = std::min(ymin, sp[v].y), ymax = std::max(ymax, sp[v].y);
      }
      const double px0 = std::max(std::ceil(xmin), 0.0), px1 = std::min(std::floor(xmax), W - 1.0);
      const double py0 = std::max(std::ceil(ymin), 0.0), py1 = std::min(std::floor(ymax), H - 1.0);
      if (px0 > px1 || py0 > py1) return false;
      x0 = static_cast<int>(px0) / kTile, x1 = static_cast<int>(px1) / kTile;
      y0 = static_cast<int>(py0) / kTile, y1 = static_cast<int>(py1) / kTile;
      return true;
    };
    for (const Tet& t : mesh.tets) {
      int x0, x1, y0, y1;
      if (!tile_range(t, x0, x1, y0, y1)) continue;
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) ++offsets[static_cast<std::size_t>(y) * tw + x + 1];
    }
    for (const Hex& h : mesh.hexes) {
      int x0, x1, y0, y1;
      if (!tile_range(h, x0, x1, y0, y1)) continue;
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) ++offsets[static_cast<std::size_t>(y) * tw + x + 1];
    }
    for (std::size_t i = 1; i < offsets.size(); ++i) offsets[i] += offsets[i - 1];
    std::vector<uint32_t>& items = index.items;
    items.resize(offsets.back());
    std::vector<uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (uint32_t ti = 0; ti < mesh.NumTets(); ++ti) {
      int x0, x1, y0, y1;
      if (!tile_range(mesh.tets[ti], x0, x1, y0, y1)) continue;
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) items[fill[static_cast<std::size_t>(y) * tw + x]++] = ti;
    }
    const auto nt = static_cast<uint32_t>(mesh.NumTets());
    for (uint32_t hi = 0; hi < mesh.NumHexes(); ++hi) {
      int x0, x1, y0, y1;
      if (!tile_range(mesh.hexes[hi], x0, x1, y0, y1)) continue;
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) items[fill[static_cast<std::size_t>(y) * tw + x]++] = nt + hi;
    }
    ledger_.Set("tile_index", (offsets.size() + items.size()) * sizeof(uint32_t), true);
    return index;
  }

  // Traversal and compositing of one tile's pixels: each ray's segments in the cells of the tile,
  // sorted by depth and integrated front to back. Inlined into the frame's loop, as it was written.
  [[gnu::always_inline]] void TraceTile(const FrameInput& frame, const std::vector<ScreenPoint>& sp,
                                        const TileIndex& index, double term, uint32_t num_tets, int W, int H,
                                        std::size_t tile, Image& image, FrameStats& st) const {
    const Mesh& mesh = *mesh_;
    const int tw = index.tw;
    std::vector<Segment> segs;
    const int tx = static_cast<int>(tile % tw), ty = static_cast<int>(tile / tw);
    const uint32_t* begin = index.items.data() + index.offsets[tile];
    const uint32_t* end = index.items.data() + index.offsets[tile + 1];
    if (begin == end) return;
    for (int py = ty * kTile; py < std::min(H, (ty + 1) * kTile); ++py)
      for (int px = tx * kTile; px < std::min(W, (tx + 1) * kTile); ++px) {
        segs.clear();
        uint64_t ties = 0;
        uint64_t odd = 0;
        for (const uint32_t* it = begin; it != end; ++it) {
          Segment s;
          if (*it < num_tets) {
            if (Intersect(mesh.tets[*it], sp, px, py, s, ties)) segs.push_back(s);
          } else {
            odd += !IntersectHex(mesh.hexes[*it - num_tets], sp, px, py, segs, ties);
          }
        }
        if (ties) st.degenerate["exact_ties"] += ties;
        if (odd) st.degenerate["hex_odd_crossings"] += odd;
        if (segs.empty()) continue;
        std::sort(segs.begin(), segs.end(), [](const Segment& a, const Segment& b) { return a.z0 < b.z0; });
        RayAccumulator acc;
        ++st.rays;
        double last_z = -1e300;
        for (const Segment& s : segs) {
          // A gap between consecutive segments is a stretch outside the mesh: a re-entry.
          if (s.z0 > last_z + 1e-9 * (1 + std::abs(last_z))) {
            ++st.boundary_entries;
            if (last_z > -1e300) ++st.reentries;
          }
          last_z = std::max(last_z, s.z1);
          ++st.face_crossings;
          TETCAST_INJECTED_WORK();  // only in tetcast-perfinject, for the perf gate's self-test
          acc.Add(frame.integrator.Segment(s.t0, s.t1, (s.z1 - s.z0) * frame.length_scale));
          if (acc.Done(term)) {
            ++st.early_terminations;
            break;
          }
        }
        image.At(px, py) = acc.ToPixel();
      }
  }

  // Entry and exit of the ray through pixel (px, py) in tet t, if it crosses it with positive length.
  static bool Intersect(const Tet& t, const std::vector<ScreenPoint>& sp, double px, double py, Segment& out,
                        uint64_t& ties) {
    const ScreenPoint* v[4] = {&sp[t[0]], &sp[t[1]], &sp[t[2]], &sp[t[3]]};
    // Quick reject on the projected bounding box.
    double xmin = v[0]->x, xmax = v[0]->x, ymin = v[0]->y, ymax = v[0]->y;
    for (int i = 1; i < 4; ++i) {
      xmin = std::min(xmin, v[i]->x), xmax = std::max(xmax, v[i]->x);
      ymin = std::min(ymin, v[i]->y), ymax = std::max(ymax, v[i]->y);
    }
    if (px < xmin || px > xmax || py < ymin || py > ymax) return false;
    // The six edges, each evaluated once in canonical order; sign[a][b] orients it a -> b.
    double e[4][4];
    bool tie = false;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) {
        const bool a_lo = t[a] < t[b];
        const double val = a_lo ? EdgeValue(*v[a], *v[b], px, py, tie) : EdgeValue(*v[b], *v[a], px, py, tie);
        e[a][b] = a_lo ? val : -val;
        e[b][a] = -e[a][b];
      }
    if (tie) ++ties;
    double zmin = 1e300, zmax = -1e300, tmin = 0, tmax = 0;
    int hits = 0;
    for (int f = 0; f < 4; ++f) {
      int a, b, c;
      // Face opposite vertex f, any fixed order; inside when the three edge values agree in sign
      // with the triangle's own orientation.
      if (f == 0) a = 1, b = 2, c = 3;
      else if (f == 1) a = 0, b = 2, c = 3;
      else if (f == 2) a = 0, b = 1, c = 3;
      else a = 0, b = 1, c = 2;
      const double ea = e[b][c], eb = e[c][a], ec = e[a][b];  // opposite a, b, c
      const bool pos = ea > 0 && eb > 0 && ec > 0, neg = ea < 0 && eb < 0 && ec < 0;
      if (!pos && !neg) continue;
      const double sum = ea + eb + ec;  // twice the projected area, same sign as the edges
      if (!(std::abs(sum) > 1e-250)) continue;  // a face seen exactly edge-on covers nothing
      const double la = ea / sum, lb = eb / sum, lc = ec / sum;
      const double z = la * v[a]->z + lb * v[b]->z + lc * v[c]->z;
      const double s = la * v[a]->t + lb * v[b]->t + lc * v[c]->t;
      if (z < zmin) zmin = z, tmin = s;
      if (z > zmax) zmax = z, tmax = s;
      ++hits;
    }
    if (hits < 2 || !(zmax > zmin)) return false;
    out = {zmin, tmin, zmax, tmax};
    return true;
  }

  // The segments of the ray through pixel (px, py) in hex h, appended to `segs`: its facet
  // crossings sorted by depth, paired. False if the crossings were odd in number (not expected:
  // coverage is watertight), in which case the last one is dropped.
  static bool IntersectHex(const Hex& h, const std::vector<ScreenPoint>& sp, double px, double py,
                           std::vector<Segment>& segs, uint64_t& ties) {
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (uint32_t v : h) {
      xmin = std::min(xmin, sp[v].x), xmax = std::max(xmax, sp[v].x);
      ymin = std::min(ymin, sp[v].y), ymax = std::max(ymax, sp[v].y);
    }
    if (px < xmin || px > xmax || py < ymin || py > ymax) return true;
    struct Hit {
      double z, t;
    };
    std::array<Hit, kHexFacets> hits;
    int n = 0;
    bool tie = false;
    // The edge function of (a, b) in canonical order, signed for a -> b.
    auto edge = [&](uint32_t a, uint32_t b) {
      return a < b ? EdgeValue(sp[a], sp[b], px, py, tie) : -EdgeValue(sp[b], sp[a], px, py, tie);
    };
    for (int f = 0; f < kHexFacets; ++f) {
      const auto id = HexFacetVertices(h, f);
      const double ea = edge(id[1], id[2]), eb = edge(id[2], id[0]), ec = edge(id[0], id[1]);
      const bool pos = ea > 0 && eb > 0 && ec > 0, neg = ea < 0 && eb < 0 && ec < 0;
      if (!pos && !neg) continue;
      const double sum = ea + eb + ec;
      if (!(std::abs(sum) > 1e-250)) continue;  // edge-on: its neighbours cover the pixel
      const ScreenPoint &a = sp[id[0]], &b = sp[id[1]], &c = sp[id[2]];
      const double la = ea / sum, lb = eb / sum, lc = ec / sum;
      hits[n++] = {la * a.z + lb * b.z + lc * c.z, la * a.t + lb * b.t + lc * c.t};
    }
    if (tie) ++ties;
    // Insertion sort: at most 12 crossings (and std::sort on the array's prefix trips GCC 12's
    // -Warray-bounds with a false positive).
    for (int i = 1; i < n; ++i)
      for (int j = i; j > 0 && hits[j].z < hits[j - 1].z; --j) std::swap(hits[j], hits[j - 1]);
    for (int i = 0; i + 1 < n; i += 2)
      if (hits[i + 1].z > hits[i].z) segs.push_back({hits[i].z, hits[i].t, hits[i + 1].z, hits[i + 1].t});
    return n % 2 == 0;
  }

  RendererOptions options_;
  const Mesh* mesh_ = nullptr;
};

}  // namespace

std::unique_ptr<Renderer> MakeReferenceRenderer(const RendererOptions& o) {
  return std::make_unique<ReferenceRenderer>(o);
}

// The 8x8 tile index: offsets per tile, and each tet in every tile its bounding box touches
// (about its area / 64 plus its perimeter's tiles): at most a few per tet-layer and tile.
FrameBytes ReferenceFrameBytes(const RendererOptions&, const ScreenFootprint& f, const MemoryLedger& prepared) {
  const double depth = std::max(1.0, f.depth_complexity);
  return {MeshFrameBytes(prepared),
          BytesPerPixel(4.0 / 64, f.image_pixels) + BytesPerPixel(4.0 * depth * 4 / 64, f.footprint_pixels)};
}

}  // namespace tetcast
