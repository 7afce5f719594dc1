// Per-face quantities and whole-mesh measures shared by methods and tools.
#pragma once

#include "core/mesh.hpp"

namespace mdn {

// Mean length of the mesh's edges (each undirected edge once); 0 for a mesh without edges.
double mean_edge_length(const Mesh &mesh, const Points &positions);

// Diagonal of the axis-aligned bounding box of the vertices that triangles use.
double bounding_box_diagonal(const Mesh &mesh, const Points &positions);

// Signed enclosed volume by the divergence theorem, sum of p0 . (p1 x p2) / 6; meaningful for
// closed, consistently oriented meshes.
double signed_volume(const Mesh &mesh, const Points &positions);

// Mean distance |a_i - b_i| over the vertices that triangles use.
double mean_vertex_distance(const Mesh &mesh, const Points &a, const Points &b);

} // namespace mdn
