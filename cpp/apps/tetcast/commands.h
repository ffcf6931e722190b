// The tetcast command-line tool: one function per subcommand, each registering itself with CLI11
// and returning the action to run once the command line is parsed.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace tetcast::cli {

using Action = std::function<int()>;

void AddInfoCommand(CLI::App& app, Action& action);
void AddMeshCommand(CLI::App& app, Action& action);
// `mesh import`, a subcommand of `mesh` (cmd_mesh_import.cpp).
void AddMeshImportCommand(CLI::App& mesh, Action& action);
// `mesh partition`, a subcommand of `mesh` (cmd_mesh_partition.cpp).
void AddMeshPartitionCommand(CLI::App& mesh, Action& action);
void AddRenderCommand(CLI::App& app, Action& action);
void AddStabilityCommand(CLI::App& app, Action& action);
void AddVersionCommand(CLI::App& app, Action& action);

}  // namespace tetcast::cli
