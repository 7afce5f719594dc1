// The noise level of a mesh, measured from the mesh itself: the standard deviation sigma of
// zero-mean noise along the surface normal (for isotropic Gaussian noise of sigma per
// coordinate, and for Gaussian noise of sigma along the normals, both the same sigma).
//
// Estimator: at every sampled vertex v that is not on a boundary or a non-manifold edge, a
// quadric height field h = c0 + c1 u + c2 w + c3 u^2 + c4 u w + c5 w^2 is fitted by least
// squares to the vertices of v's 2-ring (v itself left out) in the tangent frame of v's
// area-weighted normal; its residual r_v = h_v - c0 is a linear combination of the vertices'
// normal offsets (the intercept row of the fit's hat matrix). Shape the quadric misses varies
// smoothly from vertex to vertex and the noise does not, so the sample is r_v less the mean
// residual of v's 1-ring, divided by its exact standard deviation under pure noise (sigma times
// the root of the sum of its squared coefficients). Shape that survives (sharp edges, detail
// finer than the 2-ring) only ever adds, so the estimate is a low quantile, not the spread:
// sigma = Q_q(|sample|) / z_q with z_q the q-quantile of |N(0, 1)| (q = 0.25: Q / 0.3186). At
// most 20,000 samples (every k-th vertex), so the number of fits does not grow with the mesh.
#pragma once

#include "core/mesh.hpp"

#include <memory>
#include <vector>

namespace mdn {

// sigma in the units of positions; 0 when no vertex qualifies (fewer than 50 interior ones).
double estimate_noise_sigma(const Mesh &mesh, const Points &positions, int threads);

// The sample vertices among [first, end) of a mesh of vertex_count vertices: every k-th vertex
// (a fixed choice: the result is deterministic), k such that there are at most 20,000.
std::vector<int> noise_sample_vertices(int vertex_count, int first, int end);

// The estimate from sample values (NoiseEstimator::samples, possibly pooled): 0 for fewer
// than 50.
double noise_sigma_of_samples(std::vector<double> samples);

// The same estimate, for a caller that measures one mesh many times (the adaptive rounds): what
// depends on the topology only (the samples, the vertices their residuals need, those vertices'
// 2-rings) is found once, and the scratch (residual-term pools, coefficient sums) is kept, so an
// estimate pays for the fits only. Not shared between threads; mesh must outlive it.
class NoiseEstimator {
public:
    // Samples at noise_sample_vertices(mesh.vertex_count(), 0, mesh.vertex_count()).
    NoiseEstimator(const Mesh &mesh, int threads);
    // Samples at the vertices sampled, for a caller that pools the samples of several meshes
    // (tiles) into one estimate.
    NoiseEstimator(const Mesh &mesh, int threads, std::vector<int> sampled);
    ~NoiseEstimator();
    NoiseEstimator(const NoiseEstimator &) = delete;
    NoiseEstimator &operator=(const NoiseEstimator &) = delete;
    double estimate(const Points &positions);
    // The samples' values (|sample| over its standard deviation per unit sigma), in the order
    // of the vertices sampled, those that do not qualify left out.
    std::vector<double> samples(const Points &positions);

private:
    struct State;
    std::unique_ptr<State> state_;
};

} // namespace mdn
