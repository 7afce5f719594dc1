// Mesh files by extension (case-insensitive): OBJ, OFF, PLY and STL through the strict readers
// and writers of mesh_formats.cpp, every other format OpenMesh knows (e.g. its own .om) through
// OpenMesh. Writing goes to a temporary file renamed over the target, so a failed write leaves
// an existing file untouched.
#include "tools/mesh_data.hpp"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <sys/stat.h>
#include <unistd.h>

namespace mdn::tools {
namespace {

struct DoubleTraits : public OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
};
using FileMesh = OpenMesh::PolyMesh_ArrayKernelT<DoubleTraits>;

std::string read_file(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open mesh file '" + path + "'");
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw std::runtime_error("cannot read mesh file '" + path + "'");
    return bytes;
}

// Writes bytes to a temporary file beside path, then renames it over path.
void replace_file(const std::string &path, const std::string &bytes) {
    std::string temporary = path + ".XXXXXX";
    const int fd = mkstemp(temporary.data());
    if (fd < 0) throw std::runtime_error("cannot write mesh file '" + path + "'");
    // mkstemp creates the file 0600: give it the mode the target has, or the umask's default.
    struct stat existing;
    mode_t mode = 0;
    if (::stat(path.c_str(), &existing) == 0) {
        mode = existing.st_mode & 07777;
    } else {
        const mode_t mask = ::umask(0);
        ::umask(mask);
        mode = 0666 & ~mask;
    }
    ::fchmod(fd, mode);
    std::size_t written = 0;
    while (written < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
        if (n <= 0) break;
        written += static_cast<std::size_t>(n);
    }
    const bool ok = written == bytes.size() && ::fsync(fd) == 0;
    ::close(fd);
    if (!ok || std::rename(temporary.c_str(), path.c_str()) != 0) {
        std::remove(temporary.c_str());
        throw std::runtime_error("cannot write mesh file '" + path + "'");
    }
}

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

std::string lower_extension(const std::string &path) {
    const std::size_t dot = path.find_last_of('.');
    const std::size_t slash = path.find_last_of('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

MeshData read_mesh(const std::string &path, FileInfo *info) {
    const std::string ext = lower_extension(path);
    if (info) *info = FileInfo();
    const MeshData data = has_own_format(ext) ? parse_mesh(read_file(path), ext, path, info)
                                              : read_with_openmesh(path);
    if (data.triangles.empty()) throw std::runtime_error("mesh file '" + path + "' has no faces");
    return data;
}

std::string cannot_write_mesh(const std::string &path) {
    const std::string ext = lower_extension(path);
    if (!has_own_format(ext) && !OpenMesh::IO::IOManager().can_write(ext))
        return "cannot write '" + path + "': unknown mesh format '." + ext +
               "' (use .off, .obj, .ply, .stl or another format OpenMesh writes)";
    const std::size_t slash = path.find_last_of('/');
    const std::string directory = slash == std::string::npos ? "." : path.substr(0, slash + 1);
    if (::access(directory.c_str(), W_OK) != 0)
        return "cannot write '" + path + "': directory '" + directory +
               "' does not exist or is not writable";
    return "";
}

void write_mesh(const std::string &path, const MeshData &data, std::optional<bool> binary,
                const FileInfo *attributes) {
    const std::string ext = lower_extension(path);
    if (has_own_format(ext))
        replace_file(path, format_mesh(data, ext, binary.value_or(ext == "stl"), attributes));
    else
        write_with_openmesh(path, data);
}

} // namespace mdn::tools
