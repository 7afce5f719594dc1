// The kernels (kernels/kernels.hpp), compiled once per instruction set by the files
// variant_<isa>.cpp, which define MDN_KERNEL_VARIANT (the namespace) before including this.
//
// Rules for this file, so the variants cannot leak into each other: everything has internal
// linkage except the variant's table; no Eigen and no standard-library templates (an inline
// function a variant instantiates would be a weak symbol the linker may pick for every caller);
// plain loops the compiler vectorises for the variant's instruction set, reductions through
// `omp simd` (its lanes fix the order of the sums, so each variant is deterministic).
// tests/check_kernel_symbols.sh checks the first rule on the built objects.
#include "core/fast_exp.hpp"
#include "kernels/kernels.hpp"

namespace mdn::kernels::MDN_KERNEL_VARIANT {
namespace {

using Index = std::ptrdiff_t;

void window_exponents(const Window &w, double inverse_range2, double *exponents) {
    const double *__restrict frames = w.frames;
    const int *__restrict faces = w.faces;
    double *__restrict out = exponents;
    const int count = w.count;
    const double *centre = frames + 3 * static_cast<Index>(faces[0]);
    const double cx = centre[0], cy = centre[1], cz = centre[2];
#pragma omp simd
    for (int i = 0; i < count; ++i) {
        const Index f = 3 * static_cast<Index>(faces[i]); // indexed, so a gather can load it
        const double dx = cx - frames[f], dy = cy - frames[f + 1], dz = cz - frames[f + 2];
        out[i] = (dx * dx + dy * dy + dz * dz) * inverse_range2;
    }
}

// weights = e^-x of the exponents, or 0 for those above negligible (left out). Two passes,
// each of which vectorises (in one, the compiler moves the exp behind a branch): the exp of
// every exponent clamped to negligible, then the choice.
void weights_from_exponents(int count, double negligible, const double *__restrict exponents,
                            double *__restrict weights) {
#pragma omp simd
    for (int i = 0; i < count; ++i)
        weights[i] = exp_nonpositive(-(exponents[i] > negligible ? negligible : exponents[i]));
#pragma omp simd
    for (int i = 0; i < count; ++i)
        weights[i] = exponents[i] > negligible ? 0.0 : weights[i];
}

void window_moments(const Window &w, const double *exponents, double negligible, bool linear,
                    const double *u, const double *v, double inverse_mean_edge, double *weights_out,
                    WindowMoments &out) {
    const int count = w.count;
    weights_from_exponents(count, negligible, exponents, weights_out);
    const double *__restrict weights = weights_out;
    const int *__restrict faces = w.faces;
    const double *__restrict gradients = w.gradients;
    double total = 0, scale = 0, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
    if (!linear) {
#pragma omp simd reduction(+ : total, scale, xx, xy, xz, yy, yz, zz)
        for (int i = 0; i < count; ++i) {
            const double c = weights[i];
            const Index f = 3 * static_cast<Index>(faces[i]);
            const double rx = gradients[f], ry = gradients[f + 1], rz = gradients[f + 2];
            const double cx = c * rx, cy = c * ry, cz = c * rz;
            total += c;
            scale += cx * rx + cy * ry + cz * rz;
            xx += cx * rx, xy += cx * ry, xz += cx * rz;
            yy += cy * ry, yz += cy * rz, zz += cz * rz;
        }
        out = WindowMoments{total, {scale, xx, xy, xz, yy, yz, zz}, {}, {}, {}, {}};
        return;
    }
    const double *__restrict barycenters = w.barycenters;
    const double *centre = barycenters + 3 * static_cast<Index>(faces[0]);
    const double bx = centre[0], by = centre[1], bz = centre[2];
    const double ux = u[0], uy = u[1], uz = u[2], vx = v[0], vy = v[1], vz = v[2];
    double s1u = 0, s1v = 0, s2uu = 0, s2uv = 0, s2vv = 0;
    double au = 0, axxu = 0, axyu = 0, axzu = 0, ayyu = 0, ayzu = 0, azzu = 0;
    double av = 0, axxv = 0, axyv = 0, axzv = 0, ayyv = 0, ayzv = 0, azzv = 0;
#pragma omp simd reduction(+ : total, scale, xx, xy, xz, yy, yz, zz, s1u, s1v, s2uu, s2uv,     \
                               s2vv, au, axxu, axyu, axzu, ayyu, ayzu, azzu, av, axxv, axyv,   \
                               axzv, ayyv, ayzv, azzv)
    for (int i = 0; i < count; ++i) {
        const double c = weights[i];
        const Index f = 3 * static_cast<Index>(faces[i]);
        const double rx = gradients[f], ry = gradients[f + 1], rz = gradients[f + 2];
        const double cx = c * rx, cy = c * ry, cz = c * rz;
        const double r2 = cx * rx + cy * ry + cz * rz; // c |r|^2
        const double rxx = cx * rx, rxy = cx * ry, rxz = cx * rz;
        const double ryy = cy * ry, ryz = cy * rz, rzz = cz * rz;
        total += c;
        scale += r2;
        xx += rxx, xy += rxy, xz += rxz, yy += ryy, yz += ryz, zz += rzz;
        const double ox = (barycenters[f] - bx) * inverse_mean_edge;
        const double oy = (barycenters[f + 1] - by) * inverse_mean_edge;
        const double oz = (barycenters[f + 2] - bz) * inverse_mean_edge;
        const double qu = ox * ux + oy * uy + oz * uz, qv = ox * vx + oy * vy + oz * vz;
        s1u += c * qu, s1v += c * qv;
        s2uu += c * qu * qu, s2uv += c * qu * qv, s2vv += c * qv * qv;
        au += qu * r2, axxu += qu * rxx, axyu += qu * rxy, axzu += qu * rxz;
        ayyu += qu * ryy, ayzu += qu * ryz, azzu += qu * rzz;
        av += qv * r2, axxv += qv * rxx, axyv += qv * rxy, axzv += qv * rxz;
        ayyv += qv * ryy, ayzv += qv * ryz, azzv += qv * rzz;
    }
    out = WindowMoments{total,
                        {scale, xx, xy, xz, yy, yz, zz},
                        {s1u, s1v},
                        {s2uu, s2uv, s2vv},
                        {au, axxu, axyu, axzu, ayyu, ayzu, azzu},
                        {av, axxv, axyv, axzv, ayyv, ayzv, azzv}};
}

// out[row] = (M y)[row] for the rows [first, last), three columns per pass over a row's
// entries (the coordinates: one pass).
void csr_product(const CsrMatrix &M, Index n, int k, Index first, Index last, const double *y,
                 double *out) {
    for (int c = 0; c < k; c += 3) {
        const int width = k - c < 3 ? k - c : 3;
        const double *y0 = y + c * n;
        const double *y1 = y + (c + (width > 1 ? 1 : 0)) * n;
        const double *y2 = y + (c + (width > 2 ? 2 : 0)) * n;
        for (Index row = first; row < last; ++row) {
            double s0 = 0.0, s1 = 0.0, s2 = 0.0;
            for (int e = M.outer[row]; e < M.outer[row + 1]; ++e) {
                const double value = M.values[e];
                const int at = M.inner[e];
                s0 += value * y0[at];
                s1 += value * y1[at];
                s2 += value * y2[at];
            }
            out[c * n + row] = s0;
            if (width > 1) out[(c + 1) * n + row] = s1;
            if (width > 2) out[(c + 2) * n + row] = s2;
        }
    }
}

void cg_start(const CsrMatrix &M, Index n, int k, Index first, Index last, const double *B,
              const double *x, const double *inverse_diagonal, double *r, double *p, double *q,
              double *sums) {
    csr_product(M, n, k, first, last, x, q);
    for (int c = 0; c < k; ++c) {
        const Index at = c * n;
        double rz = 0, rr = 0, bb = 0;
#pragma omp simd reduction(+ : rz, rr, bb)
        for (Index row = first; row < last; ++row) {
            const double b = B[at + row], residual = b - q[at + row];
            const double z = inverse_diagonal[row] * residual;
            r[at + row] = residual;
            p[at + row] = z;
            rz += residual * z;
            rr += residual * residual;
            bb += b * b;
        }
        sums[c] += rz, sums[k + c] += rr, sums[2 * k + c] += bb;
    }
}

void cg_product(const CsrMatrix &M, Index n, int k, Index first, Index last, const double *p,
                double *q, double *sums) {
    csr_product(M, n, k, first, last, p, q);
    for (int c = 0; c < k; ++c) {
        const Index at = c * n;
        double pq = 0;
#pragma omp simd reduction(+ : pq)
        for (Index row = first; row < last; ++row)
            pq += p[at + row] * q[at + row];
        sums[c] += pq;
    }
}

void cg_update(Index n, int k, Index first, Index last, const double *alpha, const double *p,
               const double *q, const double *inverse_diagonal, double *x, double *r,
               double *sums) {
    for (int c = 0; c < k; ++c) {
        const Index at = c * n;
        const double a = alpha[c];
        double rz = 0, rr = 0;
#pragma omp simd reduction(+ : rz, rr)
        for (Index row = first; row < last; ++row) {
            x[at + row] += a * p[at + row];
            const double left = r[at + row] - a * q[at + row];
            r[at + row] = left;
            rz += left * inverse_diagonal[row] * left;
            rr += left * left;
        }
        sums[c] += rz, sums[k + c] += rr;
    }
}

void cg_direction(Index n, int k, Index first, Index last, const double *beta, const double *r,
                  const double *inverse_diagonal, double *p) {
    for (int c = 0; c < k; ++c) {
        const Index at = c * n;
        const double b = beta[c];
#pragma omp simd
        for (Index row = first; row < last; ++row)
            p[at + row] = inverse_diagonal[row] * r[at + row] + b * p[at + row];
    }
}

void umbrella_step(const int *offsets, const int *items, const double *weights,
                   const unsigned char *fixed, const double *positions, double step, int first,
                   int last, double *out) {
    for (int vertex = first; vertex < last; ++vertex) {
        const double *p = positions + 3 * static_cast<Index>(vertex);
        double *o = out + 3 * static_cast<Index>(vertex);
        const int begin = offsets[vertex], end = offsets[vertex + 1];
        if ((fixed && fixed[vertex]) || begin == end) {
            o[0] = p[0], o[1] = p[1], o[2] = p[2];
            continue;
        }
        double sx = 0, sy = 0, sz = 0, total = 0;
        if (weights)
            for (int s = begin; s < end; ++s) {
                const double w = weights[s] > 0.0 ? weights[s] : 0.0;
                const double *q = positions + 3 * static_cast<Index>(items[s]);
                sx += w * q[0], sy += w * q[1], sz += w * q[2];
                total += w;
            }
        if (!(total > 0.0)) { // uniform, or no positive weight: the plain mean
            sx = sy = sz = 0;
            for (int s = begin; s < end; ++s) {
                const double *q = positions + 3 * static_cast<Index>(items[s]);
                sx += q[0], sy += q[1], sz += q[2];
            }
            total = end - begin;
        }
        o[0] = p[0] + step * (sx / total - p[0]);
        o[1] = p[1] + step * (sy / total - p[1]);
        o[2] = p[2] + step * (sz / total - p[2]);
    }
}

// Four outputs by 16 faces at a time (accumulators that stay in registers), so each input
// value loaded feeds four multiply-adds; every face's sum runs over the inputs in order (the
// vector lanes are faces).
void dense_layer(const double *weights, const double *bias, int inputs, int outputs, int stride,
                 const double *in, bool relu, double *out) {
    constexpr int kLanes = kDenseLanes;
    for (int o = 0; o < outputs; o += 4) {
        const int rows = outputs - o < 4 ? outputs - o : 4;
        const double *w[4];
        double *y[4], b[4];
        for (int j = 0; j < 4; ++j) { // a short group repeats its last row (written twice)
            const int row = o + (j < rows ? j : rows - 1);
            w[j] = weights + static_cast<Index>(row) * inputs;
            y[j] = out + static_cast<Index>(row) * stride;
            b[j] = bias[row];
        }
        const double *__restrict w0 = w[0], *__restrict w1 = w[1], *__restrict w2 = w[2],
                                 *__restrict w3 = w[3];
        for (int f = 0; f < stride; f += kLanes) {
            double a0[kLanes], a1[kLanes], a2[kLanes], a3[kLanes];
#pragma omp simd
            for (int l = 0; l < kLanes; ++l)
                a0[l] = b[0], a1[l] = b[1], a2[l] = b[2], a3[l] = b[3];
            for (int i = 0; i < inputs; ++i) {
                const double *__restrict x = in + static_cast<Index>(i) * stride + f;
                const double c0 = w0[i], c1 = w1[i], c2 = w2[i], c3 = w3[i];
#pragma omp simd
                for (int l = 0; l < kLanes; ++l)
                    a0[l] += c0 * x[l], a1[l] += c1 * x[l], a2[l] += c2 * x[l], a3[l] += c3 * x[l];
            }
#pragma omp simd
            for (int l = 0; l < kLanes; ++l) {
                const bool keep = !relu;
                y[0][f + l] = keep || a0[l] > 0.0 ? a0[l] : 0.0;
                y[1][f + l] = keep || a1[l] > 0.0 ? a1[l] : 0.0;
                y[2][f + l] = keep || a2[l] > 0.0 ? a2[l] : 0.0;
                y[3][f + l] = keep || a3[l] > 0.0 ? a3[l] : 0.0;
            }
        }
    }
}

} // namespace

extern const Kernels table;
const Kernels table = {window_exponents, window_moments, cg_start,      cg_product,
                       cg_update,        cg_direction,   umbrella_step, dense_layer};

} // namespace mdn::kernels::MDN_KERNEL_VARIANT
