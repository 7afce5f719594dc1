#include "geometry/measures.hpp"

#include "core/parallel.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace mdn {

Eigen::Vector2d edges_to_later(const Mesh &mesh, const Points &positions, int v) {
    const Adjacency &nb = mesh.topology.vertex_neighbours;
    Eigen::Vector2d sum(0.0, 0.0);
    for (int s = nb.begin(v); s < nb.end(v); ++s)
        if (nb.items[s] > v)
            sum += Eigen::Vector2d((positions.row(v) - positions.row(nb.items[s])).norm(), 1.0);
    return sum;
}

double mean_edge_length(const Mesh &mesh, const Points &positions, int threads) {
    const Eigen::Vector2d total =
        parallel_sum(threads, mesh.vertex_count(), Eigen::Vector2d(0.0, 0.0), [&](std::int64_t i) {
            return edges_to_later(mesh, positions, static_cast<int>(i));
        });
    return total[1] > 0.0 ? total[0] / total[1] : 0.0;
}

double signed_volume(const Mesh &mesh, const Points &positions, int threads) {
    return parallel_sum(threads, mesh.triangle_count(), 0.0,
                        [&](std::int64_t i) {
                            const Triangle &t = mesh.triangles[static_cast<std::size_t>(i)];
                            return point(positions, t[0])
                                .dot(point(positions, t[1]).cross(point(positions, t[2])));
                        }) /
           6.0;
}

double mean_vertex_distance(const Mesh &mesh, const Points &a, const Points &b) {
    double sum = 0.0;
    std::size_t count = 0;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
        if (mesh.topology.is(v, kVertexIsolated)) continue;
        sum += (a.row(v) - b.row(v)).norm();
        ++count;
    }
    return count ? sum / static_cast<double>(count) : 0.0;
}

void edge_length_moments(const Mesh &mesh, const Points &positions, int threads, Vec3Array &out) {
    const Adjacency &nb = mesh.topology.vertex_neighbours;
    out.resize(mesh.vertex_count());
    parallel_for(threads, mesh.vertex_count(), [&](int v) {
        Eigen::Vector3d m = Eigen::Vector3d::Zero();
        for (int s = nb.begin(v); s < nb.end(v); ++s) {
            const double l = (positions.row(v) - positions.row(nb.items[s])).norm();
            m += Eigen::Vector3d(1.0, l, l * l);
        }
        out[v] = m;
    });
}

double edge_length_spread(const Eigen::Vector3d &moments, double floor) {
    if (!(moments[0] > 0.0)) return floor;
    const double mean = moments[1] / moments[0];
    return std::max(std::sqrt(std::max(moments[2] / moments[0] - mean * mean, 0.0)), floor);
}

Vec3 fan_area_vector(const Mesh &mesh, const Points &positions, int v) {
    const Adjacency &vf = mesh.topology.vertex_faces;
    Vec3 sum = Vec3::Zero();
    for (int s = vf.begin(v); s < vf.end(v); ++s) {
        const Triangle &t = mesh.triangles[vf.items[s]];
        sum += (point(positions, t[1]) - point(positions, t[0]))
                   .cross(point(positions, t[2]) - point(positions, t[0]));
    }
    return sum;
}

void vertex_normals(const Mesh &mesh, const Points &positions, int threads, Vec3Array &out) {
    out.resize(mesh.vertex_count());
    parallel_for(threads, mesh.vertex_count(), [&](int v) {
        const Vec3 sum = fan_area_vector(mesh, positions, v);
        const double norm = sum.norm();
        out[v] = norm > 0.0 ? Vec3(sum / norm) : Vec3::Zero();
    });
}

bool is_closed(const Mesh &mesh) {
    for (std::uint8_t flags : mesh.topology.vertex_flags)
        if (flags & (kVertexBoundary | kVertexNonManifold)) return false;
    return true;
}

void restore_volume(const Mesh &mesh, const VertexMask &fixed, double target, int threads,
                    Points &positions) {
    Vec3Array normals;
    vertex_normals(mesh, positions, threads, normals);
    const double free_area = parallel_sum(threads, mesh.triangle_count(), 0.0, [&](std::int64_t t) {
        const Triangle &tri = mesh.triangles[static_cast<std::size_t>(t)];
        const Vec3 p0 = point(positions, tri[0]);
        const double area =
            0.5 * (point(positions, tri[1]) - p0).cross(point(positions, tri[2]) - p0).norm();
        const int free = !fixed[tri[0]] + !fixed[tri[1]] + !fixed[tri[2]];
        return free * (area / 3.0);
    });
    const double volume = signed_volume(mesh, positions, threads);
    if (!(free_area > 0.0) || !std::isfinite(volume)) return;
    const double delta = (target - volume) / free_area;
    parallel_for(threads, mesh.vertex_count(), [&](int v) {
        if (!fixed[v]) positions.row(v) += delta * normals[v].transpose();
    });
}

Vec3 top_eigenvector(const Eigen::Matrix3d &a) {
    using Mat3 = Eigen::Matrix3d;
    // Shifted to trace 0 and scaled to entries of at most 1: the characteristic polynomial is
    // p(x) = x^3 - s x / 2 - det(b) with s = |b|_F^2 = the sum of the squared eigenvalues, whose
    // largest is then at most sqrt(2 s / 3) (eigenvalues summing to 0).
    const double shift = a.trace() / 3.0;
    Mat3 b = a - shift * Mat3::Identity();
    const double scale = b.cwiseAbs().maxCoeff();
    if (!(scale > 0.0)) return Vec3::UnitZ(); // a multiple of I: any vector is one (Eigen's)
    b /= scale;
    const double s = b.squaredNorm(), det = b.determinant();
    // p is convex and increasing right of its largest root, so Newton's steps from above
    // decrease to it; they stop when one no longer does (rounding reached).
    double x = std::sqrt(2.0 * s / 3.0);
    for (int step = 0; step < 64; ++step) {
        const double p = (x * x - 0.5 * s) * x - det, slope = 3.0 * x * x - 0.5 * s;
        if (!(slope > 0.0)) break;
        const double next = x - p / slope;
        if (!(next < x)) break;
        x = next;
    }
    // The longest cross product of two rows of b - x I: it lies along the eigenvector.
    const Mat3 m = b - x * Mat3::Identity();
    const Vec3 c01 = m.row(0).cross(m.row(1)), c02 = m.row(0).cross(m.row(2)),
               c12 = m.row(1).cross(m.row(2));
    const double n01 = c01.squaredNorm(), n02 = c02.squaredNorm(), n12 = c12.squaredNorm();
    const double longest = std::max({n01, n02, n12});
    // The rows span a plane only when the next eigenvalue is at least ~1e-6 below (in units of
    // the scaled entries); closer, the direction is Eigen's to settle.
    if (!(longest > 1e-12)) {
        Eigen::SelfAdjointEigenSolver<Mat3> eigen;
        eigen.computeDirect(a);
        return eigen.eigenvectors().col(2);
    }
    return (longest == n01 ? c01 : longest == n02 ? c02 : c12) / std::sqrt(longest);
}

} // namespace mdn
