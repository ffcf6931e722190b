#include "io/image_io.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "io/file_bytes.h"
#include "scene/scene.h"

namespace tetcast {
namespace {

std::array<float, 4> Final(const Pixel& p, const std::array<double, 3>& bg) {
  const double w = 1.0 - p.a;
  return {static_cast<float>(p.r + w * bg[0]), static_cast<float>(p.g + w * bg[1]),
          static_cast<float>(p.b + w * bg[2]), p.a};
}

}  // namespace

std::vector<float> ComposeOverBackground(const Image& image, const std::array<double, 3>& background) {
  std::vector<float> data;
  data.reserve(image.size() * 4);
  for (std::size_t i = 0; i < image.size(); ++i) {
    const auto c = Final(image[i], background);
    data.insert(data.end(), c.begin(), c.end());
  }
  return data;
}

void WritePng(const Image& image, const std::array<double, 3>& background, Quantize quantize,
              const std::string& path) {
  WriteFileAtomically(path, [&](std::FILE* f) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) throw InputError(path, "", "libpng initialisation failed");
    std::vector<unsigned char> row(static_cast<std::size_t>(image.width()) * 3);
    if (setjmp(png_jmpbuf(png))) {
      png_destroy_write_struct(&png, &info);
      throw InputError(path, "", "libpng failed to write the image");
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, image.width(), image.height(), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < image.height(); ++y) {
      for (int x = 0; x < image.width(); ++x) {
        const auto c = Final(image.At(x, y), background);
        for (int k = 0; k < 3; ++k) {
          const double v = std::clamp(static_cast<double>(c[k]), 0.0, 1.0) * 255.0;
          row[3 * x + k] = static_cast<unsigned char>(quantize == Quantize::kTruncate ? v : std::lround(v));
        }
      }
      png_write_row(png, row.data());
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
  });
}

void WriteNpy(const Image& image, const std::array<double, 3>& background, const std::string& path) {
  // NPY format 1.0: magic, version, little-endian header length, a Python dict literal padded
  // with spaces to a multiple of 64 bytes, then the raw array.
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(image.height()) +
                       ", " + std::to_string(image.width()) + ", 4), }";
  const std::size_t preamble = 10;
  while ((preamble + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string out = "\x93NUMPY";
  out += '\x01';
  out += '\x00';
  const uint16_t hl = static_cast<uint16_t>(header.size());
  out += static_cast<char>(hl & 0xff);
  out += static_cast<char>(hl >> 8);
  out += header;
  const std::vector<float> data = ComposeOverBackground(image, background);
  out.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(float));
  WriteTextAtomically(path, out);
}

Image ReadNpy(const std::string& path) {
  const std::string b = ReadFileBytes(path);
  if (b.size() < 10 || b.compare(0, 6, "\x93NUMPY") != 0) throw InputError(path, "", "not a .npy file");
  const std::size_t hl = static_cast<unsigned char>(b[8]) | (static_cast<unsigned char>(b[9]) << 8);
  if (10 + hl > b.size()) throw InputError(path, "", "truncated .npy header");
  const std::string header = b.substr(10, hl);
  if (header.find("'<f4'") == std::string::npos) throw InputError(path, "", "expected float32 data");
  int h = 0, w = 0, c = 0;
  const auto shape = header.find("'shape': (");
  if (shape == std::string::npos ||
      std::sscanf(header.c_str() + shape + 10, "%d, %d, %d", &h, &w, &c) != 3 || c != 4 || h < 1 || w < 1)
    throw InputError(path, "", "expected shape (H, W, 4)");
  const std::size_t n = static_cast<std::size_t>(h) * w * 4;
  if (b.size() != 10 + hl + n * 4) throw InputError(path, "", "data size does not match the shape");
  Image img(w, h);
  std::vector<float> data(n);
  std::memcpy(data.data(), b.data() + 10 + hl, n * 4);
  for (std::size_t i = 0; i < img.size(); ++i) img[i] = {data[4 * i], data[4 * i + 1], data[4 * i + 2], data[4 * i + 3]};
  return img;
}

}  // namespace tetcast
