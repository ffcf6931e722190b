// The arguments of `tetcast render`, shared with `tetcast-mpi render` (cpp/apps/mpi/), which takes
// the same ones: their registration on a CLI11 subcommand, and the scene and mesh they name.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "mesh/mesh.h"
#include "scene/scene.h"

namespace tetcast::cli {

struct RenderArgs {
  std::string mesh, algorithm, scene, scene_dir, image, npy, metrics, memory_limit;
  int size = 0, threads = 0;
  std::vector<std::string> overrides;
  bool quiet = false;
};

// Adds render's options to `command`, parsed into `a`.
void AddRenderOptions(CLI::App& command, RenderArgs& a);

// The scene the arguments name (the dataset's own by default), with --size, --threads and --set
// applied.
Scene LoadRenderScene(const RenderArgs& a);

// The sha256 recorded for the mesh: of the file, or of the cells of a synthetic mesh.
std::string MeshSha256(const std::string& path, const Mesh& mesh);

}  // namespace tetcast::cli
