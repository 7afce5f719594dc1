#include "methods/umbrella_iteration.hpp"

#include "core/fault_injection.hpp"
#include "core/parallel.hpp"
#include "geometry/laplacian.hpp"

namespace mdn {

void iterate_umbrella(const Mesh &mesh, const Points &input, const ParamSet &params,
                      std::initializer_list<double> steps,
                      Progress &progress, Points &out) {
    const int iterations = params.integer("iterations");
    const auto kind = static_cast<EdgeWeights>(params.integer("weights"));
    const int threads = resolve_threads(params.integer("threads"));
    const std::vector<std::uint8_t> fixed =
        fixed_vertices(mesh.topology, params.flag("fix_boundary"));

    Points current = input, next;
    std::vector<double> weights;
    for (int it = 0; it < iterations; ++it) {
        for (double step : steps) {
            MDN_FAULT_POINT();
            edge_weights(mesh, current, kind, threads, weights);
            umbrella_step(mesh, current, weights, step, fixed, threads, next);
            current.swap(next);
        }
        progress.report(static_cast<double>(it + 1) / iterations, "smooth");
    }
    out.swap(current);
}

} // namespace mdn
