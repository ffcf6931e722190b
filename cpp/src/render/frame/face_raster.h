// Rasterizing a projected triangle: the pixels (integer screen points) it covers.
//
// Watertight: edges are evaluated with their vertices in canonical (vertex id) order, and a
// pixel exactly on an edge or vertex is resolved by a fixed symbolic perturbation of the pixel
// (+e, +e^2). Triangles that tile a region (the visible boundary faces of a convex patch)
// therefore cover each pixel exactly once: no pixel gets two entries, none falls through a crack.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "render/frame/screen_vertex.h"

namespace tetcast {

namespace raster_detail {

// Edge function of (lo -> hi) at p in double, perturbed when exactly zero (see header comment).
inline double Edge(double lx, double ly, double hx, double hy, double px, double py) {
  const double dx = hx - lx, dy = hy - ly;
  const double e = dx * (py - ly) - dy * (px - lx);
  if (e != 0) return e;
  if (dy != 0) return dy > 0 ? -1e-300 : 1e-300;
  return dx > 0 ? 1e-300 : -1e-300;
}

}  // namespace raster_detail

// The three steps of projecting a face, named after the thesis's cache-study profile (section
// 8.2): BBox (the pixel bounding box), CVFC (the face's edge set-up) and CPxInF (the per-pixel
// edge tests). TETCAST_RASTER_STEP is empty by default (the compiler inlines them); the cache-study
// build defines it as [[gnu::noinline]] so that each shows up as its own function in Callgrind.
#ifndef TETCAST_RASTER_STEP
#define TETCAST_RASTER_STEP
#endif

struct PixelBox {
  int x0, x1, y0, y1;  // inclusive; empty when x0 > x1 or y0 > y1
};

// The projected triangle's oriented edges, each evaluated with its vertices in canonical order.
struct TriangleEdges {
  double x[3], y[3];
  uint32_t id[3];
  double sgn;  // orientation of the projected triangle, so that inside means all edges > 0
  bool valid;  // false for a triangle of zero (or non-finite) projected area
};

// BBox: the pixels of [x_lo, x_hi) x [y_lo, y_hi) inside the projected bounding box.
TETCAST_RASTER_STEP inline PixelBox BBox(const TriangleEdges& t, int x_lo, int y_lo, int x_hi, int y_hi) {
  return {static_cast<int>(std::max(double(x_lo), std::ceil(std::min({t.x[0], t.x[1], t.x[2]})))),
          static_cast<int>(std::min(x_hi - 1.0, std::floor(std::max({t.x[0], t.x[1], t.x[2]})))),
          static_cast<int>(std::max(double(y_lo), std::ceil(std::min({t.y[0], t.y[1], t.y[2]})))),
          static_cast<int>(std::min(y_hi - 1.0, std::floor(std::max({t.y[0], t.y[1], t.y[2]}))))};
}

// CVFC: the cross products of the face (its orientation) and its edges.
template <typename Real>
TETCAST_RASTER_STEP inline TriangleEdges CVFC(const ScreenVertex<Real>& va, uint32_t ia, const ScreenVertex<Real>& vb,
                                              uint32_t ib, const ScreenVertex<Real>& vc, uint32_t ic) {
  TriangleEdges t{{double(va.x), double(vb.x), double(vc.x)}, {double(va.y), double(vb.y), double(vc.y)},
                  {ia, ib, ic}, 1.0, false};
  const double area = (t.x[1] - t.x[0]) * (t.y[2] - t.y[0]) - (t.x[2] - t.x[0]) * (t.y[1] - t.y[0]);
  t.valid = area != 0 && std::isfinite(area);
  t.sgn = area > 0 ? 1.0 : -1.0;
  return t;
}

// CPxInF: whether pixel (px, py) is inside: the pixel's cross product with each edge.
TETCAST_RASTER_STEP inline bool CPxInF(const TriangleEdges& t, double px, double py) {
  for (int k = 0; k < 3; ++k) {
    const int u = k, w = (k + 1) % 3;
    const double e = t.id[u] < t.id[w] ? raster_detail::Edge(t.x[u], t.y[u], t.x[w], t.y[w], px, py)
                                       : -raster_detail::Edge(t.x[w], t.y[w], t.x[u], t.y[u], px, py);
    if (t.sgn * e <= 0) return false;
  }
  return true;
}

// Calls visit(px, py) for every pixel in the rectangle [x_lo, x_hi) x [y_lo, y_hi) covered by the
// triangle with vertices va, vb, vc (ids ia, ib, ic). A pixel's coverage does not depend on the
// rectangle, so image tiles rasterized separately add up to the whole image exactly. Works in
// double whatever Real is, so coverage does not depend on the renderer's precision.
template <typename Real, typename Visit>
void RasterizeTriangleInRect(const ScreenVertex<Real>& va, uint32_t ia, const ScreenVertex<Real>& vb, uint32_t ib,
                             const ScreenVertex<Real>& vc, uint32_t ic, int x_lo, int y_lo, int x_hi, int y_hi,
                             Visit visit) {
  const TriangleEdges t = CVFC(va, ia, vb, ib, vc, ic);
  if (!t.valid) return;
  const PixelBox box = BBox(t, x_lo, y_lo, x_hi, y_hi);
  for (int py = box.y0; py <= box.y1; ++py)
    for (int px = box.x0; px <= box.x1; ++px)
      if (CPxInF(t, px, py)) visit(px, py);
}

// The same over the whole image [0, width) x [0, height).
template <typename Real, typename Visit>
void RasterizeTriangle(const ScreenVertex<Real>& va, uint32_t ia, const ScreenVertex<Real>& vb, uint32_t ib,
                       const ScreenVertex<Real>& vc, uint32_t ic, int width, int height, Visit visit) {
  RasterizeTriangleInRect(va, ia, vb, ib, vc, ic, 0, 0, width, height, visit);
}

}  // namespace tetcast
