// Hexahedral meshes: topology, readers and every hex-capable renderer.
//
// Two small grids carry the tests: a 6 x 6 x 6 grid of planar hexes with a 2 x 2 x 2 cavity cut
// out of its middle (holes: rays leave the mesh and come back), and the same grid with every
// vertex jittered, whose quadrilateral faces are not planar (the split along a diagonal is then a
// real choice, and both cells of a quad must make the same one). The renderers are checked
// against `reference` on the hex meshes with the agreement criteria of the tet renderer tests
// (render_test_util.h), and against themselves on the 5-tet split where the two models
// interpolate the same (a linear scalar on planar hexes).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/mesh_io.h"
#include "io/off_io.h"
#include "io/plot3d.h"
#include "io/vtk_legacy.h"
#include "mesh/hex.h"
#include "mesh/structured_grid.h"
#include "mesh/topology.h"
#include "mesh/validate.h"
#include "file_helpers.h"
#include "plot3d_writer.h"
#include "render/frame/mixed_cells.h"
#include "render_test_util.h"
#include "test_data.h"

namespace tetcast {
namespace {

using testing::ExpectAgreement;
using testing::RenderMesh;
using testing::RenderResult;

constexpr int kCells = 6;  // cells per axis

// A cell of the 2 x 2 x 2 block in the middle of the grid (removed for the cavity).
bool InCavity(int i, int j, int k) {
  auto mid = [](int c) { return c == kCells / 2 - 1 || c == kCells / 2; };
  return mid(i) && mid(j) && mid(k);
}

// The unit cube cut into kCells^3 cells. `jitter` moves every vertex by up to that share of a
// cell in each coordinate (fixed seed), which makes the quads non-planar; `linear` gives a scalar
// linear in position, otherwise a smooth non-linear one.
StructuredGrid UnitGrid(double jitter, bool linear) {
  StructuredGrid g;
  g.ni = g.nj = g.nk = kCells + 1;
  g.source = jitter > 0 ? "jittered-grid" : "planar-grid";
  g.scalar_name = "test";
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1, 1);
  const double h = 1.0 / kCells;
  for (int k = 0; k <= kCells; ++k)
    for (int j = 0; j <= kCells; ++j)
      for (int i = 0; i <= kCells; ++i) {
        Vec3 p{i * h, j * h, k * h};
        if (jitter > 0) {
          const double dx = u(rng), dy = u(rng), dz = u(rng);
          p = p + Vec3{dx, dy, dz} * (jitter * h);
        }
        // A shear keeps the planar grid's hexes planar but not axis-aligned (no ray runs along a
        // grid line for long).
        p = {p.x + 0.2 * p.y, p.y + 0.1 * p.z, p.z};
        g.points.push_back(p);
        g.scalars.push_back(linear ? 0.2 + 0.5 * p.x - 0.25 * p.y + 0.4 * p.z
                                   : 0.5 + 0.4 * std::sin(5 * p.x) * std::cos(3 * p.y + p.z));
      }
  return g;
}

Mesh CavityHexes(double jitter, bool linear = false) {
  return HexahedralizeGrid(UnitGrid(jitter, linear), [](int i, int j, int k) { return !InCavity(i, j, k); });
}
Mesh CavityTets(double jitter, bool linear = false) {
  return TetrahedralizeGrid(UnitGrid(jitter, linear), [](int i, int j, int k) { return !InCavity(i, j, k); });
}

// Whether the four corners of a quad lie in one plane (relative tolerance).
bool Planar(const Mesh& m, const std::array<uint32_t, 4>& q) {
  const Vec3 a = m.points[q[0]], b = m.points[q[1]], c = m.points[q[2]], d = m.points[q[3]];
  const Vec3 n = Cross(b - a, c - a);
  return std::abs(Dot(n, d - a)) <= 1e-9 * Length(n) * Length(d - a);
}

// --- Topology -----------------------------------------------------------------------------------

TEST(HexTopology, CavityGridCountsFacesBoundaryAndEuler) {
  for (const double jitter : {0.0, 0.25}) {
    SCOPED_TRACE(jitter);
    const Mesh m = CavityHexes(jitter);
    const int n = kCells, removed = 8;
    ASSERT_EQ(m.NumTets(), 0u);
    ASSERT_EQ(m.NumHexes(), static_cast<std::size_t>(n * n * n - removed));
    const QuadTable quads = BuildQuadTable(m);
    const FaceTable tris = BuildFaceTable(m);
    EXPECT_EQ(tris.NumFaces(), 0u) << "a mesh of hexes has no triangle faces";
    // Quads of the full grid, 3 n^2 (n + 1), minus the 12 inside the removed 2 x 2 x 2 block.
    EXPECT_EQ(quads.NumFaces(), static_cast<std::size_t>(3 * n * n * (n + 1) - 12));
    const TopologySummary s = Summarize(m, tris, quads);
    // Outer box 6 n^2 quads, plus the 24 of the cavity's walls.
    EXPECT_EQ(s.boundary_faces, static_cast<std::size_t>(6 * n * n + 24));
    EXPECT_EQ(s.boundary_quads, s.boundary_faces);
    EXPECT_EQ(s.hexes, m.NumHexes());
    EXPECT_EQ(s.unused_vertices, 1u) << "the vertex in the middle of the cavity";
    // Edges: 3 n (n + 1)^2 in the full grid, minus the 6 at the cavity's centre vertex.
    EXPECT_EQ(s.edges, static_cast<std::size_t>(3 * n * (n + 1) * (n + 1) - 6));
    EXPECT_EQ(s.solid_euler, 2) << "a ball with a cavity";
    EXPECT_EQ(s.boundary_euler, 4) << "two closed spheres";
    EXPECT_EQ(s.open_boundary_edges, 0u);
    // Byte counts: 8 ids per hex, 4 ids and 2 cells per quad, 6 quad ids per hex.
    EXPECT_EQ(m.HexBytes(), m.NumHexes() * 8 * sizeof(uint32_t));
    EXPECT_EQ(quads.FaceBytes(), quads.NumFaces() * (4 * sizeof(uint32_t) + 2 * sizeof(int32_t)));
    EXPECT_EQ(quads.HexFaceBytes(), m.NumHexes() * 6 * sizeof(uint32_t));
    std::size_t boundary = 0;
    for (uint32_t f = 0; f < quads.NumFaces(); ++f) boundary += quads.IsBoundary(f);
    EXPECT_EQ(boundary, s.boundary_quads);
  }
}

TEST(HexTopology, JitteredGridHasNonPlanarQuads) {
  const Mesh planar = CavityHexes(0), jittered = CavityHexes(0.25);
  const QuadTable qp = BuildQuadTable(planar), qj = BuildQuadTable(jittered);
  std::size_t bent_planar = 0, bent_jittered = 0;
  for (const auto& q : qp.vertices) bent_planar += !Planar(planar, q);
  for (const auto& q : qj.vertices) bent_jittered += !Planar(jittered, q);
  EXPECT_EQ(bent_planar, 0u);
  EXPECT_GT(bent_jittered, qj.NumFaces() * 9 / 10) << "the jitter must bend nearly every quad";
  ValidationReport report;
  Mesh copy = jittered;
  report = ValidateAndOrient(copy);
  EXPECT_EQ(report.zero_volume_hexes, 0u);
  EXPECT_EQ(report.inverted_hexes_fixed, 0u) << "HexahedralizeGrid orients its cells";
}

// Both cells of a quad cut it along the same diagonal, the one through its lowest vertex id.
TEST(HexTopology, NeighboursSeeTheSameDiagonal) {
  const Mesh m = CavityHexes(0.25);
  const QuadTable quads = BuildQuadTable(m);
  const auto nb = BuildHexNeighbours(m, quads);
  std::size_t shared = 0;
  for (uint32_t h = 0; h < m.NumHexes(); ++h)
    for (int q = 0; q < kHexQuads; ++q) {
      const auto quad = HexQuad(m.hexes[h], q);
      EXPECT_EQ(quad[0], *std::min_element(quad.begin(), quad.end())) << "the cut starts at the lowest id";
      if (nb[h][q] == kNoCell) continue;
      const uint32_t o = static_cast<uint32_t>(nb[h][q]) - static_cast<uint32_t>(m.NumTets());
      int oq = 0;
      while (oq < kHexQuads && quads.hex_faces[o][oq] != quads.hex_faces[h][q]) ++oq;
      ASSERT_LT(oq, kHexQuads) << "the neighbour has the quad";
      std::set<std::array<uint32_t, 3>> mine, theirs;
      for (int half = 0; half < 2; ++half) {
        mine.insert(SortedIds(HexFacetVertices(m.hexes[h], 2 * q + half)));
        theirs.insert(SortedIds(HexFacetVertices(m.hexes[o], 2 * oq + half)));
      }
      EXPECT_EQ(mine, theirs) << "hex " << h << " quad " << q << " and hex " << o;
      ++shared;
    }
  EXPECT_EQ(shared, 2 * (quads.NumFaces() - Summarize(m, BuildFaceTable(m), quads).boundary_quads));

  // The renderers' neighbour codes: across facet f of a cell lies the same triangle, seen the
  // other way round.
  const MixedTopology topo = BuildMixedTopology(m, false, "test");
  std::size_t crossings = 0;
  for (uint32_t c = 0; c < m.NumCells(); ++c)
    for (int f = 0; f < topo.NumFacets(c); ++f) {
      uint32_t next;
      int nf;
      if (!topo.Across(c, f, next, nf)) continue;
      const auto a = FacetVertices(m, c, f), b = FacetVertices(m, next, nf);
      EXPECT_EQ(SortedIds(a), SortedIds(b)) << "cell " << c << " facet " << f;
      // Opposite orientation: b is a reversed rotation of a.
      const bool reversed = (b[0] == a[0] && b[1] == a[2]) || (b[0] == a[1] && b[1] == a[0]) ||
                            (b[0] == a[2] && b[1] == a[1]);
      EXPECT_TRUE(reversed) << "cell " << c << " facet " << f;
      uint32_t back;
      int bf;
      ASSERT_TRUE(topo.Across(next, nf, back, bf));
      EXPECT_EQ(back, c);
      EXPECT_EQ(bf, f);
      ++crossings;
    }
  EXPECT_EQ(crossings, 2 * shared);
  EXPECT_EQ(topo.boundary.size(), 2 * Summarize(m, BuildFaceTable(m), quads).boundary_quads);
}

// With consistent cuts the interior facets cancel: the hexes' volumes add up to the volume the
// boundary facets enclose (the cube minus the cavity). A cell cutting a shared quad along the other
// diagonal would leave a sliver counted once and break the equality.
TEST(HexTopology, CellVolumesAddUpToTheEnclosedVolume) {
  const Mesh m = CavityHexes(0.25);
  double cells = 0;
  for (const Hex& h : m.hexes) {
    const double v = HexVolume6(m, h);
    EXPECT_GT(v, 0);
    cells += v;
  }
  const MixedTopology topo = BuildMixedTopology(m, false, "test");
  double enclosed = 0;
  for (uint32_t key : topo.boundary) {
    uint32_t c;
    int f;
    topo.Split(key, c, f);
    const auto v = FacetVertices(m, c, f);
    enclosed += Dot(m.points[v[0]], Cross(m.points[v[1]], m.points[v[2]]));
  }
  EXPECT_NEAR(cells, enclosed, 1e-12 * std::abs(enclosed));
  // And that is the grid's volume less the cavity's, which are each sums over planar-grid cells:
  // compare against the unjittered grid only loosely (the jitter moves the boundary).
  EXPECT_NEAR(cells / 6, 1.0 - 8.0 / (kCells * kCells * kCells), 0.05);
}

// The centre split (`mesh convert --split-hexes`): conforming, the hexes' facets as its surface,
// the same volume.
TEST(HexTopology, CentreSplitConformsAndKeepsTheSurface) {
  const Mesh m = CavityHexes(0.25);
  const Mesh t = SplitHexesAtCentres(m);
  EXPECT_EQ(t.NumHexes(), 0u);
  EXPECT_EQ(t.NumTets(), 12 * m.NumHexes());
  EXPECT_EQ(t.NumVertices(), m.NumVertices() + m.NumHexes());
  const FaceTable faces = BuildFaceTable(t);
  const TopologySummary st = Summarize(t, faces);
  const TopologySummary sh = Summarize(m, BuildFaceTable(m), BuildQuadTable(m));
  EXPECT_EQ(st.boundary_faces, 2 * sh.boundary_quads) << "each boundary quad's two halves";
  EXPECT_EQ(st.solid_euler, sh.solid_euler);
  EXPECT_EQ(st.open_boundary_edges, 0u);
  double vh = 0, vt = 0;
  for (const Hex& h : m.hexes) vh += HexVolume6(m, h);
  for (const Tet& x : t.tets) {
    EXPECT_GT(TetVolume6(t, x), 0);
    vt += TetVolume6(t, x);
  }
  EXPECT_NEAR(vt, vh, 1e-12 * vh);
}

// --- Readers ------------------------------------------------------------------------------------

void ExpectSameMesh(const Mesh& got, const Mesh& want, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(got.NumVertices(), want.NumVertices());
  ASSERT_EQ(got.NumTets(), want.NumTets());
  ASSERT_EQ(got.NumHexes(), want.NumHexes());
  EXPECT_EQ(got.hexes, want.hexes);
  EXPECT_EQ(got.tets, want.tets);
  for (std::size_t i = 0; i < want.NumVertices(); ++i) {
    ASSERT_EQ(got.points[i].x, want.points[i].x) << "vertex " << i;
    ASSERT_EQ(got.points[i].y, want.points[i].y) << "vertex " << i;
    ASSERT_EQ(got.points[i].z, want.points[i].z) << "vertex " << i;
    ASSERT_EQ(got.scalars[i], want.scalars[i]) << "vertex " << i;
  }
}

TEST(HexReaders, OffWithEightIndicesRoundTrips) {
  const Mesh m = CavityHexes(0.25);
  testing::TempDir dir;
  // The writer's layout (a count before every cell).
  WriteOff(m, dir.File("hex.off"));
  ExpectSameMesh(LoadMesh(dir.File("hex.off")), m, "written by WriteOff");
  // The plain layout: 8 indices per line, 1-based, no counts.
  std::ostringstream text;
  text.precision(17);
  text << m.NumVertices() << " " << m.NumHexes() << "\n";
  for (std::size_t i = 0; i < m.NumVertices(); ++i)
    text << m.points[i].x << " " << m.points[i].y << " " << m.points[i].z << " " << m.scalars[i] << "\n";
  for (const Hex& h : m.hexes) {
    for (int c = 0; c < 8; ++c) text << (c ? " " : "") << h[c] + 1;
    text << "\n";
  }
  Mesh parsed = ParseOff(text.str(), "plain.off");
  ValidateAndOrient(parsed);
  ExpectSameMesh(parsed, m, "8 indices per line, 1-based");
  // .tcm keeps hexes too.
  SaveMesh(m, dir.File("hex.tcm"));
  ExpectSameMesh(LoadMesh(dir.File("hex.tcm")), m, ".tcm");
}

TEST(HexReaders, VtkLegacyHexahedraRoundTrip) {
  const Mesh m = CavityHexes(0.25);
  std::ostringstream text;
  text.precision(17);
  text << "# vtk DataFile Version 3.0\nhexes\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS " << m.NumVertices()
       << " double\n";
  for (const Vec3& p : m.points) text << p.x << " " << p.y << " " << p.z << "\n";
  text << "CELLS " << m.NumHexes() << " " << 9 * m.NumHexes() << "\n";
  for (const Hex& h : m.hexes) {
    text << 8;
    for (uint32_t v : h) text << " " << v;
    text << "\n";
  }
  text << "CELL_TYPES " << m.NumHexes() << "\n";
  for (std::size_t i = 0; i < m.NumHexes(); ++i) text << "12\n";
  text << "POINT_DATA " << m.NumVertices() << "\nSCALARS test double 1\nLOOKUP_TABLE default\n";
  for (double s : m.scalars) text << s << "\n";
  testing::TempDir dir;
  testing::WriteFile(dir.File("hex.vtk"), text.str());
  ExpectSameMesh(LoadMesh(dir.File("hex.vtk")), m, "VTK type 12");
}

TEST(HexReaders, Plot3dGridLoadsAsHexes) {
  const StructuredGrid g = UnitGrid(0.25, false);
  Plot3dLayout layout;
  layout.record_markers = true;
  layout.double_precision = true;  // so that the points read back exactly
  std::array<std::vector<double>, 5> q;
  for (auto& f : q) f.assign(g.points.size(), 1.0);
  q[0] = g.scalars;  // density
  for (auto& v : q[0]) v += 1.0;  // positive, as a density
  testing::TempDir dir;
  testing::WriteFile(dir.File("g.x"), testing::EncodePlot3dGrid(layout, g.ni, g.nj, g.nk, g.points, {}));
  testing::WriteFile(dir.File("g.q"), testing::EncodePlot3dSolution(layout, g.ni, g.nj, g.nk, {0, 0, 0, 0}, q));
  const StructuredGrid read = MakePlot3dGrid(dir.File("g.x"), dir.File("g.q"), "density");
  const Mesh hexes = HexahedralizeGrid(read), tets = TetrahedralizeGrid(read);
  EXPECT_EQ(hexes.NumHexes(), static_cast<std::size_t>(kCells * kCells * kCells));
  EXPECT_EQ(hexes.NumTets(), 0u);
  EXPECT_EQ(tets.NumTets(), 5 * hexes.NumHexes());
  ASSERT_EQ(hexes.NumVertices(), g.points.size());
  for (std::size_t i = 0; i < g.points.size(); ++i) {
    ASSERT_EQ(hexes.points[i].x, g.points[i].x);
    ASSERT_EQ(hexes.scalars[i], q[0][i]);
  }
  // Cell (i, j, k) is the grid's hex, in VTK order.
  EXPECT_EQ(hexes.hexes[0], read.CellHex(0, 0, 0));
  EXPECT_EQ(hexes.hexes.back(), read.CellHex(kCells - 1, kCells - 1, kCells - 1));
  // The split has the same volume as the hexes only where the quads are planar; here they are
  // not, so the two models differ slightly but by far less than a cell.
  double vh = 0, vt = 0;
  for (const Hex& h : hexes.hexes) vh += HexVolume6(hexes, h);
  for (const Tet& t : tets.tets) vt += TetVolume6(tets, t);
  EXPECT_NEAR(vh, vt, 0.01 * vh);
}

// --- Renderers ----------------------------------------------------------------------------------

class HexRenderer : public ::testing::TestWithParam<std::string> {};

Scene ObliqueScene(const std::string& integrator, int size = 128) {
  return SceneFromYaml("camera: {azimuth: 25, elevation: 35}\nimage: {width: " + std::to_string(size) +
                           ", height: " + std::to_string(size) + "}\nextinction_scale: 3\nintegrator: " +
                           integrator + "\n",
                       "hex-scene");
}

// On both grids, obliquely and edge-on to the cavity (every central ray enters twice).
TEST_P(HexRenderer, AgreesWithReferenceOnHexGrids) {
  for (const double jitter : {0.0, 0.25}) {
    const Mesh mesh = CavityHexes(jitter);
    for (const std::string integ : {"thesis", "linear", "psi"}) {
      const Scene scene = ObliqueScene(integ);
      const RenderResult ref = RenderMesh("reference", mesh, scene);
      const RenderResult got = RenderMesh(GetParam(), mesh, scene);
      ExpectAgreement(got, ref, scene, mesh.source + " / " + integ);
      EXPECT_EQ(got.stats.rays_lost, 0u) << mesh.source << " / " << integ;
    }
    const Scene side = SceneFromYaml(
        "camera: {azimuth: 90, elevation: 10}\nimage: {width: 96, height: 96}\nextinction_scale: 4\n"
        "termination_opacity: 1\n",
        "reentry-scene");
    const RenderResult ref = RenderMesh("reference", mesh, side);
    ASSERT_GT(ref.stats.reentries, 50u) << mesh.source << ": the view must make rays re-enter";
    const RenderResult got = RenderMesh(GetParam(), mesh, side);
    ExpectAgreement(got, ref, side, mesh.source + " / edge-on");
    EXPECT_EQ(got.stats.rays_lost, 0u) << mesh.source;
  }
}

// Where the two models interpolate the same, a linear scalar on planar hexes, the hex mesh
// renders like its 5-tet split, with the same renderer. Only with the exact integrator: the
// thesis's and Psi's approximations depend on the segments' lengths, and the split cuts a hex's
// segment into several (at 128 pixels that alone puts 16% (thesis) and 3% (psi) of the pixels
// more than 2/255 apart).
TEST_P(HexRenderer, RendersLikeTheFiveTetSplitWhereInterpolationIsTheSame) {
  const Mesh hexes = CavityHexes(0, true), tets = CavityTets(0, true);
  for (const std::string integ : {"linear"}) {
    const Scene scene = ObliqueScene(integ);
    const RenderResult on_hexes = RenderMesh(GetParam(), hexes, scene);
    const RenderResult on_tets = RenderMesh(GetParam(), tets, scene);
    ExpectAgreement(on_hexes, on_tets, scene, "hex vs 5-tet split / " + integ);
    // And the hex model is the smaller one.
    EXPECT_LT(on_hexes.ledger.TotalPeak(), on_tets.ledger.TotalPeak()) << integ;
  }
}

// The reference on the centre split of planar hexes with a linear scalar (exact in both) renders
// the hex mesh's image: the reference's hex path checked against its tet path.
TEST(HexReference, MatchesItsTetPathOnTheCentreSplit) {
  const Mesh hexes = CavityHexes(0, true), split = SplitHexesAtCentres(hexes);
  for (const std::string integ : {"linear"}) {
    const Scene scene = ObliqueScene(integ);
    ExpectAgreement(RenderMesh("reference", hexes, scene), RenderMesh("reference", split, scene), scene,
                    "reference on hexes vs on the centre split / " + integ);
  }
}

// A mixed mesh: the jittered hex grid beside a tetrahedral copy of the planar one (the 5-tet
// split, shifted so that the two touch nowhere), in one mesh; rays cross both kinds of cell, the
// tets through the hex-capable code (the tets-only code never sees a mesh with hexes).
Mesh MixedMesh(bool with_hexes = true, bool with_tets = true) {
  Mesh m = CavityHexes(0.25);
  if (!with_hexes) m.hexes.clear();
  const Mesh t = CavityTets(0);
  const auto offset = static_cast<uint32_t>(m.NumVertices());
  for (std::size_t i = 0; i < t.NumVertices(); ++i) {
    m.points.push_back(t.points[i] + Vec3{1.5, 0.3, 0.2});
    m.scalars.push_back(1 - t.scalars[i]);
  }
  if (with_tets)
    for (Tet x : t.tets) {
      for (uint32_t& v : x) v += offset;
      m.tets.push_back(x);
    }
  m.source = "mixed-mesh";
  ValidateAndOrient(m);
  return m;
}

TEST_P(HexRenderer, AgreesWithReferenceOnAMixedMesh) {
  const Mesh mesh = MixedMesh();
  ASSERT_GT(mesh.NumTets(), 0u);
  ASSERT_GT(mesh.NumHexes(), 0u);
  // Seen along the offset, many rays cross the tets and then the hexes.
  const Scene scene = SceneFromYaml("camera: {azimuth: 80, elevation: 15}\nimage: {width: 128, height: 128}\n"
                                    "extinction_scale: 3\n",
                                    "mixed-scene");
  const RenderResult ref = RenderMesh("reference", mesh, scene);
  const RenderResult got = RenderMesh(GetParam(), mesh, scene);
  // Pixels covered by both parts (each rendered alone, in the same frame: the framing follows the
  // bounds, which the unused points keep).
  const RenderResult hexes = RenderMesh("reference", MixedMesh(true, false), scene);
  const RenderResult tets = RenderMesh("reference", MixedMesh(false, true), scene);
  int both = 0;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) both += hexes.image.At(x, y).a > 0.01f && tets.image.At(x, y).a > 0.01f;
  ASSERT_GT(both, 1000) << "rays must cross both kinds of cell";
  ExpectAgreement(got, ref, scene, "mixed");
  EXPECT_EQ(got.stats.rays_lost, 0u);
}

// Threads change neither the image nor the segments on hex meshes (the hex paths have their own
// per-worker face stores and slots).
TEST_P(HexRenderer, ThreadsChangeNeitherTheImageNorTheSegments) {
  const Mesh mesh = MixedMesh();
  Scene scene = ObliqueScene("thesis");
  const RenderResult one = RenderMesh(GetParam(), mesh, scene);
  // Both work splits (only VF-Ray has two; the others split by rows whatever the scene says).
  for (const WorkSplit split : {WorkSplit::kVisibleFaces, WorkSplit::kImageTiles}) {
    for (const int threads : {2, 3}) {
      SCOPED_TRACE(std::to_string(threads) + " threads, " + ToString(split));
      scene.threads = threads;
      scene.work_split = split;
      scene.tile_size = 16;
      const RenderResult many = RenderMesh(GetParam(), mesh, scene);
      const ImageError e = CompareImages(many.image, one.image, scene.background);
      EXPECT_EQ(e.max_error, 0.0);
      EXPECT_GT(e.covered_by_reference, 1000u);
      EXPECT_EQ(many.stats.face_crossings, one.stats.face_crossings);
      EXPECT_EQ(many.stats.rays_lost, 0u);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(HexCapable, HexRenderer, ::testing::Values("meray", "emeray", "vfray", "zsweep"),
                         [](const auto& info) { return info.param; });

// The reference itself: in a homogeneous medium only the chord through the solid counts, so the
// hex reference matches the 5-tet split's (the reference's tet path): exactly where the quads are
// planar (the two solids are the same), up to the bent boundary quads' two different cuts where
// they are not. The cavity makes rays enter twice (no cell counted twice or missed).
TEST(HexReference, HomogeneousMediumMatchesTheSplitsReference) {
  const Scene scene = SceneFromYaml(
      "camera: {azimuth: 40, elevation: 25}\nimage: {width: 96, height: 96}\n"
      "transfer_function: {points: [[0, 1, 1, 1, 2.0], [1, 1, 1, 1, 2.0]]}\nlength_unit: world\n"
      "termination_opacity: 1\n",
      "chord-scene");
  for (const double jitter : {0.0, 0.25}) {
    SCOPED_TRACE(jitter);
    const RenderResult on_hexes = RenderMesh("reference", CavityHexes(jitter), scene);
    const RenderResult on_tets = RenderMesh("reference", CavityTets(jitter), scene);
    EXPECT_GT(on_hexes.stats.reentries, 0u) << "rays through the cavity enter twice";
    if (jitter == 0) {
      ExpectAgreement(on_hexes, on_tets, scene, "planar");
    } else {
      const ImageError e = CompareImages(on_hexes.image, on_tets.image, scene.background);
      EXPECT_GT(e.covered_by_reference, 2000u);
      EXPECT_LT(e.rmse, 0.02) << "the two solids differ by the jittered boundary's cuts only";
    }
  }
}

// The tetrahedral-only renderers refuse a mesh with hexes, naming it and the way out.
TEST(HexRefusal, TetOnlyRenderersRefuseHexMeshes) {
  const Mesh m = CavityHexes(0);
  for (const std::string name : {"evfray", "evfray-teste", "bunyk"}) {
    if (!IsAvailable(name)) continue;
    auto r = MakeRenderer(name, RendererOptions{});
    try {
      r->Prepare(m);
      ADD_FAILURE() << name << " accepted a mesh with hexahedra";
    } catch (const RefusedError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(name), std::string::npos) << msg;
      EXPECT_NE(msg.find(m.source), std::string::npos) << msg;
      EXPECT_NE(msg.find("--split-hexes"), std::string::npos) << msg;
    }
  }
}

}  // namespace
}  // namespace tetcast
