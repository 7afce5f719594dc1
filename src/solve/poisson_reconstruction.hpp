// Poisson reconstruction with barycenter constraints (Wu et al. 2011, Eqs. 5-9): the positions
// x (all three coordinates at once) minimising
//     || K x - d ||^2 + beta^2 || C x - c ||^2,
// K the stiffness matrix of the domain mesh (face_gradients.hpp), d the divergence of the
// filtered gradient field, C the face barycenter operator (1/3 at each corner), c the target
// barycenters and beta the barycenter weight. Fixed vertices keep their positions (Dirichlet,
// Eq. 5): they are eliminated, and only the free ones are unknowns. Solved through the normal
// equations (K_F^T K_F + beta^2 C_F^T C_F) x_F = K_F^T (d - K_B x_B) + beta^2 C_F^T (c - C_B x_B)
// with a sparse Cholesky factorisation whose symbolic analysis is reused across domains.
// Neither K_F, C_F nor their products are formed as matrices: every entry of the normal matrix
// and the right-hand side is summed straight from K's columns and the triangles around each
// vertex (K is symmetric, so column v is also row v), one column per task, so the assembly
// runs in parallel, in the same order for any thread count.
//
// The Galerkin formulation minimises the Dirichlet energy instead,
//     int |grad x - w|^2 + beta^2 || C x - c ||^2,
// whose normal equations are (K_FF + beta^2 C_F^T C_F) x_F = d_F - K_FB x_B + beta^2 C_F^T (...):
// K itself instead of K^T K, so 1-ring sparsity, a third of the fill and a condition number
// growing like n instead of n^2 (iterative solvers converge far faster). Both return the input
// for an unfiltered field.
// A tiny anchor eps ||x_F - x_F^0||^2 (eps = 1e-10 x the mean diagonal, x^0 the positions the
// solve starts from) keeps the system positive definite on degenerate input (coincident or
// collinear corners, where K vanishes) and moves a regular result by about 1e-10 relative.
#pragma once

#include "core/mesh.hpp"
#include "geometry/face_gradients.hpp"
#include "solve/spd_solver.hpp"

#include <cstdint>
#include <vector>

namespace mdn {

enum class PoissonFormulation { LeastSquares = 0, Galerkin = 1 };

class PoissonReconstruction {
public:
    // fixed_positions supplies the positions of the fixed vertices (the others are ignored).
    PoissonReconstruction(const Mesh &mesh, const std::vector<std::uint8_t> &fixed,
                          const Points &fixed_positions, double barycenter_weight,
                          PoissonFormulation formulation, const SolverSettings &solver);

    // Assembles and factorises the operators of a domain mesh (its face gradients). Every
    // solve until the next call uses them.
    void set_domain(const FaceGradients &domain);
    // Whether set_domain() factorises (the direct solver) or only assembles (conjugate
    // gradients).
    bool factorises() const {
        return solver_.factorises(static_cast<Eigen::Index>(free_vertex_.size()));
    }

    // divergence: n x 3 (of the filtered field, on the domain); targets: a barycenter per face;
    // anchor: the positions the anchor term pulls towards (the mesh entering the iteration).
    // Writes all positions to out, the fixed ones unchanged. report: as SpdSolver::solve's.
    // The right-hand side's arrays are kept for the next solve (fresh ones cost page faults).
    void solve(const Points &divergence, const Vec3Array &targets, const Points &anchor,
               Points &out, const SpdSolver::IterationReport &report = {});
    // Frees the arrays solve() and set_domain() keep (made again by the next), keeping the
    // patterns: for a system held while other work needs the memory.
    void release_buffers();

private:
    // Appends the free rows u of column j (free index) of the normal matrix, unsorted, once each;
    // mark: per vertex, the last column that saw it.
    void normal_column_rows(int j, std::vector<int> &mark, std::vector<int> &rows) const;

    const Mesh &mesh_;
    std::vector<int> free_index_, fixed_index_; // per vertex: its unknown / fixed number, or -1
    std::vector<int> free_vertex_;              // per unknown: its vertex
    Points fixed_positions_;                    // x_B, one row per fixed vertex
    double weight_;
    PoissonFormulation formulation_;
    int threads_;
    // K over all vertices (symmetric: column v is also row v), its pattern the corners of the
    // triangles around each vertex, sorted; the values follow the domain.
    SparseMatrix stiffness_;
    // The normal matrix over the unknowns (both triangles), its pattern found once (it depends
    // on the connectivity only), its values assembled column by column in parallel.
    SparseMatrix normal_;
    double anchor_weight_ = 0.0;
    SpdSolver solver_;
    Points vertex_residual_, face_residual_;
    Eigen::MatrixXd rhs_, unknowns_;
    std::vector<FillVector<double>> column_sums_; // set_domain's, per thread: n zeros
};

} // namespace mdn
