// The iteration loop Laplacian and Taubin smoothing share: each iteration applies the umbrella
// operator once per step size in steps (Laplacian: {lambda}; Taubin: {lambda, mu}).
#pragma once

#include "core/mesh.hpp"
#include "core/progress.hpp"
#include "geometry/laplacian.hpp"

#include <initializer_list>

namespace mdn {

struct UmbrellaIteration {
    int iterations;
    EdgeWeights weights;
    int threads;         // 0 = what the runtime offers
    double trust_radius; // max_deviation after each iteration (core/deviation_limit.hpp); 0 = none
};

void iterate_umbrella(const Mesh &mesh, const Points &input, const VertexMask &fixed,
                      const UmbrellaIteration &settings, std::initializer_list<double> steps,
                      Progress &progress, Points &out);

} // namespace mdn
