// Per-face quantities and whole-mesh measures shared by methods and tools.
#pragma once

#include "core/mesh.hpp"

namespace mdn {

// Mean length of the mesh's edges (each undirected edge once); 0 for a mesh without edges.
// Parallel over vertices with threads, the same for any thread count.
double mean_edge_length(const Mesh &mesh, const Points &positions, int threads = 1);
// Vertex v's share of mean_edge_length: (total length, number) of its edges to later vertices.
// Summed in fixed blocks of vertices (parallel_sum), so a planner that sees the mesh tile by
// tile (api/tiled_files.cpp) sums the same terms in the same blocks.
Eigen::Vector2d edges_to_later(const Mesh &mesh, const Points &positions, int v);

// Twice the area-weighted normal of the faces around vertex v, unnormalised (sum of the faces'
// cross products): the direction of its area-weighted normal.
Vec3 fan_area_vector(const Mesh &mesh, const Points &positions, int v);

// Area-weighted vertex normals, unit (zero for a vertex whose faces have no area). Parallel per
// vertex, deterministic.
void vertex_normals(const Mesh &mesh, const Points &positions, int threads, Vec3Array &out);

// Per face t, the unit sum of face_vector(f) (a Vec3) over the faces f sharing a vertex with t,
// or fallback(t) where that sum vanishes: with area-weighted normals, the frame a face's bending
// is measured against. Summed per vertex first (a face sharing an edge with t counts twice, t
// three times), so a hub of valence k costs O(k), not O(k^2). Parallel, deterministic.
template <class FaceVector, class Fallback>
void fan_normals(const Mesh &mesh, int threads, FaceVector &&face_vector, Fallback &&fallback,
                 Vec3Array &out) {
    const Adjacency &vf = mesh.topology.vertex_faces;
    Vec3Array fans(static_cast<std::size_t>(mesh.vertex_count()));
    parallel_for(threads, mesh.vertex_count(), [&](int v) {
        Vec3 sum = Vec3::Zero();
        for (int s = vf.begin(v); s < vf.end(v); ++s)
            sum += face_vector(vf.items[s]);
        fans[v] = sum;
    });
    out.resize(static_cast<std::size_t>(mesh.triangle_count()));
    parallel_for(threads, mesh.triangle_count(), [&](int t) {
        const Triangle &tri = mesh.triangles[t];
        const Vec3 sum = fans[tri[0]] + fans[tri[1]] + fans[tri[2]];
        const double norm = sum.norm();
        out[t] = norm > 0.0 ? Vec3(sum / norm) : fallback(t);
    });
}

// The unit eigenvector of the largest eigenvalue of a symmetric 3x3 matrix (its sign is not
// chosen). Newton's method on the characteristic polynomial from an upper bound of the largest
// root (monotone: no trigonometry), then the longest cross product of two rows of a - lambda I;
// a largest eigenvalue too close to the next for that (the rows nearly parallel) goes to
// Eigen's direct solver. Accurate to about rounding over the product of the largest
// eigenvalue's gaps to the other two: the filter's re-projection.
Vec3 top_eigenvector(const Eigen::Matrix3d &a);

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
