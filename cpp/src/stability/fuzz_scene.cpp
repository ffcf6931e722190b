#include "stability/fuzz_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "core/error.h"
#include "mesh/hex.h"
#include "mesh/structured_grid.h"
#include "mesh/synth.h"
#include "mesh/validate.h"

namespace tetcast {
namespace {

// The input, one byte per choice; past its end a fixed sequence, so every input is a whole scene.
// Every read is sequenced (a statement or declarator of its own, or a braced list): the operands
// of one `+` are evaluated in an unspecified order, and gcc and clang would make different scenes.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  uint8_t Byte() {
    if (at_ < size_) return data_[at_++];
    filler_ = filler_ * 1103515245u + 12345u;
    return static_cast<uint8_t>(filler_ >> 16);
  }
  int Below(int n) { return Byte() % n; }
  double Unit() { return Byte() / 255.0; }
  // A signed unit in [-1, 1].
  double Signed() { return (Byte() - 127.5) / 127.5; }
  template <typename T, std::size_t N>
  T Pick(const T (&values)[N]) {
    return values[Below(static_cast<int>(N))];
  }

 private:
  const uint8_t* data_;
  std::size_t size_, at_ = 0;
  uint32_t filler_ = 0x2545F491u;
};

std::string Num(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

// The scalar field: a smooth one with chosen coefficients, a constant, a linear ramp or one value
// per point.
std::vector<double> Scalars(ByteReader& in, const std::vector<Vec3>& points) {
  const int mode = in.Below(4);
  const double a = in.Signed() * 3, b = in.Signed() * 3, c = in.Signed() * 3, d = in.Signed();
  std::vector<double> s;
  for (const Vec3& p : points) {
    switch (mode) {
      case 0: s.push_back(std::sin(a * p.x + d) * std::cos(b * p.y) + 0.5 * std::sin(c * p.z)); break;
      case 1: s.push_back(0.5); break;
      case 2: s.push_back(a * p.x + b * p.y + c * p.z); break;
      default: s.push_back(in.Unit()); break;
    }
  }
  return s;
}

std::optional<FuzzScene> DelaunayScene(ByteReader& in, std::FILE* qhull_messages) {
  const bool lattice = in.Below(2) == 0;  // 5 values per axis: coplanar and cospherical points
  const bool corners = in.Below(2) == 0;  // the unit cube's corners: a convex box hull
  // Qhull's flat tets kept (zero-volume cells) or dropped (cracks: coincident boundary faces).
  const bool keep_flat = in.Below(2) == 0;
  const int n = 5 + in.Below(60);
  std::vector<Vec3> points;
  if (corners)
    for (int c = 0; c < 8; ++c) points.push_back({double(c & 1), double((c >> 1) & 1), double((c >> 2) & 1)});
  for (int i = 0; i < n; ++i) {
    if (lattice)
      points.push_back({in.Below(5) / 4.0, in.Below(5) / 4.0, in.Below(5) / 4.0});
    else
      points.push_back({in.Unit(), in.Unit(), in.Unit()});
  }
  // Qhull drops repeated points; they must not stay behind as unused vertices.
  std::sort(points.begin(), points.end(),
            [](const Vec3& p, const Vec3& q) { return std::tie(p.x, p.y, p.z) < std::tie(q.x, q.y, q.z); });
  points.erase(std::unique(points.begin(), points.end(),
                           [](const Vec3& p, const Vec3& q) { return p.x == q.x && p.y == q.y && p.z == q.z; }),
               points.end());
  FuzzScene s;
  try {
    s.mesh = DelaunayOfPoints(points, Scalars(in, points), keep_flat, qhull_messages);
  } catch (const std::runtime_error&) {
    return std::nullopt;  // coplanar or too few points: no tetrahedralization
  }

  CompactVertices(s.mesh);
  if (s.mesh.tets.empty()) return std::nullopt;
  s.description = std::string("Delaunay of ") + std::to_string(points.size()) + (lattice ? " lattice" : " free") +
                  " points" + (corners ? " and the cube's corners" : "") +
                  (keep_flat ? ", flat tets kept" : ", flat tets dropped");
  return s;
}

// 0 where |v| is below `tiny`, else its sign.
int SignOf(double v, double tiny) { return v > tiny ? 1 : (v < -tiny ? -1 : 0); }

// True where a cell's volume changed sign from the undeformed grid (`base` points): a point moved
// past a neighbour folded the grid, and its cells overlap (no longer a mesh every renderer must
// agree on). A volume that became zero is no fold: those are the collapsed and squeezed cells.
bool Folded(const Mesh& m, const std::vector<Vec3>& base) {
  Mesh undeformed = m;
  undeformed.points = base;
  const double edge = m.LongestEdge();
  const double tiny = 1e-12 * std::max(1e-300, edge * edge * edge);
  for (const Tet& t : m.tets)
    if (SignOf(TetVolume6(m, t), tiny) * SignOf(TetVolume6(undeformed, t), tiny) < 0) return true;
  for (const Hex& h : m.hexes)
    if (SignOf(HexVolume6(m, h), tiny) * SignOf(HexVolume6(undeformed, h), tiny) < 0) return true;
  return false;
}

// Splits the hexes `chosen` says into the 12 tets joining their facets to their centre (as
// SplitHexesAtCentres does for all): the facets are shared with the neighbours, so the mix of
// hexes and tets stays conforming.
Mesh SplitChosenHexes(const Mesh& m, ByteReader& in) {
  Mesh out;
  out.points = m.points;
  out.scalars = m.scalars;
  out.tets = m.tets;
  for (const Hex& h : m.hexes) {
    if (in.Below(2) == 0) {
      out.hexes.push_back(h);
      continue;
    }
    Vec3 c{0, 0, 0};
    double s = 0;
    for (uint32_t v : h) c = c + m.points[v] * 0.125, s += m.scalars[v] * 0.125;
    const uint32_t centre = static_cast<uint32_t>(out.points.size());
    out.points.push_back(c);
    out.scalars.push_back(s);
    for (int f = 0; f < kHexFacets; ++f) {
      const auto tri = HexFacetVertices(h, f);
      out.tets.push_back({tri[0], tri[1], tri[2], centre});
    }
  }
  return out;
}

enum class GridCells { kTets, kHexes, kMixed };

std::optional<FuzzScene> GridScene(ByteReader& in, GridCells cells, bool& aligned_unit_grid) {
  StructuredGrid g;
  g.ni = 2 + in.Below(4), g.nj = 2 + in.Below(4), g.nk = 2 + in.Below(4);
  const double spacings[] = {1, 1, 0.5, 3};
  const double sx = in.Pick(spacings), sy = in.Pick(spacings), sz = in.Pick(spacings);
  for (int k = 0; k < g.nk; ++k)
    for (int j = 0; j < g.nj; ++j)
      for (int i = 0; i < g.ni; ++i) g.points.push_back({i * sx, j * sy, k * sz});
  const std::vector<Vec3> base = g.points;
  std::string what;
  const double jitters[] = {0, 0, 1e-6, 1e-3, 0.02, 0.1};
  const double jitter = in.Pick(jitters);
  if (jitter > 0) {
    for (Vec3& p : g.points) p = p + Vec3{in.Signed() * sx, in.Signed() * sy, in.Signed() * sz} * jitter;
    what += ", jittered by " + Num(jitter);
  }
  // Points moved onto a grid neighbour: the cells between them lose an edge and their volume. Not
  // in hexes: a hex with a corner on its neighbour's has facets that cross, and no inside that
  // two renderers must agree on.
  const int collapses = cells == GridCells::kTets ? in.Below(4) : 0;
  for (int c = 0; c < collapses; ++c) {
    const int i = in.Below(g.ni), j = in.Below(g.nj), k = in.Below(g.nk), axis = in.Below(3);
    int ni = i, nj = j, nk = k;
    (axis == 0 ? ni : axis == 1 ? nj : nk) += (axis == 0 ? i + 1 < g.ni : axis == 1 ? j + 1 < g.nj : k + 1 < g.nk) ? 1 : -1;
    g.points[g.Index(i, j, k)] = g.points[g.Index(ni, nj, nk)];
    what += ", point (" + std::to_string(i) + "," + std::to_string(j) + "," + std::to_string(k) + ") collapsed";
  }
  // One layer of cells squeezed to a billionth of its thickness: nearly coplanar points.
  if (cells == GridCells::kTets && g.nk >= 3 && in.Below(3) == 0) {
    const int layer = 1 + in.Below(g.nk - 2);
    for (int k = layer; k < g.nk; ++k)
      for (int j = 0; j < g.nj; ++j)
        for (int i = 0; i < g.ni; ++i) g.points[g.Index(i, j, k)].z -= sz * (1 - 1e-9);
    what += ", layer " + std::to_string(layer - 1) + " squeezed to 1e-9";
  }
  g.scalars = Scalars(in, g.points);
  // Cells cut out: a closed cavity, a hole through the grid along an axis, or cells at random.
  const int ci = g.ni - 1, cj = g.nj - 1, ck = g.nk - 1;
  std::vector<char> keep(static_cast<std::size_t>(ci * cj * ck), 1);
  auto cell = [&](int i, int j, int k) -> char& { return keep[static_cast<std::size_t>(i + ci * (j + cj * k))]; };
  const int cut = in.Below(4);
  const int hole_axis = in.Below(3);
  for (int k = 0; k < ck; ++k)
    for (int j = 0; j < cj; ++j)
      for (int i = 0; i < ci; ++i) {
        const bool inner_i = i > 0 && i + 1 < ci, inner_j = j > 0 && j + 1 < cj, inner_k = k > 0 && k + 1 < ck;
        bool drop = false;
        if (cut == 1) drop = inner_i && inner_j && inner_k;
        if (cut == 2) drop = hole_axis == 0 ? inner_j && inner_k : hole_axis == 1 ? inner_i && inner_k : inner_i && inner_j;
        if (cut == 3) drop = in.Below(4) == 0;
        if (drop) cell(i, j, k) = 0;
      }
  if (cut == 1) what += ", a cavity";
  if (cut == 2) what += std::string(", a hole along ") + "xyz"[hole_axis];
  if (cut == 3) what += ", cells cut at random";
  if (std::none_of(keep.begin(), keep.end(), [](char b) { return b != 0; })) return std::nullopt;

  FuzzScene s;
  try {
    if (cells == GridCells::kTets) {
      Mesh m;  // TetrahedralizeGrid without its validation: the fold check comes first
      m.points = g.points;
      m.scalars = g.scalars;
      for (int k = 0; k < ck; ++k)
        for (int j = 0; j < cj; ++j)
          for (int i = 0; i < ci; ++i)
            if (cell(i, j, k))
              for (const Tet& t : SplitHexFiveTets(g.CellHex(i, j, k), (i + j + k) & 1)) m.tets.push_back(t);
      s.mesh = std::move(m);
    } else {
      Mesh m;
      m.points = g.points;
      m.scalars = g.scalars;
      for (int k = 0; k < ck; ++k)
        for (int j = 0; j < cj; ++j)
          for (int i = 0; i < ci; ++i)
            if (cell(i, j, k)) m.hexes.push_back(g.CellHex(i, j, k));
      s.mesh = std::move(m);
    }
    if (Folded(s.mesh, base)) return std::nullopt;
    if (cells == GridCells::kMixed) s.mesh = SplitChosenHexes(s.mesh, in);
    ValidateAndOrient(s.mesh);
  } catch (const InputError&) {
    return std::nullopt;
  }
  CompactVertices(s.mesh);
  const char* kinds[] = {"tet", "hex", "mixed hex and tet"};
  s.description = std::string(kinds[static_cast<int>(cells)]) + " grid of " + std::to_string(ci) + "x" +
                  std::to_string(cj) + "x" + std::to_string(ck) + " cells (spacing " + Num(sx) + ", " + Num(sy) +
                  ", " + Num(sz) + ")" + what;
  aligned_unit_grid = jitter == 0 && collapses == 0 && sx == 1 && sy == 1 && sz == 1 && s.description.find("squeezed") == std::string::npos;
  return s;
}

// The camera and image: any direction, along an axis, a hair off one, along an axis with the pixel
// centres on the grid's vertices and edges, or zoomed and moved so that part of the mesh is
// outside the image.
std::string ViewYaml(ByteReader& in, const Mesh& mesh, bool aligned_unit_grid, bool& degenerate_view) {
  const int mode = in.Below(6);
  const char* axes[] = {"[1, 0, 0]", "[-1, 0, 0]", "[0, 1, 0]", "[0, -1, 0]", "[0, 0, 1]", "[0, 0, -1]"};
  const char* ups[] = {"[0, 1, 0]", "[0, 1, 0]", "[0, 0, 1]", "[0, 0, 1]", "[0, 1, 0]", "[0, 1, 0]"};
  const int axis = in.Below(6);
  int width = 4 + in.Below(45), height = 4 + in.Below(45);
  std::string camera;
  switch (mode) {
    case 2:
      camera = std::string("direction: ") + axes[axis] + ", up: " + ups[axis];
      break;
    case 3: {
      const int hairs = 1 + in.Below(100);
      const double off = 1e-7 * hairs * (in.Below(2) ? 1 : -1);
      const double azimuth = 90 * in.Below(4) + off, elevation = in.Below(2) ? off : -off;
      camera = "azimuth: " + Num(azimuth) + ", elevation: " + Num(elevation);
      break;
    }
    case 4: {
      // Peer framing puts the first and last pixel centres on the bounding box's largest extent;
      // on a grid of unit cells, an even number of pixel steps per cell puts centres on every
      // grid line of every axis.
      camera = std::string("direction: ") + axes[axis] + ", up: " + ups[axis] + ", framing: peer";
      const Vec3 e = mesh.ComputeBounds().Extent();
      const int cells = static_cast<int>(std::lround(std::max({e.x, e.y, e.z})));
      const int steps = 2 * (1 + in.Below(4));
      width = height = std::min(cells * steps, 48) + 1;
      degenerate_view = aligned_unit_grid;
      break;
    }
    case 5: {
      const double zooms[] = {0.5, 2, 4};
      const Bounds b = mesh.ComputeBounds();
      const double fx = in.Signed(), fy = in.Signed(), fz = in.Signed();
      const Vec3 c = b.Center() + Vec3{b.Extent().x * fx, b.Extent().y * fy, b.Extent().z * fz} * 0.5;
      const double azimuth = in.Byte() * 360.0 / 256, elevation = in.Signed() * 80, zoom = in.Pick(zooms);
      camera = "azimuth: " + Num(azimuth) + ", elevation: " + Num(elevation) + ", zoom: " + Num(zoom) +
               ", center: [" + Num(c.x) + ", " + Num(c.y) + ", " + Num(c.z) + "]";
      break;
    }
    default: {
      const double coarse = in.Byte(), fine = in.Unit(), elevation = in.Signed() * 89;
      camera = "azimuth: " + Num((coarse + fine) * 360.0 / 256) + ", elevation: " + Num(elevation);
      break;
    }
  }
  if (mode == 2 && aligned_unit_grid) degenerate_view = true;  // rays along the grid lines too
  return "camera: {" + camera + "}\nimage: {width: " + std::to_string(width) + ", height: " +
         std::to_string(height) + "}\n";
}

// Transfer function, integrator, precision, termination and background.
std::string ShadingYaml(ByteReader& in) {
  std::string yaml = "transfer_function: {points: [";
  const int n = 2 + in.Below(3);
  for (int i = 0; i < n; ++i) {
    const double tau = std::ldexp(1.0, in.Below(11) - 6);  // 1/64 .. 16 per unit length
    const double r = in.Unit(), g = in.Unit(), b = in.Unit();
    yaml += std::string(i ? ", " : "") + "[" + Num(double(i) / (n - 1)) + ", " + Num(r) + ", " + Num(g) + ", " +
            Num(b) + ", " + Num(tau) + "]";
  }
  yaml += "]}\n";
  const char* integrators[] = {"thesis", "linear", "psi"};
  const char* precisions[] = {"float", "double"};
  const char* terminations[] = {"0.998", "1", "0.9"};
  const char* integrator = in.Pick(integrators);
  const char* precision = in.Pick(precisions);
  const char* termination = in.Pick(terminations);
  const int extinction_scale = 1 + in.Below(4);
  yaml += std::string("integrator: ") + integrator + "\nprecision: " + precision + "\ntermination_opacity: " +
          termination + "\nextinction_scale: " + std::to_string(extinction_scale) + "\n";
  if (in.Below(4) == 0) {
    const double r = in.Unit(), g = in.Unit(), b = in.Unit();
    yaml += "background: [" + Num(r) + ", " + Num(g) + ", " + Num(b) + "]\n";
  }
  return yaml;
}

}  // namespace

std::optional<FuzzScene> DecodeFuzzScene(const uint8_t* data, std::size_t size) {
  static std::FILE* const qhull_messages = std::fopen("/dev/null", "w");  // Qhull's complaints are expected
  ByteReader in(data, size);
  const int kind = in.Below(5);
  bool aligned_unit_grid = false;
  std::optional<FuzzScene> s;
  if (kind < 2) s = DelaunayScene(in, qhull_messages ? qhull_messages : stderr);
  else s = GridScene(in, kind == 2 ? GridCells::kTets : kind == 3 ? GridCells::kHexes : GridCells::kMixed,
                     aligned_unit_grid);
  if (!s) return std::nullopt;
  s->mesh.source = "fuzz: " + s->description;
  s->mesh.scalar_name = "fuzz";
  const ValidationReport report = ValidateAndOrient(s->mesh);
  s->degenerate_cells = report.zero_volume_tets + report.zero_volume_hexes > 0;
  s->scene_yaml = ViewYaml(in, s->mesh, aligned_unit_grid, s->degenerate_view) + ShadingYaml(in);
  return s;
}

}  // namespace tetcast
