#include "stability/crossing_bound.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "mesh/hex.h"

namespace tetcast {

bool NearTriangle(const Vec3& a, const Vec3& b, const Vec3& c, double px, double py, double m) {
  auto cross = [&](const Vec3& u, const Vec3& v) { return (v.x - u.x) * (py - u.y) - (v.y - u.y) * (px - u.x); };
  const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  const double e0 = cross(a, b), e1 = cross(b, c), e2 = cross(c, a);
  if (area > 0 && e0 >= 0 && e1 >= 0 && e2 >= 0) return true;
  if (area < 0 && e0 <= 0 && e1 <= 0 && e2 <= 0) return true;
  auto near_segment = [&](const Vec3& u, const Vec3& v) {
    const double dx = v.x - u.x, dy = v.y - u.y, len2 = dx * dx + dy * dy;
    const double t = len2 > 0 ? std::clamp(((px - u.x) * dx + (py - u.y) * dy) / len2, 0.0, 1.0) : 0.0;
    const double qx = u.x + t * dx - px, qy = u.y + t * dy - py;
    return qx * qx + qy * qy <= m * m;
  };
  return near_segment(a, b) || near_segment(b, c) || near_segment(c, a);
}

namespace {

constexpr double kMargin = 1e-3;

// Calls f(x, y) for every pixel of the view inside the bounding rectangle of `corners` (screen
// points), widened by the margin.
template <typename F>
void ForPixelsNear(const View& view, const Vec3* corners, int n, F&& f) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (int k = 0; k < n; ++k) {
    x0 = std::min(x0, corners[k].x), x1 = std::max(x1, corners[k].x);
    y0 = std::min(y0, corners[k].y), y1 = std::max(y1, corners[k].y);
  }
  const double lx = std::max(0.0, std::ceil(x0 - kMargin)), hx = std::min(view.width - 1.0, std::floor(x1 + kMargin));
  const double ly = std::max(0.0, std::ceil(y0 - kMargin)), hy = std::min(view.height - 1.0, std::floor(y1 + kMargin));
  for (double y = ly; y <= hy; ++y)
    for (double x = lx; x <= hx; ++x) f(x, y);
}

}  // namespace

CrossingBound CrossingBoundOf(const Mesh& mesh, const View& view, long max_steps_per_ray) {
  std::vector<Vec3> s(mesh.points.size());
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = view.ToScreen(mesh.points[i]);
  CrossingBound b;
  b.max_steps = max_steps_per_ray;
  b.per_pixel.assign(static_cast<std::size_t>(view.width) * view.height, 0);
  auto add = [&](double x, double y, uint32_t n) {
    b.along_rays += n;
    b.per_pixel[static_cast<std::size_t>(y) * view.width + static_cast<std::size_t>(x)] += n;
  };
  for (const Tet& t : mesh.tets) {
    const Vec3 c[4] = {s[t[0]], s[t[1]], s[t[2]], s[t[3]]};
    ForPixelsNear(view, c, 4, [&](double x, double y) {
      add(x, y, NearTriangle(c[1], c[2], c[3], x, y, kMargin) || NearTriangle(c[0], c[2], c[3], x, y, kMargin) ||
                    NearTriangle(c[0], c[1], c[3], x, y, kMargin) || NearTriangle(c[0], c[1], c[2], x, y, kMargin));
    });
  }
  for (const Hex& h : mesh.hexes) {
    Vec3 c[8];
    for (int k = 0; k < 8; ++k) c[k] = s[h[k]];
    ForPixelsNear(view, c, 8, [&](double x, double y) {
      uint64_t facets = 0;
      for (int f = 0; f < kHexFacets; ++f) {
        const auto v = HexFacetVertices(h, f);
        facets += NearTriangle(s[v[0]], s[v[1]], s[v[2]], x, y, kMargin);
      }
      add(x, y, static_cast<uint32_t>((facets + 1) / 2));
    });
  }
  return b;
}

}  // namespace tetcast
