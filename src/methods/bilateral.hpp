// Bilateral mesh denoising (Fleishman, Drori and Cohen-Or, SIGGRAPH 2003).
#pragma once

#include "core/mesh.hpp"
#include "core/progress.hpp"

namespace mdn::bilateral {

// Lengths are in mean edge lengths of the input.
struct Options {
    int iterations = 3;         // filtering steps
    double sigma_c = 1.0;       // closeness (spatial) standard deviation, mean edge lengths
    double sigma_s = 0.2;       // similarity (normal offset) standard deviation, mean edge lengths
    double support = 2.0;       // neighbours within support x sigma_c (Fleishman et al.: 2)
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

} // namespace mdn::bilateral
