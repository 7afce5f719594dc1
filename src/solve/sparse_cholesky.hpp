// Sparse symmetric positive definite factorisation that keeps its symbolic analysis across
// factorisations of matrices with one sparsity pattern (the iterations of a method).
// Eigen's SimplicialLDLT (AMD ordering) by default; CHOLMOD's supernodal Cholesky when the
// library is built with MDN_WITH_CHOLMOD (off by default: that part of SuiteSparse is GPL).
#pragma once

#include "geometry/laplacian.hpp"

#include <Eigen/SparseCholesky>
#ifdef MDN_WITH_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

namespace mdn {

class SparseCholesky {
public:
    // Factorises M (symmetric, lower triangle used). The first call, or a call whose pattern
    // differs from the analysed one, runs the symbolic analysis. Throws Error(NUMERICAL) when M
    // is not positive definite to working precision.
    void factorize(const SparseMatrix &M);
    // Solves M X = B for the last factorised M, all columns at once.
    Eigen::MatrixXd solve(const Eigen::MatrixXd &B) const;

private:
#ifdef MDN_WITH_CHOLMOD
    Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> solver_;
#else
    Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower> solver_;
#endif
    Eigen::Index analysed_rows_ = -1, analysed_nonzeros_ = -1;
};

} // namespace mdn
