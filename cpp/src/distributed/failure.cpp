#include "distributed/failure.h"

#include <algorithm>
#include <cstdio>

#include "core/error.h"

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

Agreement AgreeOnFailure(MPI_Comm comm, int code, const std::string& message) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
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
