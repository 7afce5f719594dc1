#include "core/mesh.hpp"

#include <algorithm>
#include <numeric>

namespace mdn {
namespace {

// Vertices per task of the per-vertex passes (handed out in turn: degrees vary).
constexpr std::int64_t kVertexChunk = 1024;

// Vertex v's spokes: (w, a) for every corner w != v of the a-th triangle around v, sorted. A
// run of one w is the edge (v, w), its length the number of triangles on it, its a ascending
// (the triangles around v are in increasing order). Packed in one integer, w high: sorting
// integers is faster than sorting pairs.
struct Spoke {
    std::uint64_t packed;
    Spoke(int w, int a)
        : packed(static_cast<std::uint64_t>(w) << 32 | static_cast<std::uint32_t>(a)) {}
    int first() const { return static_cast<int>(packed >> 32); }
    int second() const { return static_cast<int>(packed & 0xffffffffu); }
    bool operator<(const Spoke &other) const { return packed < other.packed; }
};

void collect_spokes(int v, const Triangles &triangles, const Adjacency &vf,
                    std::vector<Spoke> &spokes) {
    spokes.clear();
    for (int i = vf.begin(v); i < vf.end(v); ++i)
        for (int w : triangles[vf.items[i]])
            if (w != v) spokes.emplace_back(w, i - vf.begin(v));
    std::sort(spokes.begin(), spokes.end());
}

// The triangles around each vertex in increasing order. Each of `threads` parts owns a range of
// vertices and scans every corner, counting then filling only its own: parallel,
// deterministic, and each part first touches the items it writes.
Adjacency vertex_faces(int vertex_count, const Triangles &triangles, int threads) {
    const int m = static_cast<int>(triangles.size());
    Adjacency vf;
    vf.offsets.resize(static_cast<std::size_t>(vertex_count) + 1);
    auto first = [&](int part) {
        return static_cast<int>(static_cast<std::int64_t>(vertex_count) * part / threads);
    };
    parallel_for(threads, threads, [&](int part) {
        const int lo = first(part), hi = first(part + 1);
        std::fill(vf.offsets.begin() + lo + 1, vf.offsets.begin() + hi + 1, 0);
        for (int f = 0; f < m; ++f)
            for (int v : triangles[f])
                if (v >= lo && v < hi) ++vf.offsets[v + 1];
    });
    vf.offsets[0] = 0;
    std::partial_sum(vf.offsets.begin(), vf.offsets.end(), vf.offsets.begin());
    vf.items.resize(static_cast<std::size_t>(vf.offsets[vertex_count]));
    FillVector<int> cursor(static_cast<std::size_t>(vertex_count));
    parallel_for(threads, threads, [&](int part) {
        const int lo = first(part), hi = first(part + 1);
        std::copy(vf.offsets.begin() + lo, vf.offsets.begin() + hi, cursor.begin() + lo);
        for (int f = 0; f < m; ++f)
            for (int v : triangles[f])
                if (v >= lo && v < hi) vf.items[cursor[v]++] = f;
    });
    return vf;
}

// Whether the triangles around v (manifold edges only) form more than one fan: two triangles
// are in one fan when they share an edge (v, w), a run of the sorted spokes.
bool is_bow_tie(int count, const std::vector<Spoke> &spokes, std::vector<int> &parent) {
    parent.resize(static_cast<std::size_t>(count));
    std::iota(parent.begin(), parent.end(), 0);
    auto root = [&](int a) {
        while (parent[a] != a)
            a = parent[a] = parent[parent[a]];
        return a;
    };
    for (std::size_t s = 1; s < spokes.size(); ++s)
        if (spokes[s].first() == spokes[s - 1].first())
            parent[root(spokes[s].second())] = root(spokes[s - 1].second());
    int fans = 0;
    for (int a = 0; a < count; ++a)
        fans += (root(a) == a);
    return fans > 1;
}

// The slot of edge (a, b), a < b, among the edges of triangle t in the order of their sorted
// ends: (c0, c1), (c0, c2), (c1, c2) for corners c0 < c1 < c2.
int edge_slot(const Triangle &t, int a, int b) {
    const int c0 = std::min({t[0], t[1], t[2]}), c2 = std::max({t[0], t[1], t[2]});
    return a != c0 ? 2 : b == c2 ? 1 : 0;
}

} // namespace

// Vertex by vertex in parallel: each vertex's spokes give its neighbours, its flags and, for
// its edges (v, w) with w > v, the triangles' neighbours across them, written into one slot per
// triangle edge (no other vertex writes it). The lists come out in the order the serial sweep
// over edges (a, b), a < b, in increasing order gave before (a triangle's neighbours by the order
// of its edges), so outputs do not move, for any number of threads.
Topology build_topology(int vertex_count, const Triangles &triangles, int threads) {
    Topology topology;
    const int m = static_cast<int>(triangles.size());
    topology.vertex_faces = vertex_faces(vertex_count, triangles, threads);
    const Adjacency &vf = topology.vertex_faces;

    struct Scratch {
        std::vector<Spoke> spokes;
        std::vector<int> parent;
        std::size_t non_manifold_edges = 0;
    };
    std::vector<Scratch> scratch(static_cast<std::size_t>(threads));
    // Per edge of each triangle (edge_slot order), written once by the edge's lower end: the
    // triangle across it, kNone on a boundary, or kCycle - i across a non-manifold edge, i the
    // pair of neighbours in the cycles of the lower end's chunk.
    constexpr int kNone = -1, kCycle = -2;
    FillVector<int> across(3 * static_cast<std::size_t>(m));
    topology.vertex_flags.resize(static_cast<std::size_t>(vertex_count));
    Adjacency &vn = topology.vertex_neighbours;
    vn.offsets.resize(static_cast<std::size_t>(vertex_count) + 1);
    // Each chunk's neighbour lists (copied into place once all counts are known) and pairs.
    struct Chunk {
        std::vector<int> neighbours;
        std::vector<std::array<int, 2>> cycles;
    };
    const int chunks = static_cast<int>((vertex_count + kVertexChunk - 1) / kVertexChunk);
    std::vector<Chunk> out(static_cast<std::size_t>(chunks));
    parallel_for(
        threads, chunks,
        [&](int chunk) {
            Scratch &own = scratch[thread_index()];
            const int begin = static_cast<int>(chunk * kVertexChunk);
            const int end =
                static_cast<int>(std::min<std::int64_t>(begin + kVertexChunk, vertex_count));
            // At most two spokes per triangle corner: no growth.
            out[chunk].neighbours.reserve(
                2 * static_cast<std::size_t>(vf.offsets[end] - vf.offsets[begin]));
            for (int v = begin; v < end; ++v) {
                collect_spokes(v, triangles, vf, own.spokes);
                const auto &spokes = own.spokes;
                std::uint8_t flags = vf.size(v) == 0 ? kVertexIsolated : 0;
                int neighbours = 0;
                for (std::size_t r = 0; r < spokes.size();) {
                    std::size_t s = r;
                    while (s < spokes.size() && spokes[s].first() == spokes[r].first())
                        ++s;
                    const int w = spokes[r].first(), faces = static_cast<int>(s - r);
                    out[chunk].neighbours.push_back(w);
                    ++neighbours;
                    if (faces == 1) flags |= kVertexBoundary;
                    if (faces > 2) flags |= kVertexNonManifold;
                    // Two faces on an edge are neighbours; more (a non-manifold edge, a repeated
                    // triangle) are linked as a cycle, each to the next, so k faces on one edge
                    // cost O(k), not O(k^2) (issue #13), and a walk still reaches them all.
                    if (w > v) {
                        own.non_manifold_edges += faces > 2;
                        auto face = [&](std::size_t x) {
                            return vf.items[vf.begin(v) + spokes[x].second()];
                        };
                        for (std::size_t x = r; x < s; ++x) {
                            const int f = face(x);
                            int &slot = across[3 * static_cast<std::size_t>(f) +
                                               edge_slot(triangles[f], v, w)];
                            if (faces == 1) {
                                slot = kNone;
                            } else if (faces == 2) {
                                slot = face(x == r ? s - 1 : r);
                            } else {
                                slot = kCycle - static_cast<int>(out[chunk].cycles.size());
                                // In the sweep's order: F0 hears F1 then F(k-1), Fi F(i-1)
                                // then F(i+1), F(k-1) F(k-2) then F0.
                                const std::size_t p = x == r ? r + 1 : x - 1;
                                const std::size_t q = x == r ? s - 1 : x + 1 < s ? x + 1 : r;
                                out[chunk].cycles.push_back({face(p), face(q)});
                            }
                        }
                    }
                    r = s;
                }
                if (!(flags & kVertexNonManifold) && vf.size(v) >= 2 &&
                    is_bow_tie(vf.size(v), spokes, own.parent))
                    flags |= kVertexNonManifold;
                topology.vertex_flags[v] = flags;
                vn.offsets[v + 1] = neighbours;
            }
        },
        1);
    for (const Scratch &own : scratch)
        topology.non_manifold_edge_count += own.non_manifold_edges;
    vn.offsets[0] = 0;
    std::partial_sum(vn.offsets.begin(), vn.offsets.end(), vn.offsets.begin());
    vn.items.resize(static_cast<std::size_t>(vn.offsets[vertex_count]));
    parallel_for(
        threads, chunks,
        [&](int chunk) {
            std::vector<int> &items = out[chunk].neighbours;
            std::copy(items.begin(), items.end(),
                      vn.items.begin() + vn.begin(static_cast<int>(chunk * kVertexChunk)));
            std::vector<int>().swap(items);
        },
        1);

    // The triangles' neighbours: across their edges in slot order.
    Adjacency &fn = topology.face_neighbours;
    fn.offsets.resize(static_cast<std::size_t>(m) + 1);
    parallel_for(threads, m, [&](int f) {
        const int *slots = &across[3 * static_cast<std::size_t>(f)];
        fn.offsets[f + 1] = (slots[0] >= 0       ? 1
                             : slots[0] == kNone ? 0
                                                 : 2) +
                            (slots[1] >= 0       ? 1
                             : slots[1] == kNone ? 0
                                                 : 2) +
                            (slots[2] >= 0       ? 1
                             : slots[2] == kNone ? 0
                                                 : 2);
    });
    fn.offsets[0] = 0;
    std::partial_sum(fn.offsets.begin(), fn.offsets.end(), fn.offsets.begin());
    fn.items.resize(static_cast<std::size_t>(fn.offsets[m]));
    parallel_for(threads, m, [&](int f) {
        const Triangle &t = triangles[f];
        const int lower[3] = {std::min({t[0], t[1], t[2]}), std::min({t[0], t[1], t[2]}),
                              t[0] + t[1] + t[2] - std::min({t[0], t[1], t[2]}) -
                                  std::max({t[0], t[1], t[2]})};
        int at = fn.begin(f);
        for (int e = 0; e < 3; ++e) {
            const int slot = across[3 * static_cast<std::size_t>(f) + e];
            if (slot >= 0) {
                fn.items[at++] = slot;
            } else if (slot != kNone) {
                const std::array<int, 2> &pair = out[lower[e] / kVertexChunk].cycles[kCycle - slot];
                fn.items[at++] = pair[0];
                fn.items[at++] = pair[1];
            }
        }
    });
    if (topology.non_manifold_edge_count == 0) {
        topology.face_neighbour_triples.resize(3 * static_cast<std::size_t>(m));
        parallel_for(threads, m, [&](int f) {
            int *triple = &topology.face_neighbour_triples[3 * static_cast<std::size_t>(f)];
            int k = 0;
            for (int s = fn.begin(f); s < fn.end(f); ++s)
                triple[k++] = fn.items[s];
            for (; k < 3; ++k)
                triple[k] = f;
        });
    }
    return topology;
}

VertexMask fixed_vertices(const Topology &topology, bool fix_boundary) {
    const std::uint8_t mask =
        kVertexNonManifold | kVertexIsolated | (fix_boundary ? kVertexBoundary : 0);
    VertexMask fixed(topology.vertex_flags.size());
    for (std::size_t v = 0; v < fixed.size(); ++v)
        fixed[v] = (topology.vertex_flags[v] & mask) != 0;
    return fixed;
}

VertexMask with_open_boundary(const Topology &topology, VertexMask mask) {
    for (std::size_t v = 0; v < mask.size(); ++v)
        if (topology.vertex_flags[v] & kVertexBoundary) mask[v] = 1;
    return mask;
}

} // namespace mdn
