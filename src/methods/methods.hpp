// The denoisers. Each reads the input positions (one row per vertex of mesh, whose own positions
// it ignores), writes its result into out and never modifies the
// mesh, so the caller can commit the result only when the whole run succeeded.
#pragma once

#include "api/params.hpp"
#include "core/mesh.hpp"
#include "core/progress.hpp"

namespace mdn {

void run_gradient_nlm(const Mesh &mesh, const Points &input, const ParamSet &params, Progress &progress,
              Points &out);
void run_bilateral(const Mesh &mesh, const Points &input, const ParamSet &params, Progress &progress,
              Points &out);
void run_vertex_nlm(const Mesh &mesh, const Points &input, const ParamSet &params, Progress &progress,
              Points &out);
void run_laplacian(const Mesh &mesh, const Points &input, const ParamSet &params, Progress &progress,
              Points &out);
void run_taubin(const Mesh &mesh, const Points &input, const ParamSet &params, Progress &progress,
              Points &out);

} // namespace mdn
