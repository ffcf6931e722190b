// Vertices transformed to screen space (see scene/camera.h), in the renderer's precision.
// (x, y, z, t): pixel coordinates, depth in world units, normalised scalar. 16 bytes in float:
// exactly EVF-Ray's vertList record.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "mesh/mesh.h"
#include "render/frame/renderer.h"

namespace tetcast {

template <typename Real>
struct ScreenVertex {
  Real x, y, z, t;
};

// The world-to-screen transform is done in double and rounded once to Real, so float renderers
// see coordinates relative to the view (small numbers) even for meshes far from the origin.
template <typename Real>
void TransformVertices(const Mesh& mesh, const FrameInput& frame, std::vector<ScreenVertex<Real>>& out) {
  out.resize(mesh.NumVertices());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Vec3 s = frame.view.ToScreen(mesh.points[i]);
    out[i] = {static_cast<Real>(s.x), static_cast<Real>(s.y), static_cast<Real>(s.z),
              static_cast<Real>((mesh.scalars[i] - frame.scalar_offset) * frame.scalar_scale)};
  }
}

// The largest |depth| of the screen vertices: the scale the depth tolerances (MakeTolerances) and
// tie widths of a frame are relative to.
template <typename Real>
Real DepthExtent(const std::vector<ScreenVertex<Real>>& sv) {
  Real extent = 0;
  for (const auto& v : sv) extent = std::max(extent, std::abs(v.z));
  return extent;
}

}  // namespace tetcast
