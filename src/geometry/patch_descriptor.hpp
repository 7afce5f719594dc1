// Similarity neighbourhoods (Wu et al. 2011, Sec. 2.2): a local bicubic B-spline height patch,
// fitted by least squares to the points around a surface point and sampled on an s x s grid,
// the mesh's counterpart of an image patch for non-local means.
//
// Choices the paper leaves open, made here (README, "Reading of the paper", repeats them):
//  - Frame: centre c and unit normal n are given by the caller (for faces: the barycenter and
//    the area-weighted mean normal of the faces around the face, less noisy than its own).
//  - Scale: the patch covers the square [-R, R]^2 of the tangent plane, R a metric radius the
//    same for every patch (a multiple of the mean edge length), so patches of one mesh are
//    comparable like pixels of one image. Points outside the square are ignored; the centre
//    itself (height 0) is always a data point.
//  - Fit: the 4 x 4 control net of one uniform bicubic B-spline span (Eq. 12) over [0, 1]^2,
//    least squares plus a small penalty on the net's second differences (thin-plate-like) and a
//    tiny ridge, so the 16 x 16 system is positive definite with any number of points: the fit
//    never fails and degrades towards a plane when data is scarce. One span spans exactly the
//    bicubic polynomials, so the same minimiser is computed in the monomial basis of
//    (u / R, v / R), with the penalty carried over by the change of basis: the normal matrix is
//    then built from 49 moments per point instead of a 16 x 16 rank-one update.
//  - Orientation: image patches share an orientation, surface patches do not. The square is
//    aligned with the principal directions of a quadric fitted over the disc of radius R
//    (rotation invariant), and the sampled grid's in-plane rotation is fixed canonically: the
//    first axis follows the principal direction of the
//    fitted surface's Hessian at the centre with the largest |curvature|, its sign chosen so
//    that the first moment sum(h * u) of the samples is >= 0; the second axis is n x first.
//    The grid is then sampled with half-width R / sqrt(2), so the rotated grid stays inside
//    the fitted square.
//  - Values: heights over the tangent plane in metric units (a length), so a patch distance is
//    comparable with h, which the paper ties to edge lengths.
#pragma once

#include "core/mesh.hpp"

#include <Eigen/Core>

#include <vector>

namespace mdn {

class PatchDescriptor {
public:
    // samples: s (grid s x s); radius: R, metric.
    PatchDescriptor(int samples, double radius);

    int samples() const { return samples_; }
    int size() const { return samples_ * samples_; }

    // Writes size() heights to out: the patch around centre with normal (unit), fitted to the
    // positions of the listed vertices. No heap allocation.
    void describe(const Vec3 &centre, const Vec3 &normal, const Points &positions,
                  const std::vector<int> &vertices, double *out) const;

    // Weights of the samples in the patch distance: a Gaussian of standard deviation sigma
    // (in grid samples) of the distance to the centre sample, normalised to sum 1.
    static std::vector<double> sample_weights(int samples, double sigma);

private:
    // The tangent basis of the patch: e1 along the principal direction of larger |curvature|
    // of a quadric fitted over the disc of radius R, e2 = normal x e1. The square the spline is
    // fitted on then turns with the surface, so the descriptor does not depend on an arbitrary
    // tangent basis (it would otherwise: the square's data and the net's penalty are not
    // rotation invariant).
    void principal_frame(const Vec3 &centre, const Vec3 &normal, const Points &positions,
                         const std::vector<int> &vertices, Vec3 &e1, Vec3 &e2) const;

    using Coefficients = Eigen::Matrix<double, 16, 1>; // c[4 a + b] multiplies x^a y^b
    using Normal16 = Eigen::Matrix<double, 16, 16>;

    int samples_;
    double radius_;
    Normal16 regulariser_; // the control-net penalty in the monomial basis
};

// Descriptors of many surface points, stored as floats pre-multiplied by the square roots of
// the sample weights, so that the Gaussian-weighted patch distance sum_k g_k (P_a - P_b)_k^2 is
// a plain vectorised squared norm. Heights are stored in units of a length (the patch radius),
// so the floats neither underflow nor overflow whatever the mesh's scale.
class PatchTable {
public:
    PatchTable(int samples, double sigma, std::size_t count);

    int size() const { return size_; }
    // Sets the unit of the stored heights; distances come back in unit^2.
    void set_unit(double unit) { inverse_unit_ = 1.0 / unit; }
    // Stores the heights (size() values, metric) of point index.
    void store(std::size_t index, const double *heights);
    // The weighted squared distance between two stored patches, in unit^2.
    double distance2(std::size_t a, std::size_t b) const {
        const Eigen::Map<const Eigen::VectorXf> pa(&values_[a * size_], size_),
            pb(&values_[b * size_], size_);
        return static_cast<double>((pa - pb).squaredNorm());
    }

private:
    int size_;
    double inverse_unit_ = 1.0;
    std::vector<double> root_weights_;
    std::vector<float> values_;
};

} // namespace mdn
