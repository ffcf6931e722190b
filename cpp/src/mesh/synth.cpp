#include "mesh/synth.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "core/error.h"
#include "mesh/structured_grid.h"
#include "mesh/transform.h"
#include "mesh/validate.h"

namespace tetcast {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A smooth, non-trivial field in [0, 1] so that renderings show structure.
double SmoothField(const Vec3& p) {
  return 0.5 + 0.25 * std::sin(2.1 * p.x + 0.3) * std::cos(1.7 * p.y - 0.2) + 0.2 * std::sin(1.3 * p.z + 0.5);
}

StructuredGrid BoxGrid(int nx, int ny, int nz, const Vec3& lo, const Vec3& hi) {
  StructuredGrid g;
  g.ni = nx + 1, g.nj = ny + 1, g.nk = nz + 1;
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        g.points.push_back({lo.x + (hi.x - lo.x) * i / nx, lo.y + (hi.y - lo.y) * j / ny,
                            lo.z + (hi.z - lo.z) * k / nz});
  return g;
}

void FillScalars(StructuredGrid& g, double constant = -1) {
  g.scalars.clear();
  for (const Vec3& p : g.points) g.scalars.push_back(constant >= 0 ? constant : SmoothField(p));
}

Mesh Named(Mesh m, const std::string& name) {
  m.source = "synth:" + name;
  m.scalar_name = "synthetic";
  return m;
}

// Annular sector (angle in radians) of inner radius r0 and outer r1, height h; with a full turn the
// last angular layer wraps onto the first (n_theta must then be even for the 5-tet parity).
Mesh AnnulusMesh(int n_theta, int n_r, int n_z, double angle, double r0, double r1, double h,
                 bool wrap) {
  StructuredGrid g;
  const int nt = wrap ? n_theta : n_theta + 1;
  g.ni = nt, g.nj = n_r + 1, g.nk = n_z + 1;
  for (int k = 0; k <= n_z; ++k)
    for (int j = 0; j <= n_r; ++j)
      for (int i = 0; i < nt; ++i) {
        const double th = angle * i / n_theta, r = r0 + (r1 - r0) * j / n_r;
        g.points.push_back({r * std::cos(th), r * std::sin(th), h * k / n_z - 0.5 * h});
      }
  FillScalars(g);
  Mesh m;
  m.points = g.points;
  m.scalars = g.scalars;
  // Cells i = 0 .. n_theta-1; with wrap, cell n_theta-1 uses layer 0 as its far side.
  auto idx = [&](int i, int j, int k) { return g.Index(i % nt, j, k); };
  for (int k = 0; k < n_z; ++k)
    for (int j = 0; j < n_r; ++j)
      for (int i = 0; i < n_theta; ++i) {
        const Hex h8 = {idx(i, j, k),         idx(i + 1, j, k),     idx(i + 1, j + 1, k),
                        idx(i, j + 1, k),     idx(i, j, k + 1),     idx(i + 1, j, k + 1),
                        idx(i + 1, j + 1, k + 1), idx(i, j + 1, k + 1)};
        for (const Tet& t : SplitHexFiveTets(h8, (i + j + k) & 1)) m.tets.push_back(t);
      }
  ValidateAndOrient(m);
  return m;
}

// Delaunay tetrahedralization (Qhull) of the given points (x, y, z triples), scalars from the
// smooth field.
Mesh DelaunayOf(const std::vector<double>& coords) {
  std::vector<Vec3> points;
  std::vector<double> scalars;
  for (std::size_t i = 0; i + 2 < coords.size(); i += 3) {
    points.push_back({coords[i], coords[i + 1], coords[i + 2]});
    scalars.push_back(SmoothField(points.back() * 3.0));
  }
  return DelaunayOfPoints(points, scalars);
}

// n random points in the unit cube plus its 8 corners (so the hull is the cube).
Mesh DelaunayMesh(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> coords;
  for (int c = 0; c < 8; ++c) {
    coords.push_back(c & 1);
    coords.push_back((c >> 1) & 1);
    coords.push_back((c >> 2) & 1);
  }
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) coords.push_back(0.02 + 0.96 * u(rng));
  return DelaunayOf(coords);
}

// A lattice of points, each moved by a tiny random amount: the Delaunay tetrahedralization of
// nearly cospherical points is full of slivers (flat tets with well-spread vertices).
Mesh SliverMesh(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> coords;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        // Every point moves, the hull's too: exactly coplanar hull points would make Qhull emit
        // flat tets whose removal leaves holes in the boundary.
        const double jitter = 1e-4;
        coords.push_back(double(i) / n + jitter * u(rng));
        coords.push_back(double(j) / n + jitter * u(rng));
        coords.push_back(double(k) / n + jitter * u(rng));
      }
  return DelaunayOf(coords);
}

int Res(const SynthOptions& o, int fallback) { return o.resolution > 0 ? o.resolution : fallback; }

}  // namespace

Mesh DelaunayOfPoints(const std::vector<Vec3>& points, const std::vector<double>& scalars, bool keep_flat,
                      std::FILE* qhull_messages) {
  Mesh m;
  m.points = points;
  m.scalars = scalars;
  std::vector<double> coords;  // qhull may reorder its input
  for (const Vec3& p : points) coords.insert(coords.end(), {p.x, p.y, p.z});
  const int npts = static_cast<int>(points.size());
  qhT qh_storage;
  qhT* qh = &qh_storage;
  QHULL_LIB_CHECK
  qh_zero(qh, qhull_messages);
  char options[] = "qhull d Qbb Qt Qz";
  const int exitcode = npts < 5 ? 1 : qh_new_qhull(qh, 3, npts, coords.data(), False, options, nullptr,
                                                    qhull_messages);
  if (exitcode != 0) {
    qh_freeqhull(qh, !qh_ALL);
    int cur, tot;
    qh_memfreeshort(qh, &cur, &tot);
    throw std::runtime_error("qhull failed to tetrahedralize the " + std::to_string(npts) + " points");
  }
  facetT* facet;
  FORALLfacets {
    if (facet->upperdelaunay) continue;
    Tet t{};
    int k = 0;
    vertexT *vertex, **vertexp;
    FOREACHvertex_(facet->vertices) {
      if (k < 4) t[k] = static_cast<uint32_t>(qh_pointid(qh, vertex->point));
      ++k;
    }
    if (k == 4) m.tets.push_back(t);
  }
  qh_freeqhull(qh, !qh_ALL);
  int cur, tot;
  qh_memfreeshort(qh, &cur, &tot);
  // Qhull's triangulation can leave flat tets where points are cospherical; drop them.
  if (!keep_flat) {
    std::vector<Tet> kept;
    for (const Tet& t : m.tets)
      if (!IsZeroVolume(m, t)) kept.push_back(t);
    m.tets = kept;
  }
  ValidateAndOrient(m);
  return m;
}

const std::vector<SynthInfo>& SynthMeshes() {
  static const std::vector<SynthInfo> list = {
      {"cube", "unit cube, 2x2x2 hexes split into 40 tets, constant scalar 0.5 (analytic opacity)"},
      {"slab", "homogeneous slab 4 x 4 x 0.5, constant scalar 0.5 (analytic opacity 1 - exp(-tau L))"},
      {"box", "unit cube, 8x8x8 hexes (2,560 tets), smooth scalar field"},
      {"cavity", "unit cube with a closed cubic cavity in its middle: rays leave and re-enter"},
      {"cshape", "270-degree annular sector (a thick C): non-convex, rays cross it twice"},
      {"torus", "square-section torus: non-convex with a through hole"},
      {"aligned",
       "axis-aligned 6x6x6 grid of unit cubes; with the aligned scene, rays pass exactly through "
       "vertices and along edges"},
      {"delaunay", "Delaunay tetrahedralization (Qhull) of 400 random points in the unit cube"},
      {"onetet", "a single tetrahedron"},
      {"sliver", "Delaunay tetrahedralization of a slightly jittered 6x6x6 lattice: many slivers"},
      {"flat", "4x4x4 box whose middle layer is 1e-9 thick: near-zero-volume tets across it"},
  };
  return list;
}

namespace {

// "NAME?resolution=8&seed=3&scale=1e6&offset=1e6,0,0": the options after '?' override `o`.
std::string ParseSpec(const std::string& spec, SynthOptions& o, double& scale, Vec3& offset) {
  const auto q = spec.find('?');
  if (q == std::string::npos) return spec;
  const std::string name = spec.substr(0, q);
  std::string rest = spec.substr(q + 1);
  while (!rest.empty()) {
    const auto amp = rest.find('&');
    const std::string kv = rest.substr(0, amp);
    rest = amp == std::string::npos ? "" : rest.substr(amp + 1);
    const auto eq = kv.find('=');
    const std::string key = kv.substr(0, eq), value = eq == std::string::npos ? "" : kv.substr(eq + 1);
    try {
      if (key == "resolution") o.resolution = std::stoi(value);
      else if (key == "seed") o.seed = static_cast<uint32_t>(std::stoul(value));
      else if (key == "scale") scale = std::stod(value);
      else if (key == "offset") {
        double v[3];
        if (std::sscanf(value.c_str(), "%lf,%lf,%lf", &v[0], &v[1], &v[2]) != 3) throw std::invalid_argument(value);
        offset = {v[0], v[1], v[2]};
      } else {
        throw InputError("synth:" + spec, key, "unknown option (known: resolution, seed, scale, offset)");
      }
    } catch (const std::logic_error&) {
      throw InputError("synth:" + spec, key, "bad value '" + value + "'");
    }
  }
  if (!(scale > 0) || !std::isfinite(scale)) throw InputError("synth:" + spec, "scale", "must be a positive number");
  return name;
}

Mesh MakeNamedSynthMesh(const std::string& name, const SynthOptions& o);

}  // namespace

Mesh MakeSynthMesh(const std::string& spec, const SynthOptions& options) {
  SynthOptions o = options;
  double scale = 1;
  Vec3 offset{0, 0, 0};
  const std::string name = ParseSpec(spec, o, scale, offset);
  Mesh m = MakeNamedSynthMesh(name, o);
  if (scale != 1 || offset.x != 0 || offset.y != 0 || offset.z != 0) ScaleAndOffset(m, scale, offset);
  if (spec != name) m.source = "synth:" + spec;
  return m;
}

namespace {

Mesh MakeNamedSynthMesh(const std::string& name, const SynthOptions& o) {
  if (name == "cube") {
    StructuredGrid g = BoxGrid(2, 2, 2, {0, 0, 0}, {1, 1, 1});
    FillScalars(g, 0.5);
    return Named(TetrahedralizeGrid(g), name);
  }
  if (name == "slab") {
    StructuredGrid g = BoxGrid(4, 4, 1, {0, 0, 0}, {4, 4, 0.5});
    FillScalars(g, 0.5);
    return Named(TetrahedralizeGrid(g), name);
  }
  if (name == "box") {
    const int n = Res(o, 8);
    StructuredGrid g = BoxGrid(n, n, n, {0, 0, 0}, {1, 1, 1});
    FillScalars(g);
    return Named(TetrahedralizeGrid(g), name);
  }
  if (name == "cavity") {
    const int n = Res(o, 8);
    StructuredGrid g = BoxGrid(n, n, n, {0, 0, 0}, {1, 1, 1});
    FillScalars(g);
    const int lo = n / 4, hi = n - n / 4;
    Mesh m = TetrahedralizeGrid(g, [&](int i, int j, int k) {
      return !(i >= lo && i < hi && j >= lo && j < hi && k >= lo && k < hi);
    });
    CompactVertices(m);  // the grid points strictly inside the cavity
    return Named(m, name);
  }
  if (name == "cshape") {
    const int n = Res(o, 4);
    return Named(AnnulusMesh(6 * n, n, n, 1.5 * kPi, 0.5, 1.0, 0.5, false), name);
  }
  if (name == "torus") {
    const int n = Res(o, 4);
    return Named(AnnulusMesh(8 * n, n, n, 2 * kPi, 0.6, 1.0, 0.4, true), name);
  }
  if (name == "aligned") {
    const int n = Res(o, 6);
    StructuredGrid g = BoxGrid(n, n, n, {0, 0, 0}, {double(n), double(n), double(n)});
    FillScalars(g);
    for (std::size_t i = 0; i < g.points.size(); ++i) g.scalars[i] = SmoothField(g.points[i] * (1.0 / n));
    return Named(TetrahedralizeGrid(g), name);
  }
  if (name == "delaunay") return Named(DelaunayMesh(Res(o, 400), o.seed), name);
  if (name == "onetet") {
    Mesh m;
    m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, 1}};
    m.scalars = {0.0, 0.3, 0.6, 1.0};
    m.tets = {{0, 1, 2, 3}};
    ValidateAndOrient(m);
    return Named(m, name);
  }
  if (name == "sliver") return Named(SliverMesh(Res(o, 6), o.seed), name);
  if (name == "flat") {
    StructuredGrid g = BoxGrid(4, 4, 4, {0, 0, 0}, {1, 1, 1});
    for (Vec3& p : g.points)  // squeeze the layer between z = 0.5 and z = 0.75 to 1e-9
      p.z = p.z <= 0.5 ? p.z : (p.z <= 0.75 ? 0.5 + (p.z - 0.5) * 4e-9 : p.z - 0.25 + 1e-9);
    FillScalars(g);
    return Named(TetrahedralizeGrid(g), name);
  }
  std::string known;
  for (const auto& s : SynthMeshes()) known += (known.empty() ? "" : ", ") + s.name;
  throw InputError("synth:" + name, "", "unknown synthetic mesh; known: " + known);
}

}  // namespace

}  // namespace tetcast
