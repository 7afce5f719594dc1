#include "methods/taubin.hpp"

#include "methods/umbrella_iteration.hpp"

namespace mdn::taubin {

void run(const Mesh &mesh, const Points &input, const VertexMask &fixed, const Options &options,
         Progress &progress, Points &out) {
    iterate_umbrella(mesh, input, fixed,
                     {options.iterations, options.weights, options.threads, options.trust_radius},
                     {options.lambda, options.mu}, progress, out);
}

} // namespace mdn::taubin
