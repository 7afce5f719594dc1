#include "geometry/neighbourhood.hpp"

#include <algorithm>

namespace mdn {

NeighbourhoodWalker::NeighbourhoodWalker(const Mesh &mesh)
    : mesh_(mesh), vertex_stamp_(mesh.vertex_count(), 0), face_stamp_(mesh.triangle_count(), 0) {}

void NeighbourhoodWalker::next_walk() {
    if (++stamp_ == 0) { // wrapped after 2^32 walks: start the stamps afresh
        std::fill(vertex_stamp_.begin(), vertex_stamp_.end(), 0u);
        std::fill(face_stamp_.begin(), face_stamp_.end(), 0u);
        stamp_ = 1;
    }
}

void NeighbourhoodWalker::grow_vertex_rings(std::size_t first, int rings, std::vector<int> &out) {
    const Adjacency &nb = mesh_.topology.vertex_neighbours;
    for (int ring = 0; ring < rings; ++ring) {
        const std::size_t last = out.size();
        for (std::size_t i = first; i < last; ++i)
            for (int s = nb.begin(out[i]); s < nb.end(out[i]); ++s)
                if (visit_vertex(nb.items[s])) out.push_back(nb.items[s]);
        first = last;
    }
}

void NeighbourhoodWalker::face_vertex_rings(int t, int rings, std::vector<int> &out) {
    next_walk();
    out.clear();
    for (int v : mesh_.triangles[t])
        if (visit_vertex(v)) out.push_back(v);
    grow_vertex_rings(0, rings, out);
}

void NeighbourhoodWalker::vertex_rings(int v, int rings, std::vector<int> &out) {
    next_walk();
    out.clear();
    visit_vertex(v);
    out.push_back(v);
    grow_vertex_rings(0, rings, out);
}

void NeighbourhoodWalker::faces_within(int t, const std::vector<Vec3> &centres, double radius,
                                       std::vector<int> &out) {
    next_walk();
    out.clear();
    const Adjacency &ff = mesh_.topology.face_neighbours;
    const double r2 = radius * radius;
    visit_face(t);
    out.push_back(t);
    for (std::size_t i = 0; i < out.size(); ++i)
        for (int s = ff.begin(out[i]); s < ff.end(out[i]); ++s) {
            const int f = ff.items[s];
            // The test does not depend on the path, so a face is tested once, on first sight.
            if (visit_face(f) && (centres[f] - centres[t]).squaredNorm() <= r2) out.push_back(f);
        }
}

void NeighbourhoodWalker::vertices_within(int v, const Points &positions, double radius,
                                          std::vector<int> &out) {
    next_walk();
    out.clear();
    const Adjacency &nb = mesh_.topology.vertex_neighbours;
    const double r2 = radius * radius;
    visit_vertex(v);
    out.push_back(v);
    for (std::size_t i = 0; i < out.size(); ++i)
        for (int s = nb.begin(out[i]); s < nb.end(out[i]); ++s) {
            const int w = nb.items[s];
            if (visit_vertex(w) && (positions.row(w) - positions.row(v)).squaredNorm() <= r2)
                out.push_back(w);
        }
}

} // namespace mdn
