// VF-Ray's factory with what the registry does not expose: an observer of each visible face's
// pass (for tests of the computedFaces list). The registry's MakeVfRayRenderer(options) is this
// with no observer; how threads split a frame is RendererOptions::work_split.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>

#include "render/frame/renderer.h"

namespace tetcast {

// What one pass (one visible face, or one visible face within one image tile) leaves behind. Face keys
// are cell * 4 + local face.
struct VfRayPass {
  uint32_t visible_face = 0;              // key of the visible face
  std::span<const uint32_t> computed;     // computedFaces before it was cleared (key of the cell that computed each)
  std::span<const uint32_t> crossed;      // the face each step of each ray of the pass left its cell by
  std::size_t list_size_after_clear = 0;  // length of computedFaces after the clear
  std::size_t slots_in_use_after_clear = 0;  // cell slots still pointing into the list (scans every cell)
};

struct VfRayOptions {
  // Called after each pass on the worker that made it. Costs a scan of all cell slots per pass:
  // for tests on small meshes only.
  std::function<void(const VfRayPass&)> on_pass;
};

std::unique_ptr<Renderer> MakeVfRayRenderer(const RendererOptions& options, const VfRayOptions& vfray);

// The implementation for meshes with hexahedra (vfray_mixed.cpp), which MakeVfRayRenderer hands a
// mesh with hexahedra to (render/frame/by_cell_type.h).
std::unique_ptr<Renderer> MakeVfRayMixedRenderer(const RendererOptions& options, const VfRayOptions& vfray);

}  // namespace tetcast
