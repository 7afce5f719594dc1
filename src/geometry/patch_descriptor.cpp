#include "geometry/patch_descriptor.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <cmath>

namespace mdn {
namespace {

using Normal16 = Eigen::Matrix<double, 16, 16>;

// Coefficients of the uniform cubic B-spline basis on one span as polynomials in x in [-1, 1]
// (the span parameter is t = (x + 1) / 2): row i holds N_i = sum_a Q(i, a) x^a.
Eigen::Matrix4d bspline_in_monomials() {
    // N0 = (1-t)^3/6, N1 = (3t^3 - 6t^2 + 4)/6, N2 = (-3t^3 + 3t^2 + 3t + 1)/6, N3 = t^3/6,
    // expanded with t = (1 + x) / 2.
    Eigen::Matrix4d Q;
    Q << 1.0 / 48, -3.0 / 48, 3.0 / 48, -1.0 / 48,  //
        23.0 / 48, -15.0 / 48, -3.0 / 48, 3.0 / 48, //
        23.0 / 48, 15.0 / 48, -3.0 / 48, -3.0 / 48, //
        1.0 / 48, 3.0 / 48, 3.0 / 48, 1.0 / 48;
    return Q;
}

// Control-net index of (i along u, j along v); monomial index of x^a y^b.
constexpr int net(int i, int j) { return 4 * i + j; }

} // namespace

void PatchDescriptor::principal_frame(const Vec3 &centre, const Vec3 &normal,
                                      const Points &positions, const std::vector<int> &vertices,
                                      Vec3 &e1, Vec3 &e2) const {
    // Least squares h = d x + e y + a x^2 + b x y + c y^2 over the points within the disc of
    // radius R (a rotation-invariant set), in any tangent basis; a tiny ridge keeps the 5 x 5
    // system definite when data is scarce.
    const Vec3 t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
    const double scale = 1.0 / radius_;
    Eigen::Matrix<double, 5, 5> A = 1e-9 * Eigen::Matrix<double, 5, 5>::Identity();
    Eigen::Matrix<double, 5, 1> rhs = Eigen::Matrix<double, 5, 1>::Zero();
    for (int v : vertices) {
        const Vec3 d = point(positions, v) - centre;
        const double x = d.dot(t1) * scale, y = d.dot(t2) * scale;
        if (x * x + y * y > 1.0) continue;
        const Eigen::Matrix<double, 5, 1> row(x, y, x * x, x * y, y * y);
        A.noalias() += row * row.transpose();
        rhs.noalias() += (d.dot(normal) * scale) * row;
    }
    const Eigen::Matrix<double, 5, 1> q = A.ldlt().solve(rhs);
    // The principal direction of the larger |curvature| of the Hessian [2a b; b 2c].
    const double hxx = 2 * q[2], hyy = 2 * q[4], hxy = q[3];
    double angle = 0.5 * std::atan2(2 * hxy, hxx - hyy);
    const double mean = 0.5 * (hxx + hyy);
    const double spread = std::sqrt(0.25 * (hxx - hyy) * (hxx - hyy) + hxy * hxy);
    if (std::abs(mean - spread) > std::abs(mean + spread)) angle += 0.5 * std::acos(-1.0);
    e1 = std::cos(angle) * t1 + std::sin(angle) * t2;
    e2 = normal.cross(e1);
}

PatchDescriptor::PatchDescriptor(int samples, double radius) : samples_(samples), radius_(radius) {
    // The penalty on the control net: second differences along both directions (D^T D) and a
    // tiny ridge. A net B relates to monomial coefficients c by c = T B with T = (Q kron Q)^T,
    // so the penalty B^T R B becomes c^T T^-T R T^-1 c.
    Normal16 R = Normal16::Zero();
    for (int line = 0; line < 4; ++line)
        for (int k = 0; k < 2; ++k)
            for (int direction = 0; direction < 2; ++direction) {
                Coefficients row = Coefficients::Zero();
                for (int d = 0; d < 3; ++d)
                    row[direction == 0 ? net(k + d, line) : net(line, k + d)] = d == 1 ? -2.0 : 1.0;
                R += row * row.transpose();
            }
    R += 1e-9 * Normal16::Identity();
    const Eigen::Matrix4d Q = bspline_in_monomials();
    Normal16 T; // T(4a + b, 4i + j) = Q(i, a) Q(j, b)
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            for (int a = 0; a < 4; ++a)
                for (int b = 0; b < 4; ++b)
                    T(net(a, b), net(i, j)) = Q(i, a) * Q(j, b);
    const Normal16 Tinv = T.inverse();
    regulariser_ = Tinv.transpose() * R * Tinv;
}

void PatchDescriptor::describe(const Vec3 &centre, const Vec3 &normal, const Points &positions,
                               const std::vector<int> &vertices, double *out) const {
    const double scale = 1.0 / radius_;
    Vec3 e1, e2;
    principal_frame(centre, normal, positions, vertices, e1, e2);

    // Moments sum x^p y^q (p, q <= 6) and sum h x^a y^b (a, b <= 3) over the data points in
    // [-1, 1]^2, the centre (height 0) included.
    double moments[7][7] = {}, weighted[4][4] = {};
    int used = 0;
    auto add_point = [&](double x, double y, double h) {
        double xp[7], yp[7];
        xp[0] = yp[0] = 1.0;
        for (int k = 1; k < 7; ++k)
            xp[k] = xp[k - 1] * x, yp[k] = yp[k - 1] * y;
        for (int p = 0; p < 7; ++p)
            for (int q = 0; q < 7; ++q)
                moments[p][q] += xp[p] * yp[q];
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b)
                weighted[a][b] += h * xp[a] * yp[b];
        ++used;
    };
    add_point(0.0, 0.0, 0.0);
    for (int v : vertices) {
        const Vec3 d = point(positions, v) - centre;
        const double x = d.dot(e1) * scale, y = d.dot(e2) * scale;
        if (std::abs(x) <= 1.0 && std::abs(y) <= 1.0) add_point(x, y, d.dot(normal));
    }
    // The penalty grows with the data so its relative strength does not depend on the count.
    Normal16 A = (0.01 * used / 16.0) * regulariser_;
    Coefficients rhs;
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
            rhs[net(a, b)] = weighted[a][b];
            for (int c = 0; c < 4; ++c)
                for (int d = 0; d < 4; ++d)
                    A(net(a, b), net(c, d)) += moments[a + c][b + d];
        }
    // A is positive definite (the ridge); LDLT only as a guard against rounding trouble.
    const Eigen::LLT<Normal16> llt(A);
    const Coefficients coefficient = llt.info() == Eigen::Success
                                         ? Coefficients(llt.solve(rhs))
                                         : Coefficients(A.ldlt().solve(rhs));

    // Canonical rotation from the Hessian at the centre: second derivatives of the polynomial
    // at (0, 0) are 2 c_20, c_11, 2 c_02 (the scale is the same along both axes).
    const double hxx = 2 * coefficient[net(2, 0)], hyy = 2 * coefficient[net(0, 2)];
    const double hxy = coefficient[net(1, 1)];
    double angle = 0.5 * std::atan2(2 * hxy, hxx - hyy); // eigenvector of the larger eigenvalue
    const double mean = 0.5 * (hxx + hyy);
    const double spread = std::sqrt(0.25 * (hxx - hyy) * (hxx - hyy) + hxy * hxy);
    if (std::abs(mean - spread) > std::abs(mean + spread)) angle += 0.5 * std::acos(-1.0);
    const double cu = std::cos(angle), su = std::sin(angle);

    // Sample the rotated grid; half-width R / sqrt(2) keeps it inside the fitted square.
    const double half = 1.0 / std::sqrt(2.0);
    const int s = samples_;
    double moment = 0.0;
    for (int i = 0; i < s; ++i)
        for (int j = 0; j < s; ++j) {
            const double a = s > 1 ? -half + 2 * half * i / (s - 1) : 0.0;
            const double c = s > 1 ? -half + 2 * half * j / (s - 1) : 0.0;
            const double x = cu * a - su * c, y = su * a + cu * c;
            double h = 0.0; // Horner in x of Horner in y
            for (int p = 3; p >= 0; --p) {
                const double row = ((coefficient[net(p, 3)] * y + coefficient[net(p, 2)]) * y +
                                    coefficient[net(p, 1)]) *
                                       y +
                                   coefficient[net(p, 0)];
                h = h * x + row;
            }
            out[i * s + j] = h;
            moment += h * a;
        }
    // Rotating the symmetric grid by pi reverses the sample order.
    if (moment < 0.0)
        for (int k = 0, l = s * s - 1; k < l; ++k, --l)
            std::swap(out[k], out[l]);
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
    for (double &w : weights)
        w /= total;
    return weights;
}

PatchTable::PatchTable(int samples, double sigma, std::size_t count)
    : size_(samples * samples), root_weights_(PatchDescriptor::sample_weights(samples, sigma)),
      values_(count * static_cast<std::size_t>(size_)) {
    for (double &w : root_weights_)
        w = std::sqrt(w);
}

void PatchTable::store(std::size_t index, const double *heights) {
    float *out = &values_[index * size_];
    for (int k = 0; k < size_; ++k)
        out[k] = static_cast<float>(root_weights_[k] * heights[k] * inverse_unit_);
}

} // namespace mdn
