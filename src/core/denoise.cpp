#include "core/denoise.hpp"

#include "core/deviation_limit.hpp"
#include "core/error.hpp"
#include "core/normalization.hpp"
#include "core/parallel.hpp"
#include "geometry/noise_estimate.hpp"

#include <cmath>
#include <string>

namespace mdn {
namespace {
constexpr double kMethodShare = 0.97;

} // namespace

void denoise(Mesh &mesh, const MethodCall &method, const std::vector<double> &weights,
             Progress &progress) {
    // All used vertices at one point: no scale to measure, nothing to denoise; every method's
    // answer is the input.
    const std::optional<Normalization> frame = Normalization::of(mesh);
    if (!frame) {
        progress.report(1.0, "done");
        return;
    }
    VertexMask fixed = fixed_vertices(mesh.topology, method.fix_boundary);
    for (std::size_t v = 0; v < weights.size(); ++v)
        if (weights[v] == 0.0) fixed[v] = 1;
    const int threads = resolve_threads(method.threads);
    const TeamScope team(threads);
    const ArrayPoolScope pool; // a round's medium arrays are the next round's
    const PulseScope pulse(progress);
    const Points normalized = frame->apply(mesh.positions);
    heartbeat(); // the serial preparation above takes 0.1-0.2 s at 1.66M vertices
    Points result;
    // The method's share of the fraction; the rest maps the result back to the caller's frame.
    progress.set_method_range(0.0, kMethodShare);
    method.run(mesh, normalized, fixed, method.max_deviation / frame->scale(), progress, result);
    progress.set_method_range(0.0, 1.0);
    progress.enter(kMethodShare, 1.0);
    progress.report(0.0, "finish");
    for (std::size_t v = 0; v < weights.size(); ++v)
        if (weights[v] > 0.0 && weights[v] < 1.0) {
            const Eigen::Index row = static_cast<Eigen::Index>(v);
            result.row(row) =
                normalized.row(row) + weights[v] * (result.row(row) - normalized.row(row));
        }
    frame->undo(result, normalized, mesh.positions, fixed, threads);
    if (method.max_deviation > 0.0)
        limit_deviation(mesh, mesh.positions, method.max_deviation, threads, result);
    const int non_finite = parallel_sum(threads, result.rows(), 0, [&](std::int64_t v) {
        return static_cast<int>(!result.row(static_cast<Eigen::Index>(v)).allFinite());
    });
    if (non_finite > 0)
        throw Error(MDN_ERROR_NUMERICAL,
                    std::string("method ") + method.name + " produced non-finite coordinates");
    progress.enter(1.0, 1.0);
    progress.report(1.0, "done");
    mesh.positions.swap(result); // the only lasting write to the mesh: all or nothing
}

double measure_noise(const Mesh &mesh) {
    const std::optional<Normalization> frame = Normalization::of(mesh);
    if (!frame) return 0.0;
    const int team_size = resolve_threads(0);
    const TeamScope team(team_size);
    const ArrayPoolScope pool;
    return frame->scale() * estimate_noise_sigma(mesh, frame->apply(mesh.positions), team_size);
}

} // namespace mdn
