#include "geometry/face_gradients.hpp"

#include "core/parallel.hpp"

#include <algorithm>
#include <cmath>

namespace mdn {

void compute_face_gradients(const Mesh &mesh, const Points &positions, int threads,
                            FaceGradients &out) {
    const int m = mesh.triangle_count();
    out.normals.resize(m);
    out.areas.resize(m);
    out.barycenters.resize(m);
    out.gradients.resize(m);
    parallel_for(threads, m, [&](int t) {
        const Triangle &tri = mesh.triangles[t];
        const Vec3 p[3] = {point(positions, tri[0]), point(positions, tri[1]),
                           point(positions, tri[2])};
        const Vec3 edge[3] = {p[2] - p[1], p[0] - p[2], p[1] - p[0]}; // opposite each corner
        const Vec3 cross = edge[2].cross(-edge[1]);                   // (p1 - p0) x (p2 - p0)
        const double longest2 =
            std::max({edge[0].squaredNorm(), edge[1].squaredNorm(), edge[2].squaredNorm()});
        const double area = 0.5 * cross.norm();
        Vec3 n;
        if (area > 0.0) {
            n = cross / (2.0 * area);
        } else {
            // Collinear corners: any unit vector perpendicular to the longest edge keeps the
            // operator finite; with coincident corners everything below is zero anyway.
            const Vec3 &e = edge[0].squaredNorm() == longest2   ? edge[0]
                            : edge[1].squaredNorm() == longest2 ? edge[1]
                                                                : edge[2];
            n = e.unitOrthogonal();
            if (!n.allFinite()) n = Vec3::UnitZ();
        }
        const double effective = std::max(area, FaceGradients::kAreaFloor * longest2);
        out.normals[t] = n;
        out.areas[t] = effective;
        out.barycenters[t] = (p[0] + p[1] + p[2]) / 3.0;
        for (int k = 0; k < 3; ++k)
            out.gradients[t].col(k) =
                effective > 0.0 ? Vec3(n.cross(edge[k]) / (2.0 * effective)) : Vec3::Zero();
    });
}

Vec3 position_gradient_vector(const Mesh &mesh, const FaceGradients &g, const Points &positions,
                              int t) {
    if (!(g.areas[t] > 0.0)) return Vec3::Zero();
    const Triangle &tri = mesh.triangles[t];
    const Vec3 p0 = point(positions, tri[0]);
    const double area =
        0.5 * (point(positions, tri[1]) - p0).cross(point(positions, tri[2]) - p0).norm();
    return std::sqrt(std::min(area / g.areas[t], 1.0)) * g.normals[t];
}

void divergence(const Mesh &mesh, const FaceGradients &g, const Mat3Array &field, int threads,
                Points &out) {
    const Adjacency &vf = mesh.topology.vertex_faces;
    const int n = mesh.vertex_count();
    resize_for_fill(out, n, 3);
    parallel_for(threads, n, [&](int v) {
        Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
        for (int s = vf.begin(v); s < vf.end(v); ++s) {
            const int t = vf.items[s];
            const Triangle &tri = mesh.triangles[t];
            const int k = tri[0] == v ? 0 : tri[1] == v ? 1 : 2;
            sum += g.areas[t] * g.gradients[t].col(k).transpose() * field[t];
        }
        out.row(v) = sum;
    });
}

} // namespace mdn
