// How the processes of a distributed frame end together when some fail. A phase that every
// process goes through alone (loading, preparing, rendering its items: no collective calls)
// ends in an agreement, so that all processes learn whether any failed and all stop with an
// error; only a failure inside a collective has to abort the job.
#pragma once

#include <mpi.h>

#include <exception>
#include <string>
#include <vector>

namespace tetcast::distributed {

// The exit code for an exception (tetcast's: 2 bad input, 3 refused, 1 anything else) and the
// message to print for it.
int ExitCodeOf(const std::exception_ptr& e, std::string& message);

struct Agreement {
  int worst = 0;             // the worst exit code (0: no process failed)
  std::vector<int> failed;   // the ranks that failed
};

// Waits, at most timeout_s seconds after this process arrives, for every process of `comm` to
// arrive here too (a barrier with a time limit; `phase` says what they were doing). A process that
// does not arrive in time (hung, deadlocked) ends the job: rank 0 names the ranks that did not
// arrive, tells the others, which print it with their own rank, and aborts the job (MPI_Abort:
// every process, the hung ones too, exits non-zero, before any image is written). If rank 0
// itself does not arrive, the first process to time out names it and aborts.
void AwaitEveryProcess(MPI_Comm comm, double timeout_s, const std::string& phase);

// Collective. Each process gives its code (0: fine) and message. A failure of every process (a
// problem of the input, the same everywhere) is printed once by rank 0; otherwise each failing
// process prints its own message with its rank, and rank 0 says which ranks failed.
// With timeout_s > 0, the processes first meet in AwaitEveryProcess (`phase`).
Agreement AgreeOnFailure(MPI_Comm comm, int code, const std::string& message, double timeout_s = 0,
                         const std::string& phase = "");

}  // namespace tetcast::distributed
