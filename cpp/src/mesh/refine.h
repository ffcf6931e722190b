// Regular 1:8 refinement: a vertex at each edge midpoint, each tet split into 8.
//
// Face subdivision (4 triangles from the edge midpoints) depends only on the face, so the
// refined mesh is conforming whatever diagonal splits each tet's inner octahedron; we take the
// shortest, for better-shaped tets. Scalars at midpoints are the mean of the edge's end points
// (linear interpolation), so the refined field equals the original piecewise-linear field.
#pragma once

#include "mesh/mesh.h"

namespace tetcast {

class Progress;

// Throws InputError for a mesh with hexahedra. `progress`, if given, counts the tets refined over
// all levels.
Mesh Refine(const Mesh& mesh, int levels = 1, Progress* progress = nullptr);

}  // namespace tetcast
