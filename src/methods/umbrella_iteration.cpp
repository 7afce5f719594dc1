#include "methods/umbrella_iteration.hpp"

#include "core/deviation_limit.hpp"
#include "core/fault_injection.hpp"
#include "core/parallel.hpp"

namespace mdn {

void iterate_umbrella(const Mesh &mesh, const Points &input, const VertexMask &fixed,
                      const UmbrellaIteration &settings, std::initializer_list<double> steps,
                      Progress &progress, Points &out) {
    const int iterations = settings.iterations;
    const EdgeWeights kind = settings.weights;
    const int threads = resolve_threads(settings.threads);

    Points current, next;
    copy_rows(threads, input, current);
    Eigen::VectorXd weights;
    // Uniform weights do not depend on the positions: none to compute.
    const bool uniform = kind == EdgeWeights::Uniform;
    for (int it = 0; it < iterations; ++it) {
        for (double step : steps) {
            MDN_FAULT_POINT();
            if (!uniform) edge_weights(mesh, current, kind, threads, weights);
            umbrella_step(mesh, current, uniform ? nullptr : &weights, step, fixed, threads, next);
            current.swap(next);
        }
        limit_deviation(mesh, input, settings.trust_radius, threads, current);
        progress.report(static_cast<double>(it + 1) / iterations, "smooth");
    }
    out.swap(current);
}

} // namespace mdn
