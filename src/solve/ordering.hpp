// The fill-reducing ordering of the sparse Cholesky factorisation (sparse_cholesky.hpp):
// Eigen's approximate minimum degree (AMD), in a copy that beats the progress pulse as it
// eliminates (eigen_amd.hpp), so that the ordering of a large system reports progress and stops
// on a cancel (issue #14: Eigen's own call is silent for 0.45 s at 416k unknowns on one core,
// and longer above). The same permutation as Eigen::AMDOrdering's, so factors and results are
// unchanged.
//
// Why not an ordering of our own: nested dissection by breadth-first level separators, AMD on
// the pieces, filled 36% more and factorised 3.8x slower than AMD at 104k unknowns on
// armadillo's least-squares pattern (bench/results/progress.md; the commit before this file's).
#pragma once

#include "geometry/laplacian.hpp"

#include <vector>

namespace mdn {

// The permutation new -> old (order[k] is the row of M that becomes row k of P M P^T) of M
// symmetric, its lower triangle read. Beats the pulse (core/parallel.hpp) as it goes.
std::vector<int> minimum_degree(const SparseMatrix &M);

} // namespace mdn
