#include "geometry/laplacian.hpp"

#include "core/parallel.hpp"
#include "kernels/kernels.hpp"

#include <algorithm>

namespace mdn {
namespace {

// Index into vertex_neighbours.items of the edge (v, w); the lists are sorted.
int neighbour_slot(const Adjacency &nb, int v, int w) {
    const auto first = nb.items.begin() + nb.begin(v), last = nb.items.begin() + nb.end(v);
    return static_cast<int>(std::lower_bound(first, last, w) - nb.items.begin());
}

int corner_of(const Triangle &t, int v) { return t[0] == v ? 0 : t[1] == v ? 1 : 2; }

} // namespace

void edge_weights(const Mesh &mesh, const Points &positions, EdgeWeights kind, int threads,
                  Eigen::VectorXd &weights) {
    const Adjacency &nb = mesh.topology.vertex_neighbours;
    const bool uniform = kind == EdgeWeights::Uniform;
    FaceGradients g;
    if (!uniform) compute_face_gradients(mesh, positions, threads, g);
    resize_for_fill(weights, static_cast<Eigen::Index>(nb.items.size()), Eigen::Index{1});
    const Adjacency &vf = mesh.topology.vertex_faces;
    const int n = mesh.vertex_count();
    parallel_for(threads, n, [&](int v) {
        for (int s = nb.begin(v); s < nb.end(v); ++s)
            weights[s] = uniform ? 1.0 : 0.0;
        if (uniform) return;
        for (int s = vf.begin(v); s < vf.end(v); ++s) {
            const int t = vf.items[s];
            const Triangle &tri = mesh.triangles[t];
            const int k = corner_of(tri, v);
            for (int o : {(k + 1) % 3, (k + 2) % 3})
                weights[neighbour_slot(nb, v, tri[o])] -=
                    g.areas[t] * g.gradients[t].col(k).dot(g.gradients[t].col(o));
        }
    });
}

void umbrella_step(const Mesh &mesh, const Points &p, const Eigen::VectorXd *weights, double step,
                   const VertexMask &fixed, int threads, Points &out) {
    const Adjacency &nb = mesh.topology.vertex_neighbours;
    const int n = mesh.vertex_count();
    resize_for_fill(out, n, 3);
    // Blocks of vertices for the kernel (kernels/kernels.hpp), small enough for the loop's
    // checkpoints (progress, cancellation) to come often.
    constexpr int kBlock = 1024;
    const kernels::Kernels &kernel = kernels::kernels();
    const unsigned char *held = fixed.empty() ? nullptr : fixed.data();
    parallel_for(threads, (n + kBlock - 1) / kBlock, [&](int b) {
        kernel.umbrella_step(nb.offsets.data(), nb.items.data(),
                             weights ? weights->data() : nullptr, held, p.data(), step, b * kBlock,
                             std::min(n, (b + 1) * kBlock), out.data());
    });
}

} // namespace mdn
