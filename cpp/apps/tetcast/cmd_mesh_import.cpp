// `tetcast mesh import IN [--scalar NAME] -o OUT.tcm`: any tetrahedral or hexahedral mesh file that
// meshio reads (.vtu, Gmsh .msh, .xdmf, Exodus .e, ...), through the Python package's importer
// (`python -m tetcast import`), which does the reading and the cell checks; this command only finds
// the interpreter and says how to get the package when it is not installed.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.h"
#include "core/error.h"

extern char** environ;

namespace tetcast::cli {
namespace {

namespace fs = std::filesystem;

// $TETCAST_PYTHON, else the repository's .venv/ (build/bin/tetcast -> ../../.venv/bin/python, the
// environment `make` installs the package into), else python3 on PATH.
std::string PythonInterpreter() {
  if (const char* env = std::getenv("TETCAST_PYTHON"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec)
    for (fs::path d = exe.parent_path(); !d.empty() && d != d.root_path(); d = d.parent_path())
      if (fs::exists(d / ".venv/bin/python")) return (d / ".venv/bin/python").string();
  return "python3";
}

// Runs argv (searched on PATH) and returns its exit status; -1 if it could not be started.
int Spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

void AddMeshImportCommand(CLI::App& mesh, Action& action) {
  auto* c = mesh.add_subcommand("import", "Import a mesh that meshio reads (.vtu, .msh, .xdmf, .e, ...) to .tcm "
                                          "(needs the tetcast Python package)");
  static std::string in, out, scalar;
  c->add_option("input", in, "Input mesh in any format meshio reads")->required();
  c->add_option("-o,--output", out, "Output mesh (.tcm)")->required();
  c->add_option("--scalar", scalar, "Point array to use as the scalar (default: the file's first)");
  c->callback([&action] {
    action = [] {
      const std::string python = PythonInterpreter();
      const int probe = Spawn({python, "-c", "import tetcast, meshio"});
      if (probe != 0)
        throw InputError(python, "",
                         "`tetcast mesh import` needs the tetcast Python package and meshio, which this "
                         "interpreter " + std::string(probe < 0 ? "could not be started to check" : "does not have") +
                             "; install them with `make python` (into the repository's .venv/) or "
                             "`pip install .` in the repository, or point TETCAST_PYTHON at an interpreter "
                             "that has them");
      std::vector<std::string> args = {python, "-m", "tetcast", "import", in, "-o", out};
      if (!scalar.empty()) args.insert(args.end(), {"--scalar", scalar});
      const int status = Spawn(args);
      if (status < 0) throw std::runtime_error("could not run " + python + " -m tetcast import");
      return status;  // the importer's own: 0, 2 for bad input (it printed why)
    };
  });
}

}  // namespace tetcast::cli
