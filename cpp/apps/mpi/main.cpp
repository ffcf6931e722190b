// tetcast-mpi: one frame of the VF family rendered by the processes of an MPI job
// (docs/cluster.md). `tetcast-mpi render` takes the arguments of `tetcast render` and --timeout;
// the division is the scene's work_split (mode: visible-faces or image-tiles, the mesh replicated
// on each process, balance static or dynamic; or mesh-parts, --mesh naming the directory that
// `tetcast mesh partition` wrote, each process loading its own part only). Rank 0 writes the image and the metrics, which add per-rank times, bytes
// sent and memory. Exit codes as tetcast's: 0 success, 1 unexpected failure, 2 bad input, 3 refused.
//
// Launched by `mpirun -np P` or `srun` under SLURM. Every process runs one thread.
#include <mpi.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>

#include "core/atomic_file.h"
#include "core/error.h"
#include "distributed/distributed_frame.h"
#include "distributed/failure.h"
#include "io/image_io.h"
#include "io/mesh_io.h"
#include "measure/metrics.h"
#include "measure/process_memory.h"
#include "measure/stopwatch.h"
#include "partition/partition_dir.h"
#include "render/frame/memory_estimate.h"
#include "render/frame/registry.h"
#include "render_args.h"

namespace tetcast::cli {
namespace {

using distributed::InjectedFault;

// The renderers that divide a frame between processes.
bool Divisible(const std::string& algorithm) {
  return algorithm == "vfray" || algorithm == "evfray" || algorithm == "evfray-fast";
}

// TETCAST_MPI_FAIL_RANK=R (throw), R:kill (SIGKILL) or R:hang (sleeps for ever) on rank R at its
// first item: the fault tests.
InjectedFault FaultFor(int rank) {
  const char* v = std::getenv("TETCAST_MPI_FAIL_RANK");
  if (!v || !*v) return InjectedFault::kNone;
  const std::string s = v;
  const std::size_t colon = s.find(':');
  if (std::atoi(s.substr(0, colon).c_str()) != rank) return InjectedFault::kNone;
  const std::string how = colon == std::string::npos ? "" : s.substr(colon + 1);
  return how == "kill" ? InjectedFault::kKill : how == "hang" ? InjectedFault::kHang : InjectedFault::kThrow;
}

// The mesh a process holds, in bytes: vertices and tets, and a part's global ids and interfaces.
std::size_t MeshBytes(const Mesh& mesh, const MeshPart* part) {
  std::size_t bytes = mesh.VertexBytes() + mesh.TetBytes() + mesh.HexBytes();
  if (part)
    bytes += (part->global_vertices.size() + part->global_tets.size()) * sizeof(uint32_t) +
             part->interfaces.size() * sizeof(InterfaceFace);
  return bytes;
}

int Run(const RenderArgs& a, double timeout_s, int rank, int size) {
  const bool talk = !a.quiet && rank == 0;
  // Phase 1, alone: the scene and what tetcast-mpi accepts.
  std::unique_ptr<Scene> scene;
  PartitionManifest manifest;
  bool mesh_parts = false;
  std::string message;
  int code = 0;
  try {
    if (!(timeout_s > 0)) throw InputError("--timeout", "", "must be a positive number of seconds");
    // A partitioned mesh (a directory, or its manifest) takes the scene of the mesh it came from.
    std::error_code ec;
    const bool partitioned = std::filesystem::is_directory(a.mesh, ec) ||
                             std::filesystem::path(a.mesh).filename() == "manifest.json";
    RenderArgs scene_args = a;
    if (partitioned) {
      manifest = ReadPartitionManifest(a.mesh);
      scene_args.mesh = manifest.source;
    }
    scene = std::make_unique<Scene>(LoadRenderScene(scene_args));
    mesh_parts = scene->work_split == WorkSplit::kMeshParts;
    if (partitioned && !mesh_parts)
      throw RefusedError(a.mesh + " is a partitioned mesh: render it with --set work_split.mode=mesh-parts");
    if (!Divisible(a.algorithm))
      throw RefusedError("--algorithm " + a.algorithm +
                         ": tetcast-mpi divides the frames of vfray, evfray and evfray-fast only");
    if (scene->threads != 1)
      throw RefusedError("threads = " + std::to_string(scene->threads) +
                         ": tetcast-mpi runs one thread per process; start more processes instead");
    if (scene->face_subset > 0)
      throw RefusedError("visible_face_subset: the cache study's subset is a one-process experiment");
    if (mesh_parts) {
      // Every process reads the manifest (small), none the whole mesh.
      if (!partitioned) manifest = ReadPartitionManifest(a.mesh);  // says how to write one
      if (manifest.parts.size() != static_cast<std::size_t>(size))
        throw RefusedError(manifest.path + ": the mesh is divided into " + std::to_string(manifest.parts.size()) +
                           " parts, but the job has " + std::to_string(size) + " processes: start " +
                           std::to_string(manifest.parts.size()) + " processes, or partition the mesh with --parts " +
                           std::to_string(size));
    }
  } catch (...) {
    code = distributed::ExitCodeOf(std::current_exception(), message);
  }
  if (const int worst = distributed::AgreeOnFailure(MPI_COMM_WORLD, code, message).worst) return worst;

  // With mesh-parts every item of a process's part is its own: a queue of this process alone.
  distributed::WorkQueue queue(mesh_parts ? MPI_COMM_SELF : MPI_COMM_WORLD,
                               mesh_parts ? WorkBalance::kStatic : scene->work_balance);  // collective
  const distributed::PixelOwners owners(TileGrid{scene->width, scene->height, scene->tile_size}, size);
  distributed::ProcessPart part(queue, owners, rank, size, FaultFor(rank),
                                mesh_parts ? distributed::PartScope::kOwnMesh : distributed::PartScope::kSharedFrame);

  // Phase 2, alone: mesh, renderer, frame input, the memory check.
  RunRecord run;
  run.algorithm = a.algorithm;
  run.mesh_file = a.mesh;
  run.scene = scene.get();
  std::unique_ptr<Mesh> mesh;
  std::unique_ptr<Renderer> renderer;
  std::unique_ptr<Integrator> integrator;
  std::unique_ptr<FrameInput> frame;
  std::unique_ptr<Image> image;
  std::size_t estimate_bytes = 0, memory_limit = 0, mesh_bytes = 0;
  try {
    Stopwatch load_clock;
    if (mesh_parts) {
      const std::string file = manifest.PartPath(static_cast<std::size_t>(rank));
      try {
        MeshPart mine = LoadPartOfManifest(manifest, static_cast<std::size_t>(rank));
        mesh = std::make_unique<Mesh>(std::move(mine.mesh));
        mine.mesh = Mesh{};
        mesh_bytes = MeshBytes(*mesh, &mine);
      } catch (const InputError& e) {
        throw InputError(file, "", std::string("rank ") + std::to_string(rank) + " could not load its part: " + e.what());
      }
    } else {
      try {
        mesh = std::make_unique<Mesh>(LoadMesh(a.mesh));
      } catch (const InputError& e) {
        throw InputError(a.mesh, "", std::string("rank ") + std::to_string(rank) + " could not load it: " + e.what());
      }
      mesh_bytes = MeshBytes(*mesh, nullptr);
    }
    run.times.load = load_clock.Seconds();
    run.mesh = mesh.get();
    run.memory.peak_rss_load = PeakRssBytes();
    if (mesh->NumHexes() > 0)
      throw RefusedError(a.mesh + ": meshes with hexahedra are not divided between processes yet");
    if (talk)
      std::fprintf(stderr, "tetcast-mpi render: %s on %s (%zu tets%s), scene %s, %dx%d, %d processes, %s %s\n",
                   a.algorithm.c_str(), a.mesh.c_str(), mesh->NumTets(), mesh_parts ? " in rank 0's part" : "",
                   scene->name.c_str(), scene->width,
                   scene->height, size, ToString(scene->work_split).c_str(),
                   mesh_parts ? "(no balance)" : ToString(scene->work_balance).c_str());
    RendererOptions options = RendererOptions::FromScene(*scene);
    options.part = &part;
    // A part's visible faces in groups, as in a shared frame of groups of visible faces.
    if (mesh_parts) options.work_split = WorkSplit::kVisibleFaces;
    renderer = MakeRenderer(a.algorithm, options);
    integrator = MakeIntegrator(scene->integrator, scene->tf, scene->source);
    run.integrator_bytes = integrator->Bytes();
    run.memory.rss_reset_supported = ResetPeakRss();
    Stopwatch prep_clock;
    renderer->Prepare(*mesh);
    run.times.preprocess = prep_clock.Seconds();
    run.memory.peak_rss_preprocess = PeakRssBytes();
    // A part's frame is set up from the whole mesh's facts (view, scalar range, length unit).
    frame = std::make_unique<FrameInput>(mesh_parts ? MakeFrameInput(*scene, manifest.facts, *integrator)
                                                    : MakeFrameInput(*scene, *mesh, *integrator));
    memory_limit = a.memory_limit.empty() ? DefaultMemoryLimit() : ParseByteSize(a.memory_limit, "--memory-limit");
    // Every process holds a whole renderer's frame structures (the mesh is replicated).
    const MemoryEstimate estimate = EstimateFrameMemory(a.algorithm, RendererOptions::FromScene(*scene),
                                                        renderer->Memory(), *mesh, frame->view, !a.npy.empty(),
                                                        !a.image.empty());
    CheckMemoryLimit(a.algorithm, estimate, memory_limit);
    estimate_bytes = estimate.Total();
    image = std::make_unique<Image>(frame->view.width, frame->view.height);
    run.memory.framebuffer = image->Bytes();
  } catch (...) {
    code = distributed::ExitCodeOf(std::current_exception(), message);
  }
  if (const int worst =
          distributed::AgreeOnFailure(MPI_COMM_WORLD, code, message, timeout_s, "loading and preparing its mesh").worst)
    return worst;
  if (rank == 0) run.mesh_sha256 = mesh_parts ? manifest.source_sha256 : MeshSha256(a.mesh, *mesh);

  ResetPeakRss();
  const distributed::DistributedFrame f =
      distributed::RenderDistributedFrame(MPI_COMM_WORLD, *renderer, part, queue, owners, *frame, *image,
                                          {timeout_s, mesh_bytes});
  if (f.error_code) return f.error_code;  // every process stops; the failing ones said why
  if (rank != 0) return 0;

  run.times.frame = f.frame_s;
  run.memory.peak_rss_frame = PeakRssBytes();
  run.ledger = &renderer->Memory();
  run.stats = &f.stats;
  try {  // rank 0 alone from here: the others are done
    if (!a.image.empty()) WritePng(*image, scene->background, scene->quantize, a.image);
    if (!a.npy.empty()) WriteNpy(*image, scene->background, a.npy);
    if (!a.metrics.empty()) {
      auto metrics = MetricsJson(run);
      metrics["program"] = "tetcast-mpi";
      metrics["memory_estimate_bytes"] = estimate_bytes;  // of one process
      metrics["memory_limit_bytes"] = memory_limit;
      // With mesh-parts every process renders its own part whole: the balance does not apply.
      metrics["distributed"] = distributed::DistributedJson(f, ToString(scene->work_split),
                                                            mesh_parts ? "none" : ToString(scene->work_balance));
      if (mesh_parts) {  // the mesh rendered is the whole one, not rank 0's part
        metrics["mesh"]["vertices"] = manifest.vertices;
        metrics["mesh"]["tets"] = manifest.tets;
      }
      if (mesh_parts)
        metrics["distributed"]["partition"] = {{"manifest", manifest.path},
                                               {"source", manifest.source},
                                               {"source_sha256", manifest.source_sha256},
                                               {"tets", manifest.tets},
                                               {"vertices", manifest.vertices},
                                               {"interface_faces", manifest.interface_faces},
                                               {"partitioner", manifest.partitioner}};
      WriteTextAtomically(a.metrics, metrics.dump(2) + "\n");
    }
  } catch (...) {
    const int failed = distributed::ExitCodeOf(std::current_exception(), message);
    std::fprintf(stderr, "tetcast-mpi: %s\n", message.c_str());
    return failed;
  }
  if (talk)
    std::fprintf(stderr, "tetcast-mpi render: frame %.3f s on %d processes, %llu steps\n", f.frame_s, size,
                 static_cast<unsigned long long>(f.stats.face_crossings));
  return 0;
}

}  // namespace
}  // namespace tetcast::cli

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  CLI::App app{"tetcast-mpi: a frame of the VF family divided between the processes of an MPI job"};
  app.require_subcommand(1);
  tetcast::cli::RenderArgs args;
  auto* render = app.add_subcommand("render", "Render one frame, divided by the scene's work_split");
  tetcast::cli::AddRenderOptions(*render, args);
  double timeout_s = 600;
  render->add_option("--timeout", timeout_s,
                     "Seconds a process waits for the others at the end of loading and of rendering; past it the "
                     "job ends with an error naming the processes that did not arrive, and no image (default 600)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Every process parses the same command line: rank 0 alone prints.
    const int code = rank == 0 ? app.exit(e) : e.get_exit_code();
    MPI_Finalize();
    return code == 0 ? 0 : 2;
  }
  int code = 0;
  try {
    code = tetcast::cli::Run(args, timeout_s, rank, size);
  } catch (...) {
    // Past the agreements (in the exchange or writing the image): the other processes may be
    // waiting in a collective, so the job ends here.
    std::string message;
    code = tetcast::distributed::ExitCodeOf(std::current_exception(), message);
    std::fprintf(stderr, "tetcast-mpi: rank %d of %d: %s; aborting the job, no image written\n", rank, size,
                 message.c_str());
    MPI_Abort(MPI_COMM_WORLD, code);
  }
  MPI_Finalize();
  return code;
}
