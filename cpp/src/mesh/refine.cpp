#include "mesh/refine.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "core/error.h"
#include "core/progress.h"
#include "mesh/validate.h"

namespace tetcast {
namespace {

uint64_t EdgeKey(uint32_t a, uint32_t b) {
  return a < b ? (uint64_t{a} << 32) | b : (uint64_t{b} << 32) | a;
}

Mesh RefineOnce(const Mesh& in, Progress* progress) {
  std::vector<uint64_t> edges;
  edges.reserve(in.tets.size() * 6);
  for (const Tet& t : in.tets)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) edges.push_back(EdgeKey(t[a], t[b]));
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  Mesh out;
  out.scalar_name = in.scalar_name;
  out.source = in.source;
  const uint32_t nv = static_cast<uint32_t>(in.points.size());
  out.points = in.points;
  out.scalars = in.scalars;
  out.points.reserve(nv + edges.size());
  out.scalars.reserve(nv + edges.size());
  for (uint64_t e : edges) {
    const uint32_t a = static_cast<uint32_t>(e >> 32), b = static_cast<uint32_t>(e);
    out.points.push_back((in.points[a] + in.points[b]) * 0.5);
    out.scalars.push_back(0.5 * (in.scalars[a] + in.scalars[b]));
  }
  auto mid = [&](uint32_t a, uint32_t b) {
    const auto it = std::lower_bound(edges.begin(), edges.end(), EdgeKey(a, b));
    return nv + static_cast<uint32_t>(it - edges.begin());
  };

  out.tets.reserve(in.tets.size() * 8);
  constexpr std::size_t kProgressBatch = 4096;  // tets between two counts of the progress
  for (std::size_t k = 0; k < in.tets.size(); ++k) {
    const Tet& t = in.tets[k];
    if (progress && k % kProgressBatch == kProgressBatch - 1) progress->Add(kProgressBatch);
    const uint32_t m01 = mid(t[0], t[1]), m02 = mid(t[0], t[2]), m03 = mid(t[0], t[3]);
    const uint32_t m12 = mid(t[1], t[2]), m13 = mid(t[1], t[3]), m23 = mid(t[2], t[3]);
    out.tets.push_back({t[0], m01, m02, m03});
    out.tets.push_back({t[1], m01, m12, m13});
    out.tets.push_back({t[2], m02, m12, m23});
    out.tets.push_back({t[3], m03, m13, m23});
    // Inner octahedron: three candidate diagonals, each with its equator in cyclic order.
    const std::array<std::array<uint32_t, 6>, 3> choices = {{
        {m01, m23, m02, m12, m13, m03},
        {m02, m13, m01, m03, m23, m12},
        {m03, m12, m01, m02, m23, m13},
    }};
    int best = 0;
    double best_len = 1e300;
    for (int c = 0; c < 3; ++c) {
      const Vec3 d = out.points[choices[c][0]] - out.points[choices[c][1]];
      if (Dot(d, d) < best_len) best_len = Dot(d, d), best = c;
    }
    const auto& ch = choices[best];
    for (int i = 0; i < 4; ++i) out.tets.push_back({ch[0], ch[1], ch[2 + i], ch[2 + (i + 1) % 4]});
  }
  if (progress) progress->Add(in.tets.size() % kProgressBatch);
  ValidateAndOrient(out);
  return out;
}

}  // namespace

Mesh Refine(const Mesh& mesh, int levels, Progress* progress) {
  // 1:8 subdivision is defined here for tetrahedra only; refining a hex would need face and cell
  // centres, which the thesis's meshes never did.
  if (!mesh.hexes.empty())
    throw InputError(mesh.source, "", "has " + std::to_string(mesh.hexes.size()) +
                                          " hexahedra; 'refine' works on tetrahedral meshes only");
  if (progress) {
    uint64_t total = 0, level_tets = mesh.tets.size();
    for (int i = 0; i < levels; ++i, level_tets *= 8) total += level_tets;
    progress->Start(total, "tets refined");
  }
  Mesh m = mesh;
  for (int i = 0; i < levels; ++i) m = RefineOnce(m, progress);
  return m;
}

}  // namespace tetcast
