#include "core/tiling.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace mdn {

std::vector<int> tile_cores(const Mesh &mesh, int most_core_vertices) {
    const int n = mesh.vertex_count();
    const int count = std::max(1, (n + most_core_vertices - 1) / most_core_vertices);
    std::vector<int> starts(static_cast<std::size_t>(count) + 1);
    for (int k = 0; k <= count; ++k)
        starts[k] = static_cast<int>(static_cast<long long>(n) * k / count);
    return starts;
}

TileBuilder::TileBuilder(const Mesh &mesh)
    : mesh_(mesh), distance_(mesh.vertex_count(), std::numeric_limits<double>::infinity()),
      local_(mesh.vertex_count(), -1) {}

Tile TileBuilder::build(int core_begin, int core_end, double halo_width) {
    const Adjacency &nb = mesh_.topology.vertex_neighbours;
    const Adjacency &vf = mesh_.topology.vertex_faces;
    Tile tile;
    tile.core = core_end - core_begin;
    // Dijkstra from all core vertices at once; a vertex joins the tile when it is settled.
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
    std::vector<int> touched; // every vertex whose distance_ was set, to reset them
    for (int v = core_begin; v < core_end; ++v) {
        distance_[v] = 0.0;
        touched.push_back(v);
        tile.vertices.push_back(v);
        local_[v] = static_cast<int>(tile.vertices.size()) - 1;
    }
    auto relax_from = [&](int v) {
        for (int s = nb.begin(v); s < nb.end(v); ++s) {
            const int u = nb.items[s];
            if (local_[u] >= 0) continue;
            const double d =
                distance_[v] + (mesh_.positions.row(v) - mesh_.positions.row(u)).norm();
            // The core's one-ring always belongs (distance 0 keeps it), whatever its edges' length.
            const double through = v < core_end && v >= core_begin ? 0.0 : d;
            if (through < distance_[u] && (through == 0.0 || d <= halo_width)) {
                if (std::isinf(distance_[u])) touched.push_back(u);
                distance_[u] = through;
                queue.push({through, u});
            }
        }
    };
    for (int v = core_begin; v < core_end; ++v)
        relax_from(v);
    while (!queue.empty()) {
        const auto [d, v] = queue.top();
        queue.pop();
        if (local_[v] >= 0 || d > distance_[v]) continue;
        tile.vertices.push_back(v);
        local_[v] = static_cast<int>(tile.vertices.size()) - 1;
        relax_from(v);
    }
    // The rim last: halo vertices with a neighbour outside the tile.
    auto inside_only = [&](int v) {
        for (int s = nb.begin(v); s < nb.end(v); ++s)
            if (local_[nb.items[s]] < 0) return false;
        return true;
    };
    const auto rim_begin =
        std::stable_partition(tile.vertices.begin() + tile.core, tile.vertices.end(), inside_only);
    tile.rim = static_cast<int>(tile.vertices.end() - rim_begin);
    for (std::size_t i = 0; i < tile.vertices.size(); ++i)
        local_[tile.vertices[i]] = static_cast<int>(i);
    // Each triangle once: from its corner of the lowest tile-local index.
    for (std::size_t i = 0; i < tile.vertices.size(); ++i) {
        const int v = tile.vertices[i];
        for (int s = vf.begin(v); s < vf.end(v); ++s) {
            const Triangle &t = mesh_.triangles[vf.items[s]];
            const Triangle local = {local_[t[0]], local_[t[1]], local_[t[2]]};
            if (std::min({local[0], local[1], local[2]}) != static_cast<int>(i)) continue;
            if (local[0] >= 0 && local[1] >= 0 && local[2] >= 0) tile.triangles.push_back(local);
        }
    }
    for (int v : touched)
        distance_[v] = std::numeric_limits<double>::infinity();
    for (int v : tile.vertices)
        local_[v] = -1;
    return tile;
}

Mesh tile_mesh(const Tile &tile, const Points &positions) {
    Mesh mesh;
    mesh.positions.resize(static_cast<Eigen::Index>(tile.vertices.size()), 3);
    for (std::size_t i = 0; i < tile.vertices.size(); ++i)
        mesh.positions.row(static_cast<Eigen::Index>(i)) = positions.row(tile.vertices[i]);
    mesh.triangles.assign(tile.triangles.begin(), tile.triangles.end());
    mesh.topology = build_topology(mesh.vertex_count(), mesh.triangles, 1);
    return mesh;
}

} // namespace mdn
