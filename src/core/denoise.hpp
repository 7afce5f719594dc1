// The denoise pipeline around every method: the one place that decides which vertices stay,
// measures the scale, runs the method in normalised coordinates (core/normalization.hpp), checks
// its result and commits it. The C layer only checks arguments and calls this.
#pragma once

#include "core/mesh.hpp"
#include "core/progress.hpp"

#include <functional>

namespace mdn {

// One method with its options bound: reads input (one row per vertex of mesh, whose own
// positions it ignores), must leave every vertex of fixed exactly where input has it, writes
// its result into out and never modifies the mesh. trust_radius: the max_deviation in input's
// frame (0 = none), for the method to respect inside (core/deviation_limit.hpp).
using MethodRun = std::function<void(const Mesh &mesh, const Points &input, const VertexMask &fixed,
                                     double trust_radius, Progress &progress, Points &out)>;

struct MethodCall {
    const char *name;  // for messages
    bool fix_boundary; // open-boundary vertices stay
    int threads;       // the method's "threads" parameter (0 = one per processor)
    // The method's "max_deviation": no vertex ends farther than this from its input position
    // (model units; 0 = no limit).
    double max_deviation;
    MethodRun run;
};

// Denoises mesh.positions with the method, its parallel loops on one thread team for the call
// (core/parallel.hpp). weights: empty, or one per vertex in [0, 1] (mdn_mesh_set_vertex_weights):
// a vertex of weight 0 is held fixed inside the method (its neighbours adapt to it) and keeps
// its coordinates bit for bit; one of weight w in (0, 1) moves w times the method's
// displacement; weight 1 is free, so all ones is bit-identical to none. Then, with a
// max_deviation, every vertex farther than it from its input position is moved back onto that
// distance, its move along the normal kept first, until the distance computed in double is at
// most the limit (core/deviation_limit.hpp). All or nothing: on
// any error (cancellation included) the positions are unchanged.
void denoise(Mesh &mesh, const MethodCall &method, const std::vector<double> &weights,
             Progress &progress);

// The noise of mesh.positions in the mesh's units (geometry/noise_estimate.hpp), measured in
// normalised coordinates like a denoise, so any finite scale works; 0 when the used vertices
// coincide. Uses one thread per processor.
double measure_noise(const Mesh &mesh);

} // namespace mdn
