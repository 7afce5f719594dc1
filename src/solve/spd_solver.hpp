// One interface for the symmetric positive definite systems of the library (the normal
// equations of the Poisson reconstruction), several strategies behind it:
//  - Direct: sparse Cholesky (sparse_cholesky.hpp), symbolic analysis reused; exact, but its
//    cost grows like n^1.5 and more, and its memory with the fill.
//  - ConjugateGradient: Jacobi-preconditioned CG for all right-hand sides at once, warm-started
//    from a guess (the mesh entering the iteration, close to the answer), stopped when each
//    column's residual has fallen by `tolerance` relative to its initial residual: a tolerance
//    on the update, not on the coordinates. Parallel and deterministic: the matrix-vector
//    product runs row-wise, and every dot product sums fixed blocks in a fixed order, so the
//    result does not depend on the number of threads.
//  - Auto: Direct below kDirectLimit unknowns, ConjugateGradient above (measured on 2 cores,
//    bench/scaling.py).
#pragma once

#include "solve/sparse_cholesky.hpp"

#include <functional>

#include <Eigen/Core>

namespace mdn {

enum class SolverKind { Auto = 0, Direct = 1, ConjugateGradient = 2 };

struct SolverSettings {
    SolverKind kind = SolverKind::Auto;
    double tolerance = 1e-6; // ConjugateGradient: residual reduction relative to its start
    int threads = 1;
};

class SpdSolver {
public:
    static constexpr int kDirectLimit = 100000;
    using IterationReport = std::function<void(double fraction)>;

    explicit SpdSolver(const SolverSettings &settings);

    // Sets the matrix (symmetric, both triangles stored) for the following solves; M must
    // outlive them (iterative strategies read it, a direct one keeps its factor only).
    void set_matrix(const SparseMatrix &M);
    // Solves M X = B. X holds the starting point of iterative strategies on entry (Direct
    // ignores it) and the solution on return; an abandoned solve leaves it undefined. report,
    // when given, hears the fraction done every few iterations of an iterative solve (progress
    // and cancellation: it may throw, which abandons the solve). The iterations' vectors are
    // kept for the next solve: at scan size fresh ones cost their page faults every round.
    void solve(const Eigen::MatrixXd &B, Eigen::MatrixXd &X, const IterationReport &report = {});

private:
    void conjugate_gradient(const Eigen::MatrixXd &B, Eigen::MatrixXd &X,
                            const IterationReport &report);

    SolverKind requested_, kind_;
    double tolerance_;
    int threads_;
    SparseCholesky cholesky_;
    const SparseMatrix *matrix_ = nullptr;
    Eigen::VectorXd inverse_diagonal_;
    Eigen::MatrixXd residual_, preconditioned_, direction_, product_; // r, z, p, q of CG
};

} // namespace mdn
