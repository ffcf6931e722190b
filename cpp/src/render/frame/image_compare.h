// Image error against a reference: the agreement criteria of the correctness tests and the
// accuracy tables. Colours are compared after compositing over the background, per channel,
// in [0, 1].
#pragma once

#include <array>
#include <cstdint>

#include "core/image.h"

namespace tetcast {

struct ImageError {
  double rmse = 0;           // over all channels and pixels
  double max_error = 0;      // largest channel difference
  double psnr = 0;           // dB, 20 log10(1 / rmse); infinite for identical images
  double frac_over_1 = 0;    // share of pixels with some channel off by more than 1/255
  double frac_over_2 = 0;    // ... by more than 2/255
  uint64_t pixels = 0;
  uint64_t covered_by_reference = 0;  // reference opacity above 0.01
  uint64_t lost = 0;         // covered by the reference but (nearly) empty in the test image
};

ImageError CompareImages(const Image& test, const Image& reference, const std::array<double, 3>& background);

}  // namespace tetcast
