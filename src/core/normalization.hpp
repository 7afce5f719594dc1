// Methods run in normalised coordinates: the used vertices' bounding-box centre at the origin
// and the diagonal scaled into [1, 2) by a power of two (exact). Results then do not depend on
// where or how large the mesh is: squared lengths of a 1e300 scan do not overflow, and a scan
// georeferenced a million units from the origin keeps its sub-millimetre detail.
#pragma once

#include "core/mesh.hpp"

namespace mdn {

class Normalization {
public:
    // diagonal: the bounding-box diagonal of the used vertices, > 0.
    Normalization(const Mesh &mesh, double diagonal);

    Points apply(const Points &positions) const;
    // Normalised lengths times scale() are the mesh's lengths.
    double scale() const { return scale_; }
    // Maps a method's result back as displacements: original + (result - normalized_input) x
    // scale, so a vertex the method did not move keeps its coordinates bit for bit, and a
    // fixed one (core/denoise.hpp decides) always does.
    Points undo(const Points &result, const Points &normalized_input, const Points &original,
                const VertexMask &fixed) const;

private:
    Vec3 centre_;
    double scale_;
};

} // namespace mdn
