// tetcast._core.Mesh: a validated mesh owned by the core, made from numpy arrays or read from a
// file in a format the C++ reads. Its arrays are handed back as read-only numpy views of the
// core's own storage (no copy).
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <cstring>
#include <optional>

#include "array_input.h"
#include "bindings.h"
#include "bound_mesh.h"
#include "core/checksum.h"
#include "io/mesh_io.h"
#include "io/plot3d.h"
#include "mesh/hex.h"
#include "mesh/mesh_info.h"
#include "mesh/structured_grid.h"

namespace nb = nanobind;

namespace tetcast::python {
namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles for the numpy views");

// The cells of an (M, K) index array into `out` (K = 4 for tets, 8 for hexes).
template <std::size_t K>
void ReadCells(const AnyArray& a, const char* name, std::size_t vertices, std::vector<std::array<uint32_t, K>>& out) {
  CheckShapeAndLayout(a, name, 2, K, K == 4 ? "(M, 4): four vertex indices per tetrahedron"
                                            : "(M, 8): eight vertex indices per hexahedron, in VTK order");
  const std::vector<uint32_t> flat = ReadIndices(a, name, vertices);
  out.resize(flat.size() / K);
  if (!flat.empty()) std::memcpy(out.data(), flat.data(), flat.size() * sizeof(uint32_t));
}

BoundMesh FromArrays(const AnyArray& points, const AnyArray& scalars, std::optional<AnyArray> tets,
                     std::optional<AnyArray> hexes, const std::string& scalar_name, const std::string& source) {
  CheckShapeAndLayout(points, "points", 2, 3, "(N, 3): x, y, z per vertex");
  CheckShapeAndLayout(scalars, "point_scalars", 1, 0, "(N,): one value per vertex");
  if (scalars.shape(0) != points.shape(0))
    throw nb::value_error(("point_scalars has " + std::to_string(scalars.shape(0)) + " values but points has " +
                           std::to_string(points.shape(0)) + " rows; expected one scalar per vertex")
                              .c_str());
  BoundMesh b;
  Mesh& m = b.mesh;
  m.source = source;
  m.scalar_name = scalar_name;
  const std::vector<double> xyz = ReadReals(points, "points");
  m.points.resize(points.shape(0));
  if (!xyz.empty()) std::memcpy(static_cast<void*>(m.points.data()), xyz.data(), xyz.size() * sizeof(double));
  m.scalars = ReadReals(scalars, "point_scalars");
  if (tets) ReadCells<4>(*tets, "tets", m.points.size(), m.tets);
  if (hexes) ReadCells<8>(*hexes, "hexes", m.points.size(), m.hexes);
  ValidateForRendering(m, &b.report);
  // As the CLI identifies a mesh that has no file (synth:NAME): by its cells' bytes.
  b.sha256 = Sha256Bytes(m.tets.data(), m.tets.size() * sizeof(Tet));
  return b;
}

BoundMesh Read(const std::string& path, const std::string& scalar) {
  BoundMesh b;
  LoadOptions options;
  options.scalar = scalar;
  b.mesh = LoadMesh(path, options, &b.report);
  b.sha256 = path.rfind("synth:", 0) == 0 ? Sha256Bytes(b.mesh.tets.data(), b.mesh.tets.size() * sizeof(Tet))
                                          : Sha256File(path);
  b.path = path;
  return b;
}

BoundMesh ReadPlot3d(const std::string& grid, const std::string& solution, const std::string& scalar,
                     const std::string& cells) {
  if (cells != "tets" && cells != "hex") throw nb::value_error("cells must be 'tets' or 'hex'");
  const StructuredGrid g = MakePlot3dGrid(grid, solution, scalar);
  BoundMesh b;
  b.mesh = cells == "hex" ? HexahedralizeGrid(g) : TetrahedralizeGrid(g);
  if (b.mesh.source.empty()) b.mesh.source = grid;
  ValidateForRendering(b.mesh, &b.report);
  b.sha256 = Sha256Bytes(b.mesh.tets.data(), b.mesh.tets.size() * sizeof(Tet));
  return b;
}

// A read-only numpy view of `count` rows of `columns` values at `data`, kept alive by `owner`.
template <typename T>
nb::ndarray<nb::numpy, const T> View(const T* data, std::size_t count, std::size_t columns, nb::handle owner) {
  if (columns == 0) return nb::ndarray<nb::numpy, const T>(data, {count}, owner);
  return nb::ndarray<nb::numpy, const T>(data, {count, columns}, owner);
}

}  // namespace

void BindMesh(nb::module_& m) {
  nb::class_<BoundMesh>(m, "Mesh")
      .def_prop_ro("points", [](nb::handle self) {
        const Mesh& mesh = nb::cast<const BoundMesh&>(self).mesh;
        return View(mesh.points.empty() ? nullptr : &mesh.points.front().x, mesh.points.size(), 3, self);
      })
      .def_prop_ro("point_scalars", [](nb::handle self) {
        const Mesh& mesh = nb::cast<const BoundMesh&>(self).mesh;
        return View(mesh.scalars.data(), mesh.scalars.size(), 0, self);
      })
      .def_prop_ro("tets", [](nb::handle self) {
        const Mesh& mesh = nb::cast<const BoundMesh&>(self).mesh;
        return View(mesh.tets.empty() ? nullptr : mesh.tets.front().data(), mesh.tets.size(), 4, self);
      })
      .def_prop_ro("hexes", [](nb::handle self) {
        const Mesh& mesh = nb::cast<const BoundMesh&>(self).mesh;
        return View(mesh.hexes.empty() ? nullptr : mesh.hexes.front().data(), mesh.hexes.size(), 8, self);
      })
      .def_prop_ro("scalar_name", [](const BoundMesh& b) { return b.mesh.scalar_name; })
      .def_prop_ro("source", [](const BoundMesh& b) { return b.mesh.source; })
      .def_prop_ro("path", [](const BoundMesh& b) { return b.path; })
      .def_prop_ro("sha256", [](const BoundMesh& b) { return b.sha256; })
      .def("save", [](const BoundMesh& b, const std::string& path) { SaveMesh(b.mesh, path); }, nb::arg("path"))
      .def("info_json", [](const BoundMesh& b) {
        return MeshInfoJson(b.mesh, b.report, b.path.empty() ? b.mesh.source : b.path).dump();
      });
  m.def("mesh_from_arrays", &FromArrays, nb::arg("points"), nb::arg("point_scalars"), nb::arg("tets").none(),
        nb::arg("hexes").none(), nb::arg("scalar_name"), nb::arg("source"));
  m.def("read_mesh", &Read, nb::arg("path"), nb::arg("scalar") = "");
  m.def("read_plot3d", &ReadPlot3d, nb::arg("grid"), nb::arg("solution"), nb::arg("scalar"), nb::arg("cells"));
}

}  // namespace tetcast::python
