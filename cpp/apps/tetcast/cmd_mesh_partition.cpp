// `tetcast mesh partition IN --parts P -o DIR`: the mesh's tets divided into P parts with METIS,
// each part written as its own file with its interfaces, and a manifest (partition/partition_dir.h),
// for tetcast-mpi's mesh-parts division (docs/cluster.md).
#include <cstdio>
#include <string>

#include "commands.h"
#include "core/error.h"
#include "io/mesh_io.h"
#include "partition/mesh_part.h"
#include "partition/partition_dir.h"
#include "render_args.h"
#ifdef TETCAST_HAVE_METIS
#include "partition/metis_partition.h"
#endif

namespace tetcast::cli {

void AddMeshPartitionCommand(CLI::App& mesh, Action& action) {
  auto* c = mesh.add_subcommand("partition", "Divide a mesh into P parts with METIS for tetcast-mpi's mesh-parts "
                                             "division: one file per part and a manifest, in DIR");
  static std::string in, out;
  static int parts = 0;
  c->add_option("input", in, "Input mesh (.tcm, .off, .vtk, synth:NAME)")->required();
  c->add_option("--parts", parts, "Number of parts (one per process of tetcast-mpi)")->required();
  c->add_option("-o,--output", out, "Output directory (created; a previous partition there is replaced)")->required();
  c->callback([&action] {
    action = [] {
#ifndef TETCAST_HAVE_METIS
      throw RefusedError("tetcast mesh partition: this build has no METIS (Debian: libmetis-dev; then rebuild)");
#else
      if (parts < 1) throw InputError(in, "--parts", "must be at least 1, not " + std::to_string(parts));
      const Mesh m = LoadMesh(in);
      const TetPartition partition = PartitionTets(m, parts);
      const std::vector<MeshPart> split = SplitMesh(m, partition.part_of_tet, parts);
      PartitionManifest manifest;
      manifest.source = in;
      manifest.source_sha256 = MeshSha256(in, m);
      manifest.partitioner = partition.partitioner;
      manifest.scalar_name = m.scalar_name;
      manifest.vertices = m.NumVertices();
      manifest.tets = m.NumTets();
      manifest.facts.bounds = m.ComputeBounds();
      manifest.facts.scalar_range = m.ScalarRange();
      manifest.facts.longest_edge = m.LongestEdge();
      manifest.facts.cells = m.NumCells();
      WritePartitionDirectory(out, manifest, split);
      std::size_t largest = 0;
      for (const MeshPart& p : split) largest = std::max(largest, p.mesh.NumTets());
      std::fprintf(stderr, "tetcast mesh: wrote %s (%d parts of %s: %zu tets, the largest part %zu, %llu interface faces)\n",
                   out.c_str(), parts, in.c_str(), m.NumTets(), largest,
                   static_cast<unsigned long long>(partition.cut_faces));
      return 0;
#endif
    };
  });
}

}  // namespace tetcast::cli
