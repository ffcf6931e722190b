#include "distributed/run_exchange.h"

#include <algorithm>
#include <climits>
#include <cstring>
#include <string>

#include "core/error.h"
#include "render/frame/run_compositor.h"

namespace tetcast::distributed {

int CheckedCount(uint64_t bytes, const char* what) {
  if (bytes > static_cast<uint64_t>(INT_MAX))
    throw RefusedError(std::string(what) + ": " + std::to_string(bytes) +
                       " bytes in one message, more than MPI's int counts allow; use more processes");
  return static_cast<int>(bytes);
}

RunExchange ExchangeAndCompositeRuns(MPI_Comm comm, std::vector<std::vector<SentRun>>& runs_by_owner,
                                     double termination_opacity, Image& image) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  RunExchange out;
  std::vector<int> send_counts(size), recv_counts(size), send_offsets(size), recv_offsets(size);
  uint64_t send_total = 0;
  for (int r = 0; r < size; ++r) {
    const uint64_t bytes = runs_by_owner[r].size() * sizeof(SentRun);
    send_counts[r] = CheckedCount(bytes, "run exchange");
    send_offsets[r] = CheckedCount(send_total, "run exchange");
    send_total += bytes;
    if (r != rank) out.bytes_sent += bytes, out.runs_sent += runs_by_owner[r].size();
  }
  CheckedCount(send_total, "run exchange");
  std::vector<SentRun> send(send_total / sizeof(SentRun));
  for (int r = 0; r < size; ++r) {
    std::copy(runs_by_owner[r].begin(), runs_by_owner[r].end(), send.begin() + send_offsets[r] / sizeof(SentRun));
    std::vector<SentRun>().swap(runs_by_owner[r]);
  }
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, comm);
  uint64_t recv_total = 0;
  for (int r = 0; r < size; ++r) {
    recv_offsets[r] = CheckedCount(recv_total, "run exchange");
    recv_total += static_cast<uint64_t>(recv_counts[r]);
  }
  CheckedCount(recv_total, "run exchange");
  std::vector<SentRun> received(recv_total / sizeof(SentRun));
  MPI_Alltoallv(send.data(), send_counts.data(), send_offsets.data(), MPI_BYTE, received.data(), recv_counts.data(),
                recv_offsets.data(), MPI_BYTE, comm);
  std::vector<SentRun>().swap(send);

  // Each process's runs arrive in its item order and no item comes from two processes, so a
  // stable sort by item gives the one-process order.
  std::stable_sort(received.begin(), received.end(),
                   [](const SentRun& a, const SentRun& b) { return a.item < b.item; });
  RunCompositor compositor;
  compositor.Reset(image.width(), image.height());
  for (const SentRun& run : received) compositor.AddKeptRun(image, run.pixel, run.z0, run.colour);
  compositor.Resolve(image, termination_opacity);
  out.runs_received = received.size();
  out.spilled_pixels = compositor.SpilledPixels();
  out.compositor_bytes = compositor.Bytes() + received.capacity() * sizeof(SentRun);
  return out;
}

}  // namespace tetcast::distributed
