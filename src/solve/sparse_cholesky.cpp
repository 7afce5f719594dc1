#include "solve/sparse_cholesky.hpp"

#include "core/error.hpp"
#include "core/fault_injection.hpp"
#include "core/parallel.hpp"
#include "solve/ordering.hpp"

#include <cmath>

namespace mdn {
namespace {

// Beats the pulse every 2^16 multiply-adds of the factorisation or the triangular solves.
class WorkPulse {
public:
    void add(long long multiply_adds) {
        work_ += multiply_adds;
        if (work_ > (1 << 16)) {
            heartbeat();
            work_ = 0;
        }
    }

private:
    long long work_ = 0;
};

[[noreturn]] void not_positive_definite() {
    throw Error(MDN_ERROR_NUMERICAL, "the sparse Cholesky factorisation failed (the system is "
                                     "not positive definite to working precision)");
}

} // namespace

#ifdef MDN_WITH_CHOLMOD

void SparseCholesky::factorize(const SparseMatrix &M) {
    MDN_FAULT_POINT();
    if (M.rows() != analysed_rows_ || M.nonZeros() != analysed_nonzeros_) {
        solver_.analyzePattern(M);
        analysed_rows_ = M.rows();
        analysed_nonzeros_ = M.nonZeros();
    }
    solver_.factorize(M);
    if (solver_.info() != Eigen::Success) not_positive_definite();
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd &B) const {
    Eigen::MatrixXd X = solver_.solve(B);
    if (solver_.info() != Eigen::Success || !X.allFinite())
        throw Error(MDN_ERROR_NUMERICAL, "the sparse solve produced non-finite values");
    return X;
}

#else

// The ordering, the elimination tree and the column counts of L (Davis's ldl_symbolic).
void SparseCholesky::analyse(const SparseMatrix &M) {
    const int n = static_cast<int>(M.rows());
    // AMD gives the new-to-old order (beating the pulse, ordering.hpp); twistedBy wants
    // old-to-new.
    order_ = minimum_degree(M).inverse();
    heartbeat();
    permuted_.resize(n, n);
    permuted_.selfadjointView<Eigen::Upper>() = M.selfadjointView<Eigen::Lower>().twistedBy(order_);
    heartbeat();

    parent_.assign(static_cast<std::size_t>(n), -1);
    std::vector<int> counts(static_cast<std::size_t>(n), 0), flag(static_cast<std::size_t>(n));
    const int *outer = permuted_.outerIndexPtr(), *inner = permuted_.innerIndexPtr();
    for (int k = 0; k < n; ++k) {
        flag[k] = k;
        for (int p = outer[k]; p < outer[k + 1]; ++p)
            for (int i = inner[p]; i < k && flag[i] != k; i = parent_[i]) {
                if (parent_[i] == -1) parent_[i] = k;
                ++counts[i];
                flag[i] = k;
            }
        if (k % 8192 == 8191) heartbeat(); // its walks visit every nonzero of L
    }
    factor_.resize(n, n);
    factor_.resizeNonZeros(0);
    int *factor_outer = factor_.outerIndexPtr();
    factor_outer[0] = 0;
    for (int k = 0; k < n; ++k)
        factor_outer[k + 1] = factor_outer[k] + counts[k];
    factor_.resizeNonZeros(factor_outer[n]);
    diagonal_.resize(n);
    analysed_rows_ = M.rows();
    analysed_nonzeros_ = M.nonZeros();
}

// Row k of L by a sparse triangular solve over the elimination tree, k = 0 .. n-1 (Davis's
// ldl_numeric); the pulse is beaten every 2^16 multiply-adds.
void SparseCholesky::factorize(const SparseMatrix &M) {
    MDN_FAULT_POINT();
    if (M.rows() != analysed_rows_ || M.nonZeros() != analysed_nonzeros_)
        analyse(M);
    else
        permuted_.selfadjointView<Eigen::Upper>() =
            M.selfadjointView<Eigen::Lower>().twistedBy(order_);
    const int n = static_cast<int>(M.rows());
    const int *outer = permuted_.outerIndexPtr(), *inner = permuted_.innerIndexPtr();
    const double *values = permuted_.valuePtr();
    const int *lp = factor_.outerIndexPtr();
    int *li = factor_.innerIndexPtr();
    double *lx = factor_.valuePtr();
    std::vector<double> y(static_cast<std::size_t>(n), 0.0);
    std::vector<int> pattern(static_cast<std::size_t>(n)), flag(static_cast<std::size_t>(n)),
        filled(static_cast<std::size_t>(n), 0);
    WorkPulse pulse;
    for (int k = 0; k < n; ++k) {
        int top = n;
        flag[k] = k;
        for (int p = outer[k]; p < outer[k + 1]; ++p) {
            int i = inner[p];
            if (i > k) continue;
            y[i] += values[p];
            int length = 0;
            for (; flag[i] != k; i = parent_[i]) {
                pattern[length++] = i;
                flag[i] = k;
            }
            while (length > 0)
                pattern[--top] = pattern[--length];
        }
        double d = y[k];
        y[k] = 0.0;
        long long row_work = 0;
        for (; top < n; ++top) {
            const int i = pattern[top];
            const double yi = y[i];
            y[i] = 0.0;
            const int end = lp[i] + filled[i];
            for (int p = lp[i]; p < end; ++p)
                y[li[p]] -= lx[p] * yi;
            row_work += end - lp[i];
            const double l = yi / diagonal_[i];
            d -= l * yi;
            li[end] = k;
            lx[end] = l;
            ++filled[i];
        }
        if (!(d > 0.0) || !std::isfinite(d)) not_positive_definite();
        diagonal_[k] = d;
        pulse.add(row_work);
    }
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd &B) const {
    const int n = static_cast<int>(B.rows());
    const int *lp = factor_.outerIndexPtr(), *li = factor_.innerIndexPtr();
    const double *lx = factor_.valuePtr();
    Eigen::MatrixXd X = order_ * B;
    // The solves beat too: three columns through a factor of 73M nonzeros (416k unknowns) were
    // 0.25 s without a report.
    WorkPulse pulse;
    for (Eigen::Index c = 0; c < X.cols(); ++c) {
        double *x = X.col(c).data();
        for (int j = 0; j < n; ++j) { // L z = P b
            for (int p = lp[j]; p < lp[j + 1]; ++p)
                x[li[p]] -= lx[p] * x[j];
            pulse.add(lp[j + 1] - lp[j]);
        }
        for (int j = 0; j < n; ++j)
            x[j] /= diagonal_[j];
        for (int j = n - 1; j >= 0; --j) { // L^T w = D^-1 z
            for (int p = lp[j]; p < lp[j + 1]; ++p)
                x[j] -= lx[p] * x[li[p]];
            pulse.add(lp[j + 1] - lp[j]);
        }
    }
    X = order_.transpose() * X;
    if (!X.allFinite())
        throw Error(MDN_ERROR_NUMERICAL, "the sparse solve produced non-finite values");
    return X;
}

#endif

} // namespace mdn
