// Which process composites a pixel when a frame is divided by groups of visible faces: the image
// is cut into tiles (work_split.tile_size pixels a side), dealt round robin, so that every process
// composites about as many pixels and each one's pixels are spread over the image.
#pragma once

#include <cstddef>

#include "render/frame/tile_bins.h"

namespace tetcast::distributed {

class PixelOwners {
 public:
  PixelOwners(const TileGrid& grid, int processes) : grid_(grid), processes_(processes) {}
  int OfTile(std::size_t tile) const { return static_cast<int>(tile % static_cast<std::size_t>(processes_)); }
  int OfPixel(std::size_t p) const {
    const int y = static_cast<int>(p / static_cast<std::size_t>(grid_.width));
    const int x = static_cast<int>(p - static_cast<std::size_t>(y) * grid_.width);
    return OfTile(grid_.TileOf(x, y));
  }
  const TileGrid& Grid() const { return grid_; }

 private:
  TileGrid grid_;
  int processes_;
};

}  // namespace tetcast::distributed
