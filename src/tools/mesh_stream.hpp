// Mesh files streamed in passes of bounded memory, for meshes larger than a process should
// hold (tiles through files, issue #32): PLY (binary either endian, or ASCII) and OFF.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace mdn::tools {

struct StreamCounts {
    std::uint64_t vertices = 0, triangles = 0;
};

// Writes the vertices of the mesh file at path to positions_path (3 doubles each, the
// machine's byte order) and its triangles to triangles_path (3 uint32 each), polygons fanned,
// as the whole-file readers read them (the same checks and messages). Throws
// std::runtime_error.
StreamCounts spill_mesh(const std::string &path, const std::string &positions_path,
                        const std::string &triangles_path);

// Gives the next vertices' new positions (3 each) and unit normals (3 each) into the buffers,
// up to capacity of them; returns how many.
using VertexSource = std::function<std::size_t(double *xyz, double *normals, std::size_t capacity)>;

// Writes out_path as path with new vertex positions from next (in the file's vertex order) and,
// where the file has vertex normals (PLY nx ny nz, OFF's N), the new normals; everything else
// byte for byte (every other vertex property and element, comments, faces). Coordinates keep
// their type (PLY float stays float); text as the shortest decimal that reads back the same.
// out_path is replaced only once complete. Throws std::runtime_error.
void rewrite_vertices(const std::string &path, const std::string &out_path,
                      const VertexSource &next);

} // namespace mdn::tools
