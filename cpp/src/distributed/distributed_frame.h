// One frame rendered by every process of an MPI communicator, the mesh replicated on each: the
// image-space divisions of the VF family (groups of visible faces, or image tiles; docs/cluster.md).
//
// Every process renders its items with the family's own renderer (given its ProcessPart as
// RendererOptions::part). With groups of visible faces the runs then go to their pixels' owners,
// which composite them (run_exchange.h); with image tiles each process composited its own tiles.
// The finished tiles are gathered on rank 0 (tile_gather.h), whose image is then the one-process
// image, bit for bit.
//
// Failures inside the renderer (on any rank, for any reason) are agreed on after it: Render makes
// no collective call, so every process reaches the agreement, and all then end the frame with the
// error and no image. A failure after that point, inside the collectives, has to abort the job.
#pragma once

#include <mpi.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "distributed/process_part.h"
#include "measure/frame_stats.h"
#include "render/frame/renderer.h"

namespace tetcast::distributed {

// What one process measured of the frame.
struct RankReport {
  int rank = 0;
  double render_s = 0;    // in Render: the replicated set-up and this process's items (busy)
  double items_s = 0;     // of which in its items
  double queue_s = 0;     // of which asking for items
  double wait_s = 0;      // after Render, waiting for the slowest process (idle)
  double exchange_s = 0;  // exchanging runs, compositing owned pixels, gathering the image
  uint64_t items = 0;
  uint64_t runs_made = 0, runs_sent = 0, runs_received = 0;
  uint64_t bytes_sent = 0;  // to other processes: runs, finished tiles and item requests
  std::size_t peak_rss = 0, frame_bytes = 0;  // the process's peak RSS; its renderer's ledger total
  std::size_t mesh_bytes = 0;  // the mesh it holds (the whole mesh, or its part): vertices, tets, part ids
  std::vector<uint32_t> item_ids;      // the items it rendered, in order
  std::vector<double> item_seconds;    // and each one's seconds
  nlohmann::json ToJson() const;
};

struct DistributedFrame {
  int error_code = 0;          // the worst exit code of any process (0: the frame succeeded)
  std::vector<int> failed_ranks;
  std::string error;           // this process's own message, if it failed
  double frame_s = 0;          // on rank 0: from the common start to the image complete
  std::vector<RankReport> ranks;  // on rank 0: every process's report
  FrameStats stats;            // on rank 0: the processes' counts summed
};

struct DistributedFrameOptions {
  // The longest a process waits after its items for the others to finish theirs (AwaitEveryProcess).
  double timeout_s = 600;
  std::size_t mesh_bytes = 0;  // this process's, for its report
};

// Collective over `comm`. `renderer` was made with `part` as RendererOptions::part and prepared;
// `image` is sized to the view and cleared. On success rank 0's image is the frame. With a part
// of scope kOwnMesh (mesh-parts) every process rendered the visible faces of its own part of the
// mesh; the runs are exchanged and composited as for groups of visible faces.
DistributedFrame RenderDistributedFrame(MPI_Comm comm, Renderer& renderer, ProcessPart& part, const WorkQueue& queue,
                                        const PixelOwners& owners, const FrameInput& frame, Image& image,
                                        const DistributedFrameOptions& options = {});

// The distributed part of the metrics: per-rank numbers, load imbalance (max over mean busy time),
// idle time and bytes sent.
nlohmann::json DistributedJson(const DistributedFrame& f, const std::string& mode, const std::string& balance);

}  // namespace tetcast::distributed
