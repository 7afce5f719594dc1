// Mesh files in the formats of mesh_formats.cpp (OBJ, OFF, PLY, STL), without OpenMesh: what
// libmeshdenoise-io (src/io) and the tools share. Writing goes to a temporary file renamed over
// the target, so a failed write leaves an existing file untouched.
#include "tools/mesh_data.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <sys/stat.h>
#include <unistd.h>

namespace mdn::tools {
namespace {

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

MeshData read_own_mesh(const std::string &path, FileInfo *info) {
    const std::string ext = lower_extension(path);
    if (!has_own_format(ext))
        throw std::runtime_error("cannot read '" + path + "': unknown mesh format '." + ext +
                                 "' (use .off, .obj, .ply or .stl)");
    const MeshData data = parse_mesh(read_file(path), ext, path, info);
    if (data.triangles.empty()) throw std::runtime_error("mesh file '" + path + "' has no faces");
    return data;
}

std::string cannot_write_directory(const std::string &path) {
    const std::size_t slash = path.find_last_of('/');
    const std::string directory = slash == std::string::npos ? "." : path.substr(0, slash + 1);
    if (::access(directory.c_str(), W_OK) != 0)
        return "cannot write '" + path + "': directory '" + directory +
               "' does not exist or is not writable";
    return "";
}

void write_own_mesh(const std::string &path, const MeshData &data, std::optional<bool> binary,
                    const FileInfo *attributes) {
    const std::string ext = lower_extension(path);
    if (!has_own_format(ext))
        throw std::runtime_error("cannot write '" + path + "': unknown mesh format '." + ext +
                                 "' (use .off, .obj, .ply or .stl)");
    replace_file(path, format_mesh(data, ext, binary.value_or(ext == "stl"), attributes));
}

} // namespace mdn::tools
