#include "render_args.h"

#include <filesystem>

#include "core/checksum.h"
#include "measure/metrics.h"

namespace tetcast::cli {
namespace {

// The scene to use when none is given: the dataset's own (scene_dir/<mesh name>.yaml) if there is
// one, else scene_dir/default.yaml.
std::string DefaultSceneFor(const std::string& mesh, const std::string& dir) {
  const std::string own = dir + "/" + MeshName(mesh) + ".yaml";
  if (std::filesystem::exists(own)) return own;
  return dir + "/default.yaml";
}

}  // namespace

void AddRenderOptions(CLI::App& c, RenderArgs& a) {
  c.add_option("--mesh", a.mesh, "Mesh file (.off, .vtk, .tcm) or synth:NAME")->required();
  c.add_option("--algorithm", a.algorithm, "Renderer name (see `tetcast algorithms`)")->required();
  c.add_option("--scene", a.scene, "Scene file or name in the scene directory (default: the dataset's own)");
  c.add_option("--scene-dir", a.scene_dir, "Scene directory (default: configs/scenes)");
  c.add_option("--size", a.size, "Image width and height (overrides the scene)")->check(CLI::Range(1, 65536));
  c.add_option("--threads", a.threads, "Threads (overrides the scene)")->check(CLI::Range(1, 1024));
  c.add_option("--set", a.overrides, "Scene override KEY=VALUE (repeatable), e.g. precision=double");
  c.add_option("--image", a.image, "Output PNG");
  c.add_option("--npy", a.npy, "Output float32 RGBA (.npy) for error metrics");
  c.add_option("--metrics", a.metrics, "Output metrics JSON");
  c.add_option("--memory-limit", a.memory_limit,
               "Refuse (exit 3) a frame whose estimated bytes exceed this, e.g. 4G (default: 8 GiB or half of MemTotal)");
  c.add_flag("--quiet", a.quiet, "No progress messages");
}

Scene LoadRenderScene(const RenderArgs& a) {
  const std::string dir = a.scene_dir.empty() ? DefaultSceneDir() : a.scene_dir;
  std::vector<std::string> overrides = a.overrides;
  if (a.size > 0) {
    overrides.push_back("image.width=" + std::to_string(a.size));
    overrides.push_back("image.height=" + std::to_string(a.size));
  }
  if (a.threads > 0) overrides.push_back("threads=" + std::to_string(a.threads));
  return LoadScene(a.scene.empty() ? DefaultSceneFor(a.mesh, dir) : a.scene, dir, overrides);
}

std::string MeshSha256(const std::string& path, const Mesh& mesh) {
  return path.rfind("synth:", 0) == 0 ? Sha256Bytes(mesh.tets.data(), mesh.tets.size() * sizeof(Tet))
                                      : Sha256File(path);
}

}  // namespace tetcast::cli
