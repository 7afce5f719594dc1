// The piecewise-linear gradient operator of a mesh, per face. Everything differential in the
// library derives from it (the cotangent Laplacian, the gradient field of the coordinates, the
// divergence of a per-face field), so the three agree exactly: with an unfiltered field,
// div(grad x) = L x to rounding, even on degenerate faces.
#pragma once

#include "core/mesh.hpp"

#include <Eigen/Core>

#include <array>
#include <vector>

namespace mdn {

using Mat3 = Eigen::Matrix3d;
using Mat3Array = FillVector<Mat3>; // a matrix per face (as Vec3Array, core/mesh.hpp)

struct FaceGradients {
    // Per face t = (a, b, c): unit normal, effective area S(t), barycenter, and the gradients of
    // the hat functions of its corners, grad phi_a = n x (p_c - p_b) / (2 S), counter-clockwise.
    // The effective area is floored at kAreaFloor x (longest edge)^2, which bounds every
    // cotangent by about 1 / (2 kAreaFloor): near-degenerate faces stay finite, and a face whose
    // corners coincide contributes nothing. gradients[t].col(k) is grad phi of corner k: a
    // matrix, not an array of vectors, so resizing leaves the memory to the parallel loop that
    // fills it (an aggregate would be zeroed first, serially: 0.65 s at 3.3M faces).
    Vec3Array normals;
    FillVector<double> areas;
    Vec3Array barycenters;
    Mat3Array gradients;

    static constexpr double kAreaFloor = 5e-4;
};

void compute_face_gradients(const Mesh &mesh, const Points &positions, int threads,
                            FaceGradients &out);

// The gradient of the coordinates on face t, G(t) = sum_a grad phi_a p_a^T (column k the
// gradient of coordinate k), is the tangent projector scaled by the ratio s of the face's true
// area to its effective one (1 unless the area floor holds, 0 for coincident corners):
// G(t) = s (I - n n^T). It is kept as the vector r = sqrt(s) n, G = |r|^2 I - r r^T
// (position_gradient_matrix): 3 numbers instead of 9, which is what the gradient-field filter
// reads for every face of every window.
Vec3 position_gradient_vector(const Mesh &mesh, const FaceGradients &g, const Points &positions,
                              int t);
inline Mat3 position_gradient_matrix(const Vec3 &r) {
    return r.squaredNorm() * Mat3::Identity() - r * r.transpose();
}

// Divergence of a per-face 3x3 field W (column k a vector field), integrated per vertex:
// out.row(i) = sum_{t around i} S(t) grad phi_i(t)^T W(t). Parallel over vertices, deterministic.
void divergence(const Mesh &mesh, const FaceGradients &g, const Mat3Array &field, int threads,
                Points &out);

} // namespace mdn
