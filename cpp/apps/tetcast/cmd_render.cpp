// `tetcast render --mesh M --algorithm A [--scene S] --size N --image out.png [--metrics out.json]`
#include <cstdio>

#include "commands.h"
#include "core/atomic_file.h"
#include "core/checksum.h"
#include "core/error.h"
#include "io/image_io.h"
#include "io/mesh_io.h"
#include "measure/metrics.h"
#include "measure/process_memory.h"
#include "measure/stopwatch.h"
#include "render/frame/memory_estimate.h"
#include "render/frame/registry.h"
#include "run/measured_frame.h"

namespace tetcast::cli {
namespace {

struct RenderArgs {
  std::string mesh, algorithm, scene, scene_dir, image, npy, metrics, memory_limit;
  int size = 0, threads = 0;
  std::vector<std::string> overrides;
  bool quiet = false;
};

int Run(const RenderArgs& a) {
  const std::string dir = a.scene_dir.empty() ? DefaultSceneDir() : a.scene_dir;
  std::vector<std::string> overrides = a.overrides;
  if (a.size > 0) {
    overrides.push_back("image.width=" + std::to_string(a.size));
    overrides.push_back("image.height=" + std::to_string(a.size));
  }
  if (a.threads > 0) overrides.push_back("threads=" + std::to_string(a.threads));
  const Scene scene = LoadScene(a.scene.empty() ? DefaultSceneFor(MeshName(a.mesh), dir) : a.scene, dir, overrides);
  RendererNamed(a.algorithm);  // an unknown name fails before a large mesh is loaded

  Stopwatch load_clock;
  const Mesh mesh = LoadMesh(a.mesh);
  const double load_seconds = load_clock.Seconds();
  const std::string mesh_sha256 = a.mesh.rfind("synth:", 0) == 0
                                      ? Sha256Bytes(mesh.tets.data(), mesh.tets.size() * sizeof(Tet))
                                      : Sha256File(a.mesh);
  const std::size_t peak_rss_load = PeakRssBytes();
  if (!a.quiet)
    std::fprintf(stderr, "tetcast render: %s on %s (%zu tets, %zu hexes), scene %s, %dx%d\n", a.algorithm.c_str(),
                 a.mesh.c_str(), mesh.NumTets(), mesh.NumHexes(), scene.name.c_str(), scene.width, scene.height);

  FrameRequest request;
  request.algorithm = a.algorithm;
  request.memory_limit = a.memory_limit.empty() ? 0 : ParseByteSize(a.memory_limit, "--memory-limit");
  request.keeps_float_copy = !a.npy.empty();
  request.keeps_png = !a.image.empty();
  MeasuredFrame frame = RenderMeasuredFrame(request, scene, mesh);
  frame.times.load = load_seconds;
  frame.memory.peak_rss_load = peak_rss_load;

  if (!a.image.empty()) WritePng(frame.image, scene.background, scene.quantize, a.image);
  if (!a.npy.empty()) WriteNpy(frame.image, scene.background, a.npy);
  if (!a.metrics.empty())
    WriteTextAtomically(a.metrics, frame.MetricsJson(a.algorithm, a.mesh, mesh_sha256, mesh, scene).dump(2) + "\n");
  if (!a.quiet)
    std::fprintf(stderr, "tetcast render: frame %.3f s (preprocess %.3f s), %llu rays, %llu steps, %llu lost\n",
                 frame.times.frame, frame.times.preprocess, static_cast<unsigned long long>(frame.stats.rays),
                 static_cast<unsigned long long>(frame.stats.face_crossings),
                 static_cast<unsigned long long>(frame.stats.rays_lost));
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
