// Taubin's lambda|mu smoothing (Taubin 1995): a shrinking step with lambda > 0 followed by an
// inflating step with mu < -lambda, a low-pass filter that keeps the volume far better than
// plain Laplacian smoothing.
#pragma once

#include "core/mesh.hpp"
#include "core/progress.hpp"
#include "geometry/laplacian.hpp"

namespace mdn::taubin {

struct Options {
    int iterations = 10; // lambda|mu step pairs
    double lambda = 0.5; // shrinking step (positive), a fraction of the umbrella vector
    double mu = -0.53;   // inflating step (negative); |mu| slightly above lambda keeps the volume
    EdgeWeights weights = EdgeWeights::Uniform;
    bool fix_boundary = true;   // open-boundary vertices stay (core/denoise.hpp)
    int threads = 0;            // most threads inside the call; 0 = what the runtime offers
    double max_deviation = 0.0; // model units; 0 = no limit (core/denoise.hpp)
    double strength = 0.5;      // the common smoothness knob (api/param_table.cpp)
    // max_deviation in the frame the method runs in, set by the pipeline: respected after each
    // iteration or round (core/deviation_limit.hpp); 0 = none
    double trust_radius = 0.0;
};

// Shapes and conventions as gradient_nlm::run.
void run(const Mesh &mesh, const Points &input, const VertexMask &fixed, const Options &options,
         Progress &progress, Points &out);

} // namespace mdn::taubin
