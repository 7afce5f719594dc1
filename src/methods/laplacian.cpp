// Explicit Laplacian smoothing: p <- p + lambda * L(p), iterated. Shrinks the mesh; the
// baseline every other method is measured against.
#include "methods/umbrella_iteration.hpp"

namespace mdn {

void run_laplacian(const Mesh &mesh, const Points &input, const ParamSet &params, Progress &progress,
              Points &out) {
    iterate_umbrella(mesh, input, params, {params.real("lambda")}, progress, out);
}

} // namespace mdn
