#include "core/mesh.hpp"

#include <algorithm>
#include <numeric>

namespace mdn {
namespace {

// Fills a compressed adjacency from (key, item) pairs with keys in [0, key_count).
Adjacency group_by_key(int key_count, const std::vector<std::pair<int, int>> &pairs) {
    Adjacency adjacency;
    adjacency.offsets.assign(static_cast<std::size_t>(key_count) + 1, 0);
    for (const auto &[key, item] : pairs)
        ++adjacency.offsets[key + 1];
    std::partial_sum(adjacency.offsets.begin(), adjacency.offsets.end(), adjacency.offsets.begin());
    adjacency.items.resize(pairs.size());
    std::vector<int> cursor(adjacency.offsets.begin(), adjacency.offsets.end() - 1);
    for (const auto &[key, item] : pairs)
        adjacency.items[cursor[key]++] = item;
    return adjacency;
}

// Marks bow-tie vertices: manifold edges only, yet the triangles around the vertex form more
// than one fan. Two triangles around v are in one fan when they share an edge (v, w); grouping
// the (w, triangle) pairs by w finds those in O(k log k) for a vertex of k triangles.
void mark_bow_ties(const std::vector<Triangle> &triangles, Topology &topology) {
    const int n = static_cast<int>(topology.vertex_flags.size());
    std::vector<int> parent;
    std::vector<std::pair<int, int>> spokes; // (other vertex w, local triangle index)
    for (int v = 0; v < n; ++v) {
        const int first = topology.vertex_faces.begin(v), count = topology.vertex_faces.size(v);
        if (count < 2 || topology.is(v, kVertexNonManifold)) continue;
        parent.resize(count);
        std::iota(parent.begin(), parent.end(), 0);
        auto root = [&](int a) {
            while (parent[a] != a)
                a = parent[a] = parent[parent[a]];
            return a;
        };
        spokes.clear();
        for (int a = 0; a < count; ++a)
            for (int w : triangles[topology.vertex_faces.items[first + a]])
                if (w != v) spokes.emplace_back(w, a);
        std::sort(spokes.begin(), spokes.end());
        for (std::size_t s = 1; s < spokes.size(); ++s)
            if (spokes[s].first == spokes[s - 1].first)
                parent[root(spokes[s].second)] = root(spokes[s - 1].second);
        int fans = 0;
        for (int a = 0; a < count; ++a)
            fans += (root(a) == a);
        if (fans > 1) topology.vertex_flags[v] |= kVertexNonManifold;
    }
}

} // namespace

Topology build_topology(int vertex_count, const std::vector<Triangle> &triangles) {
    Topology topology;
    const int m = static_cast<int>(triangles.size());

    std::vector<std::pair<int, int>> pairs;
    pairs.reserve(3 * static_cast<std::size_t>(m));
    for (int f = 0; f < m; ++f)
        for (int v : triangles[f])
            pairs.emplace_back(v, f);
    topology.vertex_faces = group_by_key(vertex_count, pairs);

    // Undirected edges (a, b), a < b, vertex by vertex: the (b, face) spokes of the triangles
    // around a, sorted; runs of one b are one edge (the order a global sort of (a, b, face)
    // records would give, at the cost of sorting a dozen items per vertex).
    topology.vertex_flags.assign(static_cast<std::size_t>(vertex_count), 0);
    std::vector<std::pair<int, int>> neighbour_pairs, face_pairs, spokes;
    neighbour_pairs.reserve(3 * static_cast<std::size_t>(m));
    face_pairs.reserve(3 * static_cast<std::size_t>(m));
    const Adjacency &vf = topology.vertex_faces;
    for (int a = 0; a < vertex_count; ++a) {
        spokes.clear();
        for (int i = vf.begin(a); i < vf.end(a); ++i)
            for (int w : triangles[vf.items[i]])
                if (w > a) spokes.emplace_back(w, vf.items[i]);
        std::sort(spokes.begin(), spokes.end());
        for (std::size_t r = 0; r < spokes.size();) {
            std::size_t s = r;
            while (s < spokes.size() && spokes[s].first == spokes[r].first)
                ++s;
            const int b = spokes[r].first;
            neighbour_pairs.emplace_back(a, b);
            neighbour_pairs.emplace_back(b, a);
            const std::size_t faces = s - r;
            if (faces == 1) {
                topology.vertex_flags[a] |= kVertexBoundary;
                topology.vertex_flags[b] |= kVertexBoundary;
            } else if (faces > 2) {
                ++topology.non_manifold_edge_count;
                topology.vertex_flags[a] |= kVertexNonManifold;
                topology.vertex_flags[b] |= kVertexNonManifold;
            }
            // Two faces on an edge are neighbours; more (a non-manifold edge, a repeated
            // triangle) are linked as a cycle, each to the next, so k faces on one edge cost
            // O(k), not O(k^2) (issue #13), and a walk still reaches them all.
            if (faces == 2) {
                if (spokes[r].second != spokes[r + 1].second) {
                    face_pairs.emplace_back(spokes[r].second, spokes[r + 1].second);
                    face_pairs.emplace_back(spokes[r + 1].second, spokes[r].second);
                }
            } else if (faces > 2) {
                for (std::size_t x = r; x < s; ++x) {
                    const std::size_t y = x + 1 < s ? x + 1 : r;
                    if (spokes[x].second == spokes[y].second) continue;
                    face_pairs.emplace_back(spokes[x].second, spokes[y].second);
                    face_pairs.emplace_back(spokes[y].second, spokes[x].second);
                }
            }
            r = s;
        }
    }
    topology.vertex_neighbours = group_by_key(vertex_count, neighbour_pairs);
    for (int v = 0; v < vertex_count; ++v)
        std::sort(topology.vertex_neighbours.items.begin() + topology.vertex_neighbours.begin(v),
                  topology.vertex_neighbours.items.begin() + topology.vertex_neighbours.end(v));
    topology.face_neighbours = group_by_key(m, face_pairs);

    for (int v = 0; v < vertex_count; ++v)
        if (topology.vertex_faces.size(v) == 0) topology.vertex_flags[v] |= kVertexIsolated;
    mark_bow_ties(triangles, topology);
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

} // namespace mdn
