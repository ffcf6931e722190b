// The parts of a partitioned mesh (partition/): splitting a mesh by a per-tet assignment, the part
// file, and the partition directory with its manifest. METIS itself is exercised by
// tests/python/test_mpi_mesh_parts.py through `tetcast mesh partition`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

#include "core/checksum.h"
#include "file_helpers.h"
#include "mesh/synth.h"
#include "mesh/topology.h"
#include "partition/mesh_part.h"
#include "partition/part_file.h"
#include "partition/partition_dir.h"

namespace tetcast {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::WriteFile;

// Three slabs of the cavity mesh by the x of each tet's first vertex: non-convex parts, each
// with interfaces to one or two others.
std::vector<int32_t> SlabsByX(const Mesh& m) {
  std::vector<int32_t> part;
  for (const Tet& t : m.tets) {
    const double x = (m.points[t[0]].x + m.points[t[1]].x + m.points[t[2]].x + m.points[t[3]].x) / 4;
    const Bounds b = m.ComputeBounds();
    const double u = (x - b.lo.x) / (b.hi.x - b.lo.x);
    part.push_back(std::min(2, static_cast<int32_t>(u * 3)));
  }
  return part;
}

std::array<uint32_t, 3> GlobalFace(const MeshPart& p, const InterfaceFace& f) {
  auto v = LocalFaceVertices(p.mesh.tets[f.tet], static_cast<int>(f.face));
  std::array<uint32_t, 3> g{p.global_vertices[v[0]], p.global_vertices[v[1]], p.global_vertices[v[2]]};
  std::sort(g.begin(), g.end());
  return g;
}

TEST(MeshPart, SplitKeepsEveryTetOnceAndPairsEveryInterface) {
  const Mesh m = MakeSynthMesh("cavity", {});
  const std::vector<int32_t> assignment = SlabsByX(m);
  const std::vector<MeshPart> parts = SplitMesh(m, assignment, 3);
  ASSERT_EQ(parts.size(), 3u);
  std::set<uint32_t> tets;
  std::map<std::array<uint32_t, 3>, std::set<uint32_t>> interface_sides;
  for (const MeshPart& p : parts) {
    EXPECT_EQ(p.parts, 3u);
    for (std::size_t lt = 0; lt < p.mesh.NumTets(); ++lt) {
      const uint32_t g = p.global_tets[lt];
      EXPECT_TRUE(tets.insert(g).second);
      EXPECT_EQ(assignment[g], static_cast<int32_t>(p.index));
      for (int k = 0; k < 4; ++k) {
        EXPECT_EQ(p.global_vertices[p.mesh.tets[lt][k]], m.tets[g][k]);  // same vertices, same order
        EXPECT_EQ(p.mesh.points[p.mesh.tets[lt][k]].x, m.points[m.tets[g][k]].x);
      }
    }
    EXPECT_TRUE(std::is_sorted(p.global_vertices.begin(), p.global_vertices.end()));
    for (const InterfaceFace& f : p.interfaces) {
      EXPECT_NE(f.neighbour_part, p.index);
      interface_sides[GlobalFace(p, f)].insert(p.index);
    }
  }
  EXPECT_EQ(tets.size(), m.NumTets());
  ASSERT_FALSE(interface_sides.empty());
  for (const auto& [face, sides] : interface_sides) EXPECT_EQ(sides.size(), 2u) << "an interface seen from one side";
  // An interface is a boundary face of its part's own mesh: a renderer sees it as an exit or entry.
  for (const MeshPart& p : parts) {
    const FaceTable faces = BuildFaceTable(p.mesh);
    std::size_t boundary_interfaces = 0;
    for (const InterfaceFace& f : p.interfaces)
      boundary_interfaces += faces.cells[faces.tet_faces[f.tet][f.face]][1] == kNoCell;
    EXPECT_EQ(boundary_interfaces, p.interfaces.size());
  }
}

TEST(MeshPart, AnEmptyPartIsRefused) {
  const Mesh m = MakeSynthMesh("cube", {});
  EXPECT_THROW(SplitMesh(m, std::vector<int32_t>(m.NumTets(), 0), 2), RefusedError);
}

TEST(MeshPart, PartFileRoundTripsAndDetectsDamage) {
  const Mesh m = MakeSynthMesh("cshape", {});
  const std::vector<MeshPart> parts = SplitMesh(m, SlabsByX(m), 3);
  const std::string bytes = MeshPartBytes(parts[1]);
  const MeshPart back = ParseMeshPart(bytes, "p.tcpart");
  EXPECT_EQ(back.index, 1u);
  EXPECT_EQ(back.parts, 3u);
  EXPECT_EQ(back.mesh.tets, parts[1].mesh.tets);
  EXPECT_EQ(back.mesh.scalars, parts[1].mesh.scalars);
  EXPECT_EQ(back.global_vertices, parts[1].global_vertices);
  EXPECT_EQ(back.global_tets, parts[1].global_tets);
  ASSERT_EQ(back.interfaces.size(), parts[1].interfaces.size());
  for (std::size_t i = 0; i < back.interfaces.size(); ++i)
    EXPECT_EQ(back.interfaces[i].neighbour_part, parts[1].interfaces[i].neighbour_part);
  std::string damaged = bytes;
  damaged[100] ^= 1;
  EXPECT_INPUT_ERROR(ParseMeshPart(damaged, "p.tcpart"), "p.tcpart", "checksum mismatch");
  EXPECT_INPUT_ERROR(ParseMeshPart(bytes.substr(0, bytes.size() - 7), "p.tcpart"), "p.tcpart", "checksum mismatch");
  EXPECT_INPUT_ERROR(ParseMeshPart("TCMESH..", "p.tcpart"), "p.tcpart", "not a tetcast mesh part file");
}

// A damaged file whose checksum was made to match (what a fuzzer would try): every header field
// and every stretch of the arrays set to 0, 1, a large and the largest value is an InputError or a
// valid part, never a crash, another exception or a huge allocation.
TEST(MeshPart, ResignedDamageIsAnInputErrorOrAValidPart) {
  const Mesh m = MakeSynthMesh("cavity", {});
  const std::string good = MeshPartBytes(SplitMesh(m, SlabsByX(m), 3)[1]);
  auto resign = [](std::string b) {
    const std::string hex = Sha256Bytes(b.data(), b.size() - 32);
    for (std::size_t i = 0; i < 32; ++i) b[b.size() - 32 + i] = static_cast<char>(std::stoi(hex.substr(2 * i, 2), nullptr, 16));
    return b;
  };
  std::size_t errors = 0, valid = 0;
  for (std::size_t at = 8; at + 4 <= good.size() - 32; at += at < 64 ? 4 : 997)
    for (const uint32_t value : {0u, 1u, 0x7fffffffu, 0xffffffffu}) {
      std::string b = good;
      std::memcpy(&b[at], &value, 4);
      try {
        ParseMeshPart(resign(b), "p.tcpart");
        ++valid;
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("p.tcpart"), std::string::npos);
        ++errors;
      }
    }
  EXPECT_GT(errors, 20u);
  EXPECT_GT(valid, 0u);  // a changed coordinate or scalar is still a part
}

TEST(MeshPart, PartitionDirectoryIsCheckedAgainstItsManifest) {
  const fs::path dir = fs::path(::testing::TempDir()) / "mesh_part_test_parts";
  fs::remove_all(dir);
  const Mesh m = MakeSynthMesh("cavity", {});
  PartitionManifest manifest;
  manifest.source = "synth:cavity";
  manifest.source_sha256 = "00";
  manifest.partitioner = "slabs by x (test)";
  manifest.tets = m.NumTets();
  manifest.vertices = m.NumVertices();
  manifest.facts.bounds = m.ComputeBounds();
  manifest.facts.scalar_range = m.ScalarRange();
  manifest.facts.cells = m.NumCells();
  const std::vector<MeshPart> parts = SplitMesh(m, SlabsByX(m), 3);
  WritePartitionDirectory(dir.string(), manifest, parts);
  WritePartitionDirectory(dir.string(), manifest, parts);  // replaces its own kind
  const PartitionManifest read = ReadPartitionManifest(dir.string());
  ASSERT_EQ(read.parts.size(), 3u);
  EXPECT_EQ(read.facts.bounds.hi.x, manifest.facts.bounds.hi.x);
  EXPECT_EQ(read.facts.scalar_range, manifest.facts.scalar_range);
  EXPECT_GT(read.interface_faces, 0u);
  EXPECT_EQ(LoadPartOfManifest(read, 2).global_tets, parts[2].global_tets);
  // Nothing but the parts and the manifest: no temporary left beside or inside.
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"manifest.json", "part-0.tcpart", "part-1.tcpart", "part-2.tcpart"}));
  for (const auto& e : fs::directory_iterator(dir.parent_path()))
    EXPECT_EQ(e.path().filename().string().find("mesh_part_test_parts."), std::string::npos) << e.path();

  // Part 1's file swapped for part 2's: the manifest does not match it.
  const std::string p1 = (dir / "part-1.tcpart").string();
  WriteFile(p1, ReadFile((dir / "part-2.tcpart").string()));
  EXPECT_INPUT_ERROR(LoadPartOfManifest(read, 1), p1, "does not match the manifest", "manifest.json");
  // A directory that is not a partition is not replaced.
  const fs::path other = fs::path(::testing::TempDir()) / "mesh_part_test_other";
  fs::create_directories(other);
  WriteFile((other / "keep.txt").string(), "x");
  EXPECT_INPUT_ERROR(WritePartitionDirectory(other.string(), manifest, parts), other.string(),
                     "is not a partition directory");
  EXPECT_TRUE(fs::exists(other / "keep.txt"));
  EXPECT_INPUT_ERROR(ReadPartitionManifest(other.string()), (other / "manifest.json").string(), "no partition manifest");
  fs::remove_all(dir);
  fs::remove_all(other);
}

}  // namespace
}  // namespace tetcast
