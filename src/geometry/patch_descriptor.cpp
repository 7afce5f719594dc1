#include "geometry/patch_descriptor.hpp"

#include <Eigen/Cholesky>

#include <cmath>

namespace mdn {
namespace {

// Uniform cubic B-spline basis on one span, t in [0, 1].
Eigen::Vector4d basis(double t) {
    const double s = 1.0 - t, t2 = t * t, t3 = t2 * t;
    return {s * s * s / 6.0, (3 * t3 - 6 * t2 + 4) / 6.0, (-3 * t3 + 3 * t2 + 3 * t + 1) / 6.0,
            t3 / 6.0};
}

// Control-net index of (i along u, j along v).
constexpr int net(int i, int j) { return 4 * i + j; }

} // namespace

PatchDescriptor::PatchDescriptor(int samples, double radius) : samples_(samples), radius_(radius) {
    regulariser_.setZero();
    // Second differences along both net directions: rows of D, accumulated as D^T D.
    for (int line = 0; line < 4; ++line)
        for (int k = 0; k < 2; ++k)
            for (int direction = 0; direction < 2; ++direction) {
                Net row = Net::Zero();
                for (int d = 0; d < 3; ++d) {
                    const double c = d == 1 ? -2.0 : 1.0;
                    row[direction == 0 ? net(k + d, line) : net(line, k + d)] = c;
                }
                regulariser_ += row * row.transpose();
            }
    regulariser_ += 1e-9 * Normal16::Identity();
}

void PatchDescriptor::describe(const Vec3 &centre, const Vec3 &normal, const Points &positions,
                               const std::vector<int> &vertices, double *out) const {
    const Vec3 e1 = normal.unitOrthogonal(), e2 = normal.cross(e1);
    const double to_param = 0.5 / radius_;

    // Least squares for the control net, the centre (height 0) included as a data point.
    Normal16 normal_matrix = Normal16::Zero();
    Net rhs = Net::Zero();
    int used = 0;
    auto add_point = [&](double u, double v, double h) {
        const Eigen::Vector4d bu = basis(0.5 + u * to_param), bv = basis(0.5 + v * to_param);
        Net b;
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) b[net(i, j)] = bu[i] * bv[j];
        normal_matrix.noalias() += b * b.transpose();
        rhs += h * b;
        ++used;
    };
    add_point(0.0, 0.0, 0.0);
    for (int v : vertices) {
        const Vec3 d = point(positions, v) - centre;
        const double u = d.dot(e1), w = d.dot(e2);
        if (std::abs(u) <= radius_ && std::abs(w) <= radius_) add_point(u, w, d.dot(normal));
    }
    // The penalty grows with the data so its relative strength does not depend on the count.
    normal_matrix += (0.01 * used / 16.0) * regulariser_;
    const Net control = normal_matrix.ldlt().solve(rhs);

    // Canonical rotation from the Hessian at the centre (parameters 0.5, 0.5).
    const Eigen::Vector4d b = basis(0.5), d2 = {0.5, -0.5, -0.5, 0.5};
    double huu = 0, hvv = 0, huv = 0;
    const Eigen::Vector4d d1 = {-0.125, -0.625, 0.625, 0.125};
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            huu += d2[i] * b[j] * control[net(i, j)];
            hvv += b[i] * d2[j] * control[net(i, j)];
            huv += d1[i] * d1[j] * control[net(i, j)];
        }
    double angle = 0.5 * std::atan2(2 * huv, huu - hvv); // eigenvector of the larger eigenvalue
    const double mean = 0.5 * (huu + hvv);
    const double spread = std::sqrt(0.25 * (huu - hvv) * (huu - hvv) + huv * huv);
    if (std::abs(mean - spread) > std::abs(mean + spread)) angle += 0.5 * std::acos(-1.0);
    const double cu = std::cos(angle), su = std::sin(angle);

    // Sample the rotated grid; half-width R / sqrt(2) keeps it inside the fitted square.
    const double half = radius_ / std::sqrt(2.0);
    const int s = samples_;
    double moment = 0.0;
    for (int i = 0; i < s; ++i)
        for (int j = 0; j < s; ++j) {
            const double a = s > 1 ? -half + 2 * half * i / (s - 1) : 0.0;
            const double c = s > 1 ? -half + 2 * half * j / (s - 1) : 0.0;
            const double u = cu * a - su * c, v = su * a + cu * c;
            const Eigen::Vector4d bu = basis(0.5 + u * to_param), bv = basis(0.5 + v * to_param);
            double h = 0.0;
            for (int p = 0; p < 4; ++p)
                for (int q = 0; q < 4; ++q) h += bu[p] * bv[q] * control[net(p, q)];
            out[i * s + j] = h;
            moment += h * a;
        }
    // Rotating the symmetric grid by pi reverses the sample order.
    if (moment < 0.0)
        for (int k = 0, l = s * s - 1; k < l; ++k, --l) std::swap(out[k], out[l]);
}

std::vector<double> PatchDescriptor::sample_weights(int samples, double sigma) {
    std::vector<double> weights(static_cast<std::size_t>(samples) * samples);
    const double centre = 0.5 * (samples - 1);
    double total = 0.0;
    for (int i = 0; i < samples; ++i)
        for (int j = 0; j < samples; ++j) {
            const double r2 = (i - centre) * (i - centre) + (j - centre) * (j - centre);
            total += weights[i * samples + j] = std::exp(-r2 / (2 * sigma * sigma));
        }
    for (double &w : weights) w /= total;
    return weights;
}

} // namespace mdn
