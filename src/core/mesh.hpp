// The library's internal mesh: flat arrays of positions and triangles plus the connectivity
// facts every method needs, computed once when the mesh is created (connectivity never changes).
#pragma once

#include "core/parallel.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace mdn {

using Vec3 = Eigen::Vector3d;
// A vector per vertex or face. At scan size these arrays are hundreds of MB: as FillVectors they
// are first touched by the parallel loops that fill them and sit on huge pages (one fault per
// 2 MB instead of per 4 KB: at 1.66M vertices 4 KB faults cost seconds on our VM).
using Vec3Array = FillVector<Vec3>;
// n x 3, one row per vertex, rows contiguous (xyz xyz ...), like callers' buffers.
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Triangle = std::array<int, 3>;
// Filled by parallel loops at scan size (FillVector: their first touch is parallel too).
using Triangles = FillVector<Triangle>;

inline Vec3 point(const Points &p, int i) { return p.row(i).transpose(); }

// Compressed adjacency lists: the items of element i are items[offsets[i] .. offsets[i + 1]).
struct Adjacency {
    FillVector<int> offsets;
    FillVector<int> items;

    int begin(int i) const { return offsets[i]; }
    int end(int i) const { return offsets[i + 1]; }
    int size(int i) const { return offsets[i + 1] - offsets[i]; }
};

// Lists made in parallel and packed in order: list(i, buffer) appends element i's items to
// buffer (and may reorder what it appended). A block of 256 elements shares one buffer: a
// std::vector per element cost more in allocations than the lists' own work.
template <class List> void pack_lists(int threads, int count, List &&list, Adjacency &out) {
    constexpr int kBlock = 256;
    std::vector<std::vector<int>> blocks(static_cast<std::size_t>((count + kBlock - 1) / kBlock));
    out.offsets.resize(static_cast<std::size_t>(count) + 1);
    out.offsets[0] = 0;
    parallel_for( // chunks of kBlock: a block's buffer is filled by one thread, in order
        threads, count,
        [&](int i) {
            std::vector<int> &buffer = blocks[static_cast<std::size_t>(i / kBlock)];
            const std::size_t before = buffer.size();
            list(i, buffer);
            out.offsets[i + 1] = static_cast<int>(buffer.size() - before); // summed below
        },
        kBlock);
    for (int i = 0; i < count; ++i)
        out.offsets[i + 1] += out.offsets[i];
    out.items.resize(static_cast<std::size_t>(out.offsets[count]));
    parallel_for(threads, static_cast<int>(blocks.size()), [&](int b) {
        std::copy(blocks[b].begin(), blocks[b].end(), out.items.begin() + out.offsets[b * kBlock]);
        std::vector<int>().swap(blocks[b]);
    });
}

enum VertexFlag : std::uint8_t {
    kVertexBoundary = 1,    // on an edge with one triangle
    kVertexNonManifold = 2, // on an edge with three or more triangles, or a bow-tie vertex
    kVertexIsolated = 4,    // used by no triangle
};

struct Topology {
    Adjacency vertex_faces;      // triangles around each vertex
    Adjacency vertex_neighbours; // vertices sharing an edge with each vertex, sorted, unique
    // Triangles sharing an edge with each triangle; on an edge of more than two, the one before
    // and the one after it in a cycle around the edge (linear size for any input).
    Adjacency face_neighbours;
    // Without non-manifold edges (empty otherwise): face f's neighbours at [3f, 3f + 3), across
    // its edges in face_neighbours' order, f itself across a boundary edge. A fixed stride saves
    // the search window's walk a dependent load per face (geometry/neighbourhood.cpp).
    FillVector<int> face_neighbour_triples;
    std::vector<std::uint8_t> vertex_flags;
    std::size_t non_manifold_edge_count = 0;

    bool is(int vertex, VertexFlag flag) const { return (vertex_flags[vertex] & flag) != 0; }
};

struct Mesh {
    Points positions;
    Triangles triangles;
    Topology topology;

    int vertex_count() const { return static_cast<int>(positions.rows()); }
    int triangle_count() const { return static_cast<int>(triangles.size()); }
};

// Builds the topology of a triangle list over vertex_count vertices (indices already valid), on
// up to threads threads; the result does not depend on their number.
Topology build_topology(int vertex_count, const Triangles &triangles, int threads);

// One byte per vertex, 1 = set: the vertices a method must not move (core/denoise.hpp decides).
using VertexMask = std::vector<std::uint8_t>;

// Vertices a method must not move: isolated and non-manifold ones always, boundary ones when
// fix_boundary is set.
VertexMask fixed_vertices(const Topology &topology, bool fix_boundary);

// mask with every open-boundary vertex set too: what smoothing steps hold that would otherwise
// shrink the boundary (the domain smoothing, the fusion's smoothing candidates).
VertexMask with_open_boundary(const Topology &topology, VertexMask mask);

} // namespace mdn
