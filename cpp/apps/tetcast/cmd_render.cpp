// `tetcast render --mesh M --algorithm A [--scene S] --size N --image out.png [--metrics out.json]`
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.h"
#include "core/atomic_file.h"
#include "core/checksum.h"
#include "core/error.h"
#include "core/progress.h"
#include "io/image_io.h"
#include "io/mesh_io.h"
#include "measure/callgrind_region.h"
#include "measure/cpu_stopwatch.h"
#include "measure/metrics.h"
#include "measure/papi_counters.h"
#include "measure/process_memory.h"
#include "measure/stopwatch.h"
#include "render/frame/memory_estimate.h"
#include "render/frame/registry.h"

namespace tetcast::cli {
namespace {

struct RenderArgs {
  std::string mesh, algorithm, scene, scene_dir, image, npy, metrics, memory_limit;
  int size = 0, threads = 0;
  std::vector<std::string> overrides;
  bool quiet = false;
};

// The scene to use when none is given: the dataset's own (scene_dir/<mesh name>.yaml) if there is
// one, else scene_dir/default.yaml.
std::string DefaultSceneFor(const std::string& mesh, const std::string& dir) {
  const std::string own = dir + "/" + MeshName(mesh) + ".yaml";
  if (std::filesystem::exists(own)) return own;
  return dir + "/default.yaml";
}

int Run(const RenderArgs& a) {
  const std::string dir = a.scene_dir.empty() ? DefaultSceneDir() : a.scene_dir;
  std::vector<std::string> overrides = a.overrides;
  if (a.size > 0) {
    overrides.push_back("image.width=" + std::to_string(a.size));
    overrides.push_back("image.height=" + std::to_string(a.size));
  }
  if (a.threads > 0) overrides.push_back("threads=" + std::to_string(a.threads));
  const Scene scene = LoadScene(a.scene.empty() ? DefaultSceneFor(a.mesh, dir) : a.scene, dir, overrides);
  auto renderer = MakeRenderer(a.algorithm, RendererOptions::FromScene(scene));

  RunRecord run;
  run.algorithm = a.algorithm;
  run.mesh_file = a.mesh;
  run.scene = &scene;
  Stopwatch load_clock;
  const Mesh mesh = LoadMesh(a.mesh);
  run.times.load = load_clock.Seconds();
  run.mesh = &mesh;
  run.mesh_sha256 = a.mesh.rfind("synth:", 0) == 0
                        ? Sha256Bytes(mesh.tets.data(), mesh.tets.size() * sizeof(Tet))
                        : Sha256File(a.mesh);
  run.memory.peak_rss_load = PeakRssBytes();
  if (!a.quiet)
    std::fprintf(stderr, "tetcast render: %s on %s (%zu tets, %zu hexes), scene %s, %dx%d\n", a.algorithm.c_str(),
                 a.mesh.c_str(), mesh.NumTets(), mesh.NumHexes(), scene.name.c_str(), scene.width, scene.height);

  const auto integrator = MakeIntegrator(scene.integrator, scene.tf, scene.source);
  run.integrator_bytes = integrator->Bytes();
  run.memory.rss_reset_supported = ResetPeakRss();
  Stopwatch prep_clock;
  renderer->Prepare(mesh);
  run.times.preprocess = prep_clock.Seconds();
  run.prepare_steps = &renderer->PrepareSteps();
  run.memory.peak_rss_preprocess = PeakRssBytes();

  FrameInput frame = MakeFrameInput(scene, mesh, *integrator);
  Progress progress;
  frame.progress = &progress;
  // Refuse (exit 3) before the frame allocates, rather than be killed for running out of memory.
  const std::size_t memory_limit =
      a.memory_limit.empty() ? DefaultMemoryLimit() : ParseByteSize(a.memory_limit, "--memory-limit");
  const MemoryEstimate estimate = EstimateFrameMemory(a.algorithm, RendererOptions::FromScene(scene),
                                                      renderer->Memory(), mesh, frame.view, !a.npy.empty(),
                                                      !a.image.empty());
  CheckMemoryLimit(a.algorithm, estimate, memory_limit);
  Image image(frame.view.width, frame.view.height);
  run.memory.framebuffer = image.Bytes();
  FrameStats stats;
  renderer->PrepareFrame(frame);
  PapiCounters papi;  // probed here, outside the timed frame
  // On a terminal, frames longer than a few seconds show how far they are (core/progress.h); its
  // thread starts and stops outside the timed frame.
  auto display = std::make_unique<ProgressDisplay>("tetcast render", progress, !a.quiet);
  ResetPeakRss();
  papi.Start();
  Stopwatch frame_clock;
  CpuStopwatch frame_cpu_clock;
  BeginCallgrindRegion();
  renderer->Render(frame, image, stats);
  EndCallgrindRegion();
  run.times.frame = frame_clock.Seconds();
  const double frame_cpu = frame_cpu_clock.Seconds();
  papi.Stop();
  display.reset();
  run.papi = papi.ToJson();
  run.memory.peak_rss_frame = PeakRssBytes();
  run.ledger = &renderer->Memory();
  run.stats = &stats;

  if (!a.image.empty()) WritePng(image, scene.background, scene.quantize, a.image);
  if (!a.npy.empty()) WriteNpy(image, scene.background, a.npy);
  if (!a.metrics.empty()) {
    auto metrics = MetricsJson(run);
    metrics["time_s"]["frame_cpu"] = frame_cpu;  // process CPU seconds of the frame, all threads
    metrics["memory_estimate_bytes"] = estimate.Total();
    metrics["memory_limit_bytes"] = memory_limit;
    WriteTextAtomically(a.metrics, metrics.dump(2) + "\n");
  }
  if (!a.quiet)
    std::fprintf(stderr, "tetcast render: frame %.3f s (preprocess %.3f s), %llu rays, %llu steps, %llu lost\n",
                 run.times.frame, run.times.preprocess, static_cast<unsigned long long>(stats.rays),
                 static_cast<unsigned long long>(stats.face_crossings),
                 static_cast<unsigned long long>(stats.rays_lost));
  return 0;
}

}  // namespace

void AddRenderCommand(CLI::App& app, Action& action) {
  auto* c = app.add_subcommand("render", "Render one frame of a mesh with one algorithm");
  static RenderArgs a;
  c->add_option("--mesh", a.mesh, "Mesh file (.off, .vtk, .tcm) or synth:NAME")->required();
  c->add_option("--algorithm", a.algorithm, "Renderer name (see `tetcast algorithms`)")->required();
  c->add_option("--scene", a.scene, "Scene file or name in the scene directory (default: the dataset's own)");
  c->add_option("--scene-dir", a.scene_dir, "Scene directory (default: configs/scenes)");
  c->add_option("--size", a.size, "Image width and height (overrides the scene)")->check(CLI::Range(1, 65536));
  c->add_option("--threads", a.threads, "Threads (overrides the scene)")->check(CLI::Range(1, 1024));
  c->add_option("--set", a.overrides, "Scene override KEY=VALUE (repeatable), e.g. precision=double");
  c->add_option("--image", a.image, "Output PNG");
  c->add_option("--npy", a.npy, "Output float32 RGBA (.npy) for error metrics");
  c->add_option("--metrics", a.metrics, "Output metrics JSON");
  c->add_option("--memory-limit", a.memory_limit,
                "Refuse (exit 3) a frame whose estimated bytes exceed this, e.g. 4G (default: 8 GiB or half of MemTotal)");
  c->add_flag("--quiet", a.quiet, "No progress messages");
  c->callback([&action] { action = [] { return Run(a); }; });

  auto* l = app.add_subcommand("algorithms", "List the renderers");
  l->callback([&action] {
    action = [] {
      for (const auto& r : Renderers())
        std::printf("%-14s %s%s\n", r.name.c_str(), r.description.c_str(), r.from_thesis ? "" : " [tetcast]");
      return 0;
    };
  });
}

}  // namespace tetcast::cli
