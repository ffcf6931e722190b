// Front-to-back compositing of one ray, with early termination.
#pragma once

#include "core/image.h"
#include "integrate/integrator.h"

namespace tetcast {

struct RayAccumulator {
  double r = 0, g = 0, b = 0, a = 0;
  // Composites a segment behind what is accumulated.
  void Add(const SegmentColor& s) {
    const double w = 1 - a;
    r += w * s.r;
    g += w * s.g;
    b += w * s.b;
    a += w * s.a;
  }
  bool Done(double termination_opacity) const { return a >= termination_opacity; }
  Pixel ToPixel() const {
    return {static_cast<float>(r), static_cast<float>(g), static_cast<float>(b), static_cast<float>(a)};
  }
};

}  // namespace tetcast
