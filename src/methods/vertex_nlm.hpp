// Similarity-weighted vertex averaging after Yoshizawa, Belyaev and Seidel (SMI 2006).
#pragma once

#include "core/mesh.hpp"
#include "core/progress.hpp"

namespace mdn::vertex_nlm {

// Lengths are in mean edge lengths of the input.
struct Options {
    int iterations = 3;         // filtering steps
    double sigma_d = 0.6;       // spatial standard deviation, mean edge lengths
    double support = 2.0;       // neighbours within support x sigma_d
    int patch_samples = 7;      // s: the similarity patch is sampled on an s x s grid
    double patch_radius = 2.0;  // half-width of the similarity patch, mean edge lengths
    double patch_sigma = 2.0;   // std. deviation of the patch samples' Gaussian weights, samples
    double h_scale = 2.0;       // h = h_scale x the edge-length spread at the vertex
    double spread_floor = 0.02; // least edge-length spread, mean edge lengths (keeps h > 0)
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

} // namespace mdn::vertex_nlm
