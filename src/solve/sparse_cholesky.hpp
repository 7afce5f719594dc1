// Sparse symmetric positive definite factorisation that keeps its symbolic analysis across
// factorisations of matrices with one sparsity pattern (the iterations of a method).
//
// By default our own up-looking LDL^T (Davis, "Algorithm 849: a concise sparse Cholesky
// factorization package", 2005) on Eigen's AMD fill-reducing ordering (ordering.hpp: on a worker
// thread while the caller beats the pulse): the algorithm of Eigen's SimplicialLDLT, written here
// so that the factorisation beats the progress pulse as it goes (core/parallel.hpp: a callback
// every 0.1 s and a prompt cancel even inside one large factorisation, issue #14). CHOLMOD's
// supernodal Cholesky when the library is built with MDN_WITH_CHOLMOD (off by default: that part of
// SuiteSparse is GPL; it reports no progress inside the factorisation).
#pragma once

#include "geometry/laplacian.hpp"

#include <vector>

#include <Eigen/SparseCore>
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
    void analyse(const SparseMatrix &M);

    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order_; // P: M -> P M P^T
    SparseMatrix permuted_;    // the upper triangle of P M P^T (rows i <= k in column k)
    std::vector<int> parent_;  // the elimination tree
    SparseMatrix factor_;      // L, unit diagonal not stored, column by column
    Eigen::VectorXd diagonal_; // D
#endif
    Eigen::Index analysed_rows_ = -1, analysed_nonzeros_ = -1;
};

} // namespace mdn
