// Similarity-weighted vertex averaging in the manner of Yoshizawa, Belyaev and Seidel,
// "Smoothing by example: mesh denoising by averaging with similarity-based weights" (SMI 2006):
// each vertex moves along its normal by the non-local-means average of its neighbours' normal
// offsets, the weight of neighbour q being
//     exp(-|q - v|^2 / 2 sigma_d^2) * exp(-||P_v - P_q||^2 / h_v^2),
// a spatial Gaussian times the similarity of the two vertices' patches. The patches are the
// gradient method's (geometry/patch_descriptor.hpp: bicubic B-spline height patches over the
// 2-ring, canonical orientation), and h_v = h_scale x the spread of edge lengths at v as there,
// so that comparing the two methods isolates what the gradient domain and the Poisson solve add.
// Neighbours: vertices reached through the mesh within support x sigma_d, the vertex itself
// included (weight 1, as the centre pixel in non-local means), so that a vertex unlike all its
// neighbours stays where it is. Yoshizawa's own kernels
// (local RBF approximations) and eta parameters are not reproduced; sigma_d is a multiple of the
// mean edge length measured once on the input.
#include "methods/vertex_nlm.hpp"

#include "core/deviation_limit.hpp"
#include "core/parallel.hpp"

#include "geometry/measures.hpp"
#include "geometry/neighbourhood.hpp"
#include "geometry/patch_descriptor.hpp"
#include "methods/normal_offset_filter.hpp"

#include <cmath>

namespace mdn::vertex_nlm {
namespace {

// The patch frame: the mean of the vertex normals over the 1-ring, less noisy than the vertex's
// own (a tilted frame adds a height ramp to the patch larger than the noise).
void frame_normals(const Mesh &mesh, const Vec3Array &normals, int threads, Vec3Array &out) {
    const Adjacency &nb = mesh.topology.vertex_neighbours;
    out.resize(normals.size());
    parallel_for(threads, mesh.vertex_count(), [&](int v) {
        Vec3 sum = normals[v];
        for (int s = nb.begin(v); s < nb.end(v); ++s)
            sum += normals[nb.items[s]];
        const double norm = sum.norm();
        out[v] = norm > 0.0 ? Vec3(sum / norm) : normals[v];
    });
}

} // namespace

void run(const Mesh &mesh, const Points &input, const VertexMask &fixed, const Options &options,
         Progress &progress, Points &out) {
    const int iterations = options.iterations, samples = options.patch_samples;
    const int threads = resolve_threads(options.threads);
    const double edge = mean_edge_length(mesh, input);
    const double sigma_d = options.sigma_d * edge, h_scale = options.h_scale;
    const double spatial = -0.5 / (sigma_d * sigma_d);
    const PatchDescriptor descriptor(samples, options.patch_radius * edge);
    PatchTable patches(samples, options.patch_sigma, mesh.vertex_count());
    patches.set_unit(edge); // distances in edge^2, and h below too
    std::vector<NeighbourhoodWalker> walkers(threads, NeighbourhoodWalker(mesh));
    std::vector<std::vector<int>> rings(threads);
    std::vector<std::vector<double>> heights(threads, std::vector<double>(descriptor.size()));

    Points current = input, next;
    Vec3Array normals, frames;
    Vec3Array moments;
    std::vector<double> inverse_h2(mesh.vertex_count());
    for (int it = 0; it < iterations; ++it) {
        const double begin = static_cast<double>(it) / iterations, span = 1.0 / iterations;
        vertex_normals(mesh, current, threads, normals);
        frame_normals(mesh, normals, threads, frames);
        edge_length_moments(mesh, current, threads, moments);
        progress.enter(begin, begin + 0.4 * span);
        for_chunks(
            mesh.vertex_count(), 8192,
            [&](int first, int last) {
                parallel_for(
                    threads, last - first,
                    [&](int i) {
                        const int v = first + i;
                        MDN_FAULT_POINT();
                        const int k = thread_index();
                        walkers[k].vertex_rings(v, 2, rings[k]);
                        descriptor.describe(point(current, v), frames[v], current, rings[k],
                                            heights[k].data());
                        patches.store(v, heights[k].data());
                        const double h =
                            h_scale * edge_length_spread(moments[v], options.spread_floor * edge) /
                            edge;
                        inverse_h2[v] = 1.0 / (h * h);
                    },
                    128);
            },
            [&](double done) { progress.report(done, "descriptors"); });
        progress.enter(begin + 0.4 * span, begin + span);
        normal_offset_step(
            mesh, current, normals, fixed, options.support * sigma_d,
            most_vertices_within(options.support * options.sigma_d), threads, progress, "filter",
            [&](int v, int q, double distance2, double) {
                return std::exp(spatial * distance2 - patches.distance2(v, q) * inverse_h2[v]);
            },
            next);
        limit_deviation(mesh, input, options.trust_radius, threads, next);
        current.swap(next);
    }
    out.swap(current);
}

} // namespace mdn::vertex_nlm
