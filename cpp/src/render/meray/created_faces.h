// ME-Ray's created faces (thesis 4.1.2), for the family's walk (meray_walk.h) on either cell
// policy: a face's parameters are computed the first time a ray crosses it and kept for the rest
// of the frame, and faces no ray crosses are never created.
//
// Storage: a slot per face key (one per cell and local face or facet, Cells::Key) holding the
// index of the face's parameters in a compact array of created faces, or "not created". A face
// has two keys, one per cell; whoever creates it writes the index into both slots, so the reuse
// path is one load from the current cell's slot.
//
// Threads: rows of pixels are traced concurrently and neighbouring rows cross the same faces, so
// the cache is shared by all workers and lock-free rather than one private cache per worker (which
// would multiply the slots by the thread count and create every face at a row boundary once per
// worker). A face is claimed by a compare-and-swap on one canonical slot (its lower key, the one of
// its lower-numbered cell): exactly one worker computes it, the others wait the few nanoseconds it
// takes. Each worker appends the faces it creates to its own chunked array (chunks never move, so
// readers need no lock), and the index records the worker. faces_computed is therefore the number
// of distinct faces crossed whatever the thread count, and since a face's parameters are computed
// from its vertices in a fixed order, the image is identical too.
#pragma once

#include <atomic>
#include <bit>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "measure/memory_ledger.h"
#include "render/frame/face_params.h"
#include "render/meray/meray_walk.h"

namespace tetcast {

template <typename Real, typename Cells>
class CreatedFaces {
 public:
  static constexpr const char* kName = "meray";
  static constexpr bool kKeepsFaces = true;

  void Prepare(const Cells& cells, MemoryLedger& ledger) {
    cells_ = &cells;
    num_slots_ = cells.NumKeys();
    slots_ = std::make_unique<std::atomic<uint32_t>[]>(num_slots_);
    ledger.Set("face_slots", num_slots_ * sizeof(uint32_t));
  }

  void BeginFrame(int workers) {
    worker_bits_ = static_cast<int>(std::bit_width(static_cast<unsigned>(workers - 1)));
    // A worker creates at most every face, and there are fewer than keys; its positions must stay
    // below the two reserved slot values once shifted by the worker bits.
    const uint64_t max_faces = num_slots_, max_position = (uint64_t{kBusy} >> worker_bits_);
    if (max_faces >= max_position)
      throw RefusedError("meray: too many cells for " + std::to_string(workers) + " threads' face indices");
    const std::size_t chunks = (num_slots_ + kChunk - 1) / kChunk;
    if (static_cast<int>(workers_.size()) != workers) workers_ = std::vector<WorkerFaces>(workers);
    for (WorkerFaces& w : workers_) {
      w.chunks.resize(chunks);  // chunk memory from an earlier frame is kept and reused
      w.count = 0;
    }
    for (std::size_t i = 0; i < num_slots_; ++i) slots_[i].store(kEmpty, std::memory_order_relaxed);
  }

  // The reuse path (one load from the current cell's slot) is kept small enough to inline into
  // the walk; creating a face is rare and out of line.
  template <typename Compute>
  FaceParams<Real> Get(uint32_t cell, int f, int worker, FaceCounters& counters, Compute compute) {
    const uint32_t s = slots_[cells_->Key(cell, f)].load(std::memory_order_acquire);
    if (s < kBusy) {
      ++counters.reused;
      return At(s);
    }
    return Create(cell, f, worker, counters, compute);
  }

  void EndFrame(MemoryLedger& ledger) const {
    // Nothing is freed during a frame, so the count at its end is the peak.
    std::size_t created = 0;
    for (const WorkerFaces& w : workers_) created += w.count;
    ledger.Set("face_params", created * sizeof(FaceParams<Real>), true);
  }

 private:
  // Not created, or not yet visible from this cell's side: claim the face through the canonical
  // slot (the lower of its two keys), or wait for the worker that claimed it.
  template <typename Compute>
  [[gnu::noinline]] FaceParams<Real> Create(uint32_t cell, int f, int worker, FaceCounters& counters,
                                            Compute compute) {
    const std::size_t own = cells_->Key(cell, f), other = cells_->AcrossKey(cell, f);
    std::size_t owner = own, mirror = kNoSlot;
    if (other != kNoSlot) {
      if (other < own) owner = other, mirror = own;
      else mirror = other;
    }
    for (int spins = 0;; ++spins) {
      uint32_t s = slots_[owner].load(std::memory_order_acquire);
      if (s < kBusy) {  // another worker created it (it wrote our slot before the owner slot)
        ++counters.reused;
        return At(s);
      }
      if (s == kEmpty &&
          slots_[owner].compare_exchange_weak(s, kBusy, std::memory_order_acquire, std::memory_order_relaxed))
        break;
      if (s == kBusy && spins > 64) std::this_thread::yield();
    }
    const FaceParams<Real> params = compute();
    const uint32_t index = Append(worker, params);
    // Release: a worker that loads either slot's index also sees the parameters.
    if (mirror != kNoSlot) slots_[mirror].store(index, std::memory_order_release);
    slots_[owner].store(index, std::memory_order_release);
    ++counters.computed;
    return params;
  }

  static constexpr uint32_t kEmpty = 0xFFFFFFFFu, kBusy = 0xFFFFFFFEu;
  static constexpr std::size_t kNoSlot = SIZE_MAX;
  static constexpr std::size_t kChunkBits = 12, kChunk = std::size_t{1} << kChunkBits;  // 4096 faces

  // One worker's created faces. Only the owner writes; a chunk pointer is set before any index in
  // the chunk is published, and the chunk table is sized before the frame, so it never moves.
  struct alignas(64) WorkerFaces {
    std::vector<std::unique_ptr<FaceParams<Real>[]>> chunks;
    std::size_t count = 0;
  };

  uint32_t Append(int worker, const FaceParams<Real>& params) {
    WorkerFaces& w = workers_[worker];
    const std::size_t position = w.count++;
    auto& chunk = w.chunks[position >> kChunkBits];
    if (!chunk) chunk = std::make_unique_for_overwrite<FaceParams<Real>[]>(kChunk);
    chunk[position & (kChunk - 1)] = params;
    return static_cast<uint32_t>(position << worker_bits_) | static_cast<uint32_t>(worker);
  }

  const FaceParams<Real>& At(uint32_t index) const {
    const WorkerFaces& w = workers_[index & ((1u << worker_bits_) - 1)];
    const std::size_t position = index >> worker_bits_;
    return w.chunks[position >> kChunkBits][position & (kChunk - 1)];
  }

  const Cells* cells_ = nullptr;
  std::size_t num_slots_ = 0;
  std::unique_ptr<std::atomic<uint32_t>[]> slots_;  // per cell and local face: index or kEmpty/kBusy
  int worker_bits_ = 0;
  std::vector<WorkerFaces> workers_;
};

}  // namespace tetcast
