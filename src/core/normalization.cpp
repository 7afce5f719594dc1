#include "core/normalization.hpp"

#include <cmath>

namespace mdn {

Normalization::Normalization(const Mesh &mesh, double diagonal) {
    Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
    for (int v = 0; v < mesh.vertex_count(); ++v)
        if (!mesh.topology.is(v, kVertexIsolated)) {
            lo = lo.cwiseMin(point(mesh.positions, v));
            hi = hi.cwiseMax(point(mesh.positions, v));
        }
    centre_ = 0.5 * lo + 0.5 * hi; // no overflow near the largest doubles
    scale_ = std::ldexp(1.0, std::ilogb(diagonal));
}

Points Normalization::apply(const Points &positions) const {
    return ((positions.rowwise() - centre_.transpose()) / scale_).eval();
}

Points Normalization::undo(const Points &result, const Points &normalized_input,
                           const Points &original, const VertexMask &fixed) const {
    Points out = original;
    for (Eigen::Index v = 0; v < result.rows(); ++v)
        if (!fixed[v]) out.row(v) += (result.row(v) - normalized_input.row(v)) * scale_;
    return out;
}

} // namespace mdn
