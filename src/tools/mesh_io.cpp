// Mesh files through OpenMesh. Vertex order is kept as in the file (OBJ, OFF, PLY), so results
// can be compared vertex by vertex with a reference; STL has no shared vertices and OpenMesh
// merges coincident corners on reading.
#include "tools/mesh_data.hpp"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <stdexcept>

namespace mdn::tools {
namespace {

struct DoubleTraits : public OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
};
using FileMesh = OpenMesh::PolyMesh_ArrayKernelT<DoubleTraits>;

} // namespace

MeshData read_mesh(const std::string &path) {
    FileMesh file;
    OpenMesh::IO::Options options;
    if (!OpenMesh::IO::read_mesh(file, path, options))
        throw std::runtime_error("cannot read mesh file '" + path + "'");
    MeshData data;
    data.xyz.reserve(3 * file.n_vertices());
    for (const auto v : file.vertices()) {
        const auto &p = file.point(v);
        data.xyz.insert(data.xyz.end(), {p[0], p[1], p[2]});
    }
    for (const auto f : file.faces()) {
        // Polygons become triangle fans around their first corner.
        std::vector<std::uint32_t> corners;
        for (const auto v : file.fv_range(f))
            corners.push_back(static_cast<std::uint32_t>(v.idx()));
        for (std::size_t k = 1; k + 1 < corners.size(); ++k)
            data.triangles.insert(data.triangles.end(), {corners[0], corners[k], corners[k + 1]});
    }
    if (data.triangles.empty()) throw std::runtime_error("mesh file '" + path + "' has no faces");
    return data;
}

void write_mesh(const std::string &path, const MeshData &data) {
    FileMesh file;
    std::vector<FileMesh::VertexHandle> handles;
    handles.reserve(data.vertex_count());
    for (std::size_t v = 0; v < data.vertex_count(); ++v)
        handles.push_back(
            file.add_vertex({data.xyz[3 * v], data.xyz[3 * v + 1], data.xyz[3 * v + 2]}));
    std::size_t skipped = 0;
    for (std::size_t t = 0; t < data.triangle_count(); ++t) {
        const auto face =
            file.add_face(handles[data.triangles[3 * t]], handles[data.triangles[3 * t + 1]],
                          handles[data.triangles[3 * t + 2]]);
        skipped += !face.is_valid();
    }
    if (skipped > 0)
        throw std::runtime_error(
            "cannot write '" + path + "': " + std::to_string(skipped) +
            " non-manifold triangles do not fit OpenMesh's half-edge structure");
    OpenMesh::IO::Options options;
    const bool stl = path.size() >= 4 && path.compare(path.size() - 4, 4, ".stl") == 0;
    if (stl) options += OpenMesh::IO::Options::Binary;
    if (!OpenMesh::IO::write_mesh(file, path, options, 17))
        throw std::runtime_error("cannot write mesh file '" + path + "'");
}

} // namespace mdn::tools
