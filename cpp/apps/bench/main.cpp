// tetcast-bench: Google Benchmark cases render/<algorithm>/<dataset>/<size>[/t<threads>[-tiles]],
// registered from the command line, timing only the frame (manual time: Renderer::Render), with counters for the
// rates, the bytes of each structure and the degenerate events. Google Benchmark's own flags
// (--benchmark_repetitions, --benchmark_format=json, --benchmark_out=...) work as usual.
//
//   tetcast-bench --case evfray:results/meshes/spx2.tcm:512 [--case ...] [--scene S] [--set K=V]
//
// A case's algorithm may carry its own thread count, work split and walk: ALGORITHM@tN,
// ALGORITHM@tN-tiles or ALGORITHM@tN-faces (threads=N; and work_split.mode=image-tiles or
// visible-faces, else the scene's split or the renderer's default), and -scalar after any of them
// (simd=off: evfray-fast's one-ray-at-a-time walk), over the --set overrides: so one process can
// time one and two threads, both splits, or the two walks interleaved, and their ratios come from
// one run.
//
// The JSON context carries the git commit, compiler, flags and each mesh's sha256.
#include <benchmark/benchmark.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <chrono>
#include <filesystem>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "core/build_info.h"
#include "core/checksum.h"
#include "core/error.h"
#include "io/mesh_io.h"
#include "measure/metrics.h"
#include "render/frame/registry.h"

namespace tetcast {
namespace {

struct BenchCase {
  std::string algorithm, mesh_path;
  int size = 512;
  std::string variant;  // "" or "t<threads>", then "-tiles" or "-faces", then "-scalar"
  int threads = 0;      // 0: the scene's
  std::string split;    // "" (the scene's), "image-tiles" or "visible-faces"
  bool scalar = false;  // simd=off: evfray-fast's scalar walk beside its lanes in one process
};

// ALGORITHM@tN[-tiles|-faces][-scalar] -> threads, split and walk (the case's own overrides).
void ParseVariant(const std::string& text, BenchCase& c) {
  const auto at = c.algorithm.find('@');
  if (at == std::string::npos) return;
  c.variant = c.algorithm.substr(at + 1);
  c.algorithm.resize(at);
  std::string_view v = c.variant;
  if (v.ends_with("-scalar")) c.scalar = true, v.remove_suffix(7);
  if (v.ends_with("-tiles")) c.split = "image-tiles", v.remove_suffix(6);
  else if (v.ends_with("-faces")) c.split = "visible-faces", v.remove_suffix(6);
  const char* end = v.data() + v.size();
  const bool ok = v.size() >= 2 && v[0] == 't' && std::from_chars(v.data() + 1, end, c.threads).ptr == end;
  if (!ok || c.threads < 1 || c.threads > 1024)
    throw InputError("--case", text,
                     "the variant after '@' must be tN, tN-tiles or tN-faces, each optionally followed by "
                     "-scalar, with N in [1, 1024], e.g. evfray@t2-tiles");
}

BenchCase ParseCase(const std::string& text) {
  // ALGORITHM:MESH:SIZE (MESH may itself contain ':' as in synth:box).
  const auto first = text.find(':');
  const auto last = text.rfind(':');
  if (first == std::string::npos || last == first)
    throw InputError("--case", text, "expected ALGORITHM:MESH:SIZE, e.g. evfray:results/meshes/spx2.tcm:512");
  BenchCase c;
  c.algorithm = text.substr(0, first);
  ParseVariant(text, c);
  c.mesh_path = text.substr(first + 1, last - first - 1);
  try {
    c.size = std::stoi(text.substr(last + 1));
  } catch (const std::exception&) {
    throw InputError("--case", text, "size is not an integer");
  }
  if (c.size < 1 || c.size > 65536) throw InputError("--case", text, "size must be in [1, 65536]");
  return c;
}

// Meshes are loaded once per process and shared by the cases that use them.
const Mesh& CachedMesh(const std::string& path) {
  static std::map<std::string, std::unique_ptr<Mesh>> cache;
  auto& m = cache[path];
  if (!m) m = std::make_unique<Mesh>(LoadMesh(path));
  return *m;
}

void RunCase(benchmark::State& state, BenchCase c, std::string scene_name, std::vector<std::string> overrides) {
  const Mesh& mesh = CachedMesh(c.mesh_path);
  const std::string dir = DefaultSceneDir();
  overrides.push_back("image.width=" + std::to_string(c.size));
  overrides.push_back("image.height=" + std::to_string(c.size));
  if (c.threads > 0) overrides.push_back("threads=" + std::to_string(c.threads));
  if (!c.split.empty()) overrides.push_back("work_split.mode=" + c.split);
  if (c.scalar) overrides.push_back("simd=off");
  std::string scene_file = scene_name;
  if (scene_file.empty()) {
    scene_file = dir + "/" + MeshName(c.mesh_path) + ".yaml";
    if (!std::filesystem::exists(scene_file)) scene_file = dir + "/default.yaml";
  }
  const Scene scene = LoadScene(scene_file, dir, overrides);
  auto renderer = MakeRenderer(c.algorithm, RendererOptions::FromScene(scene));
  const auto integrator = MakeIntegrator(scene.integrator, scene.tf, scene.source);
  renderer->Prepare(mesh);
  const FrameInput frame = MakeFrameInput(scene, mesh, *integrator);
  Image image(frame.view.width, frame.view.height);
  FrameStats stats;
  for (auto _ : state) {
    image.Clear();
    stats = FrameStats{};
    renderer->PrepareFrame(frame);
    const auto t0 = std::chrono::steady_clock::now();
    renderer->Render(frame, image, stats);
    const auto t1 = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    benchmark::DoNotOptimize(image[0]);
  }
  using benchmark::Counter;
  state.counters["rays_per_s"] = Counter(double(stats.rays), Counter::kIsIterationInvariantRate);
  state.counters["steps_per_s"] = Counter(double(stats.face_crossings), Counter::kIsIterationInvariantRate);
  state.counters["rays"] = double(stats.rays);
  state.counters["tet_steps"] = double(stats.face_crossings);
  state.counters["rays_lost"] = double(stats.rays_lost);
  state.counters["degenerate"] = double(stats.DegenerateTotal());
  for (const auto& [k, v] : stats.degenerate) state.counters["degenerate/" + k] = double(v);
  state.counters["bytes_total"] = double(renderer->Memory().TotalPeak());
  for (const auto& [k, e] : renderer->Memory().Entries()) state.counters["bytes/" + k] = double(e.peak);
  state.counters["framebuffer_bytes"] = double(image.Bytes());
  state.SetLabel(scene.name + " " + scene.integrator.name + " " + ToString(scene.precision));
}

}  // namespace
}  // namespace tetcast

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);  // consumes the --benchmark_* flags
  CLI::App app{"tetcast-bench: Google Benchmark cases render/<algorithm>/<dataset>/<size>"};
  std::vector<std::string> cases, overrides;
  std::string scene;
  app.add_option("--case", cases, "ALGORITHM[@tN[-tiles|-faces]]:MESH:SIZE (repeatable)");
  app.add_option("--scene", scene, "Scene file or name (default: the dataset's own, else default)");
  app.add_option("--set", overrides, "Scene override KEY=VALUE (repeatable)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (cases.empty()) cases.push_back("bunyk:synth:box:64");  // runs anywhere: a smoke case
    benchmark::AddCustomContext("git_commit", tetcast::GitCommit());
    benchmark::AddCustomContext("git_dirty", tetcast::GitDirty() ? "true" : "false");
    benchmark::AddCustomContext("compiler", tetcast::CompilerVersion());
    benchmark::AddCustomContext("flags", tetcast::CompileFlags());
    benchmark::AddCustomContext("build_type", tetcast::BuildType());
    benchmark::AddCustomContext("cpu_model", tetcast::CpuModel());
    benchmark::AddCustomContext("tetcast_date", tetcast::NowUtcIso8601());
    std::map<std::string, bool> seen;
    for (const auto& text : cases) {
      const tetcast::BenchCase c = tetcast::ParseCase(text);
      if (!seen[c.mesh_path]) {
        seen[c.mesh_path] = true;
        const std::string sha = c.mesh_path.rfind("synth:", 0) == 0 ? "synthetic" : tetcast::Sha256File(c.mesh_path);
        benchmark::AddCustomContext("sha256/" + tetcast::MeshName(c.mesh_path), sha);
      }
      std::string name = "render/" + c.algorithm + "/" + tetcast::MeshName(c.mesh_path) + "/" + std::to_string(c.size);
      if (!c.variant.empty()) name += "/" + c.variant;
      benchmark::RegisterBenchmark(name.c_str(), tetcast::RunCase, c, scene, overrides)
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
    }
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
  } catch (const tetcast::InputError& e) {
    std::fprintf(stderr, "tetcast-bench: error: %s\n", e.what());
    return 2;
  } catch (const tetcast::RefusedError& e) {
    std::fprintf(stderr, "tetcast-bench: refused: %s\n", e.what());
    return 3;
  }
  return 0;
}
