#include "distributed/process_part.h"

#include <unistd.h>

#include <csignal>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/error.h"

namespace tetcast::distributed {

ProcessPart::ProcessPart(WorkQueue& queue, const PixelOwners& owners, int rank, int processes, InjectedFault fault,
                         PartScope scope)
    : queue_(queue), owners_(owners), rank_(rank), processes_(processes), fault_(fault), scope_(scope),
      runs_(static_cast<std::size_t>(processes)) {}

void ProcessPart::Begin(WorkItemKind kind, std::size_t items) {
  if (begun_) throw std::logic_error("ProcessPart: Begin called twice in one frame");
  const char* what = kind == WorkItemKind::kImageTiles ? "image tiles" : "groups of visible faces";
  if (scope_ == PartScope::kSharedFrame && items < static_cast<std::size_t>(processes_))
    throw RefusedError(std::to_string(processes_) + " processes, but the frame has only " + std::to_string(items) +
                       " work items (" + what + "): use at most " + std::to_string(items) +
                       " processes, or a larger image or smaller tiles");
  if (items > std::numeric_limits<uint32_t>::max()) throw RefusedError("more than 2^32 work items in one frame");
  begun_ = true;
  kind_ = kind;
  items_ = items;
  queue_.Begin(items);
}

std::optional<std::size_t> ProcessPart::Next() {
  const double now = clock_.Seconds();
  if (current_) seconds_.push_back(now - item_start_);
  current_ = queue_.Next();
  item_start_ = clock_.Seconds();
  queue_seconds_ += item_start_ - now;
  if (current_) {
    if (fault_ == InjectedFault::kKill) std::raise(SIGKILL);
    while (fault_ == InjectedFault::kHang) sleep(1);
    if (fault_ == InjectedFault::kThrow)
      throw std::runtime_error("fault injected on rank " + std::to_string(rank_) + " (TETCAST_MPI_FAIL_RANK)");
    rendered_.push_back(static_cast<uint32_t>(*current_));
  }
  return current_;
}

void ProcessPart::AddRun(std::size_t p, float z0, const Pixel& run) {
  // Only reached through Next(): current_ is the item being rendered.
  runs_[static_cast<std::size_t>(owners_.OfPixel(p))].push_back(
      {static_cast<uint32_t>(*current_), static_cast<uint32_t>(p), z0, run});
  ++runs_made_;
}

}  // namespace tetcast::distributed
