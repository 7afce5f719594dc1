// The step bilateral mesh denoising (Fleishman et al. 2003) and similarity-weighted vertex
// averaging (Yoshizawa et al. 2006) share: each vertex v moves along its normal n by the
// weighted mean of its neighbours' offsets h = <n, q - v>, over the vertices q reached through
// the mesh within a radius of v. The methods differ only in the weight.
#pragma once

#include "core/fault_injection.hpp"
#include "core/mesh.hpp"
#include "core/parallel.hpp"
#include "core/progress.hpp"
#include "geometry/measures.hpp"
#include "geometry/neighbourhood.hpp"

#include <cstdint>
#include <vector>

namespace mdn {

// One step. weight(v, q, distance2, offset) returns the weight of neighbour q; q = v (offset 0)
// comes first, so a method decides whether the vertex's own position damps the move. Fixed vertices
// and vertices with a zero normal or no weighted neighbour stay. Parallel over vertices in chunks
// with progress reports between them; deterministic.
template <class Weight>
void normal_offset_step(const Mesh &mesh, const Points &p, const Vec3Array &normals,
                        const VertexMask &fixed, double radius, int most, int threads,
                        Progress &progress, const char *stage, Weight &&weight, Points &out) {
    const int n = mesh.vertex_count();
    out = p;
    std::vector<NeighbourhoodWalker> walkers(threads, NeighbourhoodWalker(mesh));
    std::vector<FillVector<int>> found(threads);
    for_chunks(
        n, 8192,
        [&](int first, int last) {
            parallel_for(
                threads, last - first,
                [&](int offset_in_chunk) {
                    const int v = first + offset_in_chunk;
                    if (fixed[v] || normals[v].squaredNorm() == 0.0) return;
                    MDN_FAULT_POINT();
                    FillVector<int> &near = found[thread_index()];
                    walkers[thread_index()].vertices_within(v, p, radius, most, near);
                    const Vec3 pv = point(p, v), nv = normals[v];
                    double sum = 0.0, total = 0.0;
                    for (std::size_t i = 0; i < near.size(); ++i) {
                        const Vec3 d = point(p, near[i]) - pv;
                        const double offset = nv.dot(d);
                        const double w = weight(v, near[i], d.squaredNorm(), offset);
                        sum += w * offset;
                        total += w;
                    }
                    if (total > 0.0) out.row(v) = (pv + nv * (sum / total)).transpose();
                },
                128);
        },
        [&](double done) { progress.report(done, stage); });
}

} // namespace mdn
