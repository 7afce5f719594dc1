#include "solve/sparse_cholesky.hpp"

#include "core/error.hpp"
#include "core/fault_injection.hpp"

namespace mdn {

void SparseCholesky::factorize(const SparseMatrix &M) {
    MDN_FAULT_POINT();
    if (M.rows() != analysed_rows_ || M.nonZeros() != analysed_nonzeros_) {
        solver_.analyzePattern(M);
        analysed_rows_ = M.rows();
        analysed_nonzeros_ = M.nonZeros();
    }
    solver_.factorize(M);
    if (solver_.info() != Eigen::Success)
        throw Error(MDN_ERROR_NUMERICAL, "the sparse Cholesky factorisation failed (the system is "
                                         "not positive definite to working precision)");
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd &B) const {
    Eigen::MatrixXd X = solver_.solve(B);
    if (solver_.info() != Eigen::Success || !X.allFinite())
        throw Error(MDN_ERROR_NUMERICAL, "the sparse solve produced non-finite values");
    return X;
}

} // namespace mdn
