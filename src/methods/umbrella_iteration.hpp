// The iteration loop Laplacian and Taubin smoothing share: each iteration applies the umbrella
// operator once per step size in steps (Laplacian: {lambda}; Taubin: {lambda, mu}).
#pragma once

#include "methods/methods.hpp"

#include <vector>

namespace mdn {

void iterate_umbrella(const Mesh &mesh, const ParamSet &params, const std::vector<double> &steps,
                      Progress &progress, Points &out);

} // namespace mdn
