// Spatial reordering of a mesh's vertices and triangles for memory locality: neighbourhood
// walks, descriptor gathers and sparse rows then touch nearby memory. Callers never see it:
// the C API keeps the permutation and writes vertices back in their original order.
#pragma once

#include "core/mesh.hpp"

#include <vector>

namespace mdn {

// For each new vertex index its original index, and for each new triangle its original index.
struct Locality {
    std::vector<int> original_vertex, original_triangle;
};

// Reorders mesh.positions and mesh.triangles (remapping indices) along a Z-order (Morton)
// curve of the positions in the bounding box of the used vertices; triangles by the curve
// position of their barycenter, on up to threads threads (the order does not depend on their
// number). Vertices no triangle uses come last, so the used ones are ordered and numbered as in
// the mesh without them. Must run before the topology is built.
Locality reorder_for_locality(Mesh &mesh, int threads);

} // namespace mdn
