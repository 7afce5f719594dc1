// Gradient-field non-local means (Wu, Xu, Xia 2011), the library's default method: non-local
// means of the per-face gradient field of the coordinates, then Poisson reconstruction with
// barycenter constraints. The algorithm and the choices where the paper is silent are described
// at the top of gradient_nlm.cpp.
#pragma once

#include "core/mesh.hpp"
#include "core/progress.hpp"
#include "solve/poisson_reconstruction.hpp"

namespace mdn::gradient_nlm {

// Lengths are in mean edge lengths of the mesh entering each iteration; each "0 = the paper"
// switch names the paper's own behaviour.
struct Options {
    int iterations = 0;            // rounds; 0 = adaptive, up to 10 (see stop_ratio)
    double stop_ratio = 0.7;       // adaptive: stop after a round that leaves more than this
                                   // fraction of the noise measured before it         // filter +
                                   // reconstruction rounds (paper: 2-3)
    bool patch_similarity = false; // weigh by B-spline patch similarity (the paper); false skips
                                   // the descriptor stage: the range term alone weighs
    int patch_samples = 7;         // s: the similarity patch is sampled on an s x s grid (paper: 7)
    double patch_radius = 2.0;     // half-width of the similarity patch, mean edge lengths
    double patch_sigma = 2.0;   // a: std. deviation of the patch samples' Gaussian weights, samples
    double search_radius = 3.0; // radius of the search window, mean edge lengths; 0 = no filter
    double h_scale = 10.0;      // h = h_scale x the local edge-length spread (paper: 10-15)
    double spread_floor = 0.02; // least edge-length spread, mean edge lengths (keeps h > 0)
    double normal_sigma = 0.35; // range term on the faces' frame normals; 0 = off (the paper)
    bool reproject = true;      // nearest tangent projector after filtering; false = the paper
    int domain_smoothing = 2;   // umbrella steps on the first domain mesh; 0 = the paper
    double domain_step = 0.5;   // step size of those umbrella steps (fraction of the umbrella)
    bool reuse_domain = false;  // keep the first domain (one factorisation); false = the paper
    PoissonFormulation formulation = PoissonFormulation::Galerkin; // LeastSquares = the paper
    SolverKind solver = SolverKind::Auto;
    double solver_tolerance = 1e-6; // cg: residual reduction relative to its start
    double barycenter_weight = 1.0; // beta of the barycenter constraints (paper: 1)
    bool preserve_volume = true;    // closed meshes: one common normal offset per round keeps
                                    // the enclosed volume of the input; false = the paper
    bool fix_boundary = false;      // open-boundary vertices stay (core/denoise.hpp); false:
                                    // they slide along the surface normal and the boundary
    int threads = 0;                // most threads inside the call; 0 = what the runtime offers
};

// input: n x 3 positions (normalised, core/normalization.hpp); fixed: the vertices that stay;
// out: n x 3, the fixed rows equal to input's.
void run(const Mesh &mesh, const Points &input, const VertexMask &fixed, const Options &options,
         Progress &progress, Points &out);

} // namespace mdn::gradient_nlm
