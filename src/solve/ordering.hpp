// The fill-reducing ordering of the sparse Cholesky factorisation (sparse_cholesky.hpp):
// Eigen's approximate minimum degree (AMD). Eigen's call is one silent step (0.45 s at 416k
// unknowns on one core, more above), so it runs on a worker thread while the calling thread
// beats the progress pulse (core/parallel.hpp): callbacks keep coming during the ordering
// (issue #14), and a cancel returns at once. Eigen's AMD cannot be stopped part way, so the
// worker orders its own copy of the matrix and finishes alone after a cancel; workers still
// running are waited for when the library unloads or the process exits.
//
// Why not a copy of Eigen's AMD that beats as it eliminates (tried: the same permutation, a beat
// every 64 pivots): the code is Timothy Davis's CSparse AMD, LGPL outside Eigen, whose licence
// covers it as part of Eigen only; the library is BSD-3-Clause with nothing GPL-family in it.
// Why not an ordering of our own: nested dissection by breadth-first level separators, AMD on
// the pieces, filled 36% more and factorised 3.8x slower than AMD at 104k unknowns on
// armadillo's least-squares pattern (bench/results/progress.md).
#pragma once

#include "geometry/laplacian.hpp"

namespace mdn {

using Permutation = Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>;

// Eigen::AMDOrdering's permutation of M symmetric, its lower triangle read: new -> old (index k
// is the row of M that becomes row k of the reordered matrix). Beats the pulse of the calling
// thread every 20 ms while it runs; a throw from a beat (a cancel) leaves the worker behind.
Permutation minimum_degree(const SparseMatrix &M);

} // namespace mdn
