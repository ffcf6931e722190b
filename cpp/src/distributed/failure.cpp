#include "distributed/failure.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>

#include "core/error.h"
#include "measure/stopwatch.h"

namespace tetcast::distributed {

int ExitCodeOf(const std::exception_ptr& e, std::string& message) {
  try {
    std::rethrow_exception(e);
  } catch (const InputError& x) {
    message = std::string("error: ") + x.what();
    return 2;
  } catch (const RefusedError& x) {
    message = std::string("refused: ") + x.what();
    return 3;
  } catch (const std::exception& x) {
    message = std::string("internal error: ") + x.what();
    return 1;
  }
}

void AwaitEveryProcess(MPI_Comm comm, double timeout_s, const std::string& phase) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  if (size == 1) return;
  // Point-to-point notes of arrival (each process to rank 0, rank 0 to each), so that on a timeout
  // rank 0 knows who is missing and the others know whether rank 0 is; a non-blocking barrier
  // says when everyone is here. Tags of their own: the frame's other traffic is collective or
  // one-sided, which never matches them.
  constexpr int kArrivedTag = 7301, kVerdictTag = 7302;
  constexpr std::size_t kVerdictBytes = 1024;
  const int note = 1;
  std::vector<int> arrived(static_cast<std::size_t>(size), 0);
  std::vector<MPI_Request> notes;  // rank 0: receives 0..size-2, then sends; others: send, receive
  std::array<char, kVerdictBytes> verdict{};
  MPI_Request verdict_request = MPI_REQUEST_NULL;
  if (rank == 0) {
    notes.resize(static_cast<std::size_t>(2 * (size - 1)));
    for (int r = 1; r < size; ++r) {
      MPI_Irecv(&arrived[r], 1, MPI_INT, r, kArrivedTag, comm, &notes[r - 1]);
      MPI_Isend(&note, 1, MPI_INT, r, kArrivedTag, comm, &notes[size - 1 + r - 1]);
    }
  } else {
    notes.resize(2);
    MPI_Isend(&note, 1, MPI_INT, 0, kArrivedTag, comm, &notes[0]);
    MPI_Irecv(&arrived[0], 1, MPI_INT, 0, kArrivedTag, comm, &notes[1]);
    MPI_Irecv(verdict.data(), static_cast<int>(kVerdictBytes), MPI_CHAR, 0, kVerdictTag, comm, &verdict_request);
  }
  MPI_Request barrier = MPI_REQUEST_NULL;
  MPI_Ibarrier(comm, &barrier);
  const Stopwatch clock;
  const std::string limit = std::to_string(static_cast<long>(timeout_s)) + " s";
  for (;;) {
    int done = 0;
    MPI_Test(&barrier, &done, MPI_STATUS_IGNORE);
    if (done) break;
    if (rank != 0) {
      int told = 0;
      MPI_Test(&verdict_request, &told, MPI_STATUS_IGNORE);
      if (told) {
        std::fprintf(stderr, "tetcast-mpi: rank %d of %d: %s\n", rank, size, verdict.data());
        std::fflush(stderr);
        MPI_Abort(comm, 1);
      }
    }
    if (clock.Seconds() > timeout_s) {
      if (rank == 0) {
        std::vector<MPI_Request> from(notes.begin(), notes.begin() + (size - 1));
        std::string missing;
        int count = 0;
        for (int r = 1; r < size; ++r) {
          int got = 0;
          MPI_Test(&from[r - 1], &got, MPI_STATUS_IGNORE);
          if (!got) missing += (missing.empty() ? "" : ", ") + std::to_string(r), ++count;
        }
        const std::string text = std::to_string(count) + " of " + std::to_string(size) + " processes (rank " +
                                 missing + ") did not finish " + phase + " within the timeout of " + limit +
                                 " (--timeout); the frame is abandoned, no image written";
        std::snprintf(verdict.data(), kVerdictBytes, "%s", text.c_str());
        std::vector<MPI_Request> told(static_cast<std::size_t>(size - 1), MPI_REQUEST_NULL);
        for (int r = 1; r < size; ++r)
          MPI_Isend(verdict.data(), static_cast<int>(kVerdictBytes), MPI_CHAR, r, kVerdictTag, comm, &told[r - 1]);
        std::fprintf(stderr, "tetcast-mpi: rank 0 of %d: %s\n", size, verdict.data());
        std::fflush(stderr);
        usleep(500000);  // the processes that arrived print it with their rank before the abort ends them
        MPI_Abort(comm, 1);
      }
      int zero_arrived = 0;
      MPI_Test(&notes[1], &zero_arrived, MPI_STATUS_IGNORE);
      // Rank 0 decides when it is here; if it is not, or has not decided long after it should
      // have, this process does.
      if (!zero_arrived || clock.Seconds() > 2 * timeout_s + 10) {
        std::fprintf(stderr,
                     "tetcast-mpi: rank %d of %d: rank 0 did not finish %s within the timeout of %s (--timeout); "
                     "the frame is abandoned, no image written\n",
                     rank, size, phase.c_str(), limit.c_str());
        std::fflush(stderr);
        MPI_Abort(comm, 1);
      }
    }
    usleep(200);  // a fifth of a millisecond late at most, without taking a shared core from a process still at work
  }
  MPI_Waitall(static_cast<int>(notes.size()), notes.data(), MPI_STATUSES_IGNORE);
  if (rank != 0) {
    MPI_Cancel(&verdict_request);
    MPI_Wait(&verdict_request, MPI_STATUS_IGNORE);
  }
}

Agreement AgreeOnFailure(MPI_Comm comm, int code, const std::string& message, double timeout_s,
                         const std::string& phase) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  if (timeout_s > 0) AwaitEveryProcess(comm, timeout_s, phase);
  std::vector<int> codes(size);
  MPI_Allgather(&code, 1, MPI_INT, codes.data(), 1, MPI_INT, comm);
  Agreement a;
  for (int r = 0; r < size; ++r)
    if (codes[r]) a.failed.push_back(r), a.worst = std::max(a.worst, codes[r]);
  const bool everyone = static_cast<int>(a.failed.size()) == size;
  if (code && everyone && rank == 0) std::fprintf(stderr, "tetcast-mpi: %s\n", message.c_str());
  if (code && !everyone) std::fprintf(stderr, "tetcast-mpi: rank %d of %d: %s\n", rank, size, message.c_str());
  if (!a.failed.empty() && !everyone && rank == 0) {
    std::string ranks;
    for (const int r : a.failed) ranks += (ranks.empty() ? "" : ", ") + std::to_string(r);
    std::fprintf(stderr, "tetcast-mpi: %zu of %d processes failed (rank %s); no image written\n", a.failed.size(), size,
                 ranks.c_str());
  }
  return a;
}

}  // namespace tetcast::distributed
