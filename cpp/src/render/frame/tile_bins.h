// The VF family's image-tile split (WorkSplit::kImageTiles): the image cut into square tiles, and
// for each tile the visible faces whose pixel bounding box overlaps it, in the order the faces
// were given (depth order for VF-Ray and EVF-Ray, curve order for evfray-fast). Each worker takes
// a whole tile and rasterizes each of its faces inside the tile only (RasterizeTriangleInRect),
// so no two workers ever touch a pixel and the compositor needs no locking.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/parallel.h"

namespace tetcast {

struct TileRect {
  int x0, y0, x1, y1;  // the pixels [x0, x1) x [y0, y1)
};

// The image cut into square tiles of `size` pixels, numbered row by row (the last column and row
// cut to the image).
struct TileGrid {
  int width = 0, height = 0, size = 1;
  int Across() const { return (width + size - 1) / size; }
  int Down() const { return (height + size - 1) / size; }
  std::size_t NumTiles() const { return static_cast<std::size_t>(Across()) * Down(); }
  TileRect Rect(std::size_t tile) const {
    const int x0 = static_cast<int>(tile % Across()) * size, y0 = static_cast<int>(tile / Across()) * size;
    return {x0, y0, std::min(width, x0 + size), std::min(height, y0 + size)};
  }
  std::size_t TileOf(int x, int y) const { return static_cast<std::size_t>(y / size) * Across() + x / size; }
};

class TileBins {
 public:
  // box_of(i) gives face i's screen bounding box {min x, max x, min y, max y}; pixel centres are
  // the integer coordinates, so the face can cover pixels ceil(min) .. floor(max) only.
  template <typename BoxOf>
  void Build(int width, int height, int tile_size, std::size_t num_faces, BoxOf box_of) {
    grid_ = {width, height, std::max(1, tile_size)};
    const int size = grid_.size, across = grid_.Across();
    offsets_.assign(grid_.NumTiles() + 1, 0);
    // Two passes over the faces (count, then fill) instead of a vector per tile.
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<uint32_t> fill;
      if (pass == 1) {
        for (std::size_t i = 1; i < offsets_.size(); ++i) offsets_[i] += offsets_[i - 1];
        items_.resize(offsets_.back());
        fill.assign(offsets_.begin(), offsets_.end() - 1);
      }
      for (std::size_t i = 0; i < num_faces; ++i) {
        const std::array<double, 4> b = box_of(i);
        const double px0 = std::max(0.0, std::ceil(b[0])), px1 = std::min(width - 1.0, std::floor(b[1]));
        const double py0 = std::max(0.0, std::ceil(b[2])), py1 = std::min(height - 1.0, std::floor(b[3]));
        if (!(px0 <= px1 && py0 <= py1)) continue;  // covers no pixel (or a NaN vertex)
        const int tx0 = static_cast<int>(px0) / size, tx1 = static_cast<int>(px1) / size;
        const int ty0 = static_cast<int>(py0) / size, ty1 = static_cast<int>(py1) / size;
        for (int ty = ty0; ty <= ty1; ++ty)
          for (int tx = tx0; tx <= tx1; ++tx) {
            const std::size_t tile = static_cast<std::size_t>(ty) * across + tx;
            if (pass == 0)
              ++offsets_[tile + 1];
            else
              items_[fill[tile]++] = static_cast<uint32_t>(i);
          }
      }
    }
  }

  std::size_t NumTiles() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  TileRect Rect(std::size_t tile) const { return grid_.Rect(tile); }
  const TileGrid& Grid() const { return grid_; }
  // The faces overlapping the tile, as indices into the list given to Build.
  std::span<const uint32_t> Faces(std::size_t tile) const {
    return {items_.data() + offsets_[tile], items_.data() + offsets_[tile + 1]};
  }
  std::size_t Bytes() const { return (offsets_.size() + items_.size()) * sizeof(uint32_t); }

 private:
  TileGrid grid_;
  std::vector<uint32_t> offsets_, items_;
};

// Calls visit(face, rect, worker) for each face of each tile, the tiles handed out dynamically to
// `threads` workers (core/parallel.h), a tile's faces in their order; `face` indexes the list
// given to Build and `rect` is the tile.
template <typename Visit>
void ForEachTileFace(const TileBins& bins, int threads, Visit visit) {
  ParallelFor(bins.NumTiles(), threads, [&](std::size_t tile, int worker) {
    const TileRect rect = bins.Rect(tile);
    for (const uint32_t face : bins.Faces(tile)) visit(face, rect, worker);
  });
}

// A triangle's screen bounding box in the form TileBins::Build wants.
template <typename V>
std::array<double, 4> ScreenBox(const V& a, const V& b, const V& c) {
  return {double(std::min({a.x, b.x, c.x})), double(std::max({a.x, b.x, c.x})), double(std::min({a.y, b.y, c.y})),
          double(std::max({a.y, b.y, c.y}))};
}

}  // namespace tetcast
