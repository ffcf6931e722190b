// What a renderer's frame needs in memory beyond what Prepare built, as each renderer models it
// (its registry entry names the model, render/frame/registry.h). The models are sized from the
// mesh's footprint on screen, measured before the frame allocates anything
// (render/frame/memory_estimate.h), so that a frame too large for the machine is refused instead
// of being killed by the kernel.
#pragma once

#include <cmath>
#include <cstddef>

#include "measure/memory_ledger.h"
#include "render/frame/renderer.h"

namespace tetcast {

// What the mesh looks like on screen, for the per-pixel terms.
struct ScreenFootprint {
  std::size_t image_width = 0, image_height = 0, image_pixels = 0;
  std::size_t footprint_pixels = 0;  // pixels inside the mesh's projected bounding rectangle
  std::size_t footprint_width = 0, footprint_height = 0;  // that rectangle's columns and rows
  double depth_complexity = 0;       // tets crossed per footprint pixel (sum of tet projected areas / footprint)
};

// A frame's own structures: those sized by the mesh (transformed vertices, visible faces, face
// parameters, sorted vertices) and those sized by the image or the covered pixels (frame buffer
// excepted: every renderer's is the same and the estimate adds it).
struct FrameBytes {
  std::size_t frame_mesh = 0;
  std::size_t frame_pixels = 0;
};

// A renderer's model. `prepared`: its ledger after Prepare.
using FrameMemoryModel = FrameBytes (*)(const RendererOptions& options, const ScreenFootprint& footprint,
                                        const MemoryLedger& prepared);

// `per_pixel` bytes for each of `pixels` pixels, rounded up.
inline std::size_t BytesPerPixel(double per_pixel, std::size_t pixels) {
  return static_cast<std::size_t>(std::ceil(per_pixel * static_cast<double>(pixels)));
}

// The usual bound of the per-frame structures sized by the mesh: about twice the view-independent
// ones (Bunyk's face parameters in double precision come closest).
inline std::size_t MeshFrameBytes(const MemoryLedger& prepared) { return 2 * prepared.TotalPeak(); }

}  // namespace tetcast
