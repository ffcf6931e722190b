// How the processes of a distributed frame get its work items (scene key work_split.balance).
//
// Static: process r of P takes items r, r + P, r + 2P, ... (equal counts, round robin), with no
// communication. Dynamic: a process takes the next item from a counter on rank 0 when it is done
// with its last, by an atomic fetch-and-add on an MPI window (one-sided: rank 0 need not answer,
// and goes on rendering its own items meanwhile). Items therefore reach every process in
// increasing order, whichever the balance, which the run exchange relies on (run_exchange.h).
#pragma once

#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <optional>

#include "scene/scene.h"

namespace tetcast::distributed {

class WorkQueue {
 public:
  // Collective over `comm`: the dynamic counter's window is made here.
  WorkQueue(MPI_Comm comm, WorkBalance balance);
  // Collective: frees the window.
  ~WorkQueue();
  WorkQueue(const WorkQueue&) = delete;
  WorkQueue& operator=(const WorkQueue&) = delete;

  // The frame has `items` items (the same count on every process). Local.
  void Begin(std::size_t items);
  // The next item for this process, or nothing. Local (dynamic: one fetch-and-add on rank 0).
  std::optional<std::size_t> Next();

  WorkBalance Balance() const { return balance_; }
  // Requests sent to the counter on another process (dynamic, ranks other than 0), and their bytes.
  uint64_t Requests() const { return requests_; }
  uint64_t BytesSent() const { return requests_ * sizeof(int64_t); }

 private:
  MPI_Comm comm_;
  WorkBalance balance_;
  int rank_ = 0, size_ = 1;
  std::size_t items_ = 0, next_static_ = 0;
  bool begun_ = false;
  MPI_Win window_ = MPI_WIN_NULL;
  int64_t* counter_ = nullptr;  // rank 0's counter (dynamic)
  uint64_t requests_ = 0;
};

}  // namespace tetcast::distributed
