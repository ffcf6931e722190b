// This process's share of a distributed frame (render/frame/frame_part.h): the items its work
// queue hands it, the time each took, and, for groups of visible faces, every run it made, binned
// by the process that owns the run's pixel.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "distributed/pixel_owners.h"
#include "distributed/work_queue.h"
#include "measure/stopwatch.h"
#include "render/frame/frame_part.h"

namespace tetcast::distributed {

// A run on its way to its pixel's owner: the item that made it (the owner composites runs in item
// order, as one process would have made them), the pixel, and the run as the compositor keeps it.
struct SentRun {
  uint32_t item;
  uint32_t pixel;
  float z0;
  Pixel colour;
};
static_assert(sizeof(SentRun) == 28, "SentRun travels as bytes");

// A fault the tests inject on one rank when its first item is handed out (TETCAST_MPI_FAIL_RANK):
// an exception, SIGKILL, or a hang (sleeping for ever, as a deadlocked process would wait).
enum class InjectedFault { kNone, kThrow, kKill, kHang };

// What the part's items are items of.
enum class PartScope {
  kSharedFrame,  // the image-space divisions: the frame's items, shared between the processes
  kOwnMesh,      // mesh-parts: every item of this process's own part of the mesh is its own
};

class ProcessPart final : public FramePart {
 public:
  ProcessPart(WorkQueue& queue, const PixelOwners& owners, int rank, int processes,
              InjectedFault fault = InjectedFault::kNone, PartScope scope = PartScope::kSharedFrame);

  // Refuses (RefusedError) a shared frame with fewer items than processes (a part of the mesh may
  // have any number of visible faces).
  void Begin(WorkItemKind kind, std::size_t items) override;
  std::optional<std::size_t> Next() override;
  void AddRun(std::size_t p, float z0, const Pixel& run) override;

  bool Begun() const { return begun_; }
  PartScope Scope() const { return scope_; }
  WorkItemKind Kind() const { return kind_; }
  std::size_t Items() const { return items_; }
  // The items this process rendered, in the order it rendered them, and each one's seconds.
  const std::vector<uint32_t>& Rendered() const { return rendered_; }
  const std::vector<double>& ItemSeconds() const { return seconds_; }
  // Seconds spent asking the queue for items.
  double QueueSeconds() const { return queue_seconds_; }
  // Runs by owning process (groups of visible faces only), in the order they were made.
  std::vector<std::vector<SentRun>>& RunsByOwner() { return runs_; }
  uint64_t RunsMade() const { return runs_made_; }

 private:
  WorkQueue& queue_;
  const PixelOwners& owners_;
  int rank_, processes_;
  InjectedFault fault_;
  PartScope scope_;
  bool begun_ = false;
  WorkItemKind kind_ = WorkItemKind::kVisibleFaceGroups;
  std::size_t items_ = 0;
  std::optional<std::size_t> current_;
  Stopwatch clock_;
  double item_start_ = 0, queue_seconds_ = 0;
  std::vector<uint32_t> rendered_;
  std::vector<double> seconds_;
  std::vector<std::vector<SentRun>> runs_;
  uint64_t runs_made_ = 0;
};

}  // namespace tetcast::distributed
