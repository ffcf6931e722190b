// A face's "parameters" (thesis chapter 4): depth and scalar as affine functions of the pixel
// (x, y), which is what an orthographic ray caster needs to intersect a ray with the face.
// 32 bytes in float, the size of the thesis's face record.
#pragma once

#include <cmath>
#include <limits>

#include "render/frame/screen_vertex.h"

namespace tetcast {

template <typename Real>
struct FaceParams {
  Real x0, y0, z0, t0;  // a reference vertex of the face
  Real zx, zy, tx, ty;  // gradients of depth and scalar over the screen

  Real Z(Real x, Real y) const { return z0 + zx * (x - x0) + zy * (y - y0); }
  Real T(Real x, Real y) const { return t0 + tx * (x - x0) + ty * (y - y0); }
  // A face seen exactly edge-on has no finite plane over the screen; its depth is +infinity
  // everywhere, so it is never the nearest face beyond a point.
  bool EdgeOn() const { return z0 == std::numeric_limits<Real>::infinity(); }
};

template <typename Real>
FaceParams<Real> ComputeFaceParams(const ScreenVertex<Real>& a, const ScreenVertex<Real>& b,
                                   const ScreenVertex<Real>& c) {
  const Real e1x = b.x - a.x, e1y = b.y - a.y, e2x = c.x - a.x, e2y = c.y - a.y;
  const Real det = e1x * e2y - e2x * e1y;  // twice the projected area
  FaceParams<Real> f{a.x, a.y, a.z, a.t, 0, 0, 0, 0};
  if (det == 0) {
    f.z0 = std::numeric_limits<Real>::infinity();
    return f;
  }
  const Real inv = Real(1) / det;
  const Real dz1 = b.z - a.z, dz2 = c.z - a.z, dt1 = b.t - a.t, dt2 = c.t - a.t;
  f.zx = (dz1 * e2y - dz2 * e1y) * inv;
  f.zy = (dz2 * e1x - dz1 * e2x) * inv;
  f.tx = (dt1 * e2y - dt2 * e1y) * inv;
  f.ty = (dt2 * e1x - dt1 * e2x) * inv;
  return f;
}

// Barycentric coordinates of (px, py) in the projected triangle (a, b, c); all >= 0 inside.
// Returns false for a triangle of zero projected area.
template <typename Real>
bool Barycentric2D(const ScreenVertex<Real>& a, const ScreenVertex<Real>& b, const ScreenVertex<Real>& c,
                   Real px, Real py, Real l[3]) {
  const Real det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
  if (det == 0) return false;
  const Real inv = Real(1) / det;
  l[1] = ((px - a.x) * (c.y - a.y) - (c.x - a.x) * (py - a.y)) * inv;
  l[2] = ((b.x - a.x) * (py - a.y) - (px - a.x) * (b.y - a.y)) * inv;
  l[0] = Real(1) - l[1] - l[2];
  return true;
}

}  // namespace tetcast
