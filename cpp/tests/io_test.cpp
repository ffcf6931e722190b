// The mesh readers on good input: exact round trips, every OFF variant, VTK legacy 3.0 and 5.1,
// and PLOT3D in every layout the reader claims to detect, each written here with known contents.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/binary_mesh.h"
#include "io/mesh_io.h"
#include "io/off_io.h"
#include "io/plot3d.h"
#include "io/vtk_legacy.h"
#include "mesh/synth.h"
#include "file_helpers.h"
#include "plot3d_writer.h"
#include "test_data.h"

namespace tetcast {
namespace {

using testing::TempDir;
using testing::WriteFile;

// Bitwise, so that -0.0 vs 0.0 or a lost last digit is a failure.
void ExpectSameBits(double got, double want, const std::string& what) {
  EXPECT_EQ(std::bit_cast<uint64_t>(got), std::bit_cast<uint64_t>(want))
      << what << ": got " << got << ", want " << want;
}

void ExpectSameMesh(const Mesh& got, const Mesh& want) {
  ASSERT_EQ(got.points.size(), want.points.size());
  ASSERT_EQ(got.scalars.size(), want.scalars.size());
  ASSERT_EQ(got.tets.size(), want.tets.size());
  for (std::size_t i = 0; i < want.points.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      ExpectSameBits(got.points[i][c], want.points[i][c], "point " + std::to_string(i));
    ExpectSameBits(got.scalars[i], want.scalars[i], "scalar " + std::to_string(i));
  }
  for (std::size_t t = 0; t < want.tets.size(); ++t) EXPECT_EQ(got.tets[t], want.tets[t]) << "tet " << t;
}

// Values that a careless text writer would not round-trip: negative zero, a subnormal, extremes,
// and decimals with no short binary form.
Mesh AwkwardMesh() {
  Mesh m;
  m.points = {{-0.0, 0.1, 1e300}, {5e-324, -1e-300, 3.141592653589793},
              {1.0 / 3.0, -2.5e-8, 123456789.123456789}, {0.7, 0.2, -0.3}};
  m.scalars = {-0.0, 1.0 / 7.0, 6.02214076e23, -1e-310};
  m.tets = {{0, 1, 2, 3}, {3, 2, 1, 0}};
  m.scalar_name = "awkward name with spaces";
  return m;
}

std::vector<Mesh> RoundTripMeshes() {
  std::vector<Mesh> out = {AwkwardMesh()};
  for (const char* name : {"onetet", "box", "cavity", "delaunay"}) out.push_back(MakeSynthMesh(name));
  return out;
}

TEST(RoundTrip, OffGivesBackIdenticalMesh) {
  TempDir dir;
  for (const Mesh& m : RoundTripMeshes()) {
    SCOPED_TRACE(m.source);
    const std::string path = dir.File("m.off");
    WriteOff(m, path);
    ExpectSameMesh(ReadOff(path, IndexBase::kZero), m);
    // Auto-detection must not mistake WriteOff's 0-based output for 1-based.
    ExpectSameMesh(ReadOff(path), m);
  }
}

// The VTK writer feeds VTK-based peers; its output must read back bit for bit, here and in VTK
// (tests/python/test_peers_stage.py reads it with VTK's own reader where the wheel is installed).
TEST(RoundTrip, VtkLegacyGivesBackIdenticalMesh) {
  TempDir dir;
  for (const Mesh& m : RoundTripMeshes()) {
    SCOPED_TRACE(m.source);
    const std::string path = dir.File("m.vtk");
    SaveMesh(m, path);
    const Mesh back = ReadVtkLegacy(path);
    ExpectSameMesh(back, m);
    // Array names are single tokens in the format.
    EXPECT_EQ(back.scalar_name.find(' '), std::string::npos) << back.scalar_name;
  }
}

TEST(RoundTrip, BinaryMeshGivesBackIdenticalMesh) {
  TempDir dir;
  for (const Mesh& m : RoundTripMeshes()) {
    SCOPED_TRACE(m.source);
    const std::string path = dir.File("m.tcm");
    WriteBinaryMesh(m, path);
    EXPECT_TRUE(LooksLikeBinaryMesh(path));
    const Mesh back = ReadBinaryMesh(path);
    ExpectSameMesh(back, m);
    EXPECT_EQ(back.scalar_name, m.scalar_name);
  }
}

// Regression (fuzz_binary_mesh): a mesh without vertices made the reader memcpy into a null
// vector data() pointer, undefined behaviour that the sanitizer build (TETCAST_SANITIZE) reports.
TEST(RoundTrip, EmptyMesh) {
  TempDir dir;
  Mesh empty;
  empty.scalar_name = "";
  WriteBinaryMesh(empty, dir.File("e.tcm"));
  const Mesh b = ReadBinaryMesh(dir.File("e.tcm"));
  ExpectSameMesh(b, empty);
  EXPECT_EQ(b.scalar_name, "");
  WriteOff(empty, dir.File("e.off"));
  ExpectSameMesh(ReadOff(dir.File("e.off")), empty);
}

TEST(RoundTrip, SaveAndLoadMeshChooseTheFormat) {
  TempDir dir;
  const Mesh m = MakeSynthMesh("cshape");
  for (const char* name : {"c.off", "c.tcm", "C.OFF"}) {
    SCOPED_TRACE(name);
    SaveMesh(m, dir.File(name));
    ValidationReport report;
    ExpectSameMesh(LoadMesh(dir.File(name), {}, &report), m);
    EXPECT_EQ(report.inverted_tets_fixed, 0u);
  }
  // A binary mesh is recognised by its magic whatever its name.
  SaveMesh(m, dir.File("c.tcm"));
  std::rename(dir.File("c.tcm").c_str(), dir.File("c.data").c_str());
  ExpectSameMesh(LoadMesh(dir.File("c.data")), m);
}

TEST(RoundTrip, WritersLeaveNoTemporaryFiles) {
  TempDir dir;
  const Mesh m = MakeSynthMesh("onetet");
  WriteOff(m, dir.File("a.off"));
  WriteBinaryMesh(m, dir.File("a.tcm"));
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir.File("")))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"a.off", "a.tcm"}));
}

// A writer killed mid-write leaves "<path>.tmp.<pid>"; the next write of the same file removes it
// when that process is gone, and leaves a live process's temporary (pid 1 is always alive) alone.
TEST(RoundTrip, AWriteRemovesTheTemporaryOfAKilledWriter) {
  TempDir dir;
  const std::string dead = dir.File("a.off.tmp.999999999"), live = dir.File("a.off.tmp.1");
  const std::string other = dir.File("b.off.tmp.999999999");
  for (const std::string& p : {dead, live, other}) std::fclose(std::fopen(p.c_str(), "w"));
  WriteOff(MakeSynthMesh("onetet"), dir.File("a.off"));
  EXPECT_FALSE(std::filesystem::exists(dead));
  EXPECT_TRUE(std::filesystem::exists(live));
  EXPECT_TRUE(std::filesystem::exists(other));  // another file's temporary
}

// --- OFF variants -------------------------------------------------------------------------------

// Two tets sharing a face; vertex 4 is (1, 1, 1). Scalars 0.5 .. 4.5.
Mesh TwoTets() {
  Mesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  m.scalars = {0.5, 1.5, 2.5, 3.5, 4.5};
  m.tets = {{0, 1, 2, 3}, {1, 2, 3, 4}};
  return m;
}

const char* kTwoTetVertices =
    "0 0 0 0.5\n1 0 0 1.5\n0 1 0 2.5\n0 0 1 3.5\n1 1 1 4.5\n";

Mesh ParseOffText(const std::string& text, IndexBase base = IndexBase::kAuto) {
  return ParseOff(text, "test.off", base);
}

TEST(Off, CountsOnOneLine) {
  ExpectSameMesh(ParseOffText(std::string("5 2\n") + kTwoTetVertices + "0 1 2 3\n1 2 3 4\n"), TwoTets());
}

TEST(Off, CountsOnTwoLines) {
  ExpectSameMesh(ParseOffText(std::string("5\n2\n") + kTwoTetVertices + "0 1 2 3\n1 2 3 4\n"), TwoTets());
}

TEST(Off, KeywordCommentsAndCrlf) {
  std::string text = std::string("OFF\n# a comment line\n5 2   # counts\n") + kTwoTetVertices +
                     "0 1 2 3\n# between tets\n1 2 3 4\n";
  ExpectSameMesh(ParseOffText(text), TwoTets());
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  ExpectSameMesh(ParseOffText(crlf), TwoTets());
}

TEST(Off, NumberSpellings) {
  const Mesh m = ParseOffText("4 1\n+1.5 -.25 1e-3 0\n2. 0 0 1E2\n0 1 0 -0\n0 0 1 1e-400\n0 1 2 3\n");
  EXPECT_EQ(m.points[0].x, 1.5);
  EXPECT_EQ(m.points[0].y, -0.25);
  EXPECT_EQ(m.points[0].z, 1e-3);
  EXPECT_EQ(m.points[1].x, 2.0);
  EXPECT_EQ(m.scalars[1], 100.0);
  EXPECT_TRUE(std::signbit(m.scalars[2]));
  EXPECT_EQ(m.scalars[3], 0.0);  // underflows to zero rather than being rejected
}

TEST(Off, OneBasedIndicesAreDetected) {
  ExpectSameMesh(ParseOffText(std::string("5 2\n") + kTwoTetVertices + "1 2 3 4\n2 3 4 5\n"), TwoTets());
}

TEST(Off, ZeroBasedIndicesAreDetected) {
  // Vertex 0 unused and the highest index nv - 1: still 0-based.
  const Mesh m = ParseOffText(std::string("5 1\n") + kTwoTetVertices + "1 2 3 4\n");
  ASSERT_EQ(m.tets.size(), 1u);
  EXPECT_EQ(m.tets[0], (Tet{1, 2, 3, 4}));
}

TEST(Off, ExplicitIndexBaseOverridesDetection) {
  // 1..4 with 5 vertices is valid either way; detection says 0-based, the caller decides.
  const std::string text = std::string("5 1\n") + kTwoTetVertices + "1 2 3 4\n";
  EXPECT_EQ(ParseOffText(text, IndexBase::kZero).tets[0], (Tet{1, 2, 3, 4}));
  EXPECT_EQ(ParseOffText(text, IndexBase::kOne).tets[0], (Tet{0, 1, 2, 3}));
  EXPECT_EQ(ParseOffText(text, IndexBase::kAuto).tets[0], (Tet{1, 2, 3, 4}));
}

TEST(Off, FourPrefixOnTetLines) {
  ExpectSameMesh(ParseOffText(std::string("5 2\n") + kTwoTetVertices + "4 0 1 2 3\n4 1 2 3 4\n"), TwoTets());
  ExpectSameMesh(ParseOffText(std::string("5 2\n") + kTwoTetVertices + "4 1 2 3 4\n4 2 3 4 5\n"), TwoTets());
}

TEST(Off, ReadOffUsesThePathAsSource) {
  TempDir dir;
  WriteFile(dir.File("t.off"), std::string("5 2\n") + kTwoTetVertices + "0 1 2 3\n1 2 3 4\n");
  EXPECT_EQ(ReadOff(dir.File("t.off")).source, dir.File("t.off"));
}

// --- VTK legacy ----------------------------------------------------------------------------------

// A VTK legacy writer for the tests, in the old (counted cell lists) or the 5.1 (OFFSETS /
// CONNECTIVITY) layout, with enough digits to round-trip a double.
std::string VtkText(const Mesh& m, bool v51) {
  std::string s = v51 ? "# vtk DataFile Version 5.1\n" : "# vtk DataFile Version 3.0\n";
  s += "written by io_test\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  char buf[128];
  s += "POINTS " + std::to_string(m.points.size()) + " double\n";
  for (const Vec3& p : m.points) {
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", p.x, p.y, p.z);
    s += buf;
  }
  const std::size_t nt = m.tets.size();
  if (v51) {
    s += "CELLS " + std::to_string(nt + 1) + " " + std::to_string(4 * nt) + "\nOFFSETS vtktypeint64\n";
    for (std::size_t t = 0; t <= nt; ++t) s += std::to_string(4 * t) + "\n";
    s += "CONNECTIVITY vtktypeint64\n";
    for (const Tet& t : m.tets)
      s += std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + " " +
           std::to_string(t[3]) + "\n";
  } else {
    s += "CELLS " + std::to_string(nt) + " " + std::to_string(5 * nt) + "\n";
    for (const Tet& t : m.tets)
      s += "4 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + " " +
           std::to_string(t[3]) + "\n";
  }
  s += "CELL_TYPES " + std::to_string(nt) + "\n";
  for (std::size_t t = 0; t < nt; ++t) s += "10\n";
  s += "POINT_DATA " + std::to_string(m.points.size()) + "\nSCALARS " + m.scalar_name +
       " double 1\nLOOKUP_TABLE default\n";
  for (double v : m.scalars) {
    std::snprintf(buf, sizeof buf, "%.17g\n", v);
    s += buf;
  }
  return s;
}

TEST(Vtk, Version3And51RoundTripSyntheticMeshes) {
  TempDir dir;
  for (const char* name : {"onetet", "box", "torus"}) {
    Mesh m = MakeSynthMesh(name);
    m.scalar_name = "field";
    for (bool v51 : {false, true}) {
      SCOPED_TRACE(std::string(name) + (v51 ? " 5.1" : " 3.0"));
      const std::string path = dir.File(std::string(name) + ".vtk");
      WriteFile(path, VtkText(m, v51));
      const Mesh back = ReadVtkLegacy(path);
      ExpectSameMesh(back, m);
      EXPECT_EQ(back.scalar_name, "field");
      EXPECT_EQ(back.source, path);
    }
  }
}

constexpr const char* kVtk30 = R"(# vtk DataFile Version 3.0
two tets
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 5 float
0 0 0  1 0 0  0 1 0
0 0 1  1 1 1
CELLS 2 10
4 0 1 2 3
4 1 2 3 4
CELL_TYPES 2
10 10
CELL_DATA 2
SCALARS cell_id int 1
LOOKUP_TABLE default
0 1
POINT_DATA 5
VECTORS velocity float
1 0 0 1 0 0 1 0 0 1 0 0 1 0 0
SCALARS first float 1
LOOKUP_TABLE default
9 9 9 9 9
SCALARS temperature double 1
LOOKUP_TABLE my_table
0.5 1.5 2.5 3.5 4.5
NORMALS n float
0 0 1 0 0 1 0 0 1 0 0 1 0 0 1
)";

// As VTK 9 writes it: METADATA blocks after arrays (each ending at a blank line), OFFSETS and
// CONNECTIVITY, and a second point array as a FIELD.
constexpr const char* kVtk51 = R"(# vtk DataFile Version 5.1
vtk output
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 5 float
0 0 0 1 0 0 0 1 0 
0 0 1 1 1 1 
METADATA
INFORMATION 2
NAME L2_NORM_RANGE LOCATION vtkDataArray
DATA 2 0 1.73205 
NAME L2_NORM_FINITE_RANGE LOCATION vtkDataArray
DATA 2 0 1.73205 

CELLS 3 8
OFFSETS vtktypeint64
0 4 8 
CONNECTIVITY vtktypeint64
0 1 2 3 1 2 3 4 
CELL_TYPES 2
10
10

POINT_DATA 5
SCALARS temperature double
LOOKUP_TABLE default
0.5 1.5 2.5 3.5 4.5 
METADATA
INFORMATION 0

FIELD FieldData 2
pressure 1 5 double
10 11 12 13 14 
METADATA
INFORMATION 0

vel 3 5 float
0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 
)";

TEST(Vtk, Version30WithSeveralArraysTakesTheFirstOrTheNamedScalars) {
  Mesh m = ParseVtkLegacy(kVtk30, "a.vtk");
  EXPECT_EQ(m.scalar_name, "first");
  EXPECT_EQ(m.scalars, std::vector<double>(5, 9.0));
  m = ParseVtkLegacy(kVtk30, "a.vtk", "temperature");
  ExpectSameMesh(m, TwoTets());
  EXPECT_EQ(m.scalar_name, "temperature");
}

TEST(Vtk, Version51AsWrittenByVtk9) {
  Mesh m = ParseVtkLegacy(kVtk51, "b.vtk");
  ExpectSameMesh(m, TwoTets());
  EXPECT_EQ(m.scalar_name, "temperature");
  // A FIELD point array can be chosen by name.
  m = ParseVtkLegacy(kVtk51, "b.vtk", "pressure");
  EXPECT_EQ(m.scalar_name, "pressure");
  EXPECT_EQ(m.scalars, (std::vector<double>{10, 11, 12, 13, 14}));
}

TEST(Vtk, ColourTablesAndOtherArraysAreSkipped) {
  std::string tensors;  // 9 per point
  for (int i = 0; i < 45; ++i) tensors += "0 ";
  const std::string full = std::string(kVtk30) + "LOOKUP_TABLE my_table 2\n0 0 0 1 1 1 1 1\nTENSORS t float\n" +
                           tensors + "\nTEXTURE_COORDINATES uv 2 float\n0 0 0 0 0 0 0 0 0 0\n"
                           "COLOR_SCALARS c 3\n0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n";
  const Mesh m = ParseVtkLegacy(full, "a.vtk", "temperature");
  ExpectSameMesh(m, TwoTets());
}

TEST(Vtk, FieldArrayIsUsedWhenThereAreNoScalars) {
  const std::string text =
      "# vtk DataFile Version 5.1\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n"
      "0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 2 4\nOFFSETS vtktypeint64\n0 4\nCONNECTIVITY vtktypeint64\n"
      "0 1 2 3\nCELL_TYPES 1\n10\nPOINT_DATA 4\nFIELD FieldData 1\nrho 1 4 double\n1 2 3 4\n";
  const Mesh m = ParseVtkLegacy(text, "f.vtk");
  EXPECT_EQ(m.scalar_name, "rho");
  EXPECT_EQ(m.scalars, (std::vector<double>{1, 2, 3, 4}));
}

TEST(Vtk, LoadMeshRecognisesVtkByContent) {
  TempDir dir;
  WriteFile(dir.File("mesh.txt"), kVtk51);
  ExpectSameMesh(LoadMesh(dir.File("mesh.txt")), TwoTets());
}

// --- PLOT3D --------------------------------------------------------------------------------------

constexpr int kNi = 3, kNj = 2, kNk = 2;

// Dyadic values, exact in single precision, different in every point and coordinate.
std::vector<Vec3> GridPoints() {
  std::vector<Vec3> p;
  for (int k = 0; k < kNk; ++k)
    for (int j = 0; j < kNj; ++j)
      for (int i = 0; i < kNi; ++i) p.push_back({0.5 * i + 0.125 * j, 0.75 * j - 0.25 * k, 1.5 * k + 0.0625 * i});
  return p;
}

std::vector<int> Iblank() {
  std::vector<int> v;
  for (int i = 0; i < kNi * kNj * kNk; ++i) v.push_back(i % 3 == 0 ? 0 : (i % 3 == 1 ? 1 : -1));
  return v;
}

std::array<std::vector<double>, 5> QFields() {
  std::array<std::vector<double>, 5> q;
  for (int f = 0; f < 5; ++f)
    for (int i = 0; i < kNi * kNj * kNk; ++i) q[f].push_back(1.0 + f + 0.25 * i);
  return q;
}

void ExpectSameLayout(const Plot3dLayout& got, const Plot3dLayout& want, bool check_iblank) {
  EXPECT_EQ(got.big_endian, want.big_endian);
  EXPECT_EQ(got.record_markers, want.record_markers);
  EXPECT_EQ(got.grid_count, want.grid_count);
  EXPECT_EQ(got.double_precision, want.double_precision);
  if (check_iblank) {
    EXPECT_EQ(got.iblank, want.iblank);
  }
}

TEST(Plot3d, GridIsReadInEveryLayout) {
  TempDir dir;
  const auto points = GridPoints();
  for (const Plot3dLayout& l : testing::AllPlot3dLayouts(true)) {
    SCOPED_TRACE(l.Describe());
    const std::string path = dir.File("g.x");
    WriteFile(path, testing::EncodePlot3dGrid(l, kNi, kNj, kNk, points, Iblank()));
    const Plot3dGrid g = ReadPlot3dGrid(path);
    ExpectSameLayout(g.layout, l, true);
    EXPECT_EQ(g.ni, kNi);
    EXPECT_EQ(g.nj, kNj);
    EXPECT_EQ(g.nk, kNk);
    ASSERT_EQ(g.points.size(), points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(g.points[i][c], points[i][c]) << "point " << i;
    EXPECT_EQ(g.iblank, l.iblank ? Iblank() : std::vector<int>{});
  }
}

TEST(Plot3d, SolutionIsReadInEveryLayoutWithAndWithoutPadding) {
  TempDir dir;
  const auto q = QFields();
  for (const Plot3dLayout& l : testing::AllPlot3dLayouts(false))
    for (std::size_t padding : {std::size_t{0}, std::size_t{484}}) {
      SCOPED_TRACE(l.Describe() + ", padding " + std::to_string(padding));
      const std::string path = dir.File("s.q");
      WriteFile(path, testing::EncodePlot3dSolution(l, kNi, kNj, kNk, {0.5, 2.25, 1e6, 0.125}, q, padding));
      const Plot3dSolution s = ReadPlot3dSolution(path);
      ExpectSameLayout(s.layout, l, false);
      EXPECT_EQ(s.padding_bytes, padding);
      EXPECT_EQ(s.ni, kNi);
      EXPECT_EQ(s.nj, kNj);
      EXPECT_EQ(s.nk, kNk);
      EXPECT_EQ(s.mach, 0.5);
      EXPECT_EQ(s.alpha, 2.25);
      EXPECT_EQ(s.reynolds, 1e6);
      EXPECT_EQ(s.time, 0.125);
      for (int f = 0; f < 5; ++f) EXPECT_EQ(s.q[f], q[f]) << "q" << f + 1;
    }
}

// Regression: the layouts were tried single precision first and trailing zeros accepted as
// padding, so a double-precision file whose last fields are zero was read as single precision.
// (The padded single-precision files of the test above check the opposite preference.)
TEST(Plot3d, DoubleSolutionEndingInZerosIsNotTakenForPaddedSingle) {
  Plot3dLayout l;
  l.double_precision = true;
  auto q = QFields();
  for (int f = 2; f < 5; ++f) q[f].assign(q[f].size(), 0.0);
  const Plot3dSolution s =
      ParsePlot3dSolution(testing::EncodePlot3dSolution(l, kNi, kNj, kNk, {0, 0, 0, 0}, q), "z.q");
  EXPECT_TRUE(s.layout.double_precision);
  EXPECT_EQ(s.padding_bytes, 0u);
  for (int f = 0; f < 5; ++f) EXPECT_EQ(s.q[f], q[f]) << "q" << f + 1;
}

TEST(Plot3d, MakePlot3dGridCombinesGridAndSolution) {
  TempDir dir;
  Plot3dLayout l;
  l.record_markers = true;
  l.big_endian = false;
  WriteFile(dir.File("g.x"), testing::EncodePlot3dGrid(l, kNi, kNj, kNk, GridPoints(), {}));
  WriteFile(dir.File("s.q"), testing::EncodePlot3dSolution(l, kNi, kNj, kNk, {0, 0, 0, 0}, QFields()));
  const StructuredGrid g = MakePlot3dGrid(dir.File("g.x"), dir.File("s.q"), "energy");
  EXPECT_EQ(g.ni * g.nj * g.nk, kNi * kNj * kNk);
  EXPECT_EQ(g.scalars, QFields()[4]);
  EXPECT_EQ(g.scalar_name, "energy");
}

// One point with rho = 2, momentum (2, 4, 4) (|m| = 6), energy 20; a second with rho = 0.5,
// momentum (0, -3, 0), energy 10.
Plot3dSolution HandSolution() {
  Plot3dSolution s;
  s.ni = 2, s.nj = 1, s.nk = 1;
  s.q[0] = {2, 0.5};
  s.q[1] = {2, 0};
  s.q[2] = {4, -3};
  s.q[3] = {4, 0};
  s.q[4] = {20, 10};
  return s;
}

TEST(Plot3d, DerivedScalarsMatchHandComputation) {
  const Plot3dSolution s = HandSolution();
  const auto get = [&](const char* name) { return Plot3dScalar(s, name, "hand.q"); };
  EXPECT_EQ(get("density"), (std::vector<double>{2, 0.5}));
  EXPECT_EQ(get("x_momentum"), (std::vector<double>{2, 0}));
  EXPECT_EQ(get("y_momentum"), (std::vector<double>{4, -3}));
  EXPECT_EQ(get("z_momentum"), (std::vector<double>{4, 0}));
  EXPECT_EQ(get("energy"), (std::vector<double>{20, 10}));
  // |m| = 6 and 3; |v| = |m| / rho = 3 and 6.
  EXPECT_EQ(get("momentum_magnitude"), (std::vector<double>{6, 3}));
  EXPECT_EQ(get("velocity_magnitude"), (std::vector<double>{3, 6}));
  // p = (gamma - 1) (e - |m|^2 / (2 rho)), gamma = 1.4: 0.4 (20 - 36/4) = 4.4; 0.4 (10 - 9) = 0.4.
  const auto p = get("pressure");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p[0], 4.4, 1e-12);
  EXPECT_NEAR(p[1], 0.4, 1e-12);
  // Every advertised name is computable.
  for (const std::string& name : Plot3dScalarNames()) EXPECT_EQ(Plot3dScalar(s, name, "hand.q").size(), 2u);
}

TEST(Plot3d, PublicBluntFinLayoutIsDetected) {
  TETCAST_REQUIRE_DATA(x, "bluntfin/bluntfinxyz.bin");
  TETCAST_REQUIRE_DATA(q, "bluntfin/bluntfinq.bin");
  const Plot3dGrid g = ReadPlot3dGrid(x);
  EXPECT_TRUE(g.layout.big_endian);
  EXPECT_FALSE(g.layout.record_markers);
  EXPECT_FALSE(g.layout.double_precision);
  EXPECT_TRUE(g.iblank.empty());
  EXPECT_EQ(ReadPlot3dSolution(q).padding_bytes, 484u);  // per the dataset's provenance
}

}  // namespace
}  // namespace tetcast
