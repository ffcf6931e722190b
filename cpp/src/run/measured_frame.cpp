#include "run/measured_frame.h"

#include <memory>

#include "core/error.h"
#include "core/progress.h"
#include "integrate/integrator.h"
#include "measure/callgrind_region.h"
#include "measure/cpu_stopwatch.h"
#include "measure/papi_counters.h"
#include "measure/process_memory.h"
#include "measure/stopwatch.h"
#include "render/frame/registry.h"

namespace tetcast {

MeasuredFrame RenderMeasuredFrame(const FrameRequest& request, const Scene& scene, const Mesh& mesh) {
  MeasuredFrame out;
  if (scene.work_split == WorkSplit::kMeshParts)
    throw RefusedError(scene.source + ": work_split.mode: mesh-parts divides the mesh between the processes of "
                       "tetcast-mpi (docs/cluster.md); one process renders it whole with visible-faces or image-tiles");
  const RendererOptions options = RendererOptions::FromScene(scene);
  auto renderer = MakeRenderer(request.algorithm, options);
  const auto integrator = MakeIntegrator(scene.integrator, scene.tf, scene.source);
  out.integrator_bytes = integrator->Bytes();
  out.memory.rss_reset_supported = ResetPeakRss();
  Stopwatch prep_clock;
  renderer->Prepare(mesh);
  out.times.preprocess = prep_clock.Seconds();
  out.memory.peak_rss_preprocess = PeakRssBytes();
  out.prepare_steps = renderer->PrepareSteps();

  FrameInput frame = MakeFrameInput(scene, mesh, *integrator);
  Progress progress;
  frame.progress = &progress;
  out.memory_limit = request.memory_limit ? request.memory_limit : DefaultMemoryLimit();
  out.estimate = EstimateFrameMemory(request.algorithm, options, renderer->Memory(), mesh, frame.view,
                                     request.keeps_float_copy, request.keeps_png);
  CheckMemoryLimit(request.algorithm, out.estimate, out.memory_limit);
  out.image = Image(frame.view.width, frame.view.height);
  out.memory.framebuffer = out.image.Bytes();
  renderer->PrepareFrame(frame);
  PapiCounters papi;  // probed here, outside the timed frame
  // The progress line's thread starts and stops outside the timed frame.
  auto display = std::make_unique<ProgressDisplay>(request.progress_label, progress, !request.progress_label.empty());
  ResetPeakRss();
  papi.Start();
  Stopwatch frame_clock;
  CpuStopwatch frame_cpu_clock;
  BeginCallgrindRegion();
  renderer->Render(frame, out.image, out.stats);
  EndCallgrindRegion();
  out.times.frame = frame_clock.Seconds();
  out.frame_cpu = frame_cpu_clock.Seconds();
  papi.Stop();
  display.reset();
  out.papi = papi.ToJson();
  out.memory.peak_rss_frame = PeakRssBytes();
  out.ledger = renderer->Memory();
  return out;
}

nlohmann::json MeasuredFrame::MetricsJson(const std::string& algorithm, const std::string& mesh_file,
                                          const std::string& mesh_sha256, const Mesh& mesh,
                                          const Scene& scene) const {
  RunRecord run;
  run.algorithm = algorithm;
  run.mesh_file = mesh_file;
  run.mesh_sha256 = mesh_sha256;
  run.mesh = &mesh;
  run.scene = &scene;
  run.times = times;
  run.memory = memory;
  run.ledger = &ledger;
  run.stats = &stats;
  run.integrator_bytes = integrator_bytes;
  run.papi = papi;
  run.prepare_steps = &prepare_steps;
  auto j = tetcast::MetricsJson(run);
  j["time_s"]["frame_cpu"] = frame_cpu;
  j["memory_estimate_bytes"] = estimate.Total();
  j["memory_limit_bytes"] = memory_limit;
  return j;
}

}  // namespace tetcast
