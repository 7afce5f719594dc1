// Gradient-field non-local means (Wu, Xu, Xia 2011), the library's default method: non-local
// means of the per-face gradient field of the coordinates, then Poisson reconstruction with
// barycenter constraints. The algorithm and the choices where the paper is silent are described
// at the top of gradient_nlm.cpp.
#pragma once

#include "core/mesh.hpp"
#include "core/progress.hpp"
#include "solve/poisson_reconstruction.hpp"

#include <memory>

namespace mdn::gradient_nlm {

// Lengths are in mean edge lengths of the mesh entering each iteration; each "0 = the paper"
// switch names the paper's own behaviour.
// How the patch similarity's h is set: from the spread of the edge lengths around the face (our
// reading of the paper), or from the measured noise of the mesh entering the round (the
// image-NLM rule: h proportional to the noise's sigma).
enum class HRule { EdgeSpread = 0, Noise = 1 };
// What the non-local means fit to the weighted field of the window: a constant (the weighted
// mean, the paper's Eq. 10), or, in rounds after the first, a linear function of the position in
// t's tangent plane evaluated at t (weighted least squares). The mean of a field that varies
// across the window is biased towards the window's average, which flattens curved surfaces
// round by round but also pulls the normals next to a sharp edge back to their face's plane;
// the linear fit is unbiased on curved surfaces and keeps the rounding of such edges.
enum class FieldFit { Mean = 0, Linear = 1 };
// The surface the default is told it denoises (methods/fusion.hpp).
enum class Shape { Auto = 0, Freeform = 1, Prismatic = 2 };

struct RunRecord {
    int rounds = 0;         // rounds made
    double input_noise = 0; // the input's measured noise (normalised units; 0 = not measured)
    bool keep_first_round = false;
    Points first_round; // with keep_first_round: the positions after the first round
    // With keep_system: the run's Poisson system (its patterns; solve's arrays released), for
    // a caller solving again on the same mesh with the same fixed vertices and settings (the
    // fusion: its assembly is then one set_domain).
    bool keep_system = false;
    std::unique_ptr<PoissonReconstruction> system;
};

struct Options {
    // Rounds of filter + reconstruction (paper: 2-3); 0 = adaptive: after each round the noise
    // is measured again (geometry/noise_estimate.hpp), and the round that leaves more than
    // stop_ratio of the noise measured before it is the last (at most 10 rounds).
    int iterations = 0;
    double stop_ratio = 0.7;
    // Weigh the non-local means by B-spline patch similarity (the paper); false skips the
    // descriptor stage: the range term and the window alone weigh (the ablation: the same
    // quality, 30% less time).
    bool patch_similarity = false;
    int patch_samples = 7;      // s: the similarity patch is sampled on an s x s grid (paper: 7)
    double patch_radius = 2.0;  // half-width of the similarity patch, mean edge lengths
    double patch_sigma = 2.0;   // a: std. deviation of the patch samples' Gaussian weights, samples
    double search_radius = 3.0; // radius of the search window, mean edge lengths; 0 = no filter
    double h_scale = 10.0;      // h = h_scale x the local edge-length spread (paper: 10-15)
    HRule h_rule = HRule::EdgeSpread;
    double spread_floor = 0.02; // least edge-length spread, mean edge lengths (keeps h > 0)
    double normal_sigma = 0.35; // range term on the faces' frame normals; 0 = off (the paper)
    FieldFit field_fit = FieldFit::Mean;
    // normal_sigma holds for measured input noise of 0.2 mean edges or more; below, it narrows
    // in proportion (not below 0.1), so light noise keeps fine detail.
    bool range_follows_noise = false;
    bool reproject = true;    // nearest tangent projector after filtering; false = the paper
    int domain_smoothing = 2; // most umbrella steps on the first domain mesh; 0 = the paper
    bool domain_until_unfolded = true; // stop those steps once no face is folded over
    double domain_step = 0.5;          // step size of those steps (fraction of the umbrella vector)
    // A later round's operators are built on a copy of its mesh smoothed as the first round's
    // are (with domain_until_unfolded: only while faces are folded) when more than this fraction
    // of its faces are folded over; 0 = whenever any is, 1 = never (the first round only).
    // Ignored with reuse_domain; tiled runs use 1 (each tile would decide on its own faces).
    double domain_fold_fraction = 0.005;
    bool reuse_domain = false; // keep the first domain (one assembly); false = the paper
    PoissonFormulation formulation = PoissonFormulation::Galerkin; // LeastSquares = the paper
    SolverKind solver = SolverKind::Auto;
    // cg: residual reduction relative to its start. 1e-4 moved the 416k armadillo by 3e-5 mean
    // edges rms (5e-3 at most) from a 1e-6 solve, normal error the same to 4 digits, 40% fewer
    // iterations (README: solver strategy).
    double solver_tolerance = 1e-4;
    double barycenter_weight = 1.0; // beta of the barycenter constraints (paper: 1)
    // Closed meshes: after each round one common offset along the vertex normals restores the
    // input's enclosed volume; false = the paper.
    bool preserve_volume = true;
    // Open-boundary vertices stay (core/denoise.hpp); false: they slide along the surface
    // normal and the boundary curve, never across it.
    bool fix_boundary = false;
    int threads = 0;            // most threads inside the call; 0 = what the runtime offers
    double max_deviation = 0.0; // model units; 0 = no limit (core/denoise.hpp)
    double strength = 0.5;      // the common smoothness knob (api/param_table.cpp)
    // max_deviation in the frame the method runs in, set by the pipeline; 0 = none. shape auto
    // and freeform hold their smoother candidates to it after each iteration; the filter's own
    // rounds run free (held vertices inside them cost more than the final projection).
    double trust_radius = 0.0;
    // What the default fuses (methods/fusion.hpp): auto = the learned per-face fusion of several
    // candidates, freeform and prismatic = fixed settings for a user who knows the surface
    // (prismatic: this filter alone, the rounds as set above).
    Shape shape = Shape::Auto;
    // auto and freeform: reconstruct the fused field by the Poisson solve (false: the blended
    // positions are the result, the ablation's "no fusion solve").
    bool fusion_solve = true;
    // auto: the input's noise as the fusion's model sees it, in mean edges; 0 = measured
    // (geometry/noise_estimate.hpp). Tiles are given the whole mesh's, so that every tile's
    // model sees the same.
    double noise_level = 0.0;
    // Not a parameter: where run() records what it measured and made, for the fusion (the
    // first round's result, the input's noise) and for tiles (the rounds an adaptive run
    // chooses, api/tiled.cpp); nullptr = not recorded.
    RunRecord *record = nullptr;
    // Not a parameter: the time of what the caller runs after this filter, in units of one
    // round, so that the progress fraction tracks time over the whole call (the fusion's
    // smoothers, fusion and solve).
    double following_cost = 0.0;
};

// input: n x 3 positions (normalised, core/normalization.hpp); fixed: the vertices that stay;
// out: n x 3, the fixed rows equal to input's.
void run(const Mesh &mesh, const Points &input, const VertexMask &fixed, const Options &options,
         Progress &progress, Points &out);

// The domain smoothing's fold checks, for tiles (api/tiled.cpp): all domain_smoothing steps of
// input are made (fixed and the open boundary held, as in a run), and element k of the result
// is 1 when a face with counted[t] set is folded over before step k. With domain_until_unfolded
// a run stops before the first step whose element is 0; for a mesh cut into tiles, that is the
// first 0 of the OR of its tiles' results (each face counted in some tile), a decision every
// tile must share.
std::vector<std::uint8_t> domain_fold_checks(const Mesh &mesh, const Points &input,
                                             const VertexMask &fixed, const Options &options,
                                             const std::vector<std::uint8_t> &counted);

} // namespace mdn::gradient_nlm
