// Arbitrary bytes turned into a small, valid scene for the differential fuzzing of the renderers
// (cpp/fuzz/fuzz_renderers.cpp and its corpus replay in the unit tests): a mesh, a view, a
// transfer function and an integrator, all chosen by the bytes.
//
// The meshes are those that break ray casters: the Delaunay tetrahedralization (Qhull) of points
// on a coarse lattice (coplanar and cospherical by the dozen) or anywhere; structured grids split
// into tets with their points jittered, collapsed onto a neighbour or squeezed into a nearly flat
// layer; the same grids with a cavity, a through-hole or random cells cut out; hexahedral grids
// and grids of hexes mixed with tets. The views look along any direction, exactly along an axis,
// a hair off one, or along an axis with the pixel centres on the grid's vertices and edges.
//
// Every field reads one byte (the bytes after the input's end read as a fixed filler), so that a
// mutation of one byte changes one choice and short inputs still make a whole scene. The mesh is
// kept small (at most a few hundred cells, images of at most 48 x 48) so that one input renders
// with every renderer in milliseconds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "mesh/mesh.h"

namespace tetcast {

struct FuzzScene {
  Mesh mesh;
  std::string scene_yaml;   // read with SceneFromYaml: the scene as a user would write it
  std::string description;  // the mesh as the bytes chose it, for the finding's report
  // True where the bytes asked for a view with pixel centres exactly on grid vertices and edges
  // (every ray degenerate), or for a mesh with zero-volume or nearly flat cells.
  bool degenerate_view = false;
  bool degenerate_cells = false;
};

// The scene the bytes describe, or nothing where they make no valid mesh (Qhull cannot
// tetrahedralize the points, or every cell was cut away).
std::optional<FuzzScene> DecodeFuzzScene(const uint8_t* data, std::size_t size);

}  // namespace tetcast
