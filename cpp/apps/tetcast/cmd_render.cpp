// `tetcast render --mesh M --algorithm A [--scene S] --size N --image out.png [--metrics out.json]`
#include <cstdio>

#include "commands.h"
#include "render_args.h"
#include "core/atomic_file.h"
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

int Run(const RenderArgs& a) {
  const Scene scene = LoadRenderScene(a);
  RendererNamed(a.algorithm);  // an unknown name fails before a large mesh is loaded

  Stopwatch load_clock;
  const Mesh mesh = LoadMesh(a.mesh);
  const double load_seconds = load_clock.Seconds();
  const std::string mesh_sha256 = MeshSha256(a.mesh, mesh);
  const std::size_t peak_rss_load = PeakRssBytes();
  if (!a.quiet)
    std::fprintf(stderr, "tetcast render: %s on %s (%zu tets, %zu hexes), scene %s, %dx%d\n", a.algorithm.c_str(),
                 a.mesh.c_str(), mesh.NumTets(), mesh.NumHexes(), scene.name.c_str(), scene.width, scene.height);

  FrameRequest request;
  request.algorithm = a.algorithm;
  request.memory_limit = a.memory_limit.empty() ? 0 : ParseByteSize(a.memory_limit, "--memory-limit");
  request.keeps_float_copy = !a.npy.empty();
  request.keeps_png = !a.image.empty();
  request.progress_label = a.quiet ? "" : "tetcast render";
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
