// A frame divided by groups of visible faces: every run goes to the process that owns its pixel
// (pixel_owners.h), which composites the runs of its pixels with the family's run compositor.
//
// The compositor orders a pixel's runs by their start depths, so the order they arrive in matters
// only where two runs start at the same depth (its sort is not stable). The owner still adds them
// in the one-process order, increasing item and within an item as made, so that even such ties
// resolve as in one process and the pixels are bit-identical to the one-process frame's. That
// order holds because every process takes its items in increasing order (work_queue.h) and an item
// is rendered by one process only.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <vector>

#include "distributed/process_part.h"
#include "core/image.h"

namespace tetcast::distributed {

struct RunExchange {
  uint64_t bytes_sent = 0;     // to the other processes
  uint64_t runs_sent = 0;      // to the other processes
  uint64_t runs_received = 0;  // from every process, this one included
  uint64_t spilled_pixels = 0;  // owned pixels with several runs (the compositor's count)
  std::size_t compositor_bytes = 0;
};

// Collective. Sends runs_by_owner[r] to process r and composites what arrives into `image`
// (sized to the frame, holding no runs yet); frees the runs sent.
RunExchange ExchangeAndCompositeRuns(MPI_Comm comm, std::vector<std::vector<SentRun>>& runs_by_owner,
                                     double termination_opacity, Image& image);

// Bytes counts in one MPI call are ints: the chunks sent at once must stay below 2 GiB.
int CheckedCount(uint64_t bytes, const char* what);

}  // namespace tetcast::distributed
