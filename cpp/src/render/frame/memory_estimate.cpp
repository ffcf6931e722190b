#include "render/frame/memory_estimate.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "render/frame/registry.h"

namespace tetcast {

ScreenFootprint MeasureFootprint(const Mesh& mesh, const View& view) {
  ScreenFootprint f;
  f.image_width = static_cast<std::size_t>(std::max(view.width, 0));
  f.image_height = static_cast<std::size_t>(std::max(view.height, 0));
  f.image_pixels = f.image_width * f.image_height;
  if (mesh.points.empty() || f.image_pixels == 0) return f;
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  std::vector<std::array<double, 2>> s(mesh.points.size());
  for (std::size_t i = 0; i < mesh.points.size(); ++i) {
    const Vec3 p = view.ToScreen(mesh.points[i]);
    s[i] = {p.x, p.y};
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  // Pixel centres are at integer + 0.5 (render/frame/face_raster.h); count the columns and rows whose
  // centres the rectangle covers, clipped to the image.
  auto span = [](double lo, double hi, int n) -> std::size_t {
    const double a = std::max(0.0, std::ceil(lo - 0.5)), b = std::min(double(n - 1), std::floor(hi - 0.5));
    return b >= a ? static_cast<std::size_t>(b - a + 1) : 0;
  };
  f.footprint_width = span(x0, x1, view.width);
  f.footprint_height = span(y0, y1, view.height);
  f.footprint_pixels = f.footprint_width * f.footprint_height;
  if (f.footprint_pixels == 0) return f;
  double area = 0;
  auto tri = [&](uint32_t a, uint32_t b, uint32_t c) {
    return std::abs((s[b][0] - s[a][0]) * (s[c][1] - s[a][1]) - (s[b][1] - s[a][1]) * (s[c][0] - s[a][0])) / 2;
  };
  for (const Tet& t : mesh.tets)  // silhouette = half the projected areas of the four faces
    area += (tri(t[1], t[2], t[3]) + tri(t[0], t[2], t[3]) + tri(t[0], t[1], t[3]) + tri(t[0], t[1], t[2])) / 2;
  for (const Hex& h : mesh.hexes) {  // six quads as two triangles each, halved likewise
    static constexpr int kQuads[6][4] = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                         {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
    for (const auto& q : kQuads)
      area += (tri(h[q[0]], h[q[1]], h[q[2]]) + tri(h[q[0]], h[q[2]], h[q[3]])) / 2;
  }
  f.depth_complexity = area / static_cast<double>(f.footprint_pixels);
  return f;
}

MemoryEstimate EstimateFrameMemory(const std::string& algorithm, const RendererOptions& options,
                                   const MemoryLedger& prepared, const Mesh& mesh, const View& view, bool npy,
                                   bool png) {
  const ScreenFootprint f = MeasureFootprint(mesh, view);
  const FrameBytes frame = RendererNamed(algorithm).frame_memory(options, f, prepared);
  MemoryEstimate e;
  e.prepared = prepared.TotalPeak();
  e.frame_mesh = frame.frame_mesh;
  e.frame_pixels = frame.frame_pixels;
  e.framebuffer = f.image_pixels * sizeof(Pixel);
  // WriteNpy builds the float array and then the file's bytes; WritePng an 8-bit copy and its encoding.
  e.outputs = (npy ? 2 * f.image_pixels * 4 * sizeof(float) : 0) + (png ? f.image_pixels * 8 : 0);
  return e;
}

std::string FormatBytes(std::size_t bytes) {
  char buf[64];
  const double b = static_cast<double>(bytes);
  if (b >= 1024.0 * 1024 * 1024) std::snprintf(buf, sizeof buf, "%.2f GiB", b / (1024.0 * 1024 * 1024));
  else if (b >= 1024.0 * 1024) std::snprintf(buf, sizeof buf, "%.1f MiB", b / (1024.0 * 1024));
  else std::snprintf(buf, sizeof buf, "%zu B", bytes);
  return buf;
}

std::string MemoryEstimate::Describe() const {
  return FormatBytes(Total()) + " (prepared " + FormatBytes(prepared) + ", per-frame mesh " + FormatBytes(frame_mesh) +
         ", per-pixel " + FormatBytes(frame_pixels) + ", frame buffer " + FormatBytes(framebuffer) +
         (outputs ? ", outputs " + FormatBytes(outputs) : std::string()) + ")";
}

std::size_t DefaultMemoryLimit() {
  constexpr std::size_t kCap = std::size_t{8} << 30;
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::size_t kib = 0;
  std::string unit;
  while (in >> key >> kib >> unit)
    if (key == "MemTotal:") return std::min(kCap, kib * 1024 / 2);
  return kCap;
}

std::size_t ParseByteSize(const std::string& text, const std::string& what) {
  std::istringstream in(text);
  double v = 0;
  std::string unit;
  if (!(in >> v) || v < 0) throw InputError(what, text, "expected a size such as 8G, 512M or a number of bytes");
  in >> unit;
  std::string rest;
  if (in >> rest) throw InputError(what, text, "expected a size such as 8G, 512M or a number of bytes");
  for (char& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  double scale = 1;
  if (unit.empty() || unit == "B") scale = 1;
  else if (unit == "K" || unit == "KIB" || unit == "KB") scale = 1024.0;
  else if (unit == "M" || unit == "MIB" || unit == "MB") scale = 1024.0 * 1024;
  else if (unit == "G" || unit == "GIB" || unit == "GB") scale = 1024.0 * 1024 * 1024;
  else if (unit == "T" || unit == "TIB" || unit == "TB") scale = 1024.0 * 1024 * 1024 * 1024;
  else throw InputError(what, text, "unknown unit '" + unit + "' (B, K, M, G, T; binary multiples)");
  return static_cast<std::size_t>(v * scale);
}

void CheckMemoryLimit(const std::string& algorithm, const MemoryEstimate& e, std::size_t limit) {
  if (e.Total() <= limit) return;
  throw RefusedError(algorithm + ": this frame needs an estimated " + e.Describe() + ", above the memory limit of " +
                     FormatBytes(limit) + " (" + std::to_string(limit) +
                     " B); raise it with --memory-limit or render a smaller image");
}

}  // namespace tetcast
