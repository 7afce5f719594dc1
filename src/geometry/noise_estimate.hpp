// The noise level of a mesh, measured from the mesh itself: the standard deviation sigma of
// zero-mean noise along the surface normal (for isotropic Gaussian noise of sigma per
// coordinate, and for Gaussian noise of sigma along the normals, both the same sigma).
//
// Estimator: at every vertex v that is not on a boundary or a non-manifold edge, a quadric
// height field h = c0 + c1 u + c2 w + c3 u^2 + c4 u w + c5 w^2 is fitted by least squares to
// the vertices of v's 2-ring (v itself left out) in the tangent frame of v's area-weighted
// normal. The residual r = h_v - c0 has variance sigma^2 (1 + l), l = (X^T X)^-1_00 the
// leverage of the point (0, 0), so r / sqrt(1 + l) is a sample of the normal noise. Shape that
// the quadric cannot follow (sharp edges, detail finer than the 2-ring) only ever adds to the
// residual, so the estimate is a low quantile, not the spread: sigma = Q_q(|r'|) / z_q with
// z_q the q-quantile of |N(0, 1)| (q = 0.25: Q / 0.3186), which ignores the 75% of vertices
// whose residuals carry most shape.
#pragma once

#include "core/mesh.hpp"

namespace mdn {

// sigma in the units of positions; 0 when no vertex qualifies (fewer than 50 interior ones).
double estimate_noise_sigma(const Mesh &mesh, const Points &positions, int threads);

} // namespace mdn
