#include "methods/laplacian.hpp"

#include "methods/umbrella_iteration.hpp"

namespace mdn::laplacian {

void run(const Mesh &mesh, const Points &input, const VertexMask &fixed, const Options &options,
         Progress &progress, Points &out) {
    iterate_umbrella(mesh, input, fixed,
                     {options.iterations, options.weights, options.threads, options.trust_radius},
                     {options.lambda}, progress, out);
}

} // namespace mdn::laplacian
