// Bad input, one case per test: every reader must throw an InputError that names the file, says
// what is wrong and (where it can) where; validation problems that rendering survives are counted
// warnings; and the CLI exits with code 2 and leaves no output behind.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/binary_mesh.h"
#include "io/mesh_io.h"
#include "io/off_io.h"
#include "io/plot3d.h"
#include "io/vtk_legacy.h"
#include "mesh/synth.h"
#include "mesh/topology.h"
#include "mesh/validate.h"
#include "file_helpers.h"
#include "plot3d_writer.h"
#include "test_data.h"

#if defined(__SANITIZE_ADDRESS__)
#define TETCAST_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TETCAST_TEST_ASAN 1
#endif
#endif

namespace tetcast {
namespace {

using testing::TempDir;

class BadInput : public ::testing::Test {
 protected:
  // Writes `bytes` to a scratch file and returns its path.
  std::string Put(const std::string& name, const std::string& bytes) {
    const std::string path = dir_.File(name);
    testing::WriteFile(path, bytes);
    return path;
  }
  TempDir dir_;
};

// Child side of ExpectFastRejection: caps the address space at 256 MiB above its current size,
// reads, and exits 0 only for an InputError.
template <typename Read>
[[noreturn]] void ReadWithCappedMemory(const std::string& path, Read read) {
  long pages = 0;
  std::ifstream("/proc/self/statm") >> pages;
  const rlim_t cap =
      static_cast<rlim_t>(pages) * static_cast<rlim_t>(::sysconf(_SC_PAGESIZE)) + (rlim_t{256} << 20);
  const rlimit limit{cap, cap};
  ::setrlimit(RLIMIT_AS, &limit);
  try {
    read(path);
  } catch (const InputError&) {
    std::_Exit(0);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "bad_alloc: the reader allocated from the header\n");
    std::_Exit(3);
  }
  std::_Exit(4);
}

// Runs `read` on `path` and requires an InputError containing `phrase`, thrown quickly and
// without allocating from the header: in a child process whose address space is capped (skipped
// under ASan, whose shadow memory needs the address space), a header-sized allocation fails with
// bad_alloc instead.
template <typename Read>
void ExpectFastRejection(const std::string& path, Read read, const std::string& phrase) {
  const auto start = std::chrono::steady_clock::now();
  EXPECT_INPUT_ERROR(read(path), path, phrase);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 1.0) << "rejecting a tiny file with an absurd header took " << seconds << " s";
#ifndef TETCAST_TEST_ASAN
  ::testing::FLAGS_gtest_death_test_style = "threadsafe";
  EXPECT_EXIT(ReadWithCappedMemory(path, read), ::testing::ExitedWithCode(0), "");
#endif
}

const auto kReadOff = [](const std::string& p) { return ReadOff(p); };
const auto kReadVtk = [](const std::string& p) { return ReadVtkLegacy(p); };
const auto kReadBinary = [](const std::string& p) { return ReadBinaryMesh(p); };
const auto kReadGrid = [](const std::string& p) { return ReadPlot3dGrid(p); };
const auto kReadSolution = [](const std::string& p) { return ReadPlot3dSolution(p); };

const char* kFiveVertices = "0 0 0 0.5\n1 0 0 1.5\n0 1 0 2.5\n0 0 1 3.5\n1 1 1 4.5\n";

// --- OFF -----------------------------------------------------------------------------------------

TEST_F(BadInput, OffTruncatedMidVertex) {
  // Long enough that the counts alone could fit in what is left after the header.
  const std::string p = Put("cut.off", "5 2\n0.000000 0.000000 0.000000 0.500000\n"
                                       "1.000000 0.000000 0.000000 1.500000\n0.000000 1.000000");
  EXPECT_INPUT_ERROR(ReadOff(p), p, "line 4", "file ends where vertex z was expected", "truncated");
  // Cut so early that the counts cannot fit: caught at the header.
  const std::string q = Put("cut2.off", "5 2\n0 0 0 0.5\n1 0 0 1.5\n0 1");
  EXPECT_INPUT_ERROR(ReadOff(q), q, "line 1", "vertex count 5 cannot fit", "truncated file");
}

TEST_F(BadInput, OffTruncatedMidTet) {
  const std::string p = Put("cut.off", std::string("5 2\n") + kFiveVertices + "0 1 2 3\n1 2");
  EXPECT_INPUT_ERROR(ReadOff(p), p, "line 8", "tetrahedron vertex index", "truncated");
}

TEST_F(BadInput, OffFewerTetsThanTheHeaderSays) {
  const std::string p = Put("few.off", std::string("5 3\n") + kFiveVertices + "0 1 2 3\n1 2 3 4\n");
  EXPECT_INPUT_ERROR(ReadOff(p), p, "file ends where", "truncated");
}

TEST_F(BadInput, OffExtraTrailingData) {
  const std::string p = Put("extra.off", std::string("5 1\n") + kFiveVertices + "0 1 2 3\n1 2 3 4\n");
  EXPECT_INPUT_ERROR(ReadOff(p), p, "line 8", "unexpected data after the 1 tetrahedra");
}

TEST_F(BadInput, OffIndexOutOfRangeZeroBased) {
  const std::string p = Put("range0.off", std::string("5 2\n") + kFiveVertices + "0 1 2 3\n1 2 3 7\n");
  EXPECT_INPUT_ERROR(ReadOff(p), p, "tetrahedron 1", "vertex index 7 out of range for 5 vertices", "0-based");
}

TEST_F(BadInput, OffIndexOutOfRangeOneBased) {
  // Explicitly 1-based, an index 0 is out of range.
  const std::string p = Put("range1.off", std::string("5 2\n") + kFiveVertices + "1 2 3 4\n0 2 3 4\n");
  EXPECT_INPUT_ERROR(ReadOff(p, IndexBase::kOne), p, "tetrahedron 1", "vertex index 0 out of range", "1-based");
  // Explicitly 0-based, the 1-based maximum nv is out of range.
  const std::string q = Put("range1b.off", std::string("5 1\n") + kFiveVertices + "2 3 4 5\n");
  EXPECT_INPUT_ERROR(ReadOff(q, IndexBase::kZero), q, "vertex index 5 out of range", "0-based");
}

TEST_F(BadInput, OffNegativeIndex) {
  const std::string p = Put("neg.off", std::string("5 1\n") + kFiveVertices + "0 -1 2 3\n");
  EXPECT_INPUT_ERROR(ReadOff(p), p, "vertex index -1 out of range");
}

TEST_F(BadInput, OffNanCoordinate) {
  const std::string p = Put("nan.off", "4 1\n0 0 0 0\n1 nan 0 0\n0 1 0 0\n0 0 1 0\n0 1 2 3\n");
  EXPECT_INPUT_ERROR(ReadOff(p), p, "line 3", "vertex y is NaN or infinite");
}

TEST_F(BadInput, OffInfiniteCoordinate) {
  const std::string p = Put("inf.off", "4 1\n0 0 0 0\n1 0 0 0\n0 1 -inf 0\n0 0 1 0\n0 1 2 3\n");
  EXPECT_INPUT_ERROR(ReadOff(p), p, "line 4", "vertex z is NaN or infinite");
}

TEST_F(BadInput, OffOverflowingCoordinate) {
  const std::string p = Put("big.off", "4 1\n0 0 0 0\n1e999 0 0 0\n0 1 0 0\n0 0 1 0\n0 1 2 3\n");
  EXPECT_INPUT_ERROR(ReadOff(p), p, "line 3", "out of the range of a double");
}

TEST_F(BadInput, OffNanScalar) {
  const std::string p = Put("nans.off", "4 1\n0 0 0 0\n1 0 0 NaN\n0 1 0 0\n0 0 1 0\n0 1 2 3\n");
  EXPECT_INPUT_ERROR(ReadOff(p), p, "line 3", "vertex scalar is NaN or infinite");
}

TEST_F(BadInput, OffNegativeCounts) {
  const std::string p = Put("negc.off", "-4 1\n0 0 0 0\n");
  EXPECT_INPUT_ERROR(ReadOff(p), p, "line 1", "vertex count -4 is negative");
  const std::string q = Put("negt.off", "4 -1\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n");
  EXPECT_INPUT_ERROR(ReadOff(q), q, "tetrahedron count -1 is negative");
}

TEST_F(BadInput, OffCountBeyondInt64) {
  const std::string p = Put("huge.off", "99999999999999999999999 1\n");
  EXPECT_INPUT_ERROR(ReadOff(p), p, "vertex count", "is out of range");
}

TEST_F(BadInput, OffAbsurdCountsInATinyFileFailFast) {
  ExpectFastRejection(Put("t12.off", "1000000000000 1\n0 0 0 0\n"), kReadOff, "cannot fit");
  // Small enough to allocate (1.6 GB of vertices) had the reader trusted the header.
  ExpectFastRejection(Put("t7.off", "50000000 50000000\n0 0 0 0\n"), kReadOff, "cannot fit");
}

TEST_F(BadInput, OffMissingScalars) {
  const std::string p = Put("noscalar.off", "4 1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 1 2 3\n");
  EXPECT_INPUT_ERROR(ReadOff(p), p, "missing scalars", "x y z scalar");
}

TEST_F(BadInput, OffSurfaceHeader) {
  const std::string p = Put("surface.off", "OFF\n4 4 6\n0 0 0\n");
  EXPECT_INPUT_ERROR(ReadOff(p), p, "line 2", "3 counts", "surface OFF");
}

TEST_F(BadInput, OffGarbageToken) {
  const std::string p = Put("garbage.off", "4 1\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 1 two 3\n");
  EXPECT_INPUT_ERROR(ReadOff(p), p, "line 6", "expected an integer", "'two'");
  const std::string q = Put("plusminus.off", "4 1\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 +-1\n0 1 2 3\n");
  EXPECT_INPUT_ERROR(ReadOff(q), q, "line 5", "expected a number", "'+-1'");
}

TEST_F(BadInput, OffWrongPrefixCount) {
  const std::string p = Put("prefix.off", std::string("5 2\n") + kFiveVertices + "4 0 1 2 3\n3 1 2 3 4\n");
  EXPECT_INPUT_ERROR(ReadOff(p), p, "cell 1 is not a tetrahedron");
}

TEST_F(BadInput, OffCountsFitAloneButNotTogether) {
  // 3 vertices and 3 tets need at least 48 bytes; 40 are there, enough for either alone.
  const std::string p = Put("both.off", "3 3\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 1 2 0\n0 1 2 0\n");
  EXPECT_INPUT_ERROR(ReadOff(p), p, "line 1", "3 vertices and 3 tetrahedra cannot fit");
}

TEST_F(BadInput, MeshWithoutTets) {
  const std::string p = Put("notets.off", "4 0\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n");
  EXPECT_EQ(ReadOff(p).NumVertices(), 4u);  // well-formed as a file
  EXPECT_INPUT_ERROR(LoadMesh(p), p, "has no tetrahedra");
}

TEST_F(BadInput, EmptyFile) {
  const std::string p = Put("empty.off", "");
  EXPECT_INPUT_ERROR(ReadOff(p), p, "empty file");
}

// --- mesh validation (errors) --------------------------------------------------------------------

TEST_F(BadInput, RepeatedVertexInATet) {
  const std::string p = Put("repeat.off", std::string("5 2\n") + kFiveVertices + "0 1 2 3\n1 2 2 4\n");
  EXPECT_INPUT_ERROR(LoadMesh(p), p, "tet 1", "repeats vertex 2");
  // BuildFaceTable, which a caller may use without ValidateAndOrient, rejects it too.
  const Mesh m = ReadOff(p);
  EXPECT_INPUT_ERROR(BuildFaceTable(m), p, "tet 1", "repeats vertex 2");
}

TEST_F(BadInput, FaceSharedByThreeTets) {
  // Tets on both sides of face (0, 1, 2), and a third one on it.
  const std::string p = Put("three.off",
                            "6 3\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 -1 0\n1 1 1 0\n"
                            "0 1 2 3\n0 1 2 4\n0 1 2 5\n");
  const Mesh m = LoadMesh(p);
  EXPECT_INPUT_ERROR(BuildFaceTable(m), p, "face (0, 1, 2)", "shared by 3 tetrahedra");
}

// --- mesh validation (warnings) ------------------------------------------------------------------

TEST_F(BadInput, ZeroVolumeAndInvertedTetsAreCountedWarnings) {
  // Tet 0 positive, tets 1 and 2 inverted, tet 3 flat (four coplanar points), tet 4 nearly flat
  // (relative volume 1e-12, below the threshold); vertex 7 unused.
  const std::string p = Put("warn.off",
                            "8 5\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n1 1 0 0\n0.5 0.5 1e-12 0\n"
                            "0 0 -1 0\n9 9 9 0\n"
                            "0 1 2 3\n0 2 1 3\n0 1 2 6\n0 1 4 2\n0 1 2 5\n");
  ValidationReport r;
  Mesh m = LoadMesh(p, {}, &r);
  EXPECT_EQ(r.inverted_tets_fixed, 2u);
  EXPECT_EQ(r.zero_volume_tets, 2u);
  EXPECT_EQ(r.unused_vertices, 1u);
  EXPECT_EQ(r.Warnings().size(), 3u);
  // The inverted ones were re-oriented, the flat ones kept as they are.
  EXPECT_GT(TetVolume6(m, m.tets[0]), 0);
  EXPECT_GT(TetVolume6(m, m.tets[1]), 0);
  EXPECT_GT(TetVolume6(m, m.tets[2]), 0);
  EXPECT_EQ(m.tets[3], (Tet{0, 1, 4, 2}));
  EXPECT_EQ(m.NumTets(), 5u);
}

// --- VTK legacy ----------------------------------------------------------------------------------

std::string VtkHeader(const char* version = "3.0") {
  return std::string("# vtk DataFile Version ") + version + "\nbad input\nASCII\nDATASET UNSTRUCTURED_GRID\n";
}
const char* kVtkPoints = "POINTS 5 float\n0 0 0 1 0 0 0 1 0 0 0 1 1 1 1\n";
const char* kVtkCells = "CELLS 2 10\n4 0 1 2 3\n4 1 2 3 4\nCELL_TYPES 2\n10 10\n";
const char* kVtkScalars = "POINT_DATA 5\nSCALARS s float 1\nLOOKUP_TABLE default\n0 1 2 3 4\n";

std::string GoodVtk() { return VtkHeader() + kVtkPoints + kVtkCells + kVtkScalars; }

TEST_F(BadInput, VtkControlCaseIsValid) {
  // The cases below each break one thing in this file.
  EXPECT_EQ(ParseVtkLegacy(GoodVtk(), "good.vtk").NumTets(), 2u);
}

TEST_F(BadInput, VtkTruncated) {
  const std::string p = Put("cut.vtk", VtkHeader() + "POINTS 5 double\n0.000000 0.000000 0.000000\n"
                                                     "1.000000 0.000000 0.000000\n0.000000 1.000000 0.000000\n"
                                                     "0.000000 0.000000");
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "line 9", "file ends where point z was expected", "truncated");
  const std::string q = Put("cut2.vtk", VtkHeader() + kVtkPoints + kVtkCells +
                                            "POINT_DATA 5\nSCALARS s float 1\nLOOKUP_TABLE default\n"
                                            "0.0000000 1.0000000 2.0000000 3.0000000");
  EXPECT_INPUT_ERROR(ReadVtkLegacy(q), q, "line 15", "file ends where scalar value was expected", "truncated");
  const std::string good = GoodVtk();
  const std::string r = Put("cut3.vtk", good.substr(0, good.find("4 1 2 3 4") + 5));
  EXPECT_INPUT_ERROR(ReadVtkLegacy(r), r, "line 7", "cannot fit", "truncated file");
}

TEST_F(BadInput, VtkTooFewPoints) {
  const std::string p = Put("few.vtk", VtkHeader() + "POINTS 6 float\n0 0 0 1 0 0 0 1 0 0 0 1 1 1 1\n" +
                                           kVtkCells + kVtkScalars);
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "expected a number for point x", "'CELLS'");
}

TEST_F(BadInput, VtkExtraPoints) {
  const std::string p = Put("extra.vtk", VtkHeader() + "POINTS 4 float\n0 0 0 1 0 0 0 1 0 0 0 1 1 1 1\n" +
                                             kVtkCells + kVtkScalars);
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "line 6", "unexpected number '1'", "more values than its count");
}

TEST_F(BadInput, VtkCellSizeDisagrees) {
  const std::string p = Put("size.vtk", VtkHeader() + kVtkPoints + "CELLS 2 11\n4 0 1 2 3\n4 1 2 3 4\n" +
                                            "CELL_TYPES 2\n10 10\n" + kVtkScalars);
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "CELLS size 11 disagrees");
}

TEST_F(BadInput, VtkCellTypeCountDisagrees) {
  const std::string p = Put("types.vtk", VtkHeader() + kVtkPoints + "CELLS 2 10\n4 0 1 2 3\n4 1 2 3 4\n" +
                                             "CELL_TYPES 1\n10\n" + kVtkScalars);
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "CELL_TYPES lists 1 cells but CELLS has 2");
}

TEST_F(BadInput, VtkIndexOutOfRange) {
  const std::string p = Put("range.vtk", VtkHeader() + kVtkPoints + "CELLS 2 10\n4 0 1 2 3\n4 1 2 3 5\n" +
                                             "CELL_TYPES 2\n10 10\n" + kVtkScalars);
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "cell 1", "vertex index 5 out of range for 5 points");
  const std::string q = Put("rangeneg.vtk", VtkHeader() + kVtkPoints + "CELLS 2 10\n4 0 1 2 3\n4 1 -2 3 4\n" +
                                                "CELL_TYPES 2\n10 10\n" + kVtkScalars);
  EXPECT_INPUT_ERROR(ReadVtkLegacy(q), q, "cell 1", "vertex index -2 out of range");
}

TEST_F(BadInput, VtkNanCoordinate) {
  const std::string p = Put("nan.vtk", VtkHeader() + "POINTS 5 float\n0 0 0 1 0 0 0 nan 0\n0 0 1 1 1 1\n" +
                                           kVtkCells + kVtkScalars);
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "line 6", "point y is NaN or infinite");
}

TEST_F(BadInput, VtkInfiniteScalar) {
  const std::string p = Put("inf.vtk", VtkHeader() + kVtkPoints + kVtkCells +
                                           "POINT_DATA 5\nSCALARS s float 1\nLOOKUP_TABLE default\n0 1 inf 3 4\n");
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "line 15", "scalar value is NaN or infinite");
}

TEST_F(BadInput, VtkNegativeCount) {
  const std::string p = Put("neg.vtk", VtkHeader() + "POINTS -5 float\n0 0 0\n" + kVtkCells + kVtkScalars);
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "line 5", "point count -5 is negative");
}

TEST_F(BadInput, VtkAbsurdCountsInATinyFileFailFast) {
  ExpectFastRejection(Put("p12.vtk", VtkHeader() + "POINTS 1000000000000 float\n0 0 0\n"), kReadVtk, "cannot fit");
  ExpectFastRejection(Put("c12.vtk", VtkHeader() + kVtkPoints + "CELLS 100000000 500000000\n4 0 1 2 3\n"),
                      kReadVtk, "cannot fit");
  ExpectFastRejection(Put("o12.vtk", VtkHeader("5.1") + kVtkPoints +
                                         "CELLS 100000000 400000000\nOFFSETS vtktypeint64\n0 4\n"),
                      kReadVtk, "cannot fit");
}

// Regression (fuzzing): a corrupt vertex count made "read + 1 + k" overflow (undefined behaviour)
// before the overrun check.
TEST_F(BadInput, VtkHugeCellVertexCount) {
  const std::string p = Put("k.vtk", VtkHeader() + kVtkPoints + "CELLS 1 5\n9223372036854775807 0 1 2 3\n");
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "cell 0", "overruns the CELLS size 5");
}

// Regression (fuzzing): array sizes are products of two numbers from the file; the product
// overflowed for CELL_DATA (whose count was not checked at all) and FIELD arrays.
TEST_F(BadInput, VtkArraySizeOverflow) {
  const std::string p = Put("cd.vtk", GoodVtk() + "CELL_DATA 4611686018427387904\nSCALARS c float 4\n0\n");
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "size of a SCALARS array overflows");
  const std::string q = Put("fd.vtk", GoodVtk() + "FIELD f 1\na 4611686018427387904 4 double\n0\n");
  EXPECT_INPUT_ERROR(ReadVtkLegacy(q), q, "size of a FIELD array overflows");
  const std::string r = Put("cdn.vtk", GoodVtk() + "CELL_DATA -2\n");
  EXPECT_INPUT_ERROR(ReadVtkLegacy(r), r, "CELL_DATA count -2 is negative");
}

TEST_F(BadInput, VtkWedge) {
  const std::string p = Put("hex.vtk", VtkHeader() + "POINTS 6 float\n0 0 0 1 0 0 0 1 0 0 0 1 1 0 1 0 1 1\n"
                                                     "CELLS 1 7\n6 0 1 2 3 4 5\nCELL_TYPES 1\n13\n"
                                                     "POINT_DATA 6\nSCALARS s float\nLOOKUP_TABLE default\n"
                                                     "0 0 0 0 0 0\n");
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "cell 0", "cell type 13 (wedge) is not a tetrahedron or a hexahedron");
}

TEST_F(BadInput, VtkTriangle) {
  const std::string p = Put("tri.vtk", VtkHeader() + kVtkPoints + "CELLS 2 9\n4 0 1 2 3\n3 1 2 3\n" +
                                           "CELL_TYPES 2\n10 5\n" + kVtkScalars);
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "cell 1", "cell type 5 (triangle) is not a tetrahedron");
}

TEST_F(BadInput, VtkTetraWithWrongVertexCount) {
  const std::string p = Put("tet5.vtk", VtkHeader() + kVtkPoints + "CELLS 2 11\n4 0 1 2 3\n5 0 1 2 3 4\n" +
                                            "CELL_TYPES 2\n10 10\n" + kVtkScalars);
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "cell 1", "tetrahedron has 5 vertices instead of 4");
}

TEST_F(BadInput, VtkBinary) {
  const std::string p = Put("bin.vtk", "# vtk DataFile Version 3.0\nb\nBINARY\nDATASET UNSTRUCTURED_GRID\n");
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "line 3", "binary VTK legacy files are not supported", "ASCII");
}

TEST_F(BadInput, VtkOtherDataset) {
  const std::string p = Put("sp.vtk", "# vtk DataFile Version 3.0\nb\nASCII\nDATASET STRUCTURED_POINTS\n");
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "STRUCTURED_POINTS is not supported");
}

TEST_F(BadInput, VtkNotVtk) {
  const std::string p = Put("not.vtk", "hello\n");
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "line 1", "not a VTK legacy file");
}

TEST_F(BadInput, VtkMissingScalars) {
  const std::string p = Put("noscalars.vtk", VtkHeader() + kVtkPoints + kVtkCells);
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "missing scalars");
  // Cell scalars are not point scalars.
  const std::string q = Put("cellscalars.vtk", VtkHeader() + kVtkPoints + kVtkCells +
                                                   "CELL_DATA 2\nSCALARS c float\nLOOKUP_TABLE default\n1 2\n");
  EXPECT_INPUT_ERROR(ReadVtkLegacy(q), q, "missing scalars");
  // A named array that is not there.
  const std::string r = Put("named.vtk", GoodVtk());
  EXPECT_INPUT_ERROR(ReadVtkLegacy(r, "density"), r, "no POINT_DATA SCALARS array named 'density'");
}

TEST_F(BadInput, VtkPointDataCountDisagrees) {
  const std::string p = Put("pd.vtk", VtkHeader() + kVtkPoints + kVtkCells +
                                          "POINT_DATA 4\nSCALARS s float\nLOOKUP_TABLE default\n0 1 2 3\n");
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "POINT_DATA count 4 differs from the 5 points");
}

TEST_F(BadInput, VtkMissingSections) {
  const std::string p = Put("nopoints.vtk", VtkHeader());
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "no POINTS section");
  const std::string q = Put("nocells.vtk", VtkHeader() + kVtkPoints + kVtkScalars);
  EXPECT_INPUT_ERROR(ReadVtkLegacy(q), q, "no CELLS section");
  const std::string r = Put("pdfirst.vtk", VtkHeader() + kVtkScalars + kVtkPoints);
  EXPECT_INPUT_ERROR(ReadVtkLegacy(r), r, "POINT_DATA before POINTS");
  const std::string s = Put("twice.vtk", VtkHeader() + kVtkPoints + kVtkPoints);
  EXPECT_INPUT_ERROR(ReadVtkLegacy(s), s, "second POINTS section");
}

TEST_F(BadInput, Vtk51OffsetsDisagreeWithConnectivity) {
  const std::string p = Put("off51.vtk", VtkHeader("5.1") + kVtkPoints +
                                             "CELLS 3 8\nOFFSETS vtktypeint64\n0 4 7\nCONNECTIVITY vtktypeint64\n"
                                             "0 1 2 3 1 2 3 4\nCELL_TYPES 2\n10 10\n" + kVtkScalars);
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "OFFSETS do not match the CONNECTIVITY size 8");
  const std::string q = Put("dec51.vtk", VtkHeader("5.1") + kVtkPoints +
                                             "CELLS 4 8\nOFFSETS vtktypeint64\n0 6 4 8\nCONNECTIVITY vtktypeint64\n"
                                             "0 1 2 3 1 2 3 4\nCELL_TYPES 3\n10 10 10\n" + kVtkScalars);
  EXPECT_INPUT_ERROR(ReadVtkLegacy(q), q, "OFFSETS are not increasing");
}

TEST_F(BadInput, Vtk51WithOldCellLayout) {
  const std::string p = Put("old51.vtk", VtkHeader("5.1") + kVtkPoints + kVtkCells + kVtkScalars);
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "expected OFFSETS after CELLS", "version line");
}

TEST_F(BadInput, VtkMissingDataType) {
  // Without the check, "0" was taken as the type and every coordinate shifted by one.
  const std::string p = Put("notype.vtk", VtkHeader() + "POINTS 5\n0 0 0 1 0 0 0 1 0 0 0 1 1 1 1\n" +
                                              kVtkCells + kVtkScalars);
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "line 6", "expected a data type", "after POINTS, found '0'");
  const std::string q = Put("notype2.vtk", VtkHeader() + kVtkPoints + kVtkCells +
                                               "POINT_DATA 5\nSCALARS s 1\n0 1 2 3 4\n");
  EXPECT_INPUT_ERROR(ReadVtkLegacy(q), q, "expected a data type", "after SCALARS, found '1'");
}

TEST_F(BadInput, VtkUnknownKeyword) {
  const std::string p = Put("kw.vtk", GoodVtk() + "POLYGONS 1 4\n");
  EXPECT_INPUT_ERROR(ReadVtkLegacy(p), p, "line 16", "unexpected keyword 'POLYGONS'");
}

// --- PLOT3D --------------------------------------------------------------------------------------

constexpr int kNi = 3, kNj = 2, kNk = 2, kN = kNi * kNj * kNk;

std::vector<Vec3> Points() {
  std::vector<Vec3> p;
  for (int i = 0; i < kN; ++i) p.push_back({double(i % kNi), double(i / kNi % kNj), double(i / (kNi * kNj))});
  return p;
}

std::array<std::vector<double>, 5> Q() {
  std::array<std::vector<double>, 5> q;
  for (auto& f : q) f.assign(kN, 1.0);
  return q;
}

std::string Grid(const Plot3dLayout& l = {}) { return testing::EncodePlot3dGrid(l, kNi, kNj, kNk, Points(), {}); }
std::string Solution(const Plot3dLayout& l = {}) {
  return testing::EncodePlot3dSolution(l, kNi, kNj, kNk, {0.5, 0, 1e6, 0}, Q());
}

TEST_F(BadInput, Plot3dGridTruncated) {
  const std::string p = Put("cut.x", Grid().substr(0, Grid().size() - 7));
  EXPECT_INPUT_ERROR(ReadPlot3dGrid(p), p, "3x2x2 grid", "7 bytes short (truncated?)");
}

TEST_F(BadInput, Plot3dGridExtraTrailingData) {
  const std::string p = Put("extra.x", Grid() + std::string(3, '\0'));
  EXPECT_INPUT_ERROR(ReadPlot3dGrid(p), p, "3x2x2 grid", "3 bytes more than that (extra trailing data)");
}

TEST_F(BadInput, Plot3dSolutionTruncated) {
  const std::string p = Put("cut.q", Solution().substr(0, Solution().size() - 1));
  EXPECT_INPUT_ERROR(ReadPlot3dSolution(p), p, "3x2x2 solution", "1 bytes short (truncated?)");
}

TEST_F(BadInput, Plot3dSolutionTrailingDataThatIsNotPadding) {
  const std::string p = Put("tail.q", Solution() + std::string("\0\0\7", 3));
  EXPECT_INPUT_ERROR(ReadPlot3dSolution(p), p, "not zero padding",
                     "offset " + std::to_string(Solution().size() + 2));
}

TEST_F(BadInput, Plot3dGridNan) {
  std::vector<Vec3> pts = Points();
  pts[4].y = std::numeric_limits<double>::quiet_NaN();
  const std::string p = Put("nan.x", testing::EncodePlot3dGrid({}, kNi, kNj, kNk, pts, {}));
  // y of point 4: after the 12-byte header and 12 x values, 4 bytes each.
  EXPECT_INPUT_ERROR(ReadPlot3dGrid(p), p, "point 4, byte offset " + std::to_string(12 + (kN + 4) * 4),
                     "coordinate y is NaN or infinite");
}

TEST_F(BadInput, Plot3dSolutionInfinity) {
  auto q = Q();
  q[2][5] = std::numeric_limits<double>::infinity();
  Plot3dLayout l;
  l.double_precision = true;
  const std::string p = Put("inf.q", testing::EncodePlot3dSolution(l, kNi, kNj, kNk, {0, 0, 0, 0}, q));
  EXPECT_INPUT_ERROR(ReadPlot3dSolution(p), p, "point 5, q3, byte offset " + std::to_string(12 + 32 + (2 * kN + 5) * 8),
                     "value is NaN or infinite");
}

TEST_F(BadInput, Plot3dRecordMarkersDoNotFrameTheRecord) {
  Plot3dLayout l;
  l.record_markers = true;
  std::string b = Grid(l);
  b[b.size() - 1] ^= 1;  // the trailing marker of the coordinate record
  const std::string p = Put("markers.x", b);
  EXPECT_INPUT_ERROR(ReadPlot3dGrid(p), p, "record markers do not frame the record");
}

TEST_F(BadInput, Plot3dImplausibleDimensions) {
  for (const auto& dims : std::vector<std::array<int32_t, 3>>{{0, 2, 2}, {-3, 2, 2}, {3, 1, 2}, {200000, 2, 2}}) {
    Plot3dLayout l;
    testing::Plot3dEncoder e(l);
    e.Header(dims[0], dims[1], dims[2]);
    for (int i = 0; i < 3 * kN; ++i) e.Real(0);
    const std::string p = Put("dims.x", e.bytes());
    EXPECT_INPUT_ERROR(ReadPlot3dGrid(p), p, "not a single-grid PLOT3D grid file of any known layout");
  }
  const std::string tiny = Put("tiny.x", "abc");
  EXPECT_INPUT_ERROR(ReadPlot3dGrid(tiny), tiny, "size 3 bytes");
}

TEST_F(BadInput, Plot3dAbsurdDimensionsInATinyFileFailFast) {
  testing::Plot3dEncoder e(Plot3dLayout{});
  e.Header(1000, 1000, 1000);
  e.Real(0);
  ExpectFastRejection(Put("big.x", e.bytes()), kReadGrid, "truncated");
  testing::Plot3dEncoder s(Plot3dLayout{});
  s.Header(1000, 1000, 1000);
  ExpectFastRejection(Put("big.q", s.bytes()), kReadSolution, "truncated");
}

TEST_F(BadInput, Plot3dDimensionsOfGridAndSolutionDiffer) {
  const std::string g = Put("g.x", Grid());
  const std::string q = Put("s.q", testing::EncodePlot3dSolution({}, 2, 3, 2, {0, 0, 0, 0}, Q()));
  EXPECT_INPUT_ERROR(MakePlot3dGrid(g, q, "density"), q, "solution dimensions 2x3x2 differ from the grid's 3x2x2");
}

TEST_F(BadInput, Plot3dUnknownScalar) {
  const std::string g = Put("g.x", Grid());
  const std::string q = Put("s.q", Solution());
  EXPECT_INPUT_ERROR(MakePlot3dGrid(g, q, "vorticity"), q, "unknown PLOT3D scalar 'vorticity'", "density");
}

TEST_F(BadInput, Plot3dVelocityNeedsPositiveDensity) {
  auto field = Q();
  field[0][7] = 0;
  const std::string g = Put("g.x", Grid());
  const std::string q = Put("s.q", testing::EncodePlot3dSolution({}, kNi, kNj, kNk, {0, 0, 0, 0}, field));
  EXPECT_INPUT_ERROR(MakePlot3dGrid(g, q, "velocity_magnitude"), q, "point 7", "is not positive");
  EXPECT_INPUT_ERROR(MakePlot3dGrid(g, q, "pressure"), q, "point 7", "is not positive");
}

// --- tetcast binary mesh ------------------------------------------------------------------------

class BadBinaryMesh : public BadInput {
 protected:
  void SetUp() override {
    WriteBinaryMesh(MakeSynthMesh("onetet"), dir_.File("good.tcm"));
    good_ = testing::ReadFile(dir_.File("good.tcm"));
    ASSERT_GT(good_.size(), 100u);
  }
  std::string good_;
};

TEST_F(BadBinaryMesh, Truncated) {
  const std::string p = Put("cut.tcm", good_.substr(0, good_.size() - 40));
  EXPECT_INPUT_ERROR(ReadBinaryMesh(p), p, "header announces 4 vertices and 1 tets", "truncated");
  const std::string q = Put("cut2.tcm", good_.substr(0, 20));
  EXPECT_INPUT_ERROR(ReadBinaryMesh(q), q, "too short for the header (truncated)");
}

TEST_F(BadBinaryMesh, ExtraTrailingData) {
  const std::string p = Put("extra.tcm", good_ + "x");
  EXPECT_INPUT_ERROR(ReadBinaryMesh(p), p, "extra trailing data");
}

TEST_F(BadBinaryMesh, WrongMagic) {
  std::string b = good_;
  b[2] = 'X';
  const std::string p = Put("magic.tcm", b);
  EXPECT_INPUT_ERROR(ReadBinaryMesh(p), p, "byte offset 0", "bad magic");
  // LoadMesh goes by the .tcm extension and reports the same.
  EXPECT_INPUT_ERROR(LoadMesh(p), p, "bad magic");
}

TEST_F(BadBinaryMesh, WrongEndianness) {
  std::string b = good_;
  std::reverse(b.begin() + 12, b.begin() + 16);
  const std::string p = Put("endian.tcm", b);
  EXPECT_INPUT_ERROR(ReadBinaryMesh(p), p, "byte offset 12", "other byte order");
}

TEST_F(BadBinaryMesh, CorruptEndiannessTag) {
  std::string b = good_;
  b[13] = 0x7f;
  const std::string p = Put("tag.tcm", b);
  EXPECT_INPUT_ERROR(ReadBinaryMesh(p), p, "byte offset 12", "corrupt header: endianness tag");
}

TEST_F(BadBinaryMesh, BadVersion) {
  std::string b = good_;
  b[8] = 7;
  const std::string p = Put("version.tcm", b);
  EXPECT_INPUT_ERROR(ReadBinaryMesh(p), p, "byte offset 8", "format version 7 is not supported");
}

TEST_F(BadBinaryMesh, CorruptChecksum) {
  std::string b = good_;
  b[60] ^= 0x10;  // inside the positions
  const std::string p = Put("data.tcm", b);
  EXPECT_INPUT_ERROR(ReadBinaryMesh(p), p, "checksum mismatch");
  std::string c = good_;
  c.back() ^= 1;  // the checksum itself
  const std::string q = Put("sum.tcm", c);
  EXPECT_INPUT_ERROR(ReadBinaryMesh(q), q, "byte offset " + std::to_string(c.size() - 32), "checksum mismatch");
}

TEST_F(BadBinaryMesh, NameLengthTooLong) {
  std::string b = good_;
  const uint32_t len = 100000;
  std::memcpy(&b[32], &len, 4);
  const std::string p = Put("name.tcm", b);
  EXPECT_INPUT_ERROR(ReadBinaryMesh(p), p, "byte offset 32", "scalar name length 100000 exceeds 256");
}

TEST_F(BadBinaryMesh, AbsurdCountsFailFast) {
  std::string b = good_;
  const uint64_t nv = uint64_t{1} << 40;
  std::memcpy(&b[16], &nv, 8);
  ExpectFastRejection(Put("nv40.tcm", b), kReadBinary, "exceed 32-bit indices");
  const uint64_t nv32 = 4000000000u;
  std::memcpy(&b[16], &nv32, 8);
  ExpectFastRejection(Put("nv32.tcm", b), kReadBinary, "truncated");
}

TEST_F(BadBinaryMesh, NanAndOutOfRangeIndexAreCaughtByValidation) {
  // The writer does not validate, so these files have correct checksums.
  Mesh m = MakeSynthMesh("onetet");
  m.points[2].z = std::numeric_limits<double>::quiet_NaN();
  WriteBinaryMesh(m, dir_.File("nan.tcm"));
  EXPECT_INPUT_ERROR(LoadMesh(dir_.File("nan.tcm")), dir_.File("nan.tcm"), "vertex 2", "coordinate is NaN or infinite");
  m = MakeSynthMesh("onetet");
  m.scalars[3] = -std::numeric_limits<double>::infinity();
  WriteBinaryMesh(m, dir_.File("inf.tcm"));
  EXPECT_INPUT_ERROR(LoadMesh(dir_.File("inf.tcm")), dir_.File("inf.tcm"), "vertex 3", "scalar is NaN or infinite");
  m = MakeSynthMesh("onetet");
  m.tets[0][1] = 9;
  WriteBinaryMesh(m, dir_.File("range.tcm"));
  EXPECT_INPUT_ERROR(LoadMesh(dir_.File("range.tcm")), dir_.File("range.tcm"), "tet 0",
                     "vertex index 9 out of range [0, 4)");
}

TEST_F(BadInput, WritersRejectAMeshWithoutAScalarPerVertex) {
  // Found while fixing the fuzz finding above: both writers read mesh.scalars[i] for every vertex.
  Mesh m = MakeSynthMesh("onetet");
  m.scalars.pop_back();
  EXPECT_INPUT_ERROR(WriteBinaryMesh(m, dir_.File("s.tcm")), dir_.File("s.tcm"), "4 vertices but 3 scalars");
  EXPECT_INPUT_ERROR(WriteOff(m, dir_.File("s.off")), dir_.File("s.off"), "4 vertices but 3 scalars");
  EXPECT_FALSE(std::filesystem::exists(dir_.File("s.tcm")));
  EXPECT_FALSE(std::filesystem::exists(dir_.File("s.off")));
}

// --- files that are not there or not files -------------------------------------------------------

TEST_F(BadInput, MissingFile) {
  const std::string p = dir_.File("nothere.off");
  EXPECT_INPUT_ERROR(LoadMesh(p), p, "cannot open", "No such file");
  const std::string q = dir_.File("nothere");
  EXPECT_INPUT_ERROR(LoadMesh(q), q, "cannot open", "No such file");
}

TEST_F(BadInput, Directory) {
  std::filesystem::create_directories(dir_.File("d.off"));
  EXPECT_INPUT_ERROR(LoadMesh(dir_.File("d.off")), dir_.File("d.off"), "is a directory");
  EXPECT_INPUT_ERROR(ReadPlot3dGrid(dir_.File("d.off")), dir_.File("d.off"), "is a directory");
}

TEST_F(BadInput, UnknownFormat) {
  const std::string p = Put("mesh.stl", "solid x\n");
  EXPECT_INPUT_ERROR(LoadMesh(p), p, "unknown mesh format");
  EXPECT_INPUT_ERROR(SaveMesh(MakeSynthMesh("onetet"), dir_.File("out.stl")), dir_.File("out.stl"),
                     "unknown output format (use .off, .tcm or .vtk)");
}

// --- the command-line tool ------------------------------------------------------------------------

// Runs the tetcast binary built beside this test binary (both go to <build>/bin).
class Cli : public BadInput {
 protected:
  void SetUp() override {
    const auto self = std::filesystem::read_symlink("/proc/self/exe");
    tool_ = (self.parent_path() / "tetcast").string();
    if (!std::filesystem::exists(tool_)) GTEST_SKIP() << "no tetcast binary beside the tests: " << tool_;
  }
  // Exit code of `tetcast args`; its stderr goes to err_.
  int Run(const std::string& args) {
    const std::string cmd = "'" + tool_ + "' " + args + " >'" + dir_.File("stdout") + "' 2>'" +
                            dir_.File("stderr") + "'";
    const int status = std::system(cmd.c_str());
    err_ = testing::ReadFile(dir_.File("stderr"));
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  // Files in the scratch directory whose name starts with `prefix`.
  std::vector<std::string> FilesStartingWith(const std::string& prefix) {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(dir_.File("")))
      if (e.path().filename().string().rfind(prefix, 0) == 0) out.push_back(e.path().filename().string());
    return out;
  }
  std::string tool_, err_;
};

TEST_F(Cli, InfoOnBadInputExitsWith2AndNamesTheFile) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"cut.off", std::string("5 2\n") + kFiveVertices + "0 1 2 3\n1 2"},
      {"wedge.vtk", VtkHeader() + "POINTS 6 float\n0 0 0 1 0 0 0 1 0 0 0 1 1 0 1 0 1 1\n"
                                  "CELLS 1 7\n6 0 1 2 3 4 5\nCELL_TYPES 1\n13\nPOINT_DATA 6\n"
                                  "SCALARS s float\nLOOKUP_TABLE default\n0 0 0 0 0 0\n"},
      {"bad.tcm", "TCMESH"},
      {"three.off", "6 3\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 -1 0\n1 1 1 0\n0 1 2 3\n0 1 2 4\n0 1 2 5\n"},
  };
  for (const auto& [name, text] : cases) {
    SCOPED_TRACE(name);
    const std::string p = Put(name, text);
    EXPECT_EQ(Run("info '" + p + "'"), 2);
    EXPECT_NE(err_.find(p), std::string::npos) << err_;
    EXPECT_NE(err_.find("error"), std::string::npos) << err_;
  }
  EXPECT_EQ(Run("info '" + dir_.File("missing.off") + "'"), 2);
  EXPECT_NE(err_.find(dir_.File("missing.off")), std::string::npos) << err_;
  EXPECT_NE(err_.find("No such file"), std::string::npos) << err_;
}

TEST_F(Cli, InfoOnGoodInputSucceeds) {
  // The control case: the same command on a valid mesh exits 0.
  const std::string p = Put("good.off", std::string("5 2\n") + kFiveVertices + "0 1 2 3\n1 2 3 4\n");
  EXPECT_EQ(Run("info '" + p + "'"), 0) << err_;
}

TEST_F(Cli, ConvertOfBadInputLeavesNoOutput) {
  const std::string out = dir_.File("OUT.tcm");
  for (const std::string& text : {std::string("5 2\n") + kFiveVertices + "0 1 2 3\n1 2",
                                  std::string("5 2\n") + kFiveVertices + "0 1 2 3\n1 2 3 9\n",
                                  std::string("5 2\n") + kFiveVertices + "0 1 2 3\n1 2 3 4\n7\n"}) {
    const std::string p = Put("BAD.off", text);
    const int rc = Run("mesh convert '" + p + "' -o '" + out + "'");
    EXPECT_NE(rc, 0);
    EXPECT_EQ(rc, 2);
    EXPECT_NE(err_.find(p), std::string::npos) << err_;
    EXPECT_EQ(FilesStartingWith("OUT.tcm"), std::vector<std::string>{}) << "output left behind";
  }
  // Control: a good input does produce OUT.tcm (and nothing else).
  const std::string good = Put("GOOD.off", std::string("5 2\n") + kFiveVertices + "0 1 2 3\n1 2 3 4\n");
  EXPECT_EQ(Run("mesh convert '" + good + "' -o '" + out + "'"), 0) << err_;
  EXPECT_EQ(FilesStartingWith("OUT.tcm"), std::vector<std::string>{"OUT.tcm"});
}

TEST_F(Cli, ConvertToAnUnwritablePlaceFailsCleanly) {
  const std::string good = Put("GOOD.off", std::string("5 2\n") + kFiveVertices + "0 1 2 3\n1 2 3 4\n");
  const std::string out = dir_.File("no_such_dir/OUT.tcm");
  EXPECT_EQ(Run("mesh convert '" + good + "' -o '" + out + "'"), 2);
  EXPECT_NE(err_.find(out), std::string::npos) << err_;
  EXPECT_NE(err_.find("cannot open for writing"), std::string::npos) << err_;
}

TEST_F(Cli, Plot3dOfBadSolutionLeavesNoOutput) {
  const std::string g = Put("g.x", Grid());
  const std::string q = Put("s.q", Solution().substr(0, 50));
  EXPECT_EQ(Run("mesh plot3d '" + g + "' '" + q + "' -o '" + dir_.File("P.tcm") + "'"), 2);
  EXPECT_NE(err_.find(q), std::string::npos) << err_;
  EXPECT_EQ(FilesStartingWith("P.tcm"), std::vector<std::string>{});
}

TEST_F(Cli, UsageErrorsExitWith2) {
  EXPECT_EQ(Run("info"), 2);
  EXPECT_EQ(Run("mesh plot3d '" + dir_.File("nothere.x") + "' '" + dir_.File("nothere.q") + "' -o x.tcm"), 2);
  EXPECT_EQ(Run("--help"), 0);
}

}  // namespace
}  // namespace tetcast
