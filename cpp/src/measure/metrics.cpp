#include "measure/metrics.h"

#include <filesystem>

#include "core/build_info.h"

namespace tetcast {

nlohmann::json ProvenanceJson() {
  return {{"git_commit", GitCommit()},   {"git_dirty", GitDirty()}, {"compiler", CompilerVersion()},
          {"flags", CompileFlags()},     {"build_type", BuildType()}, {"cpu", CpuModel()},
          {"host", HostName()},          {"date", NowUtcIso8601()}};
}

nlohmann::json SceneJson(const Scene& s) {
  return {{"name", s.name},
          {"file", s.source},
          {"width", s.width},
          {"height", s.height},
          {"transfer_function", s.tf_name},
          {"integrator", s.integrator.name},
          {"psi_table_size", s.integrator.psi_table_size},
          {"precision", ToString(s.precision)},
          {"degenerate", ToString(s.degenerate)},
          {"degenerate_epsilon", s.degenerate_epsilon},
          {"termination_opacity", s.termination_opacity},
          {"length_unit", ToString(s.length_unit)},
          {"threads", s.threads},
          {"work_split", ToString(s.work_split)},
          {"tile_size", s.tile_size},
          {"zsweep_bands", s.zsweep_bands},
          {"simd", s.simd ? "auto" : "off"}};
}

nlohmann::json StatsJson(const FrameStats& st) {
  nlohmann::json j = {{"rays", st.rays},
                      {"face_crossings", st.face_crossings},
                      {"boundary_entries", st.boundary_entries},
                      {"reentries", st.reentries},
                      {"rays_lost", st.rays_lost},
                      {"early_terminations", st.early_terminations},
                      {"degenerate_total", st.DegenerateTotal()}};
  j["degenerate"] = nlohmann::json::object();
  for (const auto& [k, v] : st.degenerate) j["degenerate"][k] = v;
  j["counters"] = nlohmann::json::object();
  for (const auto& [k, v] : st.counters) j["counters"][k] = v;
  return j;
}

nlohmann::json MemoryJson(const MemoryLedger& ledger) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, e] : ledger.Entries()) j[k] = {{"peak", e.peak}, {"per_frame", e.per_frame}};
  return j;
}

std::string MeshName(const std::string& path) {
  if (path.rfind("synth:", 0) == 0) return "synth-" + path.substr(6);
  return std::filesystem::path(path).stem().string();
}

nlohmann::json MetricsJson(const RunRecord& r) {
  nlohmann::json j;
  j["schema"] = "tetcast-metrics/1";
  j["algorithm"] = r.algorithm;
  j["dataset"] = MeshName(r.mesh_file);
  j["mesh"] = {{"file", r.mesh_file},
               {"sha256", r.mesh_sha256},
               {"vertices", r.mesh ? r.mesh->NumVertices() : 0},
               {"tets", r.mesh ? r.mesh->NumTets() : 0},
               {"hexes", r.mesh ? r.mesh->NumHexes() : 0}};
  if (r.scene) {
    j["scene"] = SceneJson(*r.scene);
    j["image"] = {{"width", r.scene->width}, {"height", r.scene->height}};
  }
  j["time_s"] = {{"load", r.times.load}, {"preprocess", r.times.preprocess}, {"frame", r.times.frame}};
  if (r.prepare_steps && !r.prepare_steps->Steps().empty()) {
    nlohmann::json steps = nlohmann::json::array();
    for (const StepTimes::Step& s : r.prepare_steps->Steps())
      steps.push_back({{"name", s.name}, {"seconds", s.seconds}, {"rss_bytes", s.rss_bytes}});
    j["prepare_steps"] = steps;
  }
  if (r.ledger) {
    j["bytes"] = MemoryJson(*r.ledger);
    j["bytes_total"] = r.ledger->TotalPeak();
  }
  j["framebuffer_bytes"] = r.memory.framebuffer;
  j["integrator_bytes"] = r.integrator_bytes;
  j["peak_rss_bytes"] = {{"after_load", r.memory.peak_rss_load},
                         {"preprocess", r.memory.peak_rss_preprocess},
                         {"frame", r.memory.peak_rss_frame},
                         {"reset_supported", r.memory.rss_reset_supported}};
  if (r.stats) j["counts"] = StatsJson(*r.stats);
  if (!r.papi.is_null()) j["papi"] = r.papi;
  j["provenance"] = ProvenanceJson();
  return j;
}

}  // namespace tetcast
