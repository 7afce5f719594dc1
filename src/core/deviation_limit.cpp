#include "core/deviation_limit.hpp"

#include "core/parallel.hpp"
#include "geometry/measures.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>

namespace mdn {

void limit_deviation(const Mesh &mesh, const Points &origin, double radius, int threads,
                     Points &points) {
    if (!(radius > 0.0)) return;
    const int n = static_cast<int>(points.rows());
    std::atomic<bool> any_over{false};
    parallel_for(threads, n, [&](int v) {
        if ((point(points, v) - point(origin, v)).norm() > radius)
            any_over.store(true, std::memory_order_relaxed);
    });
    if (!any_over.load()) return; // the normals cost more than the check
    Vec3Array normals;
    vertex_normals(mesh, points, threads, normals);
    parallel_for(threads, n, [&](int v) {
        const Vec3 from = point(origin, v), moved = point(points, v) - from;
        const double distance = moved.norm();
        if (!(distance > radius)) return;
        const Vec3 &normal = normals[v];
        Vec3 kept = moved * (radius / distance);
        if (normal.squaredNorm() > 0.0) {
            const double along = moved.dot(normal);
            const double held = std::clamp(along, -radius, radius);
            const Vec3 tangential = moved - along * normal;
            const double room = std::sqrt(std::max(0.0, radius * radius - held * held));
            const double slide = tangential.norm();
            kept = held * normal + (slide > room ? Vec3(tangential * (room / slide)) : tangential);
        }
        double scale = 1.0;
        Vec3 at = from + kept;
        while ((at - from).norm() > radius && scale > 0.0) {
            scale = std::nextafter(scale, 0.0);
            at = from + scale * kept;
        }
        points.row(v) = at.transpose();
    });
}

} // namespace mdn
