#include "distributed/distributed_frame.h"

#include <algorithm>
#include <stdexcept>

#include "distributed/failure.h"
#include "distributed/run_exchange.h"
#include "distributed/tile_gather.h"
#include "measure/metrics.h"
#include "measure/process_memory.h"
#include "measure/stopwatch.h"

namespace tetcast::distributed {
namespace {

FrameStats StatsFromJson(const nlohmann::json& j) {
  FrameStats s;
  s.rays = j.at("rays"), s.face_crossings = j.at("face_crossings"), s.boundary_entries = j.at("boundary_entries");
  s.reentries = j.at("reentries"), s.rays_lost = j.at("rays_lost"), s.early_terminations = j.at("early_terminations");
  for (const auto& [k, v] : j.at("degenerate").items()) s.degenerate[k] = v;
  for (const auto& [k, v] : j.at("counters").items()) s.counters[k] = v;
  return s;
}

// Gathers each process's text on rank 0.
std::vector<std::string> GatherText(MPI_Comm comm, const std::string& text) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const int n = CheckedCount(text.size(), "report gather");
  std::vector<int> counts(rank == 0 ? size : 0), offsets(rank == 0 ? size : 0);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  std::string all;
  if (rank == 0) {
    uint64_t total = 0;
    for (int r = 0; r < size; ++r) offsets[r] = CheckedCount(total, "report gather"), total += counts[r];
    all.resize(total);
  }
  MPI_Gatherv(text.data(), n, MPI_CHAR, all.data(), counts.data(), offsets.data(), MPI_CHAR, 0, comm);
  std::vector<std::string> out;
  for (int r = 0; rank == 0 && r < size; ++r) out.push_back(all.substr(offsets[r], counts[r]));
  return out;
}

}  // namespace

nlohmann::json RankReport::ToJson() const {
  return {{"rank", rank},
          {"busy_s", render_s},
          {"items_s", items_s},
          {"queue_s", queue_s},
          {"idle_s", wait_s},
          {"exchange_s", exchange_s},
          {"items", items},
          {"runs_made", runs_made},
          {"runs_sent", runs_sent},
          {"runs_received", runs_received},
          {"bytes_sent", bytes_sent},
          {"peak_rss_bytes", peak_rss},
          {"frame_bytes", frame_bytes},
          {"mesh_bytes", mesh_bytes},
          {"item_ids", item_ids},
          {"item_seconds", item_seconds}};
}

DistributedFrame RenderDistributedFrame(MPI_Comm comm, Renderer& renderer, ProcessPart& part, const WorkQueue& queue,
                                        const PixelOwners& owners, const FrameInput& frame, Image& image,
                                        const DistributedFrameOptions& options) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  DistributedFrame out;
  RankReport me;
  me.rank = rank;
  me.mesh_bytes = options.mesh_bytes;
  const bool own_mesh = part.Scope() == PartScope::kOwnMesh;
  FrameStats stats;

  MPI_Barrier(comm);  // a common start: the frame's time is from here
  Stopwatch frame_clock;
  int code = 0;
  try {
    renderer.Render(frame, image, stats);
    if (!part.Begun())
      throw std::logic_error(renderer.Name() + " rendered without dividing its frame (RendererOptions::part unused)");
  } catch (...) {
    code = ExitCodeOf(std::current_exception(), out.error);
  }
  me.render_s = frame_clock.Seconds();
  // The agreement (the idle time of all but the slowest process): did any fail, and which.
  const Agreement agreed = AgreeOnFailure(comm, code, out.error, options.timeout_s, "its share of the frame");
  me.wait_s = frame_clock.Seconds() - me.render_s;
  out.failed_ranks = agreed.failed;
  out.error_code = agreed.worst;
  if (out.error_code) return out;
  // Every process of a shared frame must have seen the same items (the set-up is deterministic; a
  // difference is a bug). The parts of a mesh have their own.
  uint64_t items[2] = {part.Items(), ~static_cast<uint64_t>(part.Items())}, most[2];
  MPI_Allreduce(items, most, 2, MPI_UINT64_T, MPI_MAX, comm);
  if (!own_mesh && most[0] != ~most[1])
    throw std::logic_error("the processes' frames have different numbers of work items");

  const double exchange_start = frame_clock.Seconds();
  me.runs_made = part.RunsMade();
  std::vector<uint32_t> finished;
  const TileGrid& grid = owners.Grid();
  if (part.Kind() == WorkItemKind::kVisibleFaceGroups) {
    // The renderer composited nothing (its runs went to the part), so `image` takes the owned pixels.
    const RunExchange x = ExchangeAndCompositeRuns(comm, part.RunsByOwner(), frame.scene.termination_opacity, image);
    me.runs_sent = x.runs_sent, me.runs_received = x.runs_received, me.bytes_sent += x.bytes_sent;
    stats.counters["spilled_pixels"] += x.spilled_pixels;
    me.frame_bytes += x.compositor_bytes;
    for (std::size_t t = 0; t < grid.NumTiles(); ++t)
      if (owners.OfTile(t) == rank) finished.push_back(static_cast<uint32_t>(t));
    me.bytes_sent += GatherTiles(comm, grid, finished, image);
  } else {
    me.bytes_sent += GatherTiles(comm, grid, part.Rendered(), image);
  }
  me.exchange_s = frame_clock.Seconds() - exchange_start;
  out.frame_s = frame_clock.Seconds();

  me.items = part.Rendered().size();
  me.item_ids = part.Rendered();
  me.item_seconds = part.ItemSeconds();
  for (const double s : me.item_seconds) me.items_s += s;
  me.queue_s = part.QueueSeconds();
  me.bytes_sent += queue.BytesSent();
  me.peak_rss = PeakRssBytes();
  me.frame_bytes += renderer.Memory().TotalPeak();

  nlohmann::json report = me.ToJson();
  report["stats"] = StatsJson(stats);
  const std::vector<std::string> all = GatherText(comm, report.dump());
  for (const std::string& text : all) {
    const nlohmann::json j = nlohmann::json::parse(text);
    RankReport r;
    r.rank = j.at("rank"), r.render_s = j.at("busy_s"), r.items_s = j.at("items_s"), r.queue_s = j.at("queue_s");
    r.wait_s = j.at("idle_s"), r.exchange_s = j.at("exchange_s"), r.items = j.at("items");
    r.runs_made = j.at("runs_made"), r.runs_sent = j.at("runs_sent"), r.runs_received = j.at("runs_received");
    r.bytes_sent = j.at("bytes_sent"), r.peak_rss = j.at("peak_rss_bytes"), r.frame_bytes = j.at("frame_bytes");
    r.mesh_bytes = j.at("mesh_bytes");
    r.item_ids = j.at("item_ids").get<std::vector<uint32_t>>();
    r.item_seconds = j.at("item_seconds").get<std::vector<double>>();
    out.ranks.push_back(std::move(r));
    out.stats.Merge(StatsFromJson(j.at("stats")));
  }
  // Summed, but for what every process computes alike (its visible faces, in a shared frame: the
  // set-up is replicated; the parts of a mesh have their own) and the peaks, of which the largest
  // is kept.
  for (auto& [key, value] : out.stats.counters) {
    if (key == "visible_faces" && !own_mesh) value /= static_cast<uint64_t>(size);
    if (key.find("peak") == std::string::npos) continue;
    value = 0;
    for (const std::string& text : all) {
      const nlohmann::json counters = nlohmann::json::parse(text).at("stats").at("counters");
      if (counters.contains(key)) value = std::max<uint64_t>(value, counters.at(key).get<uint64_t>());
    }
  }
  return out;
}

nlohmann::json DistributedJson(const DistributedFrame& f, const std::string& mode, const std::string& balance) {
  double busy_max = 0, busy_sum = 0, idle_sum = 0;
  uint64_t bytes = 0;
  std::size_t rss_max = 0, mesh_max = 0, mesh_total = 0;
  nlohmann::json ranks = nlohmann::json::array();
  for (const RankReport& r : f.ranks) {
    busy_max = std::max(busy_max, r.render_s);
    busy_sum += r.render_s;
    idle_sum += r.wait_s;
    bytes += r.bytes_sent;
    rss_max = std::max(rss_max, r.peak_rss);
    mesh_max = std::max(mesh_max, r.mesh_bytes);
    mesh_total += r.mesh_bytes;
    ranks.push_back(r.ToJson());
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, f.ranks.size()));
  const double busy_mean = busy_sum / n;
  return {{"processes", f.ranks.size()},
          {"mode", mode},
          {"balance", balance},
          {"load_imbalance", busy_mean > 0 ? busy_max / busy_mean : 1.0},
          {"busy_s_max", busy_max},
          {"busy_s_mean", busy_mean},
          {"idle_s_total", idle_sum},
          {"bytes_sent_total", bytes},
          {"peak_rss_bytes_max", rss_max},
          {"mesh_bytes_max", mesh_max},
          {"mesh_bytes_total", mesh_total},
          {"ranks", ranks}};
}

}  // namespace tetcast::distributed
