#include "methods/normal_offset_filter.hpp"

#include "geometry/face_gradients.hpp"

namespace mdn {

void vertex_normals(const Mesh &mesh, const Points &positions, int threads,
                    std::vector<Vec3> &out) {
    const Adjacency &vf = mesh.topology.vertex_faces;
    out.resize(mesh.vertex_count());
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int v = 0; v < mesh.vertex_count(); ++v) {
        Vec3 sum = Vec3::Zero();
        for (int s = vf.begin(v); s < vf.end(v); ++s) {
            const Triangle &t = mesh.triangles[vf.items[s]];
            sum += (point(positions, t[1]) - point(positions, t[0]))
                       .cross(point(positions, t[2]) - point(positions, t[0]));
        }
        const double norm = sum.norm();
        out[v] = norm > 0.0 ? Vec3(sum / norm) : Vec3::Zero();
    }
}

} // namespace mdn
