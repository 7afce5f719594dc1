// Taubin's lambda|mu smoothing (Taubin 1995): a shrinking step with lambda > 0 followed by an
// inflating step with mu < -lambda, a low-pass filter that keeps the volume far better than
// plain Laplacian smoothing.
#include "methods/umbrella_iteration.hpp"

namespace mdn {

void run_taubin(const Mesh &mesh, const Points &input, const ParamSet &params, Progress &progress,
              Points &out) {
    iterate_umbrella(mesh, input, params, {params.real("lambda"), params.real("mu")}, progress, out);
}

} // namespace mdn
