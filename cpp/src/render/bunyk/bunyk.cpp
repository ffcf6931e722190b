// `bunyk`: Bunyk, Kaufman and Silva's ray caster (1997), as the thesis describes it (4.1.1).
//
// Preprocessing: vertex list, cell list, every unique face with its one or two cells, and for each
// vertex the faces that use it (referredBy), from which each cell's faces are found. Per frame:
// transform the vertices, compute and store the parameters of every face, project the visible
// boundary faces into per-pixel entry lists kept in depth order, then walk each pixel's ray: the
// exit face is the face of the current cell whose plane the ray meets nearest beyond the current
// depth; on leaving the mesh the ray resumes at the next deeper entry of its pixel list.
//
// Degenerate rays (through a vertex or an edge) are counted; as published, Bunyk does not resolve
// them (strategy "none"), so some rays go wrong or are lost, and the counts say how many. The
// "useset" and "perturb" strategies can be selected to measure what resolving them costs.
#include <algorithm>
#include <cstring>

#include "integrate/segment_chain.h"
#include "mesh/topology.h"
#include "render/frame/face_params.h"
#include "render/frame/perf_injection.h"
#include "render/frame/pixel_entry_lists.h"
#include "render/frame/ray_accumulator.h"
#include "render/frame/renderer.h"
#include "render/frame/tets_only.h"
#include "render/frame/traversal.h"

namespace tetcast {
namespace {

template <typename Real>
class BunykRenderer final : public Renderer {
 public:
  explicit BunykRenderer(const RendererOptions& o) : options_(o) {
    strategy_ = o.degenerate == DegenerateStrategy::kDefault ? DegenerateStrategy::kNone : o.degenerate;
  }
  std::string Name() const override { return "bunyk"; }

  void Prepare(const Mesh& mesh) override {
    RefuseHexahedra(mesh, "bunyk", "Bunyk's cells are tets (4 faces found through the referredBy lists)");
    mesh_ = &mesh;
    faces_ = BuildFaceTable(mesh);
    referred_by_ = BuildVertexFaces(mesh, faces_);
    // Each cell's faces, found through the referredBy lists of its vertices (the published way;
    // the face table's own per-tet ids are not kept).
    cell_faces_.resize(mesh.NumTets());
    for (uint32_t t = 0; t < mesh.NumTets(); ++t)
      for (int i = 0; i < 4; ++i) cell_faces_[t][i] = FindFace(mesh.tets[t], i);
    faces_.tet_faces.clear();
    faces_.tet_faces.shrink_to_fit();
    boundary_ = BoundaryFaces(faces_);
    if (strategy_ == DegenerateStrategy::kUseSet) use_sets_ = BuildUseSets(mesh);
    ledger_.Set("vertices", mesh.NumVertices() * sizeof(ScreenVertex<Real>));
    ledger_.Set("cells", mesh.NumTets() * (sizeof(Tet) + sizeof(cell_faces_[0])));
    ledger_.Set("faces", faces_.FaceBytes());
    ledger_.Set("referred_by", referred_by_.Bytes());
    ledger_.Set("boundary_faces", boundary_.size() * sizeof(uint32_t));
    if (strategy_ == DegenerateStrategy::kUseSet) ledger_.Set("use_sets", use_sets_.Bytes());
  }

  void Render(const FrameInput& frame, Image& image, FrameStats& stats) override {
    const Mesh& mesh = *mesh_;
    const int W = frame.view.width, H = frame.view.height;
    TransformVertices(mesh, frame, sv_);
    // All face parameters, computed up front (Bunyk's speed and its memory).
    params_.resize(faces_.NumFaces());
    for (std::size_t f = 0; f < params_.size(); ++f) {
      const auto& v = faces_.vertices[f];
      params_[f] = ComputeFaceParams(sv_[v[0]], sv_[v[1]], sv_[v[2]]);
    }
    ledger_.Set("face_params", params_.size() * sizeof(FaceParams<Real>), true);

    // Visible boundary faces: those whose outward normal points towards the eye.
    std::vector<uint32_t> visible;
    for (uint32_t f : boundary_) {
      const uint32_t c = static_cast<uint32_t>(faces_.cells[f][0]);
      const int local = LocalIndex(c, f);
      const auto o = LocalFaceVertices(mesh.tets[c], local);
      if (Det2D(sv_[o[0]], sv_[o[1]], sv_[o[2]]) < 0) visible.push_back(f);
    }
    ledger_.Set("visible_faces", visible.size() * sizeof(uint32_t), true);
    BuildPixelEntryLists<Real>(
        visible, W, H,
        [&](uint32_t f, uint32_t id[3], const ScreenVertex<Real>* v[3]) {
          for (int k = 0; k < 3; ++k) id[k] = faces_.vertices[f][k], v[k] = &sv_[id[k]];
        },
        [&](uint32_t f, int px, int py) { return params_[f].Z(Real(px), Real(py)); }, lists_);
    ledger_.Set("pixel_lists", lists_.Bytes(), true);
    stats.counters["list_entries"] += lists_.entries.size();

    const Real depth_extent = DepthExtent(sv_);
    const Tolerances<Real> tol = MakeTolerances<Real>(options_, depth_extent);
    const int threads = std::max(1, options_.threads);
    std::vector<FrameStats> ws(threads);
    ForEachFootprintPixel(lists_, threads,
                          [&](int px, int py, int w) { TracePixel(frame, tol, px, py, image, ws[w]); });
    for (const auto& w : ws) stats.Merge(w);
  }

 private:
  static Real Det2D(const ScreenVertex<Real>& a, const ScreenVertex<Real>& b, const ScreenVertex<Real>& c) {
    return (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
  }

  uint32_t FindFace(const Tet& t, int local) const {
    const auto k = LocalFaceVertices(t, local);
    std::array<uint32_t, 3> key = k;
    std::sort(key.begin(), key.end());
    for (const uint32_t* f = referred_by_.RowBegin(key[0]); f != referred_by_.RowEnd(key[0]); ++f)
      if (faces_.vertices[*f] == key) return *f;
    return UINT32_MAX;  // unreachable for a mesh that passed BuildFaceTable
  }

  int LocalIndex(uint32_t cell, uint32_t face) const {
    const auto& cf = cell_faces_[cell];
    for (int i = 0; i < 4; ++i)
      if (cf[i] == face) return i;
    return -1;
  }

  void TracePixel(const FrameInput& frame, const Tolerances<Real>& tol, int px, int py, Image& image,
                  FrameStats& st) {
    const Real x = Real(px), y = Real(py);
    const double term = frame.scene.termination_opacity;
    // The walk from one entry of the pixel's list; returns whether the ray was lost. Forced
    // inline: left out of line, its captures are read through the closure at every step (+1.5%
    // instructions), and this is the code the thesis tables measure.
    TraceEntryList(lists_, frame, tol.z, px, py, image, st,
                   [&](const PixelEntry<Real>& entry, RayAccumulator& acc, SegmentChain& chain, Real& z_done)
                       __attribute__((always_inline)) {
      uint32_t cell = static_cast<uint32_t>(faces_.cells[entry.face][0]);
      int in_local = LocalIndex(cell, entry.face);
      Real z_in = entry.z, t_in = params_[entry.face].T(x, y);
      int32_t prev = kNoCell;
      for (long steps = 0;; ++steps) {
        if (steps >= frame.max_steps_per_ray) {
          ++st.degenerate["step_bound"];
          return true;
        }
        const auto& cf = cell_faces_[cell];
        auto params_of = [&](int f) -> const FaceParams<Real>& { return params_[cf[f]]; };
        Real z_out = 0, t_out = 0;
        // Strictly beyond, no tolerance: thin boundary-layer cells are a few float ulps deep.
        int out_local = NearestPlaneBeyond(in_local, x, y, z_in, Real(0), params_of, z_out, t_out);
        if (out_local >= 0) {
          const uint32_t fo = cf[out_local];
          const auto& fv = faces_.vertices[fo];
          const Degeneracy d = ClassifyOnTriangle(sv_[fv[0]], sv_[fv[1]], sv_[fv[2]], x, y, tol.bary);
          if (d != Degeneracy::kNone) {
            ++st.degenerate[d == Degeneracy::kEdge ? "edge" : "vertex"];
            if (strategy_ == DegenerateStrategy::kPerturb) {
              // Decide the face with the ray moved slightly; the depth stays that of the real ray.
              const Real dx = tol.bary * Real(7.0), dy = tol.bary * Real(3.0);
              Real zp, tp;
              const int alt = NearestPlaneBeyond(in_local, x + dx, y + dy, z_in, Real(0), params_of, zp, tp);
              if (alt >= 0 && alt != out_local) {
                out_local = alt;
                z_out = params_[cf[alt]].Z(x, y);
                t_out = params_[cf[alt]].T(x, y);
                ++st.degenerate["perturbed"];
              }
            }
          }
        }
        if (out_local < 0) {
          // No face beyond: the published method has nowhere to go.
          if (strategy_ == DegenerateStrategy::kUseSet) {
            const int32_t avoid[1] = {prev};
            const int32_t next = UseSetContinuation<Real>(cell, mesh_->tets, sv_, use_sets_, x, y, z_in, tol, avoid, 1);
            if (next != kNoCell) {
              ++st.degenerate["useset_resolved"];
              prev = static_cast<int32_t>(cell);
              cell = static_cast<uint32_t>(next);
              in_local = -1;
              continue;
            }
          }
          ++st.degenerate["no_exit"];
          return true;
        }
        ++st.face_crossings;
        if (z_out > z_in) {
          TETCAST_INJECTED_WORK();  // only in tetcast-perfinject, for the perf gate's self-test
          acc.Add(chain.Segment(t_in, t_out, double(z_out - z_in) * frame.length_scale));
        }
        z_done = z_out;
        if (acc.Done(term)) {
          ++st.early_terminations;
          return false;
        }
        const uint32_t fo = cf[out_local];
        const auto& fc = faces_.cells[fo];
        const int32_t next = fc[0] == static_cast<int32_t>(cell) ? fc[1] : fc[0];
        if (next == kNoCell) return false;  // left the mesh: resume from the pixel list
        prev = static_cast<int32_t>(cell);
        cell = static_cast<uint32_t>(next);
        in_local = LocalIndex(cell, fo);
        z_in = z_out;
        t_in = t_out;
      }
    });
  }

  RendererOptions options_;
  DegenerateStrategy strategy_;
  const Mesh* mesh_ = nullptr;
  FaceTable faces_;
  Csr referred_by_;
  Csr use_sets_;
  std::vector<std::array<uint32_t, 4>> cell_faces_;
  std::vector<uint32_t> boundary_;
  std::vector<ScreenVertex<Real>> sv_;
  std::vector<FaceParams<Real>> params_;
  PixelEntryLists<Real> lists_;
};

}  // namespace

std::unique_ptr<Renderer> MakeBunykRenderer(const RendererOptions& o) {
  if (o.precision == Precision::kDouble) return std::make_unique<BunykRenderer<double>>(o);
  return std::make_unique<BunykRenderer<float>>(o);
}

FrameBytes BunykFrameBytes(const RendererOptions& o, const ScreenFootprint& f, const MemoryLedger& prepared) {
  return {MeshFrameBytes(prepared), o.precision == Precision::kDouble ? PixelEntryListsFrameBytes<double>(f)
                                                                       : PixelEntryListsFrameBytes<float>(f)};
}

}  // namespace tetcast
