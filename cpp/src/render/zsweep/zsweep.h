// ZSweep's factory with the choices the registry does not expose, for tests and measurements.
// The registry's MakeZSweepRenderer(options) is this with the defaults (the published algorithm).
// The band count is RendererOptions::zsweep_bands (scene key `zsweep_bands`).
#pragma once

#include <memory>

#include "render/frame/renderer.h"

namespace tetcast {

struct ZSweepOptions {
  // Composite at the paper's z-targets during the sweep. Off, every pixel list is composited
  // once after the whole mesh has been projected: the same image, with lists as long as the
  // whole ray (what the z-target saves).
  bool z_targets = true;
};

std::unique_ptr<Renderer> MakeZSweepRenderer(const RendererOptions& options, const ZSweepOptions& zsweep);

}  // namespace tetcast
