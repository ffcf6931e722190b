// `tetcast info MESH [--json]`: counts, bounds, scalar range and bytes per structure.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "io/mesh_io.h"
#include "mesh/mesh_info.h"

namespace tetcast::cli {

namespace {

void PrintHuman(const nlohmann::json& j) {
  std::printf("%s\n", j["file"].get<std::string>().c_str());
  for (const char* k : {"vertices", "tets", "hexes", "faces", "quad_faces", "boundary_faces", "boundary_quads",
                        "edges", "zero_volume_tets", "zero_volume_hexes", "inverted_hexes_fixed",
                        "unused_vertices", "euler_solid", "euler_boundary", "open_boundary_edges"})
    if (j.contains(k)) std::printf("  %-20s %s\n", k, j[k].dump().c_str());
  std::printf("  %-20s %s .. %s\n", "bounds", j["bounds"]["min"].dump().c_str(),
              j["bounds"]["max"].dump().c_str());
  std::printf("  %-20s %s in [%g, %g]\n", "scalar", j["scalar"]["name"].get<std::string>().c_str(),
              j["scalar"]["min"].get<double>(), j["scalar"]["max"].get<double>());
  std::printf("  bytes:\n");
  for (const auto& [k, v] : j["bytes"].items()) std::printf("    %-18s %12s\n", k.c_str(), v.dump().c_str());
  for (const auto& w : j["warnings"]) std::printf("  warning: %s\n", w.get<std::string>().c_str());
}

}  // namespace

void AddInfoCommand(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("info", "Print counts, bounds, scalar range and bytes per structure");
  static std::string path;
  static bool json = false;
  static LoadOptions opts;
  static int index_base = -1;
  cmd->add_option("mesh", path, "Mesh file (.off, .vtk, .tcm) or synth:NAME")->required();
  cmd->add_flag("--json", json, "Print JSON");
  cmd->add_option("--index-base", index_base, "OFF index base (0 or 1; default: detect)")
      ->check(CLI::IsMember({0, 1}));
  cmd->add_option("--scalar", opts.scalar, "VTK point array to use as the scalar");
  cmd->callback([&action] {
    action = [] {
      if (index_base >= 0) opts.index_base = index_base ? IndexBase::kOne : IndexBase::kZero;
      ValidationReport report;
      const Mesh mesh = LoadMesh(path, opts, &report);
      const nlohmann::json j = MeshInfoJson(mesh, report, path);
      if (json) std::printf("%s\n", j.dump(2).c_str());
      else PrintHuman(j);
      return 0;
    };
  });
}

}  // namespace tetcast::cli
