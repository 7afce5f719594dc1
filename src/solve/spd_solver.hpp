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
//  - Auto: Direct for systems of at most auto_direct_limit unknowns, ConjugateGradient above.
//    A caller whose systems are well conditioned (the Galerkin form: CG converges in 8-60
//    iterations on the benchmark) sets the limit to 0: CG then beats the factorisation at every
//    size (Fandisk, 6.5k unknowns: 6 ms a solve against 15 ms). Below kDirectLimit unknowns,
//    where a factorisation is affordable, conjugate gradients chosen by Auto that have not
//    converged in kHandOverIterations hand over to it (an ill-conditioned system: slivers,
//    near-degenerate faces), and the solver stays direct for its later matrices.
#pragma once

#include "solve/sparse_cholesky.hpp"

#include <functional>

#include <Eigen/Core>

namespace mdn {

enum class SolverKind { Auto = 0, Direct = 1, ConjugateGradient = 2 };

// Above this many unknowns a factorisation's time and fill grow too fast (measured on 2 cores,
// bench/scaling.py): Auto never factorises there.
constexpr Eigen::Index kDirectLimit = 100000;

struct SolverSettings {
    SolverKind kind = SolverKind::Auto;
    double tolerance = 1e-6; // ConjugateGradient: residual reduction relative to its start
    int threads = 1;
    Eigen::Index auto_direct_limit = kDirectLimit; // Auto: factorise up to this many unknowns
};

class SpdSolver {
public:
    // 8 times the most the Galerkin systems of the benchmark need (60 iterations); the paper
    // preset's least squares (its squared operator) needs 180-600, so it keeps Direct.
    static constexpr int kHandOverIterations = 500;
    using IterationReport = std::function<void(double fraction)>;

    explicit SpdSolver(const SolverSettings &settings);

    // Sets the matrix (symmetric, both triangles stored) for the following solves; M must
    // outlive them (conjugate gradients read it, and Auto's hand-over factorises it then).
    void set_matrix(const SparseMatrix &M);
    // Whether set_matrix() of a matrix of this many rows factorises it (else it prepares
    // conjugate gradients): what a progress report calls the step.
    bool factorises(Eigen::Index rows) const;
    // Solves M X = B. X holds the starting point of iterative strategies on entry (Direct
    // ignores it) and the solution on return; an abandoned solve leaves it undefined. report,
    // when given, hears the fraction done every few iterations of an iterative solve (progress
    // and cancellation: it may throw, which abandons the solve). The iterations' vectors are
    // kept for the next solve: at scan size fresh ones cost their page faults every round.
    void solve(const Eigen::MatrixXd &B, Eigen::MatrixXd &X, const IterationReport &report = {});
    // Frees the conjugate gradients' vectors (made again by the next solve).
    void release_buffers();

private:
    // False when the residuals have not reached the tolerance in most iterations.
    bool conjugate_gradient(const Eigen::MatrixXd &B, Eigen::MatrixXd &X,
                            const IterationReport &report, int most);

    SolverKind requested_, kind_;
    double tolerance_;
    int threads_;
    Eigen::Index auto_direct_limit_;
    bool handed_over_ = false; // a solve of this solver did hand over: later ones factorise
    SparseCholesky cholesky_;
    const SparseMatrix *matrix_ = nullptr;
    Eigen::VectorXd inverse_diagonal_;
    Eigen::MatrixXd residual_, direction_, product_; // r, p, q of CG (z = D^-1 r: not stored)
    Eigen::MatrixXd partial_sums_;                   // per block of rows: its dot products
};

} // namespace mdn
