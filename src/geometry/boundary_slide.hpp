// Open-boundary vertices that move along the surface normal and the boundary curve, never across
// the curve: a reconstruction free at the rim would otherwise pull the rim inwards (used after
// every round of gradient-nlm and after the fusion's solve).
#pragma once

#include "core/mesh.hpp"

#include <vector>

namespace mdn {

class BoundarySlide {
public:
    // The free boundary vertices with their two neighbours along the boundary (a vertex where
    // several boundary loops meet has more and is left as the solve puts it).
    BoundarySlide(const Mesh &mesh, const VertexMask &fixed);

    bool empty() const { return vertices_.empty(); }

    // Removes from each such vertex of current the part of its move from reference that crosses
    // the boundary curve (the direction of the fan's normal x the curve's tangent at current).
    void apply(const Points &reference, Points &current) const;

private:
    struct BoundaryVertex {
        int vertex, previous, next;
    };
    const Mesh &mesh_;
    std::vector<BoundaryVertex> vertices_;
};

} // namespace mdn
