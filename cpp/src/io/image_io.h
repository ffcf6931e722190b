// Writing frames: PNG (8-bit RGB, for people) and NumPy .npy (float32 H x W x 4, for the error
// metrics). Both hold the colour composited over the background; the .npy's fourth channel is the
// ray's accumulated opacity. Written atomically.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/image.h"

namespace tetcast {

enum class Quantize;

// The frame as the .npy holds it: float32 H x W x 4, row-major, colour composited over
// `background` (not clamped) and the ray's opacity; what the Python package hands out as an array.
std::vector<float> ComposeOverBackground(const Image& image, const std::array<double, 3>& background);
void WritePng(const Image& image, const std::array<double, 3>& background, Quantize quantize,
              const std::string& path);
void WriteNpy(const Image& image, const std::array<double, 3>& background, const std::string& path);
// Reads back a .npy written by WriteNpy (for tests and the compare command).
Image ReadNpy(const std::string& path);

}  // namespace tetcast
