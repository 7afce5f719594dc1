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
    "1 = vertices on open boundaries (and non-manifold edges) keep their positions; 0 = they "
    "move like the others (non-manifold vertices are always fixed)",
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
    table.push_back({MDN_METHOD_GRADIENT_NLM, "gradient-nlm", false, {kThreads}, {}});
    table.push_back({MDN_METHOD_BILATERAL, "bilateral", false, {kThreads}, {}});
    table.push_back({MDN_METHOD_VERTEX_NLM, "vertex-nlm", false, {kThreads}, {}});
    table.push_back(
        {MDN_METHOD_TAUBIN,
         "taubin",
         true,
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
                     true,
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
