// `tetcast render --mesh M --algorithm A [--scene S] --size N --image out.png [--metrics out.json]`
#include <cstdio>
#include <memory>

#include "commands.h"
#include "render_args.h"
#include "core/atomic_file.h"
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

int Run(const RenderArgs& a) {
  const Scene scene = LoadRenderScene(a);
  auto renderer = MakeRenderer(a.algorithm, RendererOptions::FromScene(scene));

  RunRecord run;
  run.algorithm = a.algorithm;
  run.mesh_file = a.mesh;
  run.scene = &scene;
  Stopwatch load_clock;
  const Mesh mesh = LoadMesh(a.mesh);
  run.times.load = load_clock.Seconds();
  run.mesh = &mesh;
  run.mesh_sha256 = MeshSha256(a.mesh, mesh);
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
  AddRenderOptions(*c, a);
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
