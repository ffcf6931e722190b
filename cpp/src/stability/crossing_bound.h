// The face crossings a frame's walks can make, from the mesh's projection alone: the check that
// no renderer steps through more cells than its rays cross.
//
// A ray's line meets a convex tet in one segment, so it crosses each tet at most once, and only
// the tets whose projection (the union of its four projected faces) holds its pixel, the integer
// screen point. A hex's 12 facets bound a polyhedron that a line enters and leaves through two
// facets per segment, so it adds half the facets holding the pixel (rounded up). Summed over the
// cells, that is the bound, reached by a frame where no ray terminates early. The projections are
// taken closed, with 1e-3 pixel of margin: rays exactly through vertices and edges count for every
// cell there, and the renderers' float screen coordinates are good to about 1e-5 pixel on the
// small meshes this is used on. A walk abandoned at the step bound may have gone anywhere before:
// it adds the bound.
#pragma once

#include <cstdint>
#include <vector>

#include "mesh/mesh.h"
#include "scene/camera.h"

namespace tetcast {

struct CrossingBound {
  uint64_t along_rays = 0;  // the sum over cells described above
  std::vector<uint32_t> per_pixel;  // its terms by pixel (row-major): the cells each ray may cross
  long max_steps = 0;       // the frame's step bound per ray
  uint64_t For(uint64_t walks_at_step_bound) const {
    return along_rays + walks_at_step_bound * static_cast<uint64_t>(max_steps);
  }
};

CrossingBound CrossingBoundOf(const Mesh& mesh, const View& view, long max_steps_per_ray);

// Whether the screen point (px, py) is within `margin` of the closed triangle abc (any
// orientation, degenerate ones included: then within `margin` of its edges).
bool NearTriangle(const Vec3& a, const Vec3& b, const Vec3& c, double px, double py, double margin);

}  // namespace tetcast
