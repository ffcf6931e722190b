// One measured frame of a loaded mesh: renderer, integrator, preprocessing, the memory check and
// the timed frame, in the order `tetcast render` has always run them. The CLI and the Python
// package both call this, so that the same mesh, scene and renderer give the same image (bit for
// bit) and the same kind of metrics whichever of the two asked.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

#include "measure/frame_stats.h"
#include "measure/memory_ledger.h"
#include "measure/metrics.h"
#include "measure/step_times.h"
#include "mesh/mesh.h"
#include "core/image.h"
#include "render/frame/memory_estimate.h"
#include "scene/scene.h"

namespace tetcast {

struct FrameRequest {
  std::string algorithm;
  std::size_t memory_limit = 0;  // 0: DefaultMemoryLimit()
  // What the caller keeps of the frame beyond the float image, for the memory estimate.
  bool keeps_float_copy = false;  // an .npy file or a numpy array: one more float RGBA per pixel
  bool keeps_png = false;
  // Non-empty: on a terminal, a frame longer than a few seconds shows its progress under this
  // label (core/progress.h); the CLI's, unless --quiet.
  std::string progress_label;
};

struct MeasuredFrame {
  Image image;  // premultiplied RGBA as the renderer left it (io/image_io.h composes it)
  FrameStats stats;
  MemoryLedger ledger;  // the renderer's bytes by structure after the frame
  MemoryEstimate estimate;
  std::size_t memory_limit = 0;
  RunTimes times;       // load is the caller's (it loaded the mesh)
  RunMemory memory;     // peak_rss_load likewise
  std::size_t integrator_bytes = 0;
  double frame_cpu = 0;  // process CPU seconds of the frame, all threads
  StepTimes prepare_steps;  // the steps of the renderer's preparation, if it times them
  nlohmann::json papi;

  // The metrics JSON of `tetcast render --metrics` (docs/metrics.md) for this frame.
  nlohmann::json MetricsJson(const std::string& algorithm, const std::string& mesh_file,
                             const std::string& mesh_sha256, const Mesh& mesh, const Scene& scene) const;
};

// Throws InputError for an unknown algorithm or a bad scene, RefusedError for a frame whose
// estimated memory exceeds the limit (before it allocates) or a mesh the renderer cannot draw.
MeasuredFrame RenderMeasuredFrame(const FrameRequest& request, const Scene& scene, const Mesh& mesh);

}  // namespace tetcast
