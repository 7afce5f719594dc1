// Plain vertex/triangle arrays as the tools and tests hand them to the C API, and the helpers
// around them: file I/O, shapes generated in code, noise, comparison metrics. Outside the
// library: it uses no internal header, so the tools exercise the library as callers do.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mdn::tools {

struct MeshData {
    std::vector<double> xyz;              // 3 per vertex
    std::vector<std::uint32_t> triangles; // 3 per triangle

    std::size_t vertex_count() const { return xyz.size() / 3; }
    std::size_t triangle_count() const { return triangles.size() / 3; }
};

// Whether each vertex is used by a triangle (indices must be in range).
std::vector<bool> used_vertices(const MeshData &data);
// Mean length of the edges, each undirected edge once; 0 without edges.
double mean_edge_length(const MeshData &data);
// The area-weighted unit normal of every vertex, 3 per vertex (zero where no face has area).
std::vector<double> vertex_normals(const MeshData &data);
// Per vertex, its signed displacement from input to result along input's vertex normal (the
// deviation map's value: positive outwards); the two share their vertices and triangles.
std::vector<double> signed_deviation(const MeshData &input, const MeshData &result);
// The deviation map's colour of a signed deviation on the symmetric diverging scale of half
// range `range`: white at 0, to pure red (255, 0, 0) at +range and pure blue (0, 0, 255) at
// -range, linearly (values beyond the range clamp).
std::array<std::uint8_t, 3> deviation_colour(double deviation, double range);
// Diagonal of the bounding box of the used vertices.
double bounding_box_diagonal(const MeshData &data);
// Signed enclosed volume, sum of p0 . (p1 x p2) / 6 (closed, consistently oriented meshes).
double signed_volume(const MeshData &data);

// ---- files: OBJ, OFF, PLY, STL by extension (case-insensitive) with strict readers of our
// own, other formats through OpenMesh (mesh_io.cpp); throws std::runtime_error naming the file
// and line or element. Writing replaces the target only once the new file is complete. ----
// One scalar property of a PLY vertex element (confidence, quality, colours, texture
// coordinates), every value exact in a double, written back in its own type.
struct VertexProperty {
    std::string name, type; // type as the header spells it ("uchar", "float", ...)
    std::vector<double> values;
};
// What a file held besides the mesh, so a denoise can write it back (issue #14): the mesh's
// per-vertex data travel with it; per-vertex normals are recomputed from the new positions.
struct FileInfo {
    std::string format;  // the extension it was read as
    bool binary = false; // a binary PLY or STL
    // PLY: the vertex element's properties other than x, y, z, in file order (nx, ny, nz
    // among them when present: rewritten as the new normals).
    std::vector<VertexProperty> vertex_properties;
    // OBJ and OFF: what each vertex line holds after x y z (and after the normal, for OFF),
    // verbatim: OBJ's vertex colours, OFF's colours and texture coordinates. Empty when none.
    std::vector<std::string> vertex_extras;
    bool vertex_normals = false; // OBJ vn / OFF N / PLY nx ny nz: recomputed when written
    std::string off_keyword;     // OFF: the header keyword (OFF, COFF, NOFF, STCNOFF, ...)
    // OBJ: the vt lines verbatim, the vt of each triangle corner (-1: none), and every line
    // that is not v, vt, vn or f (mtllib, usemtl, o, g, s, comments) with the number of
    // triangles before it, so materials and groups come back where they were.
    std::vector<std::string> texture_lines;
    std::vector<int> corner_texcoords;
    std::vector<std::pair<std::size_t, std::string>> other_lines;
    // PLY: the comment and obj_info lines of the header, verbatim, and the type of x, y, z
    // ("float" when the file had them in float: written back so; else "double").
    std::vector<std::string> comments;
    std::string coordinate_type = "double";
    // What was read but cannot be written back (face properties, face colours).
    std::vector<std::string> dropped;

    const VertexProperty *property(const std::string &name) const;
};
MeshData read_mesh(const std::string &path, FileInfo *info = nullptr);
// binary: PLY as binary little-endian (doubles), STL as binary (floats, the format's) or as
// text (shortest exact decimals); none = the format's default (STL binary, the rest text).
// OFF and OBJ are text only. attributes: what the mesh's file held (read_mesh's FileInfo),
// written back when the formats match and the vertex count is the same.
void write_mesh(const std::string &path, const MeshData &data,
                std::optional<bool> binary = std::nullopt, const FileInfo *attributes = nullptr);
// The same for the formats of mesh_formats.cpp only (no OpenMesh: libmeshdenoise-io); another
// extension throws.
MeshData read_own_mesh(const std::string &path, FileInfo *info = nullptr);
void write_own_mesh(const std::string &path, const MeshData &data,
                    std::optional<bool> binary = std::nullopt,
                    const FileInfo *attributes = nullptr);
// Why a file could not be written into path's directory ("" when it can be tried).
std::string cannot_write_directory(const std::string &path);
// Why write_mesh(path) would fail before any data is there (an extension no writer knows, a
// directory that does not exist or cannot be written); empty when it can be tried.
std::string cannot_write_mesh(const std::string &path);
// The formats with readers of our own (mesh_formats.cpp): "off", "obj", "ply", "stl".
bool has_own_format(const std::string &extension);
// A file's bytes as a mesh (name is used in messages), and a mesh as a file's bytes.
MeshData parse_mesh(const std::string &text, const std::string &extension, const std::string &name,
                    FileInfo *info = nullptr);
std::string format_mesh(const MeshData &data, const std::string &extension, bool binary,
                        const FileInfo *attributes = nullptr);
// What write_mesh(path, data, ..., &attributes) leaves out of them for a path with that
// extension, in words for a note ("" when it writes them all: same format, same counts).
std::string attributes_left_out(const std::string &extension, const MeshData &data,
                                const FileInfo &attributes);
// The lower-case extension of path, without the dot ("" for none).
std::string lower_extension(const std::string &path);
// Whether extension has a binary form (PLY, STL).
bool has_binary_form(const std::string &extension);

// ---- shapes generated in code ----
// Subdivided icosahedron on a sphere: 10 * 4^level + 2 vertices.
MeshData icosphere(int level, double radius);
// Latitude-longitude sphere: the two poles and rings - 1 rings of segments vertices (thin
// triangles at the poles, as CAD exports and parametric surfaces have).
MeshData uv_sphere(int rings, int segments, double radius);
// Torus around z, major radius R, minor radius r, nu x nv quads split in two.
MeshData torus(double major_radius, double minor_radius, int nu, int nv);
// Closed box [-h, h]^3 (h = size / 2) with each face an n x n grid: sharp 90 degree edges.
MeshData box(int n, double size);
// Open flat square [0, size]^2 at z = 0, an n x n grid: a patch with a boundary.
MeshData grid_patch(int n, double size);

// The CLI's --generate shapes by name: box (box(24, 1)), sphere (icosphere(4, 1)), torus
// (torus(1, 0.35, 96, 36)), uvsphere (uv_sphere(48, 96, 1)); none for another name.
std::optional<MeshData> generated_shape(const std::string &name);

// Splits every triangle into four at its edge midpoints (shared edges get one midpoint):
// 4x the triangles, about 4x the vertices, the same surface.
void subdivide_midpoints(MeshData &data);

// ---- noise: Gaussian, sigma = level x mean edge length, on vertices that triangles use;
// deterministic for a seed (own Box-Muller over mt19937_64, portable across libstdc++).
// Isotropic: sigma per coordinate. Normal: one N(0, sigma^2) offset along each vertex's
// area-weighted normal (depth noise). Scanner: what a structured-light or laser scan merged
// from six views shows: each vertex seen by the view (along a random frame's six axis
// directions) that faces it most, its noise along that view's direction with sigma / max(cos,
// 0.5) (grazing views are noisier), each view shifted by its own registration error (0.3 sigma
// along its direction: steps where views meet), and one vertex in 500 an outlier (5 sigma).
enum class NoiseDirection { Isotropic, Normal, Scanner };
void add_gaussian_noise(MeshData &data, double level, std::uint64_t seed,
                        NoiseDirection direction = NoiseDirection::Isotropic);

// ---- metrics against a reference with the same connectivity ----
struct Comparison {
    double volume_ratio;          // volume(result) / volume(reference)
    double mean_vertex_distance;  // mean |r_i - p_i|
    double max_vertex_distance;   // max |r_i - p_i|
    double bbox_diagonal;         // of the reference
    double mean_normal_error_deg; // mean angle between face normals, degrees
};
// Throws std::runtime_error when the two meshes do not share their triangles (then vertex i of
// one is not vertex i of the other, and none of these metrics means anything).
Comparison compare(const MeshData &reference, const MeshData &result);

} // namespace mdn::tools
