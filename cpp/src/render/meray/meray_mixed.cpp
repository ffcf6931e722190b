// The face stores of ME-Ray and EME-Ray on meshes with hexahedra (render/meray/meray_mixed_walk.h), and
// their factories. They are the tet stores' (meray.cpp, emeray.cpp) with facets for faces:
//   ME-Ray  creates a facet's parameters the first time a ray needs them and keeps them for the
//           frame: a slot per facet key holds its index in the worker's chunked array; a facet
//           has two keys (one per cell), and whoever creates it writes both. With threads, the
//           facet is claimed by a compare-and-swap on its lower key, so exactly one worker
//           computes it and faces_computed is the number of distinct facets crossed.
//   EME-Ray stores nothing and recomputes the parameters at every use.
#include <atomic>
#include <bit>
#include <memory>
#include <thread>

#include "render/meray/meray_mixed.h"
#include "render/meray/meray_mixed_walk.h"

namespace tetcast {
namespace {

template <typename Real>
class CreatedFacets {
 public:
  static constexpr const char* kName = "meray";
  static constexpr bool kKeepsFaces = true;

  void Prepare(const MixedTopology& topo, MemoryLedger& ledger) {
    topo_ = &topo;
    num_slots_ = topo.num_keys;
    slots_ = std::make_unique<std::atomic<uint32_t>[]>(num_slots_);
    ledger.Set("face_slots", num_slots_ * sizeof(uint32_t));
  }

  void BeginFrame(int workers) {
    worker_bits_ = static_cast<int>(std::bit_width(static_cast<unsigned>(workers - 1)));
    if (uint64_t{num_slots_} >= (uint64_t{kBusy} >> worker_bits_))
      throw RefusedError("meray: too many cells for " + std::to_string(workers) + " threads' face indices");
    const std::size_t chunks = (num_slots_ + kChunk - 1) / kChunk;
    if (static_cast<int>(workers_.size()) != workers) workers_ = std::vector<WorkerFaces>(workers);
    for (WorkerFaces& w : workers_) {
      w.chunks.resize(chunks);
      w.count = 0;
    }
    for (std::size_t i = 0; i < num_slots_; ++i) slots_[i].store(kEmpty, std::memory_order_relaxed);
  }

  template <typename Compute>
  FaceParams<Real> Get(uint32_t cell, int f, int worker, FaceCounters& counters, Compute compute) {
    const uint32_t key = topo_->Key(cell, f);
    const uint32_t s = slots_[key].load(std::memory_order_acquire);
    if (s < kBusy) {
      ++counters.reused;
      return At(s);
    }
    return Create(key, topo_->AcrossKey(cell, f), worker, counters, compute);
  }

  void EndFrame(MemoryLedger& ledger) const {
    std::size_t created = 0;
    for (const WorkerFaces& w : workers_) created += w.count;
    ledger.Set("face_params", created * sizeof(FaceParams<Real>), true);
  }

 private:
  template <typename Compute>
  [[gnu::noinline]] FaceParams<Real> Create(uint32_t key, uint32_t across, int worker, FaceCounters& counters,
                                            Compute compute) {
    // The facet's lower key is its canonical slot; the other key mirrors it.
    const uint32_t owner = across != kNoFacet && across < key ? across : key;
    const uint32_t mirror = across == kNoFacet ? kNoFacet : (owner == key ? across : key);
    for (int spins = 0;; ++spins) {
      uint32_t s = slots_[owner].load(std::memory_order_acquire);
      if (s < kBusy) {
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
    if (mirror != kNoFacet) slots_[mirror].store(index, std::memory_order_release);
    slots_[owner].store(index, std::memory_order_release);
    ++counters.computed;
    return params;
  }

  static constexpr uint32_t kEmpty = 0xFFFFFFFFu, kBusy = 0xFFFFFFFEu;
  static constexpr std::size_t kChunkBits = 12, kChunk = std::size_t{1} << kChunkBits;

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

  const MixedTopology* topo_ = nullptr;
  uint32_t num_slots_ = 0;
  std::unique_ptr<std::atomic<uint32_t>[]> slots_;
  int worker_bits_ = 0;
  std::vector<WorkerFaces> workers_;
};

template <typename Real>
struct RecomputedFacets {
  static constexpr const char* kName = "emeray";
  static constexpr bool kKeepsFaces = false;

  void Prepare(const MixedTopology&, MemoryLedger&) {}
  void BeginFrame(int) {}
  template <typename Compute>
  FaceParams<Real> Get(uint32_t, int, int, FaceCounters& counters, Compute compute) {
    ++counters.computed;
    return compute();
  }
  void EndFrame(MemoryLedger&) const {}
};

}  // namespace

std::unique_ptr<Renderer> MakeMeRayMixedRenderer(const RendererOptions& o) {
  if (o.precision == Precision::kDouble)
    return std::make_unique<MeRayMixedRenderer<double, CreatedFacets<double>>>(o);
  return std::make_unique<MeRayMixedRenderer<float, CreatedFacets<float>>>(o);
}

std::unique_ptr<Renderer> MakeEmeRayMixedRenderer(const RendererOptions& o) {
  if (o.precision == Precision::kDouble)
    return std::make_unique<MeRayMixedRenderer<double, RecomputedFacets<double>>>(o);
  return std::make_unique<MeRayMixedRenderer<float, RecomputedFacets<float>>>(o);
}

}  // namespace tetcast
