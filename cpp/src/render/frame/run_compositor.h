// Compositing for renderers that deliver a pixel's segments in runs (one run per entry into the
// mesh) in an order that is not guaranteed to be front to back.
//
// VF-Ray and EVF-Ray process visible faces in depth order; on a non-convex mesh that does not
// order every pixel's runs (a face sorted later can cover a pixel in front of an earlier one).
// The thesis relies on the sort; the authors' code overwrites (PEER_SCENES.md). tetcast keeps a
// pixel's first run in the frame buffer with the depth where it starts (4 bytes per pixel), and
// only when a second run arrives moves the pixel's runs to a side list; Resolve() composites those
// lists in depth order. A ray's runs are disjoint stretches of depth, so their starts order them.
// The start depths are kept for the 64 x 64 pixel tiles that receive a run, allocated when their
// first run arrives, so their memory follows the mesh's projected footprint, not the image (a mesh
// covering a corner of a 16384 x 16384 image needs a few tiles, not 1 GiB).
// Memory: the start depths of the touched tiles plus the side lists, both counted.
// A frame divided between processes by groups of visible faces gives the compositor a RunSink:
// every run then goes there (to the process that owns its pixel, whose own compositor takes it).
#pragma once

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/image.h"
#include "render/frame/frame_memory_model.h"
#include "render/frame/ray_accumulator.h"

namespace tetcast {

// Who calls RunCompositor::AddRun during a frame.
enum class RunSharing {
  kOneThread,
  // Several threads, never on the same pixel (image tiles). The start-depth tiles allocated on
  // first use are still shared: a 64-pixel compositor tile spans several image tiles.
  kDisjointPixels,
  // Several threads, on the same pixels too (groups of visible faces): pixels are locked as well.
  kSharedPixels,
};

// The sharing of a frame rendered on `threads` threads with the VF family's work split.
inline RunSharing SharingOf(int threads, bool image_tiles) {
  return threads <= 1 ? RunSharing::kOneThread : image_tiles ? RunSharing::kDisjointPixels : RunSharing::kSharedPixels;
}

// Where a compositor given one sends its runs instead of compositing them (render/frame/frame_part.h).
class RunSink {
 public:
  virtual ~RunSink() = default;
  // A run of pixel p starting at depth z0, with its colour as the compositor would have kept it.
  virtual void AddRun(std::size_t p, float z0, const Pixel& run) = 0;
};

class RunCompositor {
 public:
  struct Run {
    float z0;  // where the run starts
    float r, g, b, a;
  };

  // `sharing`: see RunSharing; with kSharedPixels, pixels are locked in stripes. With a `sink`,
  // runs go there and this compositor keeps none.
  void Reset(int width, int height, RunSharing sharing = RunSharing::kOneThread, RunSink* sink = nullptr) {
    sink_ = sink;
    lock_pixels_ = sharing == RunSharing::kSharedPixels;
    concurrent_ = sharing != RunSharing::kOneThread;
    width_ = static_cast<std::size_t>(width);
    height_ = static_cast<std::size_t>(height);
    tiles_x_ = (width_ + kTile - 1) / kTile;
    const std::size_t tiles_y = (height_ + kTile - 1) / kTile;
    tiles_.assign(tiles_x_ * tiles_y, nullptr);
    owned_.clear();
    owned_floats_ = 0;
    spill_.clear();
    spilled_runs_ = 0;
  }

  // Adds a finished run of pixel p covering depths from z0 (to z1: kept in the signature for the
  // callers' clarity; the order of disjoint runs needs only their starts).
  void AddRun(Image& image, std::size_t p, double z0, double /*z1*/, const RayAccumulator& run) {
    if (run.a <= 0) return;
    if (sink_) {
      sink_->AddRun(p, static_cast<float>(z0), run.ToPixel());
      return;
    }
    AddKeptRun(image, p, static_cast<float>(z0), run.ToPixel());
  }

  // Adds a run as AddRun keeps it (its start and colour in float): the runs another process's
  // compositor sent here through its RunSink, which composite exactly as if made here.
  void AddKeptRun(Image& image, std::size_t p, float z0, const Pixel& q) {
    std::unique_lock<std::mutex> stripe;
    if (lock_pixels_) stripe = std::unique_lock<std::mutex>(stripes_[p % kStripes]);
    float& start = StartDepth(p);
    if (std::isnan(start)) {
      start = z0;
      image[p] = q;
      return;
    }
    std::lock_guard<std::mutex> lock(spill_mutex_);
    auto& runs = spill_[static_cast<uint32_t>(p)];
    if (runs.empty()) {
      const Pixel& f = image[p];
      runs.push_back({start, f.r, f.g, f.b, f.a});
      ++spilled_runs_;
    }
    runs.push_back({z0, q.r, q.g, q.b, q.a});
    ++spilled_runs_;
    peak_spilled_runs_ = std::max(peak_spilled_runs_, spilled_runs_);
  }

  // Composites every pixel that received several runs, front to back, stopping at the
  // termination opacity.
  void Resolve(Image& image, double termination_opacity) {
    for (auto& [p, runs] : spill_) {
      std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.z0 < b.z0; });
      RayAccumulator acc;
      for (const Run& r : runs) {
        acc.Add({r.r, r.g, r.b, r.a});
        if (acc.Done(termination_opacity)) break;
      }
      image[p] = acc.ToPixel();
    }
  }

  // Pixels whose runs came in more than one piece, and how many runs they had in all.
  std::size_t SpilledPixels() const { return spill_.size(); }
  std::size_t SpilledRuns() const { return spilled_runs_; }
  // Tiles of start depths allocated this frame (those that received a run).
  std::size_t TouchedTiles() const { return owned_.size(); }
  // Bytes: the start depths of the touched tiles, a pointer per tile, and the side lists at their
  // largest.
  std::size_t Bytes() const {
    return owned_floats_ * sizeof(float) + tiles_.size() * sizeof(float*) +
           peak_spilled_runs_ * (sizeof(Run) + sizeof(uint32_t));
  }

 private:
  static constexpr std::size_t kTile = 64;  // pixels per tile side (tiles at the right and bottom edges are cut to the image)
  static constexpr std::size_t kStripes = 1024;

  // The start depth of pixel p, in its tile (allocated, all NaN, on first use). With concurrent
  // callers a tile is created once under tile_mutex_; its pointer is then published atomically.
  float& StartDepth(std::size_t p) {
    const std::size_t y = p / width_, x = p - y * width_;
    const std::size_t tx = x / kTile, ty = y / kTile, t = ty * tiles_x_ + tx;
    float* tile = concurrent_ ? std::atomic_ref<float*>(tiles_[t]).load(std::memory_order_acquire) : tiles_[t];
    if (!tile) tile = NewTile(t, TileWidth(tx) * std::min(kTile, height_ - ty * kTile));
    return tile[(y % kTile) * TileWidth(tx) + x % kTile];
  }
  std::size_t TileWidth(std::size_t tx) const { return std::min(kTile, width_ - tx * kTile); }
  float* NewTile(std::size_t t, std::size_t floats) {
    std::unique_lock<std::mutex> lock(tile_mutex_, std::defer_lock);
    if (concurrent_) {
      lock.lock();
      if (float* existing = std::atomic_ref<float*>(tiles_[t]).load(std::memory_order_acquire)) return existing;
    }
    owned_.push_back(std::make_unique<float[]>(floats));
    owned_floats_ += floats;
    float* tile = owned_.back().get();
    std::fill(tile, tile + floats, std::numeric_limits<float>::quiet_NaN());
    if (concurrent_) std::atomic_ref<float*>(tiles_[t]).store(tile, std::memory_order_release);
    else tiles_[t] = tile;
    return tile;
  }

  RunSink* sink_ = nullptr;  // where runs go instead, or null
  bool concurrent_ = false;   // several threads: start-depth tiles are created under tile_mutex_
  bool lock_pixels_ = false;  // and several on one pixel: the pixel stripes are locked too
  std::size_t width_ = 0, height_ = 0, tiles_x_ = 0;
  std::size_t owned_floats_ = 0;
  std::mutex stripes_[kStripes];
  std::vector<float*> tiles_;                     // per tile: its start depths, or null
  std::vector<std::unique_ptr<float[]>> owned_;   // the allocated tiles
  std::mutex tile_mutex_;
  std::unordered_map<uint32_t, std::vector<Run>> spill_;
  std::mutex spill_mutex_;
  std::size_t spilled_runs_ = 0, peak_spilled_runs_ = 0;
};

// A heap block as glibc's malloc hands it out for `bytes`: an 8-byte header, 16-byte granules,
// 32 bytes at least.
constexpr std::size_t HeapBlockBytes(std::size_t bytes) { return std::max<std::size_t>(32, (bytes + 8 + 15) / 16 * 16); }

// What one pixel with two runs costs the side lists: its hash-map node (the next pointer and the
// key with its vector), the vector's block of two runs, and three bucket pointers (about one per
// element, and the old array beside the new one while the map rehashes).
constexpr std::size_t SpilledPixelHeapBytes() {
  using Node = std::pair<const uint32_t, std::vector<RunCompositor::Run>>;
  return HeapBlockBytes(sizeof(void*) + sizeof(Node)) + HeapBlockBytes(2 * sizeof(RunCompositor::Run)) +
         3 * sizeof(void*);
}

// A frame's compositor bytes for the memory estimate, with the renderer's own ray flags
// (`flag_bytes` per image pixel, rounded up together with the tile pointers): the start depths
// (4 B) for the 64 x 64 tiles the footprint touches (a tile more each way, as it need not be
// aligned), a tile pointer per tile of the image, and re-entering rays' side lists for up to one
// in four covered pixels, at what they take from the heap (SpilledPixelHeapBytes), not the runs
// alone: the ledger's 48 B per pixel of two runs is 40% of it, and on the cavity at 512 x 512 (a
// fifth of its pixels re-enter) the frame's RSS grew to 1.12 (VF-Ray) to 1.18 (evfray-fast) times
// the estimate that counted the runs alone.
inline std::size_t RunCompositorFrameBytes(const ScreenFootprint& f, double flag_bytes) {
  const std::size_t tiles_x =
      f.footprint_width ? std::min((f.footprint_width + 63) / 64 + 1, (f.image_width + 63) / 64) : 0;
  const std::size_t tiles_y =
      f.footprint_height ? std::min((f.footprint_height + 63) / 64 + 1, (f.image_height + 63) / 64) : 0;
  return BytesPerPixel(flag_bytes + sizeof(float*) / 4096.0, f.image_pixels) + tiles_x * tiles_y * 64 * 64 * sizeof(float) +
         BytesPerPixel(0.25 * SpilledPixelHeapBytes(), f.footprint_pixels);
}

}  // namespace tetcast
