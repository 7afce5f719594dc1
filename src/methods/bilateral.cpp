// Bilateral mesh denoising (Fleishman, Drori and Cohen-Or, SIGGRAPH 2003). Per vertex v with
// normal n: neighbours q within support x sigma_c (2 in the paper), offset h = <n, q - v>, t = |q -
// v|; the vertex moves along n by sum(Wc Ws h) / sum(Wc Ws) with closeness Wc = exp(-t^2 / 2
// sigma_c^2) and similarity Ws = exp(-h^2 / 2 sigma_s^2). sigma_c and sigma_s are multiples of the
// mean edge length (the natural reading of the values 1.5 / 2.0 that Wu et al. used), measured once
// on the input so every iteration filters at the same scale.
#include "methods/bilateral.hpp"

#include "core/deviation_limit.hpp"
#include "geometry/measures.hpp"
#include "geometry/neighbourhood.hpp"
#include "methods/normal_offset_filter.hpp"

#include <cmath>

namespace mdn::bilateral {

void run(const Mesh &mesh, const Points &input, const VertexMask &fixed, const Options &options,
         Progress &progress, Points &out) {
    const int iterations = options.iterations;
    const int threads = resolve_threads(options.threads);
    const double edge = mean_edge_length(mesh, input);
    const double sigma_c = options.sigma_c * edge, sigma_s = options.sigma_s * edge;
    const double closeness = -0.5 / (sigma_c * sigma_c), similarity = -0.5 / (sigma_s * sigma_s);

    Points current = input, next;
    Vec3Array normals;
    for (int it = 0; it < iterations; ++it) {
        progress.enter(static_cast<double>(it) / iterations,
                       static_cast<double>(it + 1) / iterations);
        vertex_normals(mesh, current, threads, normals);
        normal_offset_step(
            mesh, current, normals, fixed, options.support * sigma_c,
            most_vertices_within(options.support * options.sigma_c), threads, progress, "filter",
            [&](int v, int q, double distance2, double offset) {
                // The neighbourhood of Fleishman et al. excludes the vertex.
                return q == v ? 0.0
                              : std::exp(closeness * distance2 + similarity * offset * offset);
            },
            next);
        limit_deviation(mesh, input, options.trust_radius, threads, next);
        current.swap(next);
    }
    out.swap(current);
}

} // namespace mdn::bilateral
