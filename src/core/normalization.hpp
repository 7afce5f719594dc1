// Methods run in normalised coordinates: the used vertices' bounding-box centre at the origin
// and the diagonal scaled into [1, 2) by a power of two (exact; [2, 4) for a diagonal beyond the
// largest double). Results then do not depend on where or how large the mesh is: squared lengths
// of a 1e300 scan do not overflow, and a scan georeferenced a million units from the origin keeps
// its sub-millimetre detail.
#pragma once

#include "core/mesh.hpp"

#include <optional>

namespace mdn {

class Normalization {
public:
    // The normalisation of mesh.positions; none when the used vertices all coincide (or there
    // are none). Works over the whole finite double range: the extent is halved before it is
    // measured and the diagonal's exponent is taken without squaring, so neither 1e-305 nor
    // 1e308 overflows or underflows.
    static std::optional<Normalization> of(const Mesh &mesh);

    Points apply(const Points &positions) const;
    // Normalised lengths times scale() are the mesh's lengths.
    double scale() const { return scale_; }
    // Maps a method's result back as displacements, in place (on threads threads): result
    // becomes original + (result - normalized_input) x scale, so a vertex the method did not
    // move keeps its coordinates bit for bit, and a fixed one (core/denoise.hpp decides) always
    // does. (In place: a fresh n x 3 copy cost a run its page faults, 5% of Taubin's.)
    void undo(Points &result, const Points &normalized_input, const Points &original,
              const VertexMask &fixed, int threads) const;

private:
    Normalization(const Vec3 &centre, double scale) : centre_(centre), scale_(scale) {}
    Vec3 centre_;
    double scale_;
};

} // namespace mdn
