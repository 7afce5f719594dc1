// Mesh files by extension (case-insensitive): OBJ, OFF, PLY and STL through the strict readers
// and writers of mesh_formats.cpp (mesh_files.cpp), every other format OpenMesh knows (e.g. its
// own .om) through OpenMesh.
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

MeshData read_with_openmesh(const std::string &path) {
    FileMesh file;
    OpenMesh::IO::Options options;
    if (!OpenMesh::IO::read_mesh(file, path, options))
        throw std::runtime_error("cannot read mesh file '" + path + "'");
    MeshData data;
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
    return data;
}

void write_with_openmesh(const std::string &path, const MeshData &data) {
    FileMesh file;
    std::vector<FileMesh::VertexHandle> handles;
    for (std::size_t v = 0; v < data.vertex_count(); ++v)
        handles.push_back(
            file.add_vertex({data.xyz[3 * v], data.xyz[3 * v + 1], data.xyz[3 * v + 2]}));
    for (std::size_t t = 0; t < data.triangle_count(); ++t)
        if (!file.add_face(handles[data.triangles[3 * t]], handles[data.triangles[3 * t + 1]],
                           handles[data.triangles[3 * t + 2]])
                 .is_valid())
            throw std::runtime_error("cannot write '" + path +
                                     "': non-manifold triangles do not fit this format's "
                                     "writer (use OFF, PLY, OBJ or STL)");
    if (!OpenMesh::IO::write_mesh(file, path, OpenMesh::IO::Options(), 17))
        throw std::runtime_error("cannot write mesh file '" + path + "'");
}

} // namespace

MeshData read_mesh(const std::string &path, FileInfo *info) {
    if (has_own_format(lower_extension(path))) return read_own_mesh(path, info);
    if (info) *info = FileInfo();
    const MeshData data = read_with_openmesh(path);
    if (data.triangles.empty()) throw std::runtime_error("mesh file '" + path + "' has no faces");
    return data;
}

std::string cannot_write_mesh(const std::string &path) {
    const std::string ext = lower_extension(path);
    if (!has_own_format(ext) && !OpenMesh::IO::IOManager().can_write(ext))
        return "cannot write '" + path + "': unknown mesh format '." + ext +
               "' (use .off, .obj, .ply, .stl or another format OpenMesh writes)";
    return cannot_write_directory(path);
}

void write_mesh(const std::string &path, const MeshData &data, std::optional<bool> binary,
                const FileInfo *attributes) {
    if (has_own_format(lower_extension(path)))
        write_own_mesh(path, data, binary, attributes);
    else
        write_with_openmesh(path, data);
}

} // namespace mdn::tools
