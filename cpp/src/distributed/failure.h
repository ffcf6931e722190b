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

// Collective. Each process gives its code (0: fine) and message. A failure of every process (a
// problem of the input, the same everywhere) is printed once by rank 0; otherwise each failing
// process prints its own message with its rank, and rank 0 says which ranks failed.
Agreement AgreeOnFailure(MPI_Comm comm, int code, const std::string& message);

}  // namespace tetcast::distributed
