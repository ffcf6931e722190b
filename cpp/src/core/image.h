// The frame buffer: premultiplied RGBA accumulated front to back, in float, one per pixel.
// The background is composited only when the image is written out (io/image_io.h). A plain
// buffer, in core/ so that the renderers (which fill it) and io/ (which writes it) both stand above it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace tetcast {

struct Pixel {
  float r = 0, g = 0, b = 0, a = 0;
};

class Image {
 public:
  Image() = default;
  Image(int width, int height) : width_(width), height_(height), px_(static_cast<std::size_t>(width) * height) {}
  int width() const { return width_; }
  int height() const { return height_; }
  Pixel& At(int x, int y) { return px_[static_cast<std::size_t>(y) * width_ + x]; }
  const Pixel& At(int x, int y) const { return px_[static_cast<std::size_t>(y) * width_ + x]; }
  Pixel& operator[](std::size_t i) { return px_[i]; }
  const Pixel& operator[](std::size_t i) const { return px_[i]; }
  std::size_t size() const { return px_.size(); }
  std::size_t Bytes() const { return px_.size() * sizeof(Pixel); }
  void Clear() { std::fill(px_.begin(), px_.end(), Pixel{}); }

 private:
  int width_ = 0, height_ = 0;
  std::vector<Pixel> px_;
};

}  // namespace tetcast
