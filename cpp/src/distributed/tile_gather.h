// The finished pixels of a distributed frame, gathered on rank 0: each process sends the tiles it
// finished (the image tiles it rendered, or the tiles of pixels it owns and composited) to rank 0,
// which copies them into its image. A tile whose pixels are all zero bits is not sent: rank 0's
// image starts that way.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <vector>

#include "core/image.h"
#include "render/frame/tile_bins.h"

namespace tetcast::distributed {

// Collective. `image` is this process's frame-sized image holding `tiles` finished; on rank 0 it
// also receives everyone else's. Returns the bytes this process sent (none on rank 0).
uint64_t GatherTiles(MPI_Comm comm, const TileGrid& grid, const std::vector<uint32_t>& tiles, Image& image);

}  // namespace tetcast::distributed
