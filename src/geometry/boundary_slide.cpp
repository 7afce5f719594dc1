#include "geometry/boundary_slide.hpp"

#include "geometry/measures.hpp"

namespace mdn {

BoundarySlide::BoundarySlide(const Mesh &mesh, const VertexMask &fixed) : mesh_(mesh) {
    const Adjacency &vf = mesh.topology.vertex_faces, &nb = mesh.topology.vertex_neighbours;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
        if (fixed[v] || !mesh.topology.is(v, kVertexBoundary)) continue;
        int ends[2], found = 0;
        for (int s = nb.begin(v); s < nb.end(v); ++s) {
            const int u = nb.items[s];
            int shared = 0;
            for (int f = vf.begin(v); f < vf.end(v); ++f) {
                const Triangle &t = mesh.triangles[vf.items[f]];
                shared += t[0] == u || t[1] == u || t[2] == u;
            }
            if (shared == 1 && found < 2)
                ends[found++] = u;
            else if (shared == 1)
                found = 3;
        }
        if (found == 2) vertices_.push_back({v, ends[0], ends[1]});
    }
}

void BoundarySlide::apply(const Points &reference, Points &current) const {
    for (const BoundaryVertex &b : vertices_) {
        const Vec3 tangent = point(current, b.next) - point(current, b.previous);
        const Vec3 across = fan_area_vector(mesh_, current, b.vertex).cross(tangent);
        if (!(across.squaredNorm() > 0.0)) continue;
        const Vec3 unit = across.normalized();
        const Vec3 move = point(current, b.vertex) - point(reference, b.vertex);
        current.row(b.vertex) -= (move.dot(unit) * unit).transpose();
    }
}

} // namespace mdn
