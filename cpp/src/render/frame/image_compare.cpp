#include "render/frame/image_compare.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tetcast {

ImageError CompareImages(const Image& test, const Image& ref, const std::array<double, 3>& bg) {
  if (test.width() != ref.width() || test.height() != ref.height())
    throw std::invalid_argument("CompareImages: images differ in size");
  ImageError e;
  e.pixels = test.size();
  double sum2 = 0;
  uint64_t over1 = 0, over2 = 0;
  for (std::size_t i = 0; i < test.size(); ++i) {
    const Pixel& a = test[i];
    const Pixel& b = ref[i];
    const double ca[3] = {a.r + (1.0 - a.a) * bg[0], a.g + (1.0 - a.a) * bg[1], a.b + (1.0 - a.a) * bg[2]};
    const double cb[3] = {b.r + (1.0 - b.a) * bg[0], b.g + (1.0 - b.a) * bg[1], b.b + (1.0 - b.a) * bg[2]};
    double worst = 0;
    for (int k = 0; k < 3; ++k) {
      const double d = std::abs(ca[k] - cb[k]);
      sum2 += d * d;
      worst = std::max(worst, d);
    }
    e.max_error = std::max(e.max_error, worst);
    if (worst > 1.0 / 255) ++over1;
    if (worst > 2.0 / 255) ++over2;
    if (b.a > 0.01) {
      ++e.covered_by_reference;
      if (a.a < 0.1 * b.a) ++e.lost;
    }
  }
  const double n = std::max<double>(1, 3.0 * test.size());
  e.rmse = std::sqrt(sum2 / n);
  e.psnr = e.rmse > 0 ? 20 * std::log10(1.0 / e.rmse) : std::numeric_limits<double>::infinity();
  e.frac_over_1 = double(over1) / std::max<double>(1, test.size());
  e.frac_over_2 = double(over2) / std::max<double>(1, test.size());
  return e;
}

}  // namespace tetcast
