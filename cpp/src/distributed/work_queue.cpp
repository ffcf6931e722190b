#include "distributed/work_queue.h"

#include <stdexcept>

namespace tetcast::distributed {

WorkQueue::WorkQueue(MPI_Comm comm, WorkBalance balance) : comm_(comm), balance_(balance) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &size_);
  if (balance_ != WorkBalance::kDynamic) return;
  // MPI_Win_allocate rather than a window on our own memory: on one node Open MPI then places the
  // counter in shared memory and the fetch-and-add is a processor atomic.
  MPI_Win_allocate(rank_ == 0 ? sizeof(int64_t) : 0, sizeof(int64_t), MPI_INFO_NULL, comm_, &counter_, &window_);
  if (rank_ == 0) *counter_ = 0;
  MPI_Barrier(comm_);  // nobody takes an item before the counter is zero
  MPI_Win_lock_all(0, window_);
}

WorkQueue::~WorkQueue() {
  if (window_ == MPI_WIN_NULL) return;
  MPI_Win_unlock_all(window_);
  MPI_Win_free(&window_);
}

void WorkQueue::Begin(std::size_t items) {
  if (begun_) throw std::logic_error("WorkQueue: one frame per queue (the dynamic counter is not reset)");
  begun_ = true;
  items_ = items;
  next_static_ = static_cast<std::size_t>(rank_);
}

std::optional<std::size_t> WorkQueue::Next() {
  if (balance_ == WorkBalance::kStatic) {
    if (next_static_ >= items_) return std::nullopt;
    const std::size_t item = next_static_;
    next_static_ += static_cast<std::size_t>(size_);
    return item;
  }
  const int64_t one = 1;
  int64_t taken = 0;
  MPI_Fetch_and_op(&one, &taken, MPI_INT64_T, 0, 0, MPI_SUM, window_);
  MPI_Win_flush(0, window_);
  if (rank_ != 0) ++requests_;
  if (taken < 0 || static_cast<std::size_t>(taken) >= items_) return std::nullopt;
  return static_cast<std::size_t>(taken);
}

}  // namespace tetcast::distributed
