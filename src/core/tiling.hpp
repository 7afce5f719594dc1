// Overlapping tiles of a mesh (issue #16): a mesh too large for one process is denoised tile by
// tile, each tile being a core of vertices that it writes back plus a halo around the core that
// gives the method the neighbourhood it reads. The partition and the halo live here; what a
// method needs from a tile (halo width, pinned parameters) is decided in api/tiled.hpp.
#pragma once

#include "core/mesh.hpp"

#include <vector>

namespace mdn {

// One tile in the whole mesh's (internal) vertex numbering.
struct Tile {
    // Core first, then the halo; the last `rim` vertices are the halo's outer rim, the ones
    // with a neighbour outside the tile, which a tile run holds fixed (weight 0).
    std::vector<int> vertices;
    int core = 0;
    int rim = 0;
    // The triangles whose three corners are in the tile, in tile-local indices (positions in
    // `vertices`).
    std::vector<Triangle> triangles;
};

// The cores of the tiles: consecutive ranges of the mesh's vertex order, which is the Morton
// order (core/locality.hpp), so each core is a spatially compact block. At most
// `most_core_vertices` each, as equal in size as can be. Returns the first vertex of each core
// and, last, the vertex count.
std::vector<int> tile_cores(const Mesh &mesh, int most_core_vertices);

// Grows tiles: the halo is every vertex within halo_width (the mesh's units) of the core,
// measured along the edges (a shortest-path distance, the metric the method's windows walk),
// and always at least the core's one-ring. Keeps per-vertex scratch between tiles.
class TileBuilder {
public:
    explicit TileBuilder(const Mesh &mesh);
    Tile build(int core_begin, int core_end, double halo_width);

private:
    const Mesh &mesh_;
    std::vector<double> distance_; // infinity outside the tile being built
    std::vector<int> local_;       // tile-local index, -1 outside the tile being built
};

// The tile's own mesh: its vertices' positions (rows of positions) and its triangles, with
// topology.
Mesh tile_mesh(const Tile &tile, const Points &positions);

} // namespace mdn
