#include "render/evfray_fast/evfray_fast_model.h"

#include <algorithm>
#include <numeric>

#include "render/vf/evfray_kernel.h"

namespace tetcast::evffast {
namespace {

// Spreads the low 21 bits of x to every third bit.
uint64_t Spread3(uint64_t x) {
  x &= 0x1FFFFF;
  x = (x | x << 32) & 0x1F00000000FFFFull;
  x = (x | x << 16) & 0x1F0000FF0000FFull;
  x = (x | x << 8) & 0x100F00F00F00F00Full;
  x = (x | x << 4) & 0x10C30C30C30C30C3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

uint64_t Quantize(double v, double lo, double extent) {
  if (!(extent > 0)) return 0;
  const double u = std::clamp((v - lo) / extent, 0.0, 1.0);
  return static_cast<uint64_t>(u * double((1u << 21) - 1));
}

// The permutation that sorts `codes` (ties by the original index, so the order is deterministic).
std::vector<uint32_t> SortedOrder(const std::vector<uint64_t>& codes) {
  std::vector<uint32_t> order(codes.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&](uint32_t a, uint32_t b) { return codes[a] != codes[b] ? codes[a] < codes[b] : a < b; });
  return order;
}

}  // namespace

uint64_t MortonCode(const Vec3& p, const Vec3& lo, const Vec3& extent) {
  return Spread3(Quantize(p.x, lo.x, extent.x)) | Spread3(Quantize(p.y, lo.y, extent.y)) << 1 |
         Spread3(Quantize(p.z, lo.z, extent.z)) << 2;
}

void CompactModel::Build(const Mesh& mesh, bool morton, StepTimes& steps) {
  // EVF-Ray's model gives the neighbours, the boundary faces, the duplicated-tet check and the
  // orientation of zero-volume tets (which the visibility test needs); it is dropped afterwards.
  steps.Begin("topology");
  evf::Model<float> base;
  base.Build(mesh, false);
  zero_volume_reoriented = base.zero_volume_reoriented;
  const uint32_t nv = static_cast<uint32_t>(mesh.NumVertices()), nt = static_cast<uint32_t>(mesh.NumTets());

  old_vertex.resize(nv);
  old_tet.resize(nt);
  std::iota(old_vertex.begin(), old_vertex.end(), 0u);
  std::iota(old_tet.begin(), old_tet.end(), 0u);
  if (morton) {
    steps.Begin("morton order");
    const Bounds box = mesh.ComputeBounds();
    const Vec3 extent = box.Extent();
    std::vector<uint64_t> codes(nv);
    for (uint32_t i = 0; i < nv; ++i) codes[i] = MortonCode(mesh.points[i], box.lo, extent);
    old_vertex = SortedOrder(codes);
    codes.assign(nt, 0);
    for (uint32_t t = 0; t < nt; ++t) {
      const Tet& k = mesh.tets[t];
      const Vec3 c = (mesh.points[k[0]] + mesh.points[k[1]] + mesh.points[k[2]] + mesh.points[k[3]]) * 0.25;
      codes[t] = MortonCode(c, box.lo, extent);
    }
    old_tet = SortedOrder(codes);
  }
  steps.Begin("compact tets");
  std::vector<uint32_t> new_vertex(nv), new_tet(nt);
  for (uint32_t i = 0; i < nv; ++i) new_vertex[old_vertex[i]] = i;
  for (uint32_t i = 0; i < nt; ++i) new_tet[old_tet[i]] = i;

  tets.resize(nt);
  for (uint32_t t = 0; t < nt; ++t) {
    const evf::TetRecord& r = base.tets[old_tet[t]];
    uint32_t v[4];
    for (int i = 0; i < 4; ++i) v[i] = new_vertex[r.v[i]];
    CompactTet& c = tets[t];
    c.xr = v[0] ^ v[1] ^ v[2] ^ v[3];
    for (int i = 0; i < 4; ++i) {
      const uint32_t o = r.con[i];  // across local face i, opposite local vertex i
      c.nb[RankAmong(v[i], v[0], v[1], v[2], v[3])] = o == old_tet[t] ? kBoundary : new_tet[o];
    }
  }
  steps.Begin("boundary faces");
  boundary.clear();
  boundary.reserve(base.external_faces.size());
  for (uint32_t f : base.external_faces) {
    const evf::TetRecord& r = base.tets[f >> 2];
    const int* k = evf::kFace[f & 3];
    boundary.push_back({new_tet[f >> 2], {new_vertex[r.v[k[0]]], new_vertex[r.v[k[1]]], new_vertex[r.v[k[2]]]}});
  }
  // In tet order: visible faces are then listed in curve order without a sort.
  std::sort(boundary.begin(), boundary.end(), [](const BoundaryFace& a, const BoundaryFace& b) {
    return a.tet != b.tet ? a.tet < b.tet : std::lexicographical_compare(a.v, a.v + 3, b.v, b.v + 3);
  });
  steps.End();
}

}  // namespace tetcast::evffast
