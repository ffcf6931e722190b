// The metrics JSON written by `tetcast render --metrics` (schema in docs/metrics.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "measure/frame_stats.h"
#include "measure/memory_ledger.h"
#include "measure/step_times.h"
#include "mesh/mesh.h"
#include "scene/scene.h"

namespace tetcast {

struct RunTimes {
  double load = 0, preprocess = 0, frame = 0;
};

struct RunMemory {
  std::size_t peak_rss_load = 0, peak_rss_preprocess = 0, peak_rss_frame = 0;
  bool rss_reset_supported = false;
  std::size_t framebuffer = 0;
};

struct RunRecord {
  std::string algorithm;
  std::string mesh_file;
  std::string mesh_sha256;
  const Mesh* mesh = nullptr;
  const Scene* scene = nullptr;
  RunTimes times;
  RunMemory memory;
  const MemoryLedger* ledger = nullptr;
  const FrameStats* stats = nullptr;
  const StepTimes* prepare_steps = nullptr;  // the renderer's, when it times the steps of Prepare
  std::size_t integrator_bytes = 0;
  nlohmann::json papi;  // PapiCounters::ToJson() of the frame (counts the calling thread)
};

// Provenance of this build and machine (git commit, compiler, flags, CPU, host, date).
nlohmann::json ProvenanceJson();
nlohmann::json SceneJson(const Scene& scene);
nlohmann::json StatsJson(const FrameStats& stats);
nlohmann::json MemoryJson(const MemoryLedger& ledger);
nlohmann::json MetricsJson(const RunRecord& run);

// A dataset-ish name for a mesh path: its file stem ("results/meshes/blunt.tcm" -> "blunt",
// "synth:box" -> "synth-box").
std::string MeshName(const std::string& path);

}  // namespace tetcast
