#include "geometry/neighbourhood.hpp"

#include <algorithm>
#include <cmath>

namespace mdn {

int most_faces_within(double radius_in_mean_edges) {
    const double r2 = radius_in_mean_edges * radius_in_mean_edges;
    return static_cast<int>(std::min(64.0 + 4.0 * 7.26 * r2, 1e9));
}

int most_vertices_within(double radius_in_mean_edges) {
    const double r2 = radius_in_mean_edges * radius_in_mean_edges;
    return static_cast<int>(std::min(32.0 + 4.0 * 3.63 * r2, 1e9));
}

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
            for (int s = nb.begin(out[i]); s < nb.end(out[i]); ++s) {
                if (out.size() >= static_cast<std::size_t>(kMostRingVertices)) return;
                if (visit_vertex(nb.items[s])) out.push_back(nb.items[s]);
            }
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

template <class Within>
void NeighbourhoodWalker::grow_within(const Adjacency &adjacency, FillVector<unsigned> &stamps,
                                      int seed, int most, Within &&within, FillVector<int> &out) {
    next_walk();
    const unsigned stamp = stamp_;
    unsigned *seen = stamps.data();
    // The walk is the filter's hot loop: it writes into a buffer sized for the cap (uninitialised)
    // and reads the adjacency through raw pointers (push_back's possible aliasing made the
    // compiler reload every member each step).
    const std::size_t limit = static_cast<std::size_t>(std::max(most, 1));
    if (out.size() < limit) out.resize(limit);
    int *found = out.data();
    const int *offsets = adjacency.offsets.data(), *items = adjacency.items.data();
    seen[seed] = stamp;
    found[0] = seed;
    std::size_t count = 1;
    for (std::size_t i = 0; i < count; ++i) {
        const int from = found[i];
        for (int s = offsets[from], end = offsets[from + 1]; s < end; ++s) {
            if (count >= limit) goto full;
            const int next = items[s];
            // Branch-free: whether an element was seen before, and whether it is within, are
            // coin flips to the branch predictor (most elements are seen from two or three
            // sides), so both are computed and the slot is kept only if both hold. The test does
            // not depend on the path, so keeping the first sight's answer is exact.
            const bool fresh = seen[next] != stamp;
            seen[next] = stamp;
            found[count] = next;
            count += static_cast<std::size_t>(fresh & within(next));
        }
    }
full:
    out.resize(count);
}

namespace {

// One face of a walk over neighbour triples (NeighbourhoodWalker::faces_within): the three
// faces across face `from`'s edges visited, those fresh and within kept in found. Branch-free,
// as grow_within: whether a face was seen before and whether it is within are coin flips to
// the branch predictor. (Plain values and pointers, not an object's members: stores through
// `seen` may alias an unsigned member, which the compiler then reloads every visit.)
inline void visit_triple(const int *neighbours, const Vec3 *centres, const Vec3 &centre, double r2,
                         unsigned stamp, unsigned *seen, int *found, std::size_t &count, int from) {
    const int *across = neighbours + 3 * static_cast<std::size_t>(from);
    const int a = across[0], b = across[1], c = across[2];
    std::size_t n = count;
    for (const int face : {a, b, c}) {
        const bool fresh = seen[face] != stamp;
        seen[face] = stamp;
        found[n] = face;
        n += static_cast<std::size_t>(fresh & ((centres[face] - centre).squaredNorm() <= r2));
    }
    count = n;
}

// Visits the faces of found[next, count) and those they add, until none is left or the window
// holds limit.
inline void continue_walk(const int *neighbours, const Vec3 *centres, const Vec3 &centre, double r2,
                          unsigned stamp, unsigned *seen, int *found, std::size_t &count,
                          std::size_t next, std::size_t limit) {
    for (; next < count && count < limit; ++next)
        visit_triple(neighbours, centres, centre, r2, stamp, seen, found, count, found[next]);
}

} // namespace

void NeighbourhoodWalker::faces_within(int t, const Vec3Array &centres, double radius, int most,
                                       FillVector<int> &out) {
    const double r2 = radius * radius;
    const Vec3 centre = centres[t];
    const Vec3 *centre_of = centres.data();
    const FillVector<int> &triples = mesh_.topology.face_neighbour_triples;
    if (triples.empty()) {
        grow_within(
            mesh_.topology.face_neighbours, face_stamp_, t, most,
            [&](int f) { return (centre_of[f] - centre).squaredNorm() <= r2; }, out);
        return;
    }
    // The same walk over three neighbours a face (a boundary slot names the face itself, seen
    // already), unrolled; the cap is checked per face, the slots past it dropped at the end
    // (room for three), so the window is grow_within's.
    next_walk();
    const unsigned stamp = stamp_;
    unsigned *seen = face_stamp_.data();
    const std::size_t limit = static_cast<std::size_t>(std::max(most, 1));
    if (out.size() < limit + 3) out.resize(limit + 3);
    int *found = out.data();
    seen[t] = stamp;
    found[0] = t;
    std::size_t count = 1;
    continue_walk(triples.data(), centre_of, centre, r2, stamp, seen, found, count, 0, limit);
    out.resize(std::min(count, limit));
}

void NeighbourhoodWalker::faces_within_pair(int t, int u, const Vec3Array &centres, double radius,
                                            int most, FillVector<int> &out_t,
                                            FillVector<int> &out_u) {
    const FillVector<int> &triples = mesh_.topology.face_neighbour_triples;
    if (triples.empty()) {
        faces_within(t, centres, radius, most, out_t);
        faces_within(u, centres, radius, most, out_u);
        return;
    }
    next_walk();
    // Made on first use; started afresh with the others (next_walk's wrap).
    if (second_face_stamp_.size() != face_stamp_.size() || stamp_ == 1) {
        second_face_stamp_.resize(face_stamp_.size());
        std::fill(second_face_stamp_.begin(), second_face_stamp_.end(), 0u);
    }
    const unsigned stamp = stamp_;
    const std::size_t limit = static_cast<std::size_t>(std::max(most, 1));
    if (out_t.size() < limit + 3) out_t.resize(limit + 3);
    if (out_u.size() < limit + 3) out_u.resize(limit + 3);
    const double r2 = radius * radius;
    const int *neighbours = triples.data();
    const Vec3 *centre_of = centres.data();
    const Vec3 centre_t = centres[t], centre_u = centres[u];
    unsigned *seen_t = face_stamp_.data(), *seen_u = second_face_stamp_.data();
    int *found_t = out_t.data(), *found_u = out_u.data();
    seen_t[t] = stamp, seen_u[u] = stamp;
    found_t[0] = t, found_u[0] = u;
    std::size_t count_t = 1, count_u = 1, i = 0, j = 0;
    while (i < count_t && count_t < limit && j < count_u && count_u < limit) {
        visit_triple(neighbours, centre_of, centre_t, r2, stamp, seen_t, found_t, count_t,
                     found_t[i++]);
        visit_triple(neighbours, centre_of, centre_u, r2, stamp, seen_u, found_u, count_u,
                     found_u[j++]);
    }
    continue_walk(neighbours, centre_of, centre_t, r2, stamp, seen_t, found_t, count_t, i, limit);
    continue_walk(neighbours, centre_of, centre_u, r2, stamp, seen_u, found_u, count_u, j, limit);
    out_t.resize(std::min(count_t, limit));
    out_u.resize(std::min(count_u, limit));
}

void NeighbourhoodWalker::vertices_within(int v, const Points &positions, double radius, int most,
                                          FillVector<int> &out) {
    const double r2 = radius * radius;
    grow_within(
        mesh_.topology.vertex_neighbours, vertex_stamp_, v, most,
        [&](int w) { return (positions.row(w) - positions.row(v)).squaredNorm() <= r2; }, out);
}

} // namespace mdn
