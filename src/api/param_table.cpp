#include "api/param_table.hpp"

#include "methods/bilateral.hpp"
#include "methods/fusion.hpp"
#include "methods/gradient_nlm.hpp"
#include "methods/laplacian.hpp"
#include "methods/taubin.hpp"
#include "methods/vertex_nlm.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

namespace mdn {
namespace {

const char *const kFixBoundaryDoc =
    "1 = vertices on open boundaries keep their positions; 0 = they move like the others "
    "(vertices on non-manifold edges and bow-tie vertices are always fixed)";
// Taubin's and Laplacian's strength (their StrengthRules).
const char *const kUmbrellaStrengthDoc =
    "one smoothness knob, 0.5 = the defaults, lower gentler, higher smoother (the method noise "
    "rises with it): iterations, if not set, x 4^(strength - 0.5) (rounded, at least 1)";

// The rows of one method's parameters, each bound to a member of its options struct O. The
// default of a row is the member's initialiser.
template <class O> class Rows {
public:
    Rows &integer(const char *name, int O::*member, double lo, double hi, const char *doc) {
        return add(
            name, MDN_PARAM_INT, lo, hi, doc, {},
            [member](const O &o) { return static_cast<double>(o.*member); },
            [member](O &o, double v) { o.*member = static_cast<int>(std::lround(v)); });
    }
    Rows &flag(const char *name, bool O::*member, const char *doc) {
        return add(
            name, MDN_PARAM_INT, 0, 1, doc, {},
            [member](const O &o) { return o.*member ? 1.0 : 0.0; },
            [member](O &o, double v) { o.*member = v != 0.0; });
    }
    Rows &real(const char *name, double O::*member, double lo, double hi, const char *doc) {
        return add(
            name, MDN_PARAM_DOUBLE, lo, hi, doc, {}, [member](const O &o) { return o.*member; },
            [member](O &o, double v) { o.*member = v; });
    }
    // Options map names onto enum values explicitly; the C API sees an option's index.
    template <class E>
    Rows &choice(const char *name, E O::*member, std::vector<std::pair<const char *, E>> options,
                 const char *doc) {
        std::vector<const char *> names;
        for (const auto &option : options)
            names.push_back(option.first);
        const double last = static_cast<double>(options.size() - 1);
        return add(
            name, MDN_PARAM_CHOICE, 0, last, doc, std::move(names),
            [member, options](const O &o) {
                for (std::size_t i = 0; i < options.size(); ++i)
                    if (options[i].second == o.*member) return static_cast<double>(i);
                return -1.0; // unreachable: every value the table can set is listed
            },
            [member, options](O &o, double v) {
                o.*member = options[static_cast<std::size_t>(v)].second;
            });
    }
    // The parameters every method has.
    // strength_doc: which parameters the strength moves, and how (the method's StrengthRules).
    Rows &common(const char *strength_doc, const char *fix_boundary_doc = kFixBoundaryDoc) {
        flag("fix_boundary", &O::fix_boundary, fix_boundary_doc);
        real("strength", &O::strength, 0, 1, strength_doc);
        real("max_deviation", &O::max_deviation, 0, std::numeric_limits<double>::max(),
             "the farthest any vertex may end from its input position, in model units (not mean "
             "edges), exactly, tiles and weights included: the iterative methods hold their "
             "vertices to it after each iteration, and after the run a vertex beyond it goes "
             "back onto it, keeping its move along the normal first; 0 = no limit");
        return integer("threads", &O::threads, 0, 1024,
                       "maximum number of threads inside a call, never more than the processors "
                       "this process may run on; 0 = one per processor");
    }

    std::vector<ParamSpec> rows;

private:
    template <class Get, class Set>
    Rows &add(const char *name, mdn_param_type type, double lo, double hi, const char *doc,
              std::vector<const char *> options, Get get, Set set) {
        const double default_value = get(O{});
        rows.push_back({name, type, default_value, lo, hi, doc, std::move(options),
                        [get](const std::any &o) { return get(std::any_cast<const O &>(o)); },
                        [set](std::any &o, double v) { set(std::any_cast<O &>(o), v); }});
        return *this;
    }
};

template <class O>
using RunFunction = void (*)(const Mesh &, const Points &, const VertexMask &, const O &,
                             Progress &, Points &);

// The strength's factor: 4^(strength - 0.5), from 0.5 at strength 0 to 2 at strength 1.
double strength_factor(double strength) { return std::pow(4.0, strength - 0.5); }
// A count or a width that grows with the strength (a count stays at least 1).
double scaled_by_strength(double value, double strength) {
    return std::max(1.0, std::round(value * strength_factor(strength)));
}
double widened_by_strength(double value, double strength) {
    return value * strength_factor(strength);
}
// A ratio the adaptive rounds must beat to stop: closer to 1 (more rounds) with the strength.
double ratio_by_strength(double value, double strength) {
    return 1.0 - (1.0 - value) / strength_factor(strength);
}

template <class O>
MethodSpec method(mdn_method id, const char *name, RunFunction<O> run, Rows<O> &rows,
                  std::vector<StrengthRule> strength_rules, std::vector<Preset> presets = {}) {
    return {id,
            name,
            std::move(rows.rows),
            std::move(presets),
            std::move(strength_rules),
            O{},
            [name, run](const std::any &any) {
                const O options = std::any_cast<const O &>(any);
                return MethodCall{
                    name, options.fix_boundary, options.threads, options.max_deviation,
                    [options, run](const Mesh &mesh, const Points &input, const VertexMask &fixed,
                                   double trust_radius, Progress &progress, Points &out) {
                        O bound = options;
                        bound.trust_radius = trust_radius;
                        run(mesh, input, fixed, bound, progress, out);
                    }};
            }};
}

template <class O> void iterations(Rows<O> &rows, const char *what) {
    rows.integer("iterations", &O::iterations, 1, 10000, what);
}

template <class O> void umbrella_weights(Rows<O> &rows) {
    rows.choice("weights", &O::weights,
                {{"uniform", EdgeWeights::Uniform}, {"cotangent", EdgeWeights::Cotangent}},
                "Laplacian edge weights: uniform (umbrella) or cotangent (negative weights "
                "clamped to 0, normalised per vertex)");
}

MethodSpec gradient_nlm_row() {
    using O = gradient_nlm::Options;
    Rows<O> rows;
    rows.integer("iterations", &O::iterations, 0, 10000,
                 "number of filter + reconstruction rounds (paper: 2-3); 0 = adapt: stop after "
                 "the round that no longer lowers the measured noise below stop_ratio of what "
                 "it was, at most 10")
        .real("stop_ratio", &O::stop_ratio, 0.05, 1,
              "adaptive rounds: the least fraction of the measured noise a round must remove "
              "to be followed by another (noise estimate: mdn_mesh_estimate_noise)")
        .flag("patch_similarity", &O::patch_similarity,
              "1 = weight the non-local means by the similarity of B-spline height patches (the "
              "paper); 0 = skip the descriptor stage, only the range term and the window weigh")
        .integer("patch_samples", &O::patch_samples, 3, 15,
                 "s: the similarity patch is sampled on an s x s grid (paper: 7)")
        .real("patch_radius", &O::patch_radius, 0.5, 20,
              "half-width of the similarity patch, in mean edge lengths")
        .real("patch_sigma", &O::patch_sigma, 0.1, 100,
              "a: standard deviation of the Gaussian weighting of patch samples, in samples")
        .real("search_radius", &O::search_radius, 0, 50,
              "radius of the search window, in mean edge lengths (0 = no filtering)")
        .real("h_scale", &O::h_scale, 1e-3, 1000,
              "h = h_scale x spread of the local edge lengths (paper: 10-15)")
        .choice("h_rule", &O::h_rule,
                {{"edge-spread", gradient_nlm::HRule::EdgeSpread},
                 {"noise", gradient_nlm::HRule::Noise}},
                "h of the patch similarity: h_scale x the spread of the local edge lengths "
                "(edge-spread, our reading of the paper) or h_scale x the measured noise of the "
                "mesh entering the round (noise, the image-NLM rule)")
        .real("spread_floor", &O::spread_floor, 1e-6, 10,
              "least edge-length spread in h, in mean edge lengths (keeps h > 0 on regular "
              "meshes)")
        .real("normal_sigma", &O::normal_sigma, 0, 4,
              "extra weight exp(-|n_t - n_t'|^2 / normal_sigma^2) on the difference of the faces' "
              "smoothed normals (0 = off, the paper)")
        .choice(
            "field_fit", &O::field_fit,
            {{"mean", gradient_nlm::FieldFit::Mean}, {"linear", gradient_nlm::FieldFit::Linear}},
            "what the non-local means fit to the window's weighted gradients: mean (a "
            "constant, the paper) or linear (from the second round on, a linear function "
            "of the position in the face's tangent plane: unbiased on curved surfaces, so "
            "organic shapes keep more detail, but edges rounded in the first round stay "
            "rounder)")
        .flag("range_follows_noise", &O::range_follows_noise,
              "1 = normal_sigma holds for noise of 0.2 mean edges or more; below, it narrows in "
              "proportion to the input's measured noise (not below 0.1)")
        .flag("reproject", &O::reproject,
              "1 = replace each filtered gradient by the nearest tangent projector (0 = the paper)")
        .integer("domain_smoothing", &O::domain_smoothing, 0, 100,
                 "uniform-Laplacian steps on the copy the first iteration's operators are built on "
                 "(0 = the paper)")
        .flag("domain_until_unfolded", &O::domain_until_unfolded,
              "1 = stop the domain smoothing as soon as no face is folded over (its normal "
              "against its neighbourhood's), so unfolded input gets none")
        .real("domain_step", &O::domain_step, 1e-3, 1,
              "step size of those steps, a fraction of the umbrella vector")
        .real("domain_fold_fraction", &O::domain_fold_fraction, 0, 1,
              "a later iteration's operators are built on a smoothed copy of its mesh as the "
              "first's are when more than this fraction of its faces are folded over (heavy "
              "isotropic noise); 0 = whenever any face is, 1 = never (the first iteration's "
              "only); ignored with reuse_domain and by tiled runs")
        .flag("reuse_domain", &O::reuse_domain,
              "1 = keep the first iteration's Laplacian and divergence operators for all "
              "iterations (one assembly, and one factorisation with solver direct); 0 = rebuild "
              "them on each iteration's mesh (the paper)")
        .choice("formulation", &O::formulation,
                {{"least-squares", PoissonFormulation::LeastSquares},
                 {"galerkin", PoissonFormulation::Galerkin}},
                "reconstruction: least-squares (the paper's (K^T K + C^T C) x = K^T d + C^T c) or "
                "galerkin (the energy form (K + C^T C) x = d + C^T c: sparser, far faster at "
                "scale)")
        .choice("solver", &O::solver,
                {{"auto", SolverKind::Auto},
                 {"direct", SolverKind::Direct},
                 {"cg", SolverKind::ConjugateGradient}},
                "linear solver: auto (cg; up to 100000 vertices the factorisation takes over "
                "when cg has not converged in 500 iterations; the least-squares formulation: "
                "direct up to 100000 vertices, then cg), direct (sparse Cholesky), cg "
                "(Jacobi-preconditioned conjugate gradients, warm-started)")
        .real("solver_tolerance", &O::solver_tolerance, 1e-14, 1e-1,
              "cg: stop when the residual has fallen by this factor from its start (a tolerance "
              "on the update)")
        .real("barycenter_weight", &O::barycenter_weight, 1e-3, 1e3,
              "weight of the face barycenter constraints against the gradient term (paper: 1)")
        .flag("preserve_volume", &O::preserve_volume,
              "closed meshes: after each round one common offset along the vertex normals "
              "restores the input's enclosed volume (0 = the paper)")
        .choice("shape", &O::shape,
                {{"auto", gradient_nlm::Shape::Auto},
                 {"freeform", gradient_nlm::Shape::Freeform},
                 {"prismatic", gradient_nlm::Shape::Prismatic}},
                "what the surface is: auto (the default: this filter, its first round, Taubin, "
                "Laplacian and the input fused face by face by a learned model, then one Poisson "
                "reconstruction from the fused field), freeform (the same candidates with fixed "
                "weights suited to organic scans) or prismatic (this filter alone, for CAD "
                "parts; every other parameter here applies to it and to the fusion's filter "
                "candidate)")
        .flag("fusion_solve", &O::fusion_solve,
              "shape auto and freeform: 1 = one Poisson reconstruction with barycenter "
              "constraints from the fused normals and barycenters; 0 = the candidates' "
              "positions blended with the weights are the result")
        .real("noise_level", &O::noise_level, 0, 100,
              "shape auto: the input's noise in mean edge lengths as the fusion's model reads "
              "it (one of its features); 0 = measured (mdn_mesh_estimate_noise; tiled runs "
              "pass the whole mesh's)")
        .common("one smoothness knob, 0.5 = the defaults, lower gentler, higher smoother (the "
                "method noise rises with it); of the parameters not set, f = 4^(strength - 0.5): "
                "stop_ratio becomes 1 - (1 - stop_ratio) / f (more adaptive rounds) and "
                "normal_sigma normal_sigma x f",
                "1 = vertices on open boundaries keep their positions; 0 = they are denoised "
                "too, sliding along the surface normal and the boundary curve, never across it "
                "(vertices on non-manifold edges and bow-tie vertices are always fixed)");
    return method(MDN_METHOD_GRADIENT_NLM, "gradient-nlm", &fusion::run, rows,
                  {{"stop_ratio", &ratio_by_strength}, {"normal_sigma", &widened_by_strength}},
                  {{"paper",
                    {{"shape", 2},
                     {"iterations", 3},
                     {"patch_similarity", 1},
                     {"preserve_volume", 0},
                     {"fix_boundary", 1},
                     {"domain_until_unfolded", 0},
                     {"search_radius", 6.0},
                     {"h_scale", 10.0},
                     {"normal_sigma", 0.0},
                     {"reproject", 0},
                     {"domain_smoothing", 0},
                     {"reuse_domain", 0},
                     {"formulation", 0},
                     // The paper's solves are exact; its squared operator also converges
                     // slower under cg, whose default reduction (1e-4) left 0.008 mean edges.
                     {"solver_tolerance", 1e-6}}}});
}

MethodSpec bilateral_row() {
    using O = bilateral::Options;
    Rows<O> rows;
    iterations(rows, "number of filtering steps");
    rows.real("sigma_c", &O::sigma_c, 0.1, 20,
              "closeness (spatial) standard deviation, in mean edge lengths")
        .real("sigma_s", &O::sigma_s, 0.01, 20,
              "similarity (normal offset) standard deviation, in mean edge lengths")
        .real("support", &O::support, 0.5, 10,
              "neighbours within support x sigma_c (Fleishman et al.: 2)")
        .common(
            "one smoothness knob, 0.5 = the defaults, lower gentler, higher smoother (the method "
            "noise rises with it); of the parameters not set, f = 4^(strength - 0.5): "
            "iterations x f (rounded, at least 1) and sigma_s x f");
    return method(MDN_METHOD_BILATERAL, "bilateral", &bilateral::run, rows,
                  {{"iterations", &scaled_by_strength}, {"sigma_s", &widened_by_strength}},
                  {{"paper", {{"sigma_c", 1.5}, {"sigma_s", 2.0}, {"iterations", 3}}}});
}

MethodSpec vertex_nlm_row() {
    using O = vertex_nlm::Options;
    Rows<O> rows;
    iterations(rows, "number of filtering steps");
    rows.real("sigma_d", &O::sigma_d, 0.1, 20, "spatial standard deviation, in mean edge lengths")
        .integer("patch_samples", &O::patch_samples, 3, 15,
                 "s: the similarity patch is sampled on an s x s grid")
        .real("patch_radius", &O::patch_radius, 0.5, 20,
              "half-width of the similarity patch, in mean edge lengths")
        .real("patch_sigma", &O::patch_sigma, 0.1, 100,
              "standard deviation of the Gaussian weighting of patch samples, in samples")
        .real("h_scale", &O::h_scale, 1e-3, 1000,
              "h = h_scale x spread of the edge lengths at the vertex")
        .real("spread_floor", &O::spread_floor, 1e-6, 10,
              "least edge-length spread in h, in mean edge lengths")
        .real("support", &O::support, 0.5, 10, "neighbours within support x sigma_d")
        .common(
            "one smoothness knob, 0.5 = the defaults, lower gentler, higher smoother (the method "
            "noise rises with it); of the parameters not set, f = 4^(strength - 0.5): "
            "iterations x f (rounded, at least 1) and h_scale x f");
    return method(MDN_METHOD_VERTEX_NLM, "vertex-nlm", &vertex_nlm::run, rows,
                  {{"iterations", &scaled_by_strength}, {"h_scale", &widened_by_strength}});
}

MethodSpec taubin_row() {
    using O = taubin::Options;
    Rows<O> rows;
    iterations(rows, "number of lambda|mu step pairs");
    rows.real("lambda", &O::lambda, 1e-6, 1,
              "shrinking step size (positive), a fraction of the umbrella vector")
        .real("mu", &O::mu, -1, -1e-6,
              "inflating step size (negative); |mu| slightly above lambda keeps the volume");
    umbrella_weights(rows);
    rows.common(kUmbrellaStrengthDoc);
    return method(MDN_METHOD_TAUBIN, "taubin", &taubin::run, rows,
                  {{"iterations", &scaled_by_strength}});
}

MethodSpec laplacian_row() {
    using O = laplacian::Options;
    Rows<O> rows;
    iterations(rows, "number of smoothing steps");
    rows.real("lambda", &O::lambda, 1e-6, 1,
              "step size, a fraction of the umbrella vector (1 = move to the weighted neighbour "
              "average)");
    umbrella_weights(rows);
    rows.common(kUmbrellaStrengthDoc);
    return method(MDN_METHOD_LAPLACIAN, "laplacian", &laplacian::run, rows,
                  {{"iterations", &scaled_by_strength}});
}

} // namespace

// In the C enum's order; the first row is the default method.
const std::vector<MethodSpec> &method_table() {
    static const std::vector<MethodSpec> table = {gradient_nlm_row(), bilateral_row(),
                                                  vertex_nlm_row(), taubin_row(), laplacian_row()};
    return table;
}

const MethodSpec &default_method() { return method_table().front(); }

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
