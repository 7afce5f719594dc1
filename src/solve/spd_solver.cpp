#include "solve/spd_solver.hpp"

#include "core/parallel.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mdn {
namespace {

using Block = Eigen::MatrixXd;        // n x k, one column per right-hand side
constexpr Eigen::Index kBlock = 4096; // rows per partial sum of a dot product
constexpr int kMaxIterations = 5000;
constexpr int kReportEvery = 8; // iterations between progress reports

// Column-wise dot products a_j . b_j, summed block by block in a fixed order.
Eigen::VectorXd column_dots(const Block &a, const Block &b, int threads) {
    const Eigen::Index n = a.rows(), blocks = (n + kBlock - 1) / kBlock;
    Eigen::MatrixXd partial(a.cols(), blocks);
    parallel_for(threads, blocks, [&](Eigen::Index k) {
        const Eigen::Index first = k * kBlock, count = std::min(kBlock, n - first);
        partial.col(k) = (a.middleRows(first, count).cwiseProduct(b.middleRows(first, count)))
                             .colwise()
                             .sum()
                             .transpose();
    });
    return partial.rowwise().sum(); // sequential over blocks: same order for any thread count
}

} // namespace

SpdSolver::SpdSolver(const SolverSettings &settings)
    : requested_(settings.kind), kind_(settings.kind), tolerance_(settings.tolerance),
      threads_(settings.threads), auto_direct_limit_(settings.auto_direct_limit) {}

void SpdSolver::set_matrix(const SparseMatrix &M) {
    const bool factorisable = M.rows() <= kDirectLimit;
    kind_ = requested_;
    if (requested_ == SolverKind::Auto)
        kind_ = M.rows() <= auto_direct_limit_ || (handed_over_ && factorisable)
                    ? SolverKind::Direct
                    : SolverKind::ConjugateGradient;
    may_hand_over_ =
        requested_ == SolverKind::Auto && kind_ == SolverKind::ConjugateGradient && factorisable;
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
    const int most = may_hand_over_ ? kHandOverIterations : kMaxIterations;
    if (conjugate_gradient(B, X, report, most)) return;
    if (!may_hand_over_)
        throw Error(MDN_ERROR_NUMERICAL, "conjugate gradients did not converge in " +
                                             std::to_string(most) + " iterations");
    handed_over_ = true;
    kind_ = SolverKind::Direct;
    cholesky_.factorize(*matrix_);
    X = cholesky_.solve(B);
}

bool SpdSolver::conjugate_gradient(const Eigen::MatrixXd &B, Eigen::MatrixXd &X,
                                   const IterationReport &report, int most) {
    const Eigen::Index n = B.rows(), k = B.cols();
    // M is symmetric, so its compressed columns are also its compressed rows: the product runs
    // row by row in parallel, summed entry by entry (Eigen's sparse-row-times-dense product
    // allocates a temporary per row: a third of the solve's time at scan size).
    const int *outer = matrix_->outerIndexPtr(), *inner = matrix_->innerIndexPtr();
    const double *values = matrix_->valuePtr();
    auto product = [&](const Block &x, Block &out) {
        out.resize(n, k);
        // Three columns per pass over a row (the coordinates: one pass).
        parallel_for(threads_, n, [&](Eigen::Index row) {
            for (Eigen::Index c = 0; c < k; c += 3) {
                const Eigen::Index width = std::min<Eigen::Index>(3, k - c);
                const double *x0 = x.col(c).data();
                const double *x1 = x.col(c + (width > 1 ? 1 : 0)).data();
                const double *x2 = x.col(c + (width > 2 ? 2 : 0)).data();
                double s0 = 0.0, s1 = 0.0, s2 = 0.0;
                for (int e = outer[row]; e < outer[row + 1]; ++e) {
                    const double v = values[e];
                    const int at = inner[e];
                    s0 += v * x0[at];
                    s1 += v * x1[at];
                    s2 += v * x2[at];
                }
                const double sums[3] = {s0, s1, s2};
                for (Eigen::Index w = 0; w < width; ++w)
                    out(row, c + w) = sums[w];
            }
        });
    };
    auto precondition = [&](const Block &r, Block &z) {
        z.resize(n, k);
        parallel_for(threads_, n,
                     [&](Eigen::Index row) { z.row(row) = inverse_diagonal_[row] * r.row(row); });
    };

    // Row by row in parallel: in the first solve the vectors' fresh memory is first touched
    // here, and its page faults made the serial copies the longest silence of a 1.66M-vertex
    // solve (later solves reuse the vectors).
    auto rows = [&](Block &out, auto &&row_of) {
        out.resize(n, k);
        parallel_for(threads_, n, [&](Eigen::Index row) { out.row(row) = row_of(row); });
    };
    Block &x = X, &r = residual_, &z = preconditioned_, &p = direction_, &q = product_;
    product(x, q);
    rows(r, [&](Eigen::Index row) { return B.row(row) - q.row(row); });
    precondition(r, z);
    rows(p, [&](Eigen::Index row) { return z.row(row); });
    Eigen::VectorXd rz = column_dots(r, z, threads_);
    const Eigen::VectorXd initial = column_dots(r, r, threads_).cwiseSqrt();
    // A column stops when its residual has fallen by the tolerance (or is zero to rounding
    // relative to its right-hand side).
    const Eigen::VectorXd scale = column_dots(B, B, threads_).cwiseSqrt();
    Eigen::VectorXd target(k);
    for (Eigen::Index c = 0; c < k; ++c)
        target[c] = std::max(tolerance_ * initial[c], 1e-15 * scale[c]);

    std::vector<char> done(k, 0);
    for (int iteration = 0; iteration < most; ++iteration) {
        const Eigen::VectorXd residual = column_dots(r, r, threads_).cwiseSqrt();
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
        product(p, q);
        const Eigen::VectorXd pq = column_dots(p, q, threads_);
        Eigen::VectorXd alpha(k), beta(k);
        for (Eigen::Index c = 0; c < k; ++c)
            alpha[c] = done[c] || pq[c] <= 0 ? 0.0 : rz[c] / pq[c];
        parallel_for(threads_, n, [&](Eigen::Index row) {
            x.row(row) += p.row(row).cwiseProduct(alpha.transpose());
            r.row(row) -= q.row(row).cwiseProduct(alpha.transpose());
        });
        precondition(r, z);
        const Eigen::VectorXd rz_next = column_dots(r, z, threads_);
        for (Eigen::Index c = 0; c < k; ++c)
            beta[c] = rz[c] > 0 ? rz_next[c] / rz[c] : 0.0;
        rz = rz_next;
        parallel_for(threads_, n, [&](Eigen::Index row) {
            p.row(row) = z.row(row) + p.row(row).cwiseProduct(beta.transpose());
        });
    }
    return false;
}

} // namespace mdn
