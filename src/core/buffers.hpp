// Copying caller buffers in (with validation) and out, for any scalar/index type and stride.
#pragma once

#include "core/mesh.hpp"

#include <meshdenoise/meshdenoise.h>

namespace mdn {

struct PositionBuffer {
    const void *data;
    mdn_scalar type;
    std::size_t stride; // bytes; 0 = packed
    std::size_t count;  // vertices
};

struct TriangleBuffer {
    const void *data;
    mdn_index type;
    std::size_t stride; // bytes; 0 = packed
    std::size_t count;  // triangles
};

// Validates and copies both buffers into a new mesh, without its topology. Throws Error with
// MDN_ERROR_INVALID_ARGUMENT (bad type, stride, NULL, byte-size overflow) or
// MDN_ERROR_INVALID_MESH (empty, NaN/Inf, index out of range, repeated vertex, too large).
// Copies on up to threads threads; the error names the first offending element for any number.
Mesh copy_mesh(const PositionBuffer &positions, const TriangleBuffer &triangles, int threads);

// copy_mesh plus build_topology, in the caller's order, on one thread per processor.
Mesh import_mesh(const PositionBuffer &positions, const TriangleBuffer &triangles);

// Writes positions into a caller buffer after checking it is large enough: row i goes to
// element original[i] (original empty: to element i).
void export_positions(const Points &positions, const std::vector<int> &original, void *data,
                      mdn_scalar type, std::size_t stride, std::size_t capacity);

} // namespace mdn
