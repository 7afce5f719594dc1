// Spatial reordering of a mesh's vertices and triangles for memory locality: neighbourhood
// walks, descriptor gathers and sparse rows then touch nearby memory. Callers never see it:
// the C API keeps the permutation and writes vertices back in their original order.
#pragma once

#include "core/mesh.hpp"

#include <cstdint>
#include <vector>

namespace mdn {

// For each new vertex index its original index, and for each new triangle its original index.
struct Locality {
    std::vector<int> original_vertex, original_triangle;
};

// The Z-order (Morton) code of a point in a box: 21 bits per axis, interleaved. Vertices are
// ordered by the code in the bounding box of the used vertices (those of some triangle), so a
// vertex no triangle uses changes neither the box nor the others' codes; a planner that never
// holds the whole mesh (api/tiled_files.hpp) orders its pieces by the same codes.
class MortonCode {
public:
    MortonCode(const Vec3 &lo, const Vec3 &hi); // an empty box (lo > hi): every code 0
    std::uint64_t operator()(const Vec3 &x) const;

private:
    // The cell of an offset. A face centre of coordinates near the largest double overflows to
    // +-inf: it lands in the last or the first cell (a cast would be undefined behaviour).
    static std::uint64_t cell(double offset);

    Vec3 lo_;
    double unit_ = 1.0, scale_;
};

// The code of a vertex no triangle uses: after every other.
constexpr std::uint64_t kUnusedVertexCode = ~std::uint64_t{0};

// Reorders mesh.positions and mesh.triangles (remapping indices) along a Z-order (Morton)
// curve of the positions in the bounding box of the used vertices; triangles by the curve
// position of their barycenter, on up to threads threads (the order does not depend on their
// number). Vertices no triangle uses come last, so the used ones are ordered and numbered as in
// the mesh without them. Must run before the topology is built.
Locality reorder_for_locality(Mesh &mesh, int threads);

} // namespace mdn
