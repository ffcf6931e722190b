#include "mesh/mesh_info.h"

#include "mesh/topology.h"

namespace tetcast {

nlohmann::json MeshInfoJson(const Mesh& mesh, const ValidationReport& report, const std::string& path) {
  const FaceTable faces = BuildFaceTable(mesh);
  const QuadTable quads = BuildQuadTable(mesh);
  const TopologySummary s = Summarize(mesh, faces, quads);
  const Bounds b = mesh.ComputeBounds();
  const auto range = mesh.ScalarRange();
  const auto neighbours = BuildNeighbours(mesh, faces);
  const Csr use_sets = BuildUseSets(mesh);
  const Csr vertex_faces = BuildVertexFaces(mesh, faces);
  nlohmann::json j;
  j["file"] = path;
  j["vertices"] = s.vertices;
  j["tets"] = s.tets;
  j["hexes"] = s.hexes;
  j["faces"] = s.faces;
  j["boundary_faces"] = s.boundary_faces;
  j["edges"] = s.edges;
  j["unused_vertices"] = s.unused_vertices;
  j["zero_volume_tets"] = report.zero_volume_tets;
  if (!mesh.hexes.empty()) {
    // Faces and boundary faces above count triangles and quads together.
    j["quad_faces"] = s.quad_faces;
    j["boundary_quads"] = s.boundary_quads;
    j["zero_volume_hexes"] = report.zero_volume_hexes;
    j["inverted_hexes_fixed"] = report.inverted_hexes_fixed;
  }
  j["euler_solid"] = s.solid_euler;
  j["euler_boundary"] = s.boundary_euler;
  j["open_boundary_edges"] = s.open_boundary_edges;
  j["bounds"] = {{"min", {b.lo.x, b.lo.y, b.lo.z}}, {"max", {b.hi.x, b.hi.y, b.hi.z}}};
  j["scalar"] = {{"name", mesh.scalar_name}, {"min", range[0]}, {"max", range[1]}};
  j["longest_edge"] = mesh.LongestEdge();
  j["bytes"] = {
      {"vertices", mesh.VertexBytes()},
      {"tets", mesh.TetBytes()},
      {"faces", faces.FaceBytes()},
      {"tet_faces", faces.TetFaceBytes()},
      {"neighbours", neighbours.size() * sizeof(neighbours[0])},
      {"boundary_faces", s.boundary_faces * sizeof(uint32_t)},
      {"use_sets", use_sets.Bytes()},
      {"vertex_faces", vertex_faces.Bytes()},
  };
  if (!mesh.hexes.empty()) {
    j["bytes"]["hexes"] = mesh.HexBytes();
    j["bytes"]["quads"] = quads.FaceBytes();
    j["bytes"]["hex_faces"] = quads.HexFaceBytes();
    j["bytes"]["hex_neighbours"] = mesh.hexes.size() * sizeof(std::array<int32_t, 6>);
  }
  j["warnings"] = report.Warnings();
  return j;
}

}  // namespace tetcast
