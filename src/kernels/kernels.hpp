// The library's hot loops, compiled once per instruction set and chosen at run time.
//
// One library file runs on any x86-64 CPU and uses the vector units of the one it finds: the
// kernels below are compiled three times (kernels/variant.inl: baseline x86-64, x86-64-v3 = AVX2
// + FMA, x86-64-v4 = AVX-512), and the first call of kernels() picks the best variant the CPU
// supports, or the one the environment variable MDN_ISA names (baseline | avx2 | avx512; a
// variant the CPU lacks falls back to the best it has). On other architectures only the
// baseline variant exists.
//
// Each variant gives the same result for any number of threads (every kernel runs on a fixed
// piece of work: one face's window, one block of rows); variants differ from each other by
// rounding only (the vector variants fuse multiply-adds and sum in wider lanes).
//
// This header is read by the variants themselves, compiled with other instruction sets: it
// declares plain data and functions only, nothing inline that a variant could emit and the
// linker could then share with code compiled for the baseline.
#pragma once

#include <cstddef>

namespace mdn::kernels {

enum class Isa { Baseline = 0, Avx2 = 1, Avx512 = 2 };
constexpr int kIsaCount = 3;

// One search window of the gradient non-local means (methods/gradient_nlm.cpp). Arrays of 3
// doubles per face: frame normals, the field's vectors r (G = |r|^2 I - r r^T) and barycenters.
struct Window {
    const int *faces; // the window, its centre face first
    int count;
    const double *frames, *gradients, *barycenters;
};

// The window's moments: total weight, and the weighted sums of |r|^2 and of r r^T's six entries
// (xx xy xz yy yz zz); with a linear fit also, per tangent coordinate q = (u, v) of the
// barycenter's offset (in mean edges), sum c q, sum c q q^T (uu uv vv), and the two moment
// sums of |r|^2 and r r^T weighted by c q_u and c q_v.
struct WindowMoments {
    double total;
    double gradient[7];
    double first[2], second[3];
    double gradient_u[7], gradient_v[7];
};

// The Jacobi-preconditioned conjugate gradients' passes over one block of rows [first, last)
// of n x k column-major blocks (solve/spd_solver.cpp); the matrix is symmetric CSR (outer,
// inner, values). Each pass adds its dot products into sums, row by row in order.
struct CsrMatrix {
    const int *outer, *inner;
    const double *values;
};

constexpr int kDenseLanes = 16; // faces dense_layer computes at a time

struct Kernels {
    // The filter's exponents of the window's range term, |n_t - n_f|^2 x inverse_range2.
    void (*window_exponents)(const Window &w, double inverse_range2, double *exponents);
    // The weights e^-x of the exponents (0 for one above `negligible`: left out) into weights
    // (count of them), and the window's moments; linear: also the fit's, with the tangent frame
    // (u, v), the centre face's barycenter and 1 / mean edge.
    void (*window_moments)(const Window &w, const double *exponents, double negligible, bool linear,
                           const double *u, const double *v, double inverse_mean_edge,
                           double *weights, WindowMoments &out);
    // r = B - M x, p = D^-1 r (D^-1: inverse_diagonal), q = M x; sums: r.z, r.r, B.B per
    // column (3k).
    void (*cg_start)(const CsrMatrix &M, std::ptrdiff_t n, int k, std::ptrdiff_t first,
                     std::ptrdiff_t last, const double *B, const double *x,
                     const double *inverse_diagonal, double *r, double *p, double *q, double *sums);
    // q = M p; sums: p.q per column (k).
    void (*cg_product)(const CsrMatrix &M, std::ptrdiff_t n, int k, std::ptrdiff_t first,
                       std::ptrdiff_t last, const double *p, double *q, double *sums);
    // x += alpha p, r -= alpha q; sums: r.z and r.r of the new r per column (2k).
    void (*cg_update)(std::ptrdiff_t n, int k, std::ptrdiff_t first, std::ptrdiff_t last,
                      const double *alpha, const double *p, const double *q,
                      const double *inverse_diagonal, double *x, double *r, double *sums);
    // p = D^-1 r + beta p.
    void (*cg_direction)(std::ptrdiff_t n, int k, std::ptrdiff_t first, std::ptrdiff_t last,
                         const double *beta, const double *r, const double *inverse_diagonal,
                         double *p);
    // One umbrella step of vertices [first, last) (geometry/laplacian.hpp): positions n x 3
    // row-major, the vertex adjacency (offsets, items), edge weights per adjacency slot
    // (nullptr: uniform), fixed (nullptr: none) held in place.
    void (*umbrella_step)(const int *offsets, const int *items, const double *weights,
                          const unsigned char *fixed, const double *positions, double step,
                          int first, int last, double *out);
    // One layer of the fusion's perceptron (methods/fusion_model.cpp) over a block of faces:
    // out(o, f) = bias[o] + sum_i weights[o * inputs + i] in(i, f), summed in order of i, then
    // max(0, .) when relu; in and out hold one row of `stride` faces per unit, stride a
    // multiple of kDenseLanes (every lane is computed: pad with zeros).
    void (*dense_layer)(const double *weights, const double *bias, int inputs, int outputs,
                        int stride, const double *in, bool relu, double *out);
};

// The variant in use (chosen once, on first use; thread-safe).
const Kernels &kernels();
Isa active_isa();
const char *isa_name(Isa isa);
// Whether this library holds the variant and this CPU can run it.
bool isa_available(Isa isa);
// Makes `isa` the variant in use (when available; returns whether it is now): for tests and
// benchmarks comparing variants. Not while a run is under way.
bool use_isa(Isa isa);

} // namespace mdn::kernels
