#include "core/normalization.hpp"

#include "core/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mdn {

std::optional<Normalization> Normalization::of(const Mesh &mesh) {
    Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
    for (int v = 0; v < mesh.vertex_count(); ++v)
        if (!mesh.topology.is(v, kVertexIsolated)) {
            lo = lo.cwiseMin(point(mesh.positions, v));
            hi = hi.cwiseMax(point(mesh.positions, v));
        }
    const Vec3 half = 0.5 * hi - 0.5 * lo; // finite for finite coordinates
    const double largest = half.maxCoeff();
    if (!(largest > 0.0) || !std::isfinite(largest)) return std::nullopt;
    // diagonal = 2 |half| = 2^(k + 1) x (f x r), largest = f x 2^k with f in [1, 2) and
    // r = |half / largest| in [1, sqrt 3]: the exponent without forming the diagonal.
    const int k = std::ilogb(largest);
    const double f = std::scalbn(largest, -k), r = (half / largest).norm();
    // A diagonal beyond the largest double (extent near 1e308) takes the largest power of two:
    // the normalised diagonal is then in [2, 4).
    const int exponent =
        std::min(k + 1 + std::ilogb(f * r), std::numeric_limits<double>::max_exponent - 1);
    return Normalization(0.5 * lo + 0.5 * hi, std::ldexp(1.0, exponent));
}

// A fresh n x 3 matrix: on huge pages (core/array_memory.hpp), a serial first touch costs little.
Points Normalization::apply(const Points &positions) const {
    Points out;
    resize_for_fill(out, positions.rows(), positions.cols());
    out = (positions.rowwise() - centre_.transpose()) / scale_;
    return out;
}

void Normalization::undo(Points &result, const Points &normalized_input, const Points &original,
                         const VertexMask &fixed, int threads) const {
    parallel_for(threads, original.rows(), [&](Eigen::Index v) {
        if (fixed[v])
            result.row(v) = original.row(v);
        else
            result.row(v) = original.row(v) + (result.row(v) - normalized_input.row(v)) * scale_;
    });
}

} // namespace mdn
