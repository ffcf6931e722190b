// ZSweep's factory with the choices the registry does not expose, for tests and measurements.
// The registry's MakeZSweepRenderer(options) is this with the defaults (the published algorithm),
// except the band count, which the scene key `zsweep_bands` sets (RendererOptions::zsweep_bands).
#pragma once

#include <memory>

#include "render/renderer.h"

namespace tetcast {

struct ZSweepOptions {
  // Composite at the paper's z-targets during the sweep. Off, every pixel list is composited
  // once after the whole mesh has been projected: the same image, with lists as long as the
  // whole ray (what the z-target saves).
  bool z_targets = true;
  // Horizontal bands the image is cut into; 0: one per thread times four (one for one thread).
  int bands = 0;
};

std::unique_ptr<Renderer> MakeZSweepRenderer(const RendererOptions& options, const ZSweepOptions& zsweep);

}  // namespace tetcast
