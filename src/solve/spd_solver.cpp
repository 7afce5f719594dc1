#include "solve/spd_solver.hpp"

#include "core/parallel.hpp"

#include "core/error.hpp"
#include "kernels/kernels.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mdn {
namespace {

using Block = Eigen::MatrixXd;        // n x k, one column per right-hand side
constexpr Eigen::Index kBlock = 4096; // rows per partial sum of a dot product (and per task)
constexpr int kMaxIterations = 5000;
constexpr int kReportEvery = 8; // iterations between progress reports

} // namespace

SpdSolver::SpdSolver(const SolverSettings &settings)
    : requested_(settings.kind), kind_(settings.kind), tolerance_(settings.tolerance),
      threads_(settings.threads), auto_direct_limit_(settings.auto_direct_limit) {}

bool SpdSolver::factorises(Eigen::Index rows) const {
    if (requested_ != SolverKind::Auto) return requested_ == SolverKind::Direct;
    return rows <= auto_direct_limit_ || (handed_over_ && rows <= kDirectLimit);
}

void SpdSolver::set_matrix(const SparseMatrix &M) {
    kind_ = factorises(M.rows()) ? SolverKind::Direct : SolverKind::ConjugateGradient;
    matrix_ = &M;
    if (kind_ == SolverKind::Direct) {
        cholesky_.factorize(M);
        return;
    }
    inverse_diagonal_ = M.diagonal().cwiseInverse();
    if (!inverse_diagonal_.allFinite())
        throw Error(MDN_ERROR_NUMERICAL, "the system has a zero diagonal entry");
}

void SpdSolver::solve(const Eigen::MatrixXd &B, Eigen::MatrixXd &X, const IterationReport &report) {
    if (kind_ == SolverKind::Direct) {
        X = cholesky_.solve(B);
        return;
    }
    // Auto's conjugate gradients on a system small enough to factorise may hand over.
    const bool may_hand_over = requested_ == SolverKind::Auto && matrix_->rows() <= kDirectLimit;
    const int most = may_hand_over ? kHandOverIterations : kMaxIterations;
    if (conjugate_gradient(B, X, report, most)) return;
    if (!may_hand_over)
        throw Error(MDN_ERROR_NUMERICAL, "conjugate gradients did not converge in " +
                                             std::to_string(most) + " iterations");
    handed_over_ = true;
    kind_ = SolverKind::Direct;
    cholesky_.factorize(*matrix_);
    X = cholesky_.solve(B);
}

void SpdSolver::release_buffers() {
    for (Eigen::MatrixXd *buffer : {&residual_, &direction_, &product_, &partial_sums_})
        Eigen::MatrixXd().swap(*buffer);
}

bool SpdSolver::conjugate_gradient(const Eigen::MatrixXd &B, Eigen::MatrixXd &X,
                                   const IterationReport &report, int most) {
    const Eigen::Index n = B.rows(), k = B.cols(), blocks = (n + kBlock - 1) / kBlock;
    // M is symmetric, so its compressed columns are also its compressed rows: the passes
    // (kernels/kernels.hpp, vectorised for the CPU) run its products row by row.
    const kernels::CsrMatrix M{matrix_->outerIndexPtr(), matrix_->innerIndexPtr(),
                               matrix_->valuePtr()};
    const double *inverse_diagonal = inverse_diagonal_.data();
    const kernels::Kernels &kernel = kernels::kernels();
    const int columns = static_cast<int>(k);
    // The iteration is memory-bound at scan size, so each pass over the vectors does all it can
    // (the product with the dot product it needs, the update of x and r with the two the next
    // step needs; z = D^-1 r is never stored). pass(first, last, sums) runs on fixed blocks of
    // kBlock rows in parallel, each adding into its own `width` partial sums; the blocks' sums
    // are added in order afterwards, so the result does not depend on the number of threads.
    auto blockwise = [&](Eigen::Index width, auto &&pass) -> Eigen::VectorXd {
        partial_sums_.setZero(width, blocks);
        parallel_for(threads_, blocks, [&](Eigen::Index b) {
            const Eigen::Index first = b * kBlock;
            pass(first, std::min(n, first + kBlock), partial_sums_.col(b).data());
        });
        return partial_sums_.rowwise().sum();
    };

    // The vectors are first touched inside the passes (parallel): in the first solve their
    // fresh memory's page faults made serial copies the longest silence of a 1.66M-vertex solve
    // (later solves reuse them).
    Block &x = X, &r = residual_, &p = direction_, &q = product_;
    resize_for_fill(r, n, k), resize_for_fill(p, n, k), resize_for_fill(q, n, k);
    // r = B - M x, p = z = D^-1 r; sums r.z, r.r and B.B.
    const Eigen::VectorXd start =
        blockwise(3 * k, [&](Eigen::Index first, Eigen::Index last, double *sums) {
            kernel.cg_start(M, n, columns, first, last, B.data(), x.data(), inverse_diagonal,
                            r.data(), p.data(), q.data(), sums);
        });
    Eigen::VectorXd rz = start.head(k), residual = start.segment(k, k).cwiseSqrt();
    const Eigen::VectorXd initial = residual, scale = start.tail(k).cwiseSqrt();
    // A column stops when its residual has fallen by the tolerance (or is zero to rounding
    // relative to its right-hand side).
    Eigen::VectorXd target(k);
    for (Eigen::Index c = 0; c < k; ++c)
        target[c] = std::max(tolerance_ * initial[c], 1e-15 * scale[c]);

    std::vector<char> done(k, 0);
    Eigen::VectorXd alpha(k), beta(k);
    for (int iteration = 0; iteration < most; ++iteration) {
        bool all = true;
        for (Eigen::Index c = 0; c < k; ++c) {
            done[c] = done[c] || residual[c] <= target[c];
            all = all && done[c];
        }
        if (all) return true;
        // The fraction done: how far the slowest column's residual has fallen towards its
        // target, on a log scale (CG's residual falls roughly geometrically).
        if (report && iteration % kReportEvery == kReportEvery - 1) {
            double fraction = 1.0;
            for (Eigen::Index c = 0; c < k; ++c)
                if (!done[c] && initial[c] > target[c] && residual[c] > 0.0)
                    fraction = std::min(fraction, std::log(initial[c] / residual[c]) /
                                                      std::log(initial[c] / target[c]));
            report(std::clamp(fraction, 0.0, 1.0));
        }
        // q = M p; sums p.q.
        const Eigen::VectorXd pq =
            blockwise(k, [&](Eigen::Index first, Eigen::Index last, double *sums) {
                kernel.cg_product(M, n, columns, first, last, p.data(), q.data(), sums);
            });
        for (Eigen::Index c = 0; c < k; ++c)
            alpha[c] = done[c] || pq[c] <= 0 ? 0.0 : rz[c] / pq[c];
        // x += alpha p, r -= alpha q; sums r.z and r.r of the new r.
        const Eigen::VectorXd next =
            blockwise(2 * k, [&](Eigen::Index first, Eigen::Index last, double *sums) {
                kernel.cg_update(n, columns, first, last, alpha.data(), p.data(), q.data(),
                                 inverse_diagonal, x.data(), r.data(), sums);
            });
        for (Eigen::Index c = 0; c < k; ++c)
            beta[c] = rz[c] > 0 ? next[c] / rz[c] : 0.0;
        rz = next.head(k);
        residual = next.tail(k).cwiseSqrt();
        // p = z + beta p (no sums).
        blockwise(0, [&](Eigen::Index first, Eigen::Index last, double *) {
            kernel.cg_direction(n, columns, first, last, beta.data(), r.data(), inverse_diagonal,
                                p.data());
        });
    }
    return false;
}

} // namespace mdn
