// Discrete Laplacians on the vertex-neighbour structure of a mesh.
#pragma once

#include "core/mesh.hpp"
#include "geometry/face_gradients.hpp"

#include <Eigen/SparseCore>

#include <cstdint>
#include <vector>

namespace mdn {

enum class EdgeWeights { Uniform = 0, Cotangent = 1 };

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

// Weights w_ij aligned with topology.vertex_neighbours.items: 1 for Uniform; for Cotangent
// (cot alpha_ij + cot beta_ij) / 2, i.e. -sum_t S(t) grad phi_i . grad phi_j from the face
// gradient operator (robust to degenerate faces). Parallel per vertex, deterministic; the
// array is written in that loop only (no serial fill of 80 MB at 1.66M vertices).
void edge_weights(const Mesh &mesh, const Points &positions, EdgeWeights kind, int threads,
                  Eigen::VectorXd &weights);

// One explicit umbrella step, out_i = p_i + step * sum_j w_ij (p_j - p_i) / sum_j w_ij with
// negative weights clamped to 0 (falling back to uniform where all are 0); weights nullptr:
// uniform (w_ij = 1, nothing to compute). Fixed vertices (fixed[i] != 0) are copied unchanged.
// out must not alias p.
void umbrella_step(const Mesh &mesh, const Points &p, const Eigen::VectorXd *weights, double step,
                   const VertexMask &fixed, int threads, Points &out);

} // namespace mdn
