// Fill-reducing orderings for the sparse Cholesky factorisation (sparse_cholesky.hpp), as
// permutations new -> old: order[k] is the row of M that becomes row k of P M P^T.
//
// minimum_degree: Eigen's approximate minimum degree (AMD), one call that reports nothing.
// nested_dissection: George's nested dissection on the graph of M, tried for the large systems
// where AMD's silence alone exceeds the progress budget (issue #14: a callback every 0.25 s of
// work on one core, cancel within 0.5 s); measured worse than AMD (sparse_cholesky.cpp). Each piece
// of the graph is split by a level of a breadth-first search from a pseudo-peripheral vertex (the
// level where half the piece has been reached, reduced to its vertices adjacent to the next level);
// the two sides are ordered first, the separator last, recursively; pieces of at most kLeaf
// vertices are ordered by AMD. Surface meshes are near-planar graphs, for which such separators are
// O(sqrt n); every step is short: the pulse (core/parallel.hpp) is beaten as the searches go, and a
// cancel stops the ordering.
#pragma once

#include "geometry/laplacian.hpp"

#include <vector>

namespace mdn {

// M symmetric; its lower triangle is read.
std::vector<int> minimum_degree(const SparseMatrix &M);
std::vector<int> nested_dissection(const SparseMatrix &M);

} // namespace mdn
