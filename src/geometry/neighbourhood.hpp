// Neighbourhood walks over a mesh: rings of vertices, and faces or vertices within a metric
// radius (reached through the mesh, so a window never jumps across a gap to another sheet).
#pragma once

#include "core/mesh.hpp"
#include "core/parallel.hpp"

#include <vector>

namespace mdn {

// Caps on a walk's size (issue #13), so a hub vertex, a fan of slivers on one edge or a dense
// patch cannot make a neighbourhood, and the work per element, grow without bound: a walk stops
// after this many elements, the first ones in breadth-first order (nearest through the mesh).
// Metric walks hold at most four times what a regular mesh of the same mean edge length holds
// within the radius (7.26 r^2 faces, 3.63 r^2 vertices for r mean edges), plus a margin;
// rings hold at most kMostRingVertices (a regular 2-ring has 19).
int most_faces_within(double radius_in_mean_edges);
int most_vertices_within(double radius_in_mean_edges);
constexpr int kMostRingVertices = 128;

// Scratch of one thread: a visit stamp per vertex and per face, so a walk needs neither
// clearing nor allocation once its output vectors have grown. Not shared between threads.
class NeighbourhoodWalker {
public:
    explicit NeighbourhoodWalker(const Mesh &mesh);

    // Vertices within `rings` edge hops of the corners of face t (rings = 0: the corners), at
    // most kMostRingVertices.
    void face_vertex_rings(int t, int rings, std::vector<int> &out);
    // Vertices within `rings` edge hops of vertex v, v first, at most kMostRingVertices.
    void vertex_rings(int v, int rings, std::vector<int> &out);
    // Faces connected to face t through shared edges whose centres lie within radius of t's,
    // t first, at most `most` (most_faces_within). centres: one point per face.
    // (out: a FillVector, so sizing it for the cap costs nothing per walk.)
    void faces_within(int t, const Vec3Array &centres, double radius, int most,
                      FillVector<int> &out);
    // faces_within of t into out_t and of u into out_u (t != u), the two walks interleaved
    // step by step where the mesh has neighbour triples: each waits on memory, so together
    // they overlap (633 against 827 ns a window: meshdenoise-bench-kernels at 416k vertices).
    void faces_within_pair(int t, int u, const Vec3Array &centres, double radius, int most,
                           FillVector<int> &out_t, FillVector<int> &out_u);
    // Vertices connected to v through edges that lie within radius of v, v first, at most
    // `most` (most_vertices_within).
    void vertices_within(int v, const Points &positions, double radius, int most,
                         FillVector<int> &out);

private:
    void grow_vertex_rings(std::size_t first, int rings, std::vector<int> &out);
    // Breadth-first from seed over adjacency, keeping the elements within(element) accepts,
    // until out holds most; stamps: the visit stamps of the adjacency's elements.
    template <class Within>
    void grow_within(const Adjacency &adjacency, FillVector<unsigned> &stamps, int seed, int most,
                     Within &&within, FillVector<int> &out);
    // Marks v as seen in this walk; false if it already was.
    bool visit_vertex(int v) {
        return vertex_stamp_[v] == stamp_ ? false : (vertex_stamp_[v] = stamp_, true);
    }
    void next_walk();

    const Mesh &mesh_;
    FillVector<unsigned> vertex_stamp_, face_stamp_; // huge pages at scan size (fewer faults)
    FillVector<unsigned> second_face_stamp_;         // the pair's second walk (made on first use)
    unsigned stamp_ = 0;
};

} // namespace mdn
