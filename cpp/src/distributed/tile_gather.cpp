#include "distributed/tile_gather.h"

#include <cstring>

#include "distributed/run_exchange.h"

namespace tetcast::distributed {
namespace {

bool AllZeroBits(const Image& image, const TileRect& r) {
  for (int y = r.y0; y < r.y1; ++y) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(&image.At(r.x0, y));
    const std::size_t n = static_cast<std::size_t>(r.x1 - r.x0) * sizeof(Pixel);
    for (std::size_t i = 0; i < n; ++i)
      if (bytes[i]) return false;
  }
  return true;
}

}  // namespace

uint64_t GatherTiles(MPI_Comm comm, const TileGrid& grid, const std::vector<uint32_t>& tiles, Image& image) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  // A tile travels as its index (4 bytes) and then its pixels row by row.
  std::vector<unsigned char> send;
  if (rank != 0)
    for (const uint32_t t : tiles) {
      const TileRect r = grid.Rect(t);
      if (AllZeroBits(image, r)) continue;
      const std::size_t row = static_cast<std::size_t>(r.x1 - r.x0) * sizeof(Pixel);
      const std::size_t at = send.size();
      send.resize(at + sizeof(uint32_t) + row * static_cast<std::size_t>(r.y1 - r.y0));
      std::memcpy(send.data() + at, &t, sizeof(uint32_t));
      for (int y = r.y0; y < r.y1; ++y)
        std::memcpy(send.data() + at + sizeof(uint32_t) + row * static_cast<std::size_t>(y - r.y0), &image.At(r.x0, y), row);
    }
  const int count = CheckedCount(send.size(), "tile gather");
  std::vector<int> counts(rank == 0 ? size : 0), offsets(rank == 0 ? size : 0);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  std::vector<unsigned char> received;
  if (rank == 0) {
    uint64_t total = 0;
    for (int r = 0; r < size; ++r) offsets[r] = CheckedCount(total, "tile gather"), total += counts[r];
    received.resize(CheckedCount(total, "tile gather"));
  }
  MPI_Gatherv(send.data(), count, MPI_BYTE, received.data(), counts.data(), offsets.data(), MPI_BYTE, 0, comm);
  for (std::size_t at = 0; at < received.size();) {
    uint32_t t = 0;
    std::memcpy(&t, received.data() + at, sizeof(uint32_t));
    at += sizeof(uint32_t);
    const TileRect r = grid.Rect(t);
    const std::size_t row = static_cast<std::size_t>(r.x1 - r.x0) * sizeof(Pixel);
    for (int y = r.y0; y < r.y1; ++y, at += row) std::memcpy(&image.At(r.x0, y), received.data() + at, row);
  }
  return send.size();
}

}  // namespace tetcast::distributed
