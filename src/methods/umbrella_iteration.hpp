// The iteration loop Laplacian and Taubin smoothing share: each iteration applies the umbrella
// operator once per step size in steps (Laplacian: {lambda}; Taubin: {lambda, mu}).
#pragma once

#include "methods/methods.hpp"

#include <initializer_list>

namespace mdn {

void iterate_umbrella(const Mesh &mesh, const Points &input, const ParamSet &params,
                      std::initializer_list<double> steps,
                      Progress &progress, Points &out);

} // namespace mdn
