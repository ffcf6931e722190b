#include "render/frame/renderer.h"

#include <algorithm>

namespace tetcast {

FrameInput MakeFrameInput(const Scene& scene, const Mesh& mesh, const Integrator& integrator) {
  MeshFrameFacts facts;
  facts.bounds = mesh.ComputeBounds();
  if (!scene.scalar_range) facts.scalar_range = mesh.ScalarRange();
  if (scene.length_unit == LengthUnit::kLongestEdge) facts.longest_edge = mesh.LongestEdge();
  facts.cells = mesh.NumCells();
  return MakeFrameInput(scene, facts, integrator);
}

FrameInput MakeFrameInput(const Scene& scene, const MeshFrameFacts& mesh, const Integrator& integrator) {
  FrameInput f{scene, MakeView(scene.camera, mesh.bounds, scene.width, scene.height, scene.source), integrator};
  const auto range = scene.scalar_range ? *scene.scalar_range : mesh.scalar_range;
  f.scalar_offset = range[0];
  // A constant field maps to t = 0 (a constant scalar must still render: the analytic cases).
  f.scalar_scale = range[1] > range[0] ? 1.0 / (range[1] - range[0]) : 0.0;
  double unit = 1.0;  // the world unit in the scene's length unit (LengthUnitInWorld, from the facts)
  if (scene.length_unit == LengthUnit::kLongestEdge) unit = mesh.longest_edge;
  if (scene.length_unit == LengthUnit::kDiagonal) unit = Length(mesh.bounds.Extent());
  f.length_scale = (unit > 0 ? 1.0 / unit : 1.0) * scene.extinction_scale;
  // Without degeneracies a ray crosses each tet at most once (a hex whose folded faces make it
  // non-convex, a few times); the slack covers degenerate resolution steps. A ray that needs more
  // is looping and is abandoned (counted as lost).
  f.max_steps_per_ray = scene.max_steps_per_ray > 0 ? scene.max_steps_per_ray
                                                    : static_cast<long>(2 * mesh.cells + 1000);
  return f;
}

}  // namespace tetcast
