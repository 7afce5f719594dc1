// Bilateral mesh denoising (Fleishman, Drori and Cohen-Or, SIGGRAPH 2003). Per vertex v with
// normal n: neighbours q within 2 sigma_c, offset h = <n, q - v>, t = |q - v|; the vertex moves
// along n by sum(Wc Ws h) / sum(Wc Ws) with closeness Wc = exp(-t^2 / 2 sigma_c^2) and
// similarity Ws = exp(-h^2 / 2 sigma_s^2). sigma_c and sigma_s are multiples of the mean edge
// length (the natural reading of the values 1.5 / 2.0 that Wu et al. used), measured once on the
// input so every iteration filters at the same scale.
#include "geometry/measures.hpp"
#include "methods/methods.hpp"
#include "methods/normal_offset_filter.hpp"

#include <cmath>

namespace mdn {

void run_bilateral(const Mesh &mesh, const Points &input, const ParamSet &params, Progress &progress,
              Points &out) {
    const int iterations = params.integer("iterations");
    const int threads = resolve_threads(params.integer("threads"));
    const double edge = mean_edge_length(mesh, input);
    const double sigma_c = params.real("sigma_c") * edge, sigma_s = params.real("sigma_s") * edge;
    const double closeness = -0.5 / (sigma_c * sigma_c), similarity = -0.5 / (sigma_s * sigma_s);
    const std::vector<std::uint8_t> fixed = fixed_vertices(mesh.topology, params.flag("fix_boundary"));

    Points current = input, next;
    std::vector<Vec3> normals;
    for (int it = 0; it < iterations; ++it) {
        progress.enter(static_cast<double>(it) / iterations, static_cast<double>(it + 1) / iterations);
        vertex_normals(mesh, current, threads, normals);
        normal_offset_step(mesh, current, normals, fixed, 2.0 * sigma_c, threads, progress, "filter",
                           [&](int v, int q, double distance2, double offset) {
                               // The neighbourhood of Fleishman et al. excludes the vertex.
                               return q == v ? 0.0 : std::exp(closeness * distance2 + similarity * offset * offset);
                           },
                           next);
        current.swap(next);
    }
    out.swap(current);
}

} // namespace mdn
