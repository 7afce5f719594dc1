#include "api/param_table.hpp"

#include <cstring>

namespace mdn {
namespace {

// Parameters several methods share. Defined once, listed per method.
ParamSpec iterations_param(double default_value, const char *what) {
    return {"iterations", MDN_PARAM_INT, default_value, 1, 10000, what, {}};
}
const ParamSpec kFixBoundary = {
    "fix_boundary", MDN_PARAM_INT, 1, 0, 1,
    "1 = vertices on open boundaries keep their positions; 0 = they move like the others "
    "(vertices on non-manifold edges and bow-tie vertices are always fixed)",
    {}};
const ParamSpec kThreads = {"threads", MDN_PARAM_INT, 0, 0, 1024,
                            "maximum number of threads inside a call; 0 = all the runtime offers",
                            {}};
const ParamSpec kWeights = {"weights", MDN_PARAM_CHOICE, 0, 0, 1,
                            "Laplacian edge weights: uniform (umbrella) or cotangent (negative "
                            "weights clamped to 0, normalised per vertex)",
                            {"uniform", "cotangent"}};

std::vector<MethodSpec> build_table() {
    std::vector<MethodSpec> table;
    table.push_back(
        {MDN_METHOD_GRADIENT_NLM,
         "gradient-nlm",
         {iterations_param(3, "number of filter + reconstruction rounds (paper: 2-3)"),
          {"patch_samples", MDN_PARAM_INT, 7, 3, 15,
           "s: the similarity patch is sampled on an s x s grid (paper: 7)", {}},
          {"patch_radius", MDN_PARAM_DOUBLE, 2.0, 0.5, 20,
           "half-width of the similarity patch, in mean edge lengths", {}},
          {"patch_sigma", MDN_PARAM_DOUBLE, 2.0, 0.1, 100,
           "a: standard deviation of the Gaussian weighting of patch samples, in samples", {}},
          {"search_radius", MDN_PARAM_DOUBLE, 3.0, 0, 50,
           "radius of the search window, in mean edge lengths (0 = no filtering)", {}},
          {"h_scale", MDN_PARAM_DOUBLE, 10.0, 1e-3, 1000,
           "h = h_scale x spread of the local edge lengths (paper: 10-15)", {}},
          {"normal_sigma", MDN_PARAM_DOUBLE, 0.35, 0, 4,
           "extra weight exp(-|n_t - n_t'|^2 / normal_sigma^2) on the difference of the faces' "
           "smoothed normals (0 = off, the paper)", {}},
          {"reproject", MDN_PARAM_INT, 1, 0, 1,
           "1 = replace each filtered gradient by the nearest tangent projector (0 = the paper)", {}},
          {"domain_smoothing", MDN_PARAM_INT, 2, 0, 100,
           "uniform-Laplacian steps on the copy the first iteration's operators are built on "
           "(0 = the paper)", {}},
          {"reuse_domain", MDN_PARAM_INT, 0, 0, 1,
           "1 = keep the first iteration's Laplacian and divergence operators for all iterations "
           "(one factorisation); 0 = rebuild them on each iteration's mesh (the paper)", {}},
          {"formulation", MDN_PARAM_CHOICE, 1, 0, 1,
           "reconstruction: least-squares (the paper's (K^T K + C^T C) x = K^T d + C^T c) or "
           "galerkin (the energy form (K + C^T C) x = d + C^T c: sparser, far faster at scale)",
           {"least-squares", "galerkin"}},
          {"solver", MDN_PARAM_CHOICE, 0, 0, 2,
           "linear solver: auto (direct up to 100000 vertices, then cg), direct (sparse "
           "Cholesky), cg (Jacobi-preconditioned conjugate gradients, warm-started)",
           {"auto", "direct", "cg"}},
          {"solver_tolerance", MDN_PARAM_DOUBLE, 1e-6, 1e-14, 1e-1,
           "cg: stop when the residual has fallen by this factor from its start (a tolerance "
           "on the update)", {}},
          {"barycenter_weight", MDN_PARAM_DOUBLE, 1.0, 1e-3, 1e3,
           "weight of the face barycenter constraints against the gradient term (paper: 1)", {}},
          kFixBoundary, kThreads},
         {{"paper", {{"search_radius", 6.0}, {"h_scale", 10.0}, {"normal_sigma", 0.0},
                     {"reproject", 0}, {"domain_smoothing", 0}, {"reuse_domain", 0},
                     {"formulation", 0}}}}});
    table.push_back(
        {MDN_METHOD_BILATERAL,
         "bilateral",
         {iterations_param(3, "number of filtering steps"),
          {"sigma_c", MDN_PARAM_DOUBLE, 1.0, 0.1, 20,
           "closeness (spatial) standard deviation, in mean edge lengths; neighbours within "
           "2 sigma_c", {}},
          {"sigma_s", MDN_PARAM_DOUBLE, 0.2, 0.01, 20,
           "similarity (normal offset) standard deviation, in mean edge lengths", {}},
          kFixBoundary, kThreads},
         {{"paper", {{"sigma_c", 1.5}, {"sigma_s", 2.0}, {"iterations", 3}}}}});
    table.push_back(
        {MDN_METHOD_VERTEX_NLM,
         "vertex-nlm",
         {iterations_param(3, "number of filtering steps"),
          {"sigma_d", MDN_PARAM_DOUBLE, 0.6, 0.1, 20,
           "spatial standard deviation, in mean edge lengths; neighbours within 2 sigma_d", {}},
          {"patch_samples", MDN_PARAM_INT, 7, 3, 15,
           "s: the similarity patch is sampled on an s x s grid", {}},
          {"patch_radius", MDN_PARAM_DOUBLE, 2.0, 0.5, 20,
           "half-width of the similarity patch, in mean edge lengths", {}},
          {"patch_sigma", MDN_PARAM_DOUBLE, 2.0, 0.1, 100,
           "standard deviation of the Gaussian weighting of patch samples, in samples", {}},
          {"h_scale", MDN_PARAM_DOUBLE, 2.0, 1e-3, 1000,
           "h = h_scale x spread of the edge lengths at the vertex", {}},
          kFixBoundary, kThreads},
         {}});
    table.push_back(
        {MDN_METHOD_TAUBIN,
         "taubin",
         {iterations_param(10, "number of lambda|mu step pairs"),
          {"lambda", MDN_PARAM_DOUBLE, 0.5, 1e-6, 1,
           "shrinking step size (positive), a fraction of the umbrella vector",
           {}},
          {"mu", MDN_PARAM_DOUBLE, -0.53, -1, -1e-6,
           "inflating step size (negative); |mu| slightly above lambda keeps the volume",
           {}},
          kWeights, kFixBoundary, kThreads},
         {}});
    table.push_back({MDN_METHOD_LAPLACIAN,
                     "laplacian",
                     {iterations_param(5, "number of smoothing steps"),
                      {"lambda", MDN_PARAM_DOUBLE, 0.5, 1e-6, 1,
                       "step size, a fraction of the umbrella vector (1 = move to the weighted "
                       "neighbour average)",
                       {}},
                      kWeights, kFixBoundary, kThreads},
                     {}});
    return table;
}

} // namespace

const std::vector<MethodSpec> &method_table() {
    static const std::vector<MethodSpec> table = build_table();
    return table;
}

const MethodSpec *find_method(mdn_method method) {
    for (const MethodSpec &spec : method_table())
        if (spec.id == method) return &spec;
    return nullptr;
}

const ParamSpec *MethodSpec::find(const char *param_name) const {
    for (const ParamSpec &p : params)
        if (std::strcmp(p.name, param_name) == 0) return &p;
    return nullptr;
}

std::string MethodSpec::param_names() const {
    std::string names;
    for (const ParamSpec &p : params) {
        if (!names.empty()) names += ", ";
        names += p.name;
    }
    return names;
}

} // namespace mdn
