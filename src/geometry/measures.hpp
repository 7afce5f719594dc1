// Per-face quantities and whole-mesh measures shared by methods and tools.
#pragma once

#include "core/mesh.hpp"

namespace mdn {

// Mean length of the mesh's edges (each undirected edge once); 0 for a mesh without edges.
// Parallel over vertices with threads, the same for any thread count.
double mean_edge_length(const Mesh &mesh, const Points &positions, int threads = 1);

// Twice the area-weighted normal of the faces around vertex v, unnormalised (sum of the faces'
// cross products): the direction of its area-weighted normal.
Vec3 fan_area_vector(const Mesh &mesh, const Points &positions, int v);

// Area-weighted vertex normals, unit (zero for a vertex whose faces have no area). Parallel per
// vertex, deterministic.
void vertex_normals(const Mesh &mesh, const Points &positions, int threads, Vec3Array &out);

// Signed enclosed volume by the divergence theorem, sum of p0 . (p1 x p2) / 6; meaningful for
// closed, consistently oriented meshes. Parallel over faces with threads, the same for any
// thread count.
double signed_volume(const Mesh &mesh, const Points &positions, int threads = 1);

// Whether the mesh bounds a volume: no open boundary, nothing non-manifold.
bool is_closed(const Mesh &mesh);

// One common offset delta along the vertex normals of the vertices not in fixed restores the
// enclosed volume target: V(delta) = V + delta x (area of the free vertices' stars) to first
// order. A reconstruction's shrinkage concentrates at sharp edges, which a uniform offset cannot
// undo exactly, but the total is kept. Leaves positions as they are when they enclose no
// measurable volume.
void restore_volume(const Mesh &mesh, const VertexMask &fixed, double target, int threads,
                    Points &positions);

// Mean distance |a_i - b_i| over the vertices that triangles use.
double mean_vertex_distance(const Mesh &mesh, const Points &a, const Points &b);

// Per vertex: (count, sum, sum of squares) of the lengths of its edges, from which the spread
// of edge lengths around a vertex, or a face (the sum over its corners), follows.
void edge_length_moments(const Mesh &mesh, const Points &positions, int threads, Vec3Array &out);

// The standard deviation of the lengths summarised by moments, at least floor.
double edge_length_spread(const Eigen::Vector3d &moments, double floor);

} // namespace mdn
