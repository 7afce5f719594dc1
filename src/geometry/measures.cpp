#include "geometry/measures.hpp"

#include "core/parallel.hpp"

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

} // namespace mdn
