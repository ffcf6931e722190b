// `tetcast mesh ...`: make, convert and refine meshes.
//   synth NAME -o OUT | synth --list
//   plot3d GRID Q --scalar NAME [--cells tets|hex] -o OUT
//                                              (PLOT3D grid + solution: 5 tets per hex, or the hexes)
//   convert IN [--split-hexes] -o OUT          (.off / .vtk / .tcm -> .off / .tcm; hexes -> 12 tets each)
//   refine IN --levels N -o OUT                (regular 1:8 refinement)
//   import IN [--scalar NAME] -o OUT.tcm       (any file meshio reads; cmd_mesh_import.cpp)
//   partition IN --parts P -o DIR              (METIS parts for tetcast-mpi; cmd_mesh_partition.cpp)
#include <cstdio>

#include "commands.h"
#include "core/progress.h"
#include "io/mesh_io.h"
#include "io/plot3d.h"
#include "mesh/refine.h"
#include "mesh/hex.h"
#include "mesh/structured_grid.h"
#include "mesh/synth.h"

namespace tetcast::cli {
namespace {

void Report(const Mesh& m, const std::string& out) {
  if (m.hexes.empty())
    std::fprintf(stderr, "tetcast mesh: wrote %s (%zu vertices, %zu tets)\n", out.c_str(), m.NumVertices(),
                 m.NumTets());
  else
    std::fprintf(stderr, "tetcast mesh: wrote %s (%zu vertices, %zu tets, %zu hexes)\n", out.c_str(),
                 m.NumVertices(), m.NumTets(), m.NumHexes());
}

}  // namespace

void AddMeshCommand(CLI::App& app, Action& action) {
  auto* mesh = app.add_subcommand("mesh", "Make, convert and refine meshes");
  mesh->require_subcommand(1);

  // synth
  {
    auto* c = mesh->add_subcommand("synth", "Write one of tetcast's synthetic meshes");
    static std::string name, out;
    static bool list = false;
    static SynthOptions opts;
    c->add_option("name", name, "Synthetic mesh name (see --list)");
    c->add_option("-o,--output", out, "Output mesh (.off or .tcm)");
    c->add_flag("--list", list, "List the synthetic meshes");
    c->add_option("--resolution", opts.resolution, "Cells along the main axis (0: default)");
    c->add_option("--seed", opts.seed, "Random seed (delaunay)");
    c->callback([&action] {
      action = [] {
        if (list) {
          for (const auto& s : SynthMeshes()) std::printf("%-10s %s\n", s.name.c_str(), s.description.c_str());
          return 0;
        }
        if (name.empty() || out.empty()) throw CLI::ValidationError("synth needs NAME and -o OUT (or --list)");
        const Mesh m = MakeSynthMesh(name, opts);
        SaveMesh(m, out);
        Report(m, out);
        return 0;
      };
    });
  }
  // plot3d
  {
    auto* c = mesh->add_subcommand("plot3d", "Convert a PLOT3D grid + solution to a mesh (tets or hexes)");
    static std::string grid, q, scalar = "density", out, cells = "tets";
    c->add_option("grid", grid, "PLOT3D grid file (.x / xyz)")->required()->check(CLI::ExistingFile);
    c->add_option("solution", q, "PLOT3D solution file (.q)")->required()->check(CLI::ExistingFile);
    c->add_option("--scalar", scalar, "Scalar computed from Q")
        ->check(CLI::IsMember(Plot3dScalarNames()));
    c->add_option("--cells", cells,
                  "tets: split each hex into 5 tets (the thesis's meshes, the default); hex: keep the hexes")
        ->check(CLI::IsMember({"tets", "hex"}));
    c->add_option("-o,--output", out, "Output mesh (.off or .tcm)")->required();
    c->callback([&action] {
      action = [] {
        const StructuredGrid g = MakePlot3dGrid(grid, q, scalar);
        const bool hex = cells == "hex";
        std::fprintf(stderr, "tetcast mesh: %s is a %dx%dx%d grid; %s %ld hexes%s\n", grid.c_str(), g.ni, g.nj,
                     g.nk, hex ? "keeping its" : "splitting", g.NumCells(), hex ? "" : " into 5 tets each");
        const Mesh m = hex ? HexahedralizeGrid(g) : TetrahedralizeGrid(g);
        SaveMesh(m, out);
        Report(m, out);
        return 0;
      };
    });
  }
  // convert
  {
    auto* c = mesh->add_subcommand("convert", "Convert between mesh formats");
    static std::string in, out;
    static LoadOptions opts;
    static bool split_hexes = false;
    c->add_option("input", in, "Input mesh (.off, .vtk, .tcm)")->required();
    c->add_option("-o,--output", out, "Output mesh (.off, .tcm, or .vtk: legacy ASCII, as VTK reads it)")->required();
    c->add_option("--scalar", opts.scalar, "VTK point array to use as the scalar");
    c->add_flag("--split-hexes", split_hexes,
                "Split every hexahedron into 12 tets around its centre (for the tets-only renderers; "
                "a PLOT3D grid's 5-tet split is `mesh plot3d --cells tets`)");
    c->callback([&action] {
      action = [] {
        Mesh m = LoadMesh(in, opts);
        if (split_hexes && !m.hexes.empty()) {
          std::fprintf(stderr, "tetcast mesh: splitting %zu hexes of %s into 12 tets each\n", m.NumHexes(),
                       in.c_str());
          m = SplitHexesAtCentres(m);
        }
        SaveMesh(m, out);
        Report(m, out);
        return 0;
      };
    });
  }
  // refine
  {
    auto* c = mesh->add_subcommand("refine", "Regular 1:8 refinement, repeated N levels");
    static std::string in, out;
    static int levels = 1;
    c->add_option("input", in, "Input mesh")->required();
    c->add_option("--levels", levels, "Refinement levels")->check(CLI::Range(1, 6));
    c->add_option("-o,--output", out, "Output mesh (.off or .tcm)")->required();
    c->callback([&action] {
      action = [] {
        const Mesh base = LoadMesh(in);
        Progress progress;
        Mesh m;
        {
          const ProgressDisplay display("tetcast mesh refine", progress, true);
          m = Refine(base, levels, &progress);
        }
        SaveMesh(m, out);
        Report(m, out);
        return 0;
      };
    });
  }
  AddMeshImportCommand(*mesh, action);
  AddMeshPartitionCommand(*mesh, action);
}

}  // namespace tetcast::cli
