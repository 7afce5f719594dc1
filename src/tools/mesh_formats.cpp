// The mesh file formats the tools read and write with code of their own: OBJ, OFF, PLY (ASCII
// and binary) and STL. Strict, because OpenMesh's readers could not be made safe for hostile
// input (issue #13: a PLY header without end_header or a face count of 2^31 made them hang or
// allocate gigabytes; out-of-range indices and truncated face lists were dropped silently) and
// cannot hold non-manifold meshes. Every count is checked against what the rest of the file can
// hold before anything is allocated, every index and coordinate is checked, and an error names
// the file, line (or element) and problem. Vertex order and indices are kept exactly as in the
// file; STL, which has no shared vertices, merges corners with identical coordinates. No
// OpenMesh here, so the fuzz targets (tests/fuzz/fuzz_read.cpp) build this file alone.
#include "tools/file_formats.hpp"
#include "tools/mesh_data.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string_view>

namespace mdn::tools {

void fail(const std::string &path, const std::string &where, const std::string &what) {
    throw std::runtime_error(path + ":" + where + ": " + what);
}

void split_tokens(std::string_view line, std::vector<std::string_view> &tokens) {
    tokens.clear();
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])))
            ++i;
        if (i >= line.size() || line[i] == '#') break;
        std::size_t j = i;
        while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j])))
            ++j;
        tokens.push_back(line.substr(i, j - i));
        i = j;
    }
}

bool parse_real(std::string_view t, double &value) {
    const char *begin = t.data() + (!t.empty() && t[0] == '+');
    const auto [end, error] = std::from_chars(begin, t.data() + t.size(), value);
    return error == std::errc() && end == t.data() + t.size();
}

bool parse_integer(std::string_view t, long long &value) {
    const auto [end, error] = std::from_chars(t.data(), t.data() + t.size(), value);
    return error == std::errc() && end == t.data() + t.size();
}

namespace {

// Whitespace-separated tokens of a text file, line by line; '#' starts a comment.
class Lines {
public:
    Lines(const std::string &path, std::string_view text) : path_(path), text_(text) {}

    // The next line with a token; false at the end of the file.
    bool next() {
        while (position_ < text_.size()) {
            const std::size_t end = std::min(text_.find('\n', position_), text_.size());
            std::string_view line = text_.substr(position_, end - position_);
            line_ = line;
            position_ = end + 1;
            ++number_;
            split_tokens(line, tokens_);
            if (!tokens_.empty()) return true;
        }
        return false;
    }
    const std::vector<std::string_view> &tokens() const { return tokens_; }
    // The current line as the file has it (without its end of line).
    std::string_view line() const {
        return !line_.empty() && line_.back() == '\r' ? line_.substr(0, line_.size() - 1) : line_;
    }
    std::size_t remaining_bytes() const {
        return position_ < text_.size() ? text_.size() - position_ : 0;
    }
    [[noreturn]] void fail(const std::string &what) const {
        tools::fail(path_, "line " + std::to_string(number_), what);
    }
    void need(bool ok, const std::string &what) const {
        if (!ok) fail(what);
    }
    // The messages below are built only on failure: these run once per value of the file.
    double real(std::size_t k, const char *what) const {
        if (k >= tokens_.size()) fail(std::string("missing ") + what);
        double value = 0.0;
        const std::string_view t = tokens_[k];
        if (!parse_real(t, value))
            fail(std::string(what) + " '" + std::string(t) + "' is not a number");
        if (!std::isfinite(value))
            fail(std::string(what) + " '" + std::string(t) + "' is not finite");
        return value;
    }
    long long integer(std::size_t k, const char *what) const {
        if (k >= tokens_.size()) fail(std::string("missing ") + what);
        long long value = 0;
        const std::string_view t = tokens_[k];
        if (!parse_integer(t, value))
            fail(std::string(what) + " '" + std::string(t) + "' is not an integer");
        return value;
    }

private:
    const std::string &path_;
    std::string_view text_;
    std::size_t position_ = 0, number_ = 0;
    std::vector<std::string_view> tokens_;
    std::string_view line_;
};

// Tokens first..end of the current line as they stand in the file ("" when none).
std::string verbatim(const std::vector<std::string_view> &tokens, std::size_t first) {
    if (first >= tokens.size()) return "";
    const char *begin = tokens[first].data();
    return std::string(begin, tokens.back().data() + tokens.back().size() - begin);
}

// Keeps one vertex's extras, the list growing only once some vertex has any.
void keep_extras(FileInfo *info, std::size_t vertex, std::string extras) {
    if (!info || (extras.empty() && info->vertex_extras.empty())) return;
    info->vertex_extras.resize(vertex + 1);
    info->vertex_extras[vertex] = std::move(extras);
}

MeshData read_off(const std::string &path, const std::string &text, FileInfo *info) {
    Lines lines(path, text);
    lines.need(lines.next(), "empty file");
    const std::string_view magic = lines.tokens()[0];
    lines.need(magic.size() >= 3 && magic.substr(magic.size() - 3) == "OFF",
               "not an OFF file (no OFF header)");
    lines.need(magic.find('n') == std::string_view::npos &&
                   magic.find('4') == std::string_view::npos,
               "only 3D OFF is supported");
    // [ST][C][N]OFF: a vertex line is x y z, then the normal (N), colour (C), texture (ST).
    const bool normals = magic.find('N') != std::string_view::npos;
    if (info) {
        info->off_keyword = std::string(magic);
        info->vertex_normals = normals;
    }
    std::size_t counts_at = 1;
    if (lines.tokens().size() == 1) {
        lines.need(lines.next(), "missing vertex and face counts");
        counts_at = 0;
    }
    lines.need(!(lines.tokens().size() > counts_at &&
                 lines.tokens()[counts_at] == std::string_view("BINARY")),
               "binary OFF is not supported");
    const long long nv = lines.integer(counts_at, "vertex count");
    const long long nf = lines.integer(counts_at + 1, "face count");
    // Each vertex line takes at least 6 bytes ("0 0 0\n"), each face line 8 ("3 0 1 2\n").
    const long long room = static_cast<long long>(lines.remaining_bytes());
    lines.need(nv >= 0 && nv <= kMostElements && nv <= room / 6,
               "vertex count " + std::to_string(nv) + " is more than the file holds");
    lines.need(nf >= 0 && nf <= kMostElements && nf <= room / 8,
               "face count " + std::to_string(nf) + " is more than the file holds");
    MeshData data;
    data.xyz.reserve(3 * static_cast<std::size_t>(nv));
    for (long long v = 0; v < nv; ++v) {
        if (!lines.next())
            lines.fail("the file ends after " + std::to_string(v) + " of " + std::to_string(nv) +
                       " vertices");
        for (std::size_t k = 0; k < 3; ++k)
            data.xyz.push_back(lines.real(k, "coordinate"));
        keep_extras(info, static_cast<std::size_t>(v), verbatim(lines.tokens(), normals ? 6 : 3));
    }
    std::vector<long long> corners;
    bool face_colours = false;
    for (long long f = 0; f < nf; ++f) {
        if (!lines.next())
            lines.fail("the file ends after " + std::to_string(f) + " of " + std::to_string(nf) +
                       " faces");
        const long long k = read_off_face(lines, f, nv, corners, data.triangles);
        face_colours = face_colours || lines.tokens().size() > static_cast<std::size_t>(k) + 1;
    }
    if (info && face_colours) info->dropped.push_back("face colours");
    return data;
}

// A corner's number in a v/vt/vn list (1-based, negative relative to count), or -1 for none;
// failure(message) on a bad one (the message built only then).
template <class Failure>
long long obj_index(std::string_view token, long long count, const char *what, Failure &&failure) {
    if (token.empty()) return -1;
    long long index = 0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), index);
    if (error != std::errc() || end != token.data() + token.size())
        failure("face corner '" + std::string(token) + "' is not a " + what + " index");
    if (index == 0) failure(std::string(what) + " index 0 (OBJ counts from 1)");
    return index > 0 ? index - 1 : count + index;
}

MeshData read_obj(const std::string &path, const std::string &text, FileInfo *info) {
    Lines lines(path, text);
    MeshData data;
    std::vector<long long> corners, textures;
    long long texture_count = 0;
    auto failure = [&](const std::string &what) { lines.fail(what); };
    while (lines.next()) {
        const std::vector<std::string_view> &tokens = lines.tokens();
        const std::string_view kind = tokens[0];
        if (kind == "v") {
            for (std::size_t k = 1; k <= 3; ++k)
                data.xyz.push_back(lines.real(k, "coordinate"));
            keep_extras(info, data.vertex_count() - 1, verbatim(tokens, 4));
        } else if (kind == "vt") {
            ++texture_count;
            if (info) info->texture_lines.push_back(verbatim(tokens, 0));
        } else if (kind == "vn") {
            if (info) info->vertex_normals = true;
        } else if (kind == "f") {
            corners.clear();
            textures.clear();
            const long long count = static_cast<long long>(data.vertex_count());
            for (std::size_t k = 1; k < tokens.size(); ++k) {
                // v, v/vt, v//vn or v/vt/vn; negative is relative.
                const std::string_view t = tokens[k];
                const std::size_t slash = std::min(t.find('/'), t.size());
                const std::size_t second = std::min(t.find('/', slash + 1), t.size());
                if (slash == 0)
                    failure("face corner '" + std::string(t) + "' is not a vertex index");
                corners.push_back(obj_index(t.substr(0, slash), count, "vertex", failure));
                const std::string_view texture =
                    slash < t.size() ? t.substr(slash + 1, second - slash - 1) : "";
                const long long vt = obj_index(texture, texture_count, "texture", failure);
                if (!texture.empty() && (vt < 0 || vt >= texture_count))
                    failure("texture index " + std::string(texture) + " is outside the " +
                            std::to_string(texture_count) + " vt lines before it");
                textures.push_back(vt);
            }
            const std::size_t before = data.triangle_count();
            add_polygon(data.triangles, corners, count,
                        [&](const std::string &what) { lines.fail(what); });
            if (!info) continue;
            const bool any =
                std::any_of(textures.begin(), textures.end(), [](long long vt) { return vt >= 0; });
            if (!any && info->corner_texcoords.empty()) continue;
            info->corner_texcoords.resize(3 * before, -1);
            for (std::size_t k = 1; k + 1 < textures.size(); ++k) // the fan add_polygon made
                for (long long vt : {textures[0], textures[k], textures[k + 1]})
                    info->corner_texcoords.push_back(static_cast<int>(vt));
        } else if (info) {
            // mtllib, usemtl, o, g, s, l, ...: written back before the same triangle.
            info->other_lines.emplace_back(data.triangle_count(), verbatim(tokens, 0));
        }
    }
    if (info && !info->corner_texcoords.empty())
        info->corner_texcoords.resize(data.triangles.size(), -1);
    return data;
}

// ---- PLY ----

using ply::Element;
using ply::Property;
using ply::Scalar;
using ply::scalar_bytes;
using ply::scalar_of;

// Values of a binary PLY body, bounds-checked.
class BinaryReader {
public:
    BinaryReader(const std::string &path, std::string_view bytes, bool big_endian)
        : path_(path), bytes_(bytes), swap_(big_endian) {}
    // element i of e is being read (for the message only).
    double value(Scalar s, const Element &e, long long i) {
        const std::size_t n = scalar_bytes(s);
        if (position_ + n > bytes_.size())
            fail(path_, e.name + " " + std::to_string(i), "the file ends inside the binary data");
        const auto *raw = reinterpret_cast<const unsigned char *>(bytes_.data() + position_);
        position_ += n;
        return ply::decode(s, raw, swap_);
    }
    std::size_t remaining() const { return bytes_.size() - position_; }

private:
    const std::string &path_;
    std::string_view bytes_;
    bool swap_;
    std::size_t position_ = 0;
};

MeshData read_ply(const std::string &path, const std::string &text, FileInfo *info) {
    const ply::Header parsed = ply::parse_header(path, text);
    const std::string &format = parsed.format;
    const std::vector<Element> &elements = parsed.elements;
    const std::size_t body = parsed.body;
    if (info)
        info->comments.insert(info->comments.end(), parsed.comments.begin(), parsed.comments.end());
    const bool ascii = format == "ascii";
    if (info) info->binary = !ascii;
    if (!ascii && format != "binary_little_endian" && format != "binary_big_endian")
        fail(path, "header", "unknown format '" + format + "'");
    // What each element takes at least, so no count promises more than the file holds.
    const std::size_t room = text.size() - body;
    for (const Element &e : elements) {
        // An ASCII element is a line of its own even without properties.
        std::size_t least = ascii ? 1 : 0;
        for (const Property &p : e.properties)
            least += ascii ? 2 : scalar_bytes(p.list ? p.count : p.value);
        if (least > 0 && static_cast<unsigned long long>(e.count) > room / least)
            fail(path, "header",
                 "element " + e.name + " count " + std::to_string(e.count) +
                     " is more than the file holds");
    }

    MeshData data;
    long long vertex_count = -1;
    Lines lines(path, std::string_view(text).substr(body));
    BinaryReader binary(path, std::string_view(text).substr(body), format == "binary_big_endian");
    std::vector<long long> corners;
    std::vector<int> property_slot; // per vertex property: its FileInfo entry, or -1
    for (const Element &e : elements) {
        const bool vertices = e.name == "vertex", faces = e.name == "face";
        int xyz[3] = {-1, -1, -1}, indices = -1;
        for (std::size_t k = 0; k < e.properties.size(); ++k) {
            const Property &p = e.properties[k];
            if (vertices && !p.list && p.name.size() == 1 && p.name[0] >= 'x' && p.name[0] <= 'z')
                xyz[p.name[0] - 'x'] = static_cast<int>(k);
            if (faces && p.list && (p.name == "vertex_indices" || p.name == "vertex_index"))
                indices = static_cast<int>(k);
        }
        if (vertices) {
            if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)
                fail(path, "header", "element vertex has no x, y and z");
            // Coordinates are written back in their type when x, y and z share a float type.
            const std::string &x_type = e.properties[static_cast<std::size_t>(xyz[0])].type_name;
            Scalar coordinate{};
            if (info && scalar_of(x_type, coordinate) && coordinate == Scalar::Float32 &&
                e.properties[static_cast<std::size_t>(xyz[1])].type_name == x_type &&
                e.properties[static_cast<std::size_t>(xyz[2])].type_name == x_type)
                info->coordinate_type = x_type;
            vertex_count = e.count;
            data.xyz.resize(3 * static_cast<std::size_t>(e.count));
            if (info) {
                property_slot.assign(e.properties.size(), -1);
                for (std::size_t k = 0; k < e.properties.size(); ++k) {
                    const Property &p = e.properties[k];
                    if (p.list) {
                        info->dropped.push_back("vertex list property " + p.name);
                    } else if (!(p.name == "x" || p.name == "y" || p.name == "z")) {
                        property_slot[k] = static_cast<int>(info->vertex_properties.size());
                        info->vertex_properties.push_back(
                            {p.name, p.type_name,
                             std::vector<double>(static_cast<std::size_t>(e.count), 0.0)});
                        info->vertex_normals = info->vertex_normals || p.name == "nx";
                    }
                }
            }
        } else if (info && e.count > 0) {
            if (faces) {
                for (std::size_t k = 0; k < e.properties.size(); ++k)
                    if (static_cast<int>(k) != indices)
                        info->dropped.push_back("face property " + e.properties[k].name);
            } else {
                info->dropped.push_back("element " + e.name);
            }
        }
        if (faces && indices < 0) fail(path, "header", "element face has no vertex_indices");
        if (faces && vertex_count < 0) fail(path, "header", "faces come before the vertices");
        // A binary element without properties holds no bytes, whatever its count says.
        if (!ascii && e.properties.empty()) continue;
        for (long long i = 0; i < e.count; ++i) {
            // Built only for a message: this runs once per element of the file.
            auto where = [&] { return e.name + " " + std::to_string(i); };
            if (ascii && !lines.next()) fail(path, where(), "the file ends before this element");
            std::size_t token = 0;
            for (std::size_t k = 0; k < e.properties.size(); ++k) {
                const Property &p = e.properties[k];
                const bool wanted = static_cast<int>(k) == indices;
                long long items = 1;
                if (p.list) {
                    const double n = ascii ? static_cast<double>(lines.integer(token++, "count"))
                                           : binary.value(p.count, e, i);
                    const std::size_t least = ascii ? 1 : scalar_bytes(p.value);
                    const std::size_t left =
                        ascii ? lines.tokens().size() - token : binary.remaining() / least;
                    if (n < 0 || n > static_cast<double>(left))
                        fail(path, where(),
                             "list count " + std::to_string(n) + " is more than the file holds");
                    items = static_cast<long long>(n);
                    if (wanted) corners.clear();
                }
                for (long long j = 0; j < items; ++j) {
                    double value = 0.0;
                    if (ascii) {
                        // A float property's decimal denotes a float (what the writer's
                        // shortest float digits read back to).
                        value = p.value == Scalar::Float32 ? static_cast<double>(static_cast<float>(
                                                                 lines.real(token, "value")))
                                : p.value == Scalar::Float64
                                    ? lines.real(token, "value")
                                    : static_cast<double>(lines.integer(token, "value"));
                        ++token;
                    } else {
                        value = binary.value(p.value, e, i);
                    }
                    if (wanted) {
                        corners.push_back(value == std::floor(value) && std::abs(value) < 9e18
                                              ? static_cast<long long>(value)
                                              : -1);
                    }
                    bool coordinate = false;
                    for (int c = 0; c < 3; ++c)
                        if (vertices && static_cast<int>(k) == xyz[c]) {
                            if (!std::isfinite(value)) fail(path, where(), "coordinate not finite");
                            data.xyz[3 * static_cast<std::size_t>(i) + c] = value;
                            coordinate = true;
                        }
                    if (vertices && !coordinate && info && property_slot[k] >= 0)
                        info->vertex_properties[property_slot[k]]
                            .values[static_cast<std::size_t>(i)] = value;
                }
            }
            if (faces)
                add_polygon(data.triangles, corners, vertex_count,
                            [&](const std::string &what) { fail(path, where(), what); });
        }
    }
    if (vertex_count < 0) fail(path, "header", "no vertex element");
    return data;
}

// ---- STL ----

MeshData read_stl(const std::string &path, const std::string &text, FileInfo *info) {
    MeshData data;
    std::map<std::array<double, 3>, std::uint32_t> index; // exact corner coordinates
    auto corner = [&](const std::array<double, 3> &p) {
        const auto [at, inserted] =
            index.emplace(p, static_cast<std::uint32_t>(data.vertex_count()));
        if (inserted) data.xyz.insert(data.xyz.end(), p.begin(), p.end());
        data.triangles.push_back(at->second);
    };
    std::uint32_t declared = 0;
    if (text.size() >= 84) std::memcpy(&declared, text.data() + 80, 4);
    const bool binary = text.size() >= 84 && text.size() == 84 + 50ull * declared;
    if (info) info->binary = binary;
    if (binary) {
        for (std::uint32_t f = 0; f < declared; ++f) {
            const char *record = text.data() + 84 + 50ull * f;
            for (int c = 0; c < 3; ++c) {
                float xyz[3];
                std::memcpy(xyz, record + 12 + 12 * c, sizeof xyz);
                for (float x : xyz)
                    if (!std::isfinite(x))
                        fail(path, "facet " + std::to_string(f), "coordinate not finite");
                corner({xyz[0], xyz[1], xyz[2]});
            }
        }
        return data;
    }
    Lines lines(path, text);
    if (!lines.next() || lines.tokens()[0] != "solid")
        fail(path, "line 1",
             "neither binary STL (size does not match its facet count) nor ASCII "
             "('solid' expected)");
    int corners = 0;
    while (lines.next()) {
        const std::string_view kind = lines.tokens()[0];
        if (kind == "vertex") {
            lines.need(corners < 3, "a facet with more than 3 vertices");
            corner({lines.real(1, "coordinate"), lines.real(2, "coordinate"),
                    lines.real(3, "coordinate")});
            ++corners;
        } else if (kind == "endfacet") {
            lines.need(corners == 3, "a facet needs 3 vertices");
            corners = 0;
        }
    }
    if (corners != 0) fail(path, "end", "the file ends inside a facet");
    return data;
}

// ---- writing ----

void append_number(std::string &out, double x) {
    char buffer[32];
    const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, x); // shortest exact
    out.append(buffer, error == std::errc() ? end : buffer);
}

void append_index(std::string &out, std::uint64_t i) {
    char buffer[24];
    out.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, i).ptr);
}

// A face line's "3 a b c" (OFF, PLY).
void append_triangle(std::string &out, const std::uint32_t *corners) {
    out += '3';
    for (int k = 0; k < 3; ++k) {
        out += ' ';
        append_index(out, corners[k]);
    }
    out += '\n';
}

// Three numbers separated by spaces (a vertex or a normal), each the shortest exact decimal.
void append_triple(std::string &out, const double *x) {
    for (int k = 0; k < 3; ++k) {
        if (k) out += ' ';
        append_number(out, x[k]);
    }
}

// Twice the area vector of triangle t, (p1 - p0) x (p2 - p0).
std::array<double, 3> area_vector(const MeshData &data, std::size_t t) {
    const double *p[3];
    for (int k = 0; k < 3; ++k)
        p[k] = &data.xyz[3 * data.triangles[3 * t + k]];
    return {(p[1][1] - p[0][1]) * (p[2][2] - p[0][2]) - (p[1][2] - p[0][2]) * (p[2][1] - p[0][1]),
            (p[1][2] - p[0][2]) * (p[2][0] - p[0][0]) - (p[1][0] - p[0][0]) * (p[2][2] - p[0][2]),
            (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0])};
}

// n scaled to unit length (zero stays zero).
std::array<double, 3> unit(const std::array<double, 3> &n) {
    const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(length > 0)) return {0.0, 0.0, 0.0};
    return {n[0] / length, n[1] / length, n[2] / length};
}

// The unit normal of triangle t (zero for a degenerate one).
std::array<double, 3> face_normal(const MeshData &data, std::size_t t) {
    return unit(area_vector(data, t));
}

// list + separator + item, or item alone for an empty list.
void append_item(std::string &list, const std::string &item, const char *separator) {
    if (!list.empty()) list += separator;
    list += item;
}

// A vertex line's extras (OBJ colours, OFF colour and texture columns), if a holds any.
void append_extras(std::string &out, const FileInfo *a, std::size_t v) {
    if (a && !a->vertex_extras.empty() && !a->vertex_extras[v].empty())
        out += ' ' + a->vertex_extras[v];
}

// The attributes that fit data written as extension (read from that format, same counts).
const FileInfo *fitting(const FileInfo *a, const MeshData &data, const std::string &extension) {
    if (a == nullptr || a->format != extension) return nullptr;
    for (const VertexProperty &p : a->vertex_properties)
        if (p.values.size() != data.vertex_count()) return nullptr;
    if (!a->vertex_extras.empty() && a->vertex_extras.size() != data.vertex_count()) return nullptr;
    if (!a->corner_texcoords.empty() && a->corner_texcoords.size() != data.triangles.size())
        return nullptr;
    return a;
}

std::string off_text(const MeshData &data, const FileInfo *a) {
    std::string out = (a && !a->off_keyword.empty() ? a->off_keyword : std::string("OFF")) + "\n" +
                      std::to_string(data.vertex_count()) + " " +
                      std::to_string(data.triangle_count()) + " 0\n";
    out.reserve(out.size() + 40 * data.vertex_count() + 24 * data.triangle_count());
    const std::vector<double> normals =
        a && a->vertex_normals ? vertex_normals(data) : std::vector<double>();
    for (std::size_t v = 0; v < data.vertex_count(); ++v) {
        append_triple(out, &data.xyz[3 * v]);
        if (!normals.empty()) {
            out += ' ';
            append_triple(out, &normals[3 * v]);
        }
        append_extras(out, a, v);
        out += '\n';
    }
    for (std::size_t t = 0; t < data.triangle_count(); ++t)
        append_triangle(out, &data.triangles[3 * t]);
    return out;
}

std::string obj_text(const MeshData &data, const FileInfo *a) {
    std::string out;
    out.reserve(40 * data.vertex_count() + 24 * data.triangle_count());
    std::size_t other = 0; // the next of a's other lines to write
    auto others_until = [&](std::size_t triangle) {
        for (; a && other < a->other_lines.size() && a->other_lines[other].first <= triangle;
             ++other)
            out += a->other_lines[other].second + '\n';
    };
    others_until(0);
    for (std::size_t v = 0; v < data.vertex_count(); ++v) {
        out += "v ";
        append_triple(out, &data.xyz[3 * v]);
        append_extras(out, a, v);
        out += '\n';
    }
    const bool textures = a && !a->corner_texcoords.empty();
    if (a)
        for (const std::string &line : a->texture_lines)
            out += line + '\n';
    const bool normals = a && a->vertex_normals;
    if (normals) {
        const std::vector<double> n = vertex_normals(data);
        for (std::size_t v = 0; v < data.vertex_count(); ++v) {
            out += "vn ";
            append_triple(out, &n[3 * v]);
            out += '\n';
        }
    }
    for (std::size_t t = 0; t < data.triangle_count(); ++t) {
        others_until(t);
        out += 'f';
        for (int k = 0; k < 3; ++k) {
            const std::uint64_t vertex = data.triangles[3 * t + k] + std::uint64_t(1);
            out += ' ';
            append_index(out, vertex);
            const int vt = textures ? a->corner_texcoords[3 * t + k] : -1;
            if (vt >= 0) {
                out += '/';
                append_index(out, static_cast<std::uint64_t>(vt) + 1);
            }
            if (normals) {
                out += vt >= 0 ? "/" : "//";
                append_index(out, vertex);
            }
        }
        out += '\n';
    }
    others_until(static_cast<std::size_t>(-1));
    return out;
}

// A PLY value of type s, ASCII: integers as integers, floats as the shortest decimal that
// reads back to the same float (or double).
void append_ply_value(std::string &out, Scalar s, double x) {
    char buffer[32];
    std::to_chars_result r{};
    if (s == Scalar::Float32)
        r = std::to_chars(buffer, buffer + sizeof buffer, static_cast<float>(x));
    else if (s == Scalar::Float64)
        r = std::to_chars(buffer, buffer + sizeof buffer, x);
    else
        r = std::to_chars(buffer, buffer + sizeof buffer, static_cast<long long>(x));
    out.append(buffer, r.ec == std::errc() ? r.ptr : buffer);
}

// A PLY value of type s, little-endian binary.
void append_ply_bytes(std::string &out, Scalar s, double x) {
    unsigned char raw[8];
    ply::encode(s, x, false, raw); // little-endian hosts
    out.append(reinterpret_cast<const char *>(raw), scalar_bytes(s));
}

// PLY: the file's comments, x y z as doubles (as floats for a file that had them in float),
// then the file's other vertex properties in their own types (the normal recomputed), faces
// as a uchar count and int indices.
std::string ply_file(const MeshData &data, bool binary, const FileInfo *a) {
    std::vector<const VertexProperty *> properties;
    std::vector<Scalar> types;
    if (a)
        for (const VertexProperty &p : a->vertex_properties) {
            properties.push_back(&p);
            types.emplace_back();
            scalar_of(p.type, types.back());
        }
    const bool single = a && a->coordinate_type != "double";
    const std::string coordinate = single ? a->coordinate_type : "double";
    std::string out =
        std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") + " 1.0\n";
    if (a)
        for (const std::string &comment : a->comments)
            out += comment + "\n";
    out += "element vertex " + std::to_string(data.vertex_count()) + "\nproperty " + coordinate +
           " x\nproperty " + coordinate + " y\nproperty " + coordinate + " z\n";
    for (const VertexProperty *p : properties)
        out += "property " + p->type + " " + p->name + "\n";
    out += "element face " + std::to_string(data.triangle_count()) +
           "\nproperty list uchar int vertex_indices\nend_header\n";
    out.reserve(out.size() +
                (binary ? 24 + 4 * properties.size() : 40 + 8 * properties.size()) *
                    data.vertex_count() +
                (binary ? 13 : 24) * data.triangle_count());
    const std::vector<double> normals =
        a && a->vertex_normals ? vertex_normals(data) : std::vector<double>();
    for (std::size_t v = 0; v < data.vertex_count(); ++v) {
        if (single) {
            for (int c = 0; c < 3; ++c) {
                if (binary) {
                    append_ply_bytes(out, Scalar::Float32, data.xyz[3 * v + c]);
                } else {
                    if (c) out += ' ';
                    append_ply_value(out, Scalar::Float32, data.xyz[3 * v + c]);
                }
            }
        } else if (binary) {
            out.append(reinterpret_cast<const char *>(&data.xyz[3 * v]), 24);
        } else {
            append_triple(out, &data.xyz[3 * v]);
        }
        for (std::size_t k = 0; k < properties.size(); ++k) {
            const std::string &name = properties[k]->name;
            double x = properties[k]->values[v];
            if (!normals.empty() && name.size() == 2 && name[0] == 'n' && name[1] >= 'x' &&
                name[1] <= 'z')
                x = normals[3 * v + static_cast<std::size_t>(name[1] - 'x')];
            if (binary) {
                append_ply_bytes(out, types[k], x);
            } else {
                out += ' ';
                append_ply_value(out, types[k], x);
            }
        }
        if (!binary) out += '\n';
    }
    for (std::size_t t = 0; t < data.triangle_count(); ++t) {
        if (binary) {
            out += '\3';
            out.append(reinterpret_cast<const char *>(&data.triangles[3 * t]), 12);
            continue;
        }
        append_triangle(out, &data.triangles[3 * t]);
    }
    return out;
}

std::string stl_text(const MeshData &data) {
    std::string out = "solid meshdenoise\n";
    for (std::size_t t = 0; t < data.triangle_count(); ++t) {
        const std::array<double, 3> n = face_normal(data, t);
        out += "facet normal ";
        append_triple(out, n.data());
        out += "\nouter loop\n";
        for (int c = 0; c < 3; ++c) {
            out += "vertex ";
            append_triple(out, &data.xyz[3 * data.triangles[3 * t + c]]);
            out += '\n';
        }
        out += "endloop\nendfacet\n";
    }
    return out + "endsolid meshdenoise\n";
}

std::string stl_bytes(const MeshData &data) {
    std::string out(84 + 50 * data.triangle_count(), '\0');
    const std::uint32_t count = static_cast<std::uint32_t>(data.triangle_count());
    std::memcpy(&out[80], &count, 4);
    for (std::size_t t = 0; t < data.triangle_count(); ++t) {
        float record[12];
        const double *p[3];
        for (int k = 0; k < 3; ++k)
            p[k] = &data.xyz[3 * data.triangles[3 * t + k]];
        const std::array<double, 3> n = face_normal(data, t);
        for (int k = 0; k < 3; ++k)
            record[k] = static_cast<float>(n[k]);
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < 3; ++k)
                record[3 + 3 * c + k] = static_cast<float>(p[c][k]);
        std::memcpy(&out[84 + 50 * t], record, sizeof record);
    }
    return out;
}

} // namespace

bool has_own_format(const std::string &extension) {
    return extension == "off" || extension == "obj" || extension == "ply" || extension == "stl";
}

MeshData parse_mesh(const std::string &text, const std::string &extension, const std::string &name,
                    FileInfo *info) {
    if (info) *info = FileInfo();
    if (info) info->format = extension;
    return extension == "off"   ? read_off(name, text, info)
           : extension == "obj" ? read_obj(name, text, info)
           : extension == "ply" ? read_ply(name, text, info)
                                : read_stl(name, text, info);
}

bool has_binary_form(const std::string &extension) {
    return extension == "ply" || extension == "stl";
}

std::string format_mesh(const MeshData &data, const std::string &extension, bool binary,
                        const FileInfo *attributes) {
    if (binary && !has_binary_form(extension))
        throw std::runtime_error("." + extension + " has no binary form (PLY and STL have)");
    const FileInfo *a = fitting(attributes, data, extension);
    if (extension == "ply") return ply_file(data, binary, a);
    if (extension == "off") return off_text(data, a);
    if (extension == "obj") return obj_text(data, a);
    return binary || extension != "stl" ? stl_bytes(data) : stl_text(data);
}

const VertexProperty *FileInfo::property(const std::string &name) const {
    for (const VertexProperty &p : vertex_properties)
        if (p.name == name) return &p;
    return nullptr;
}

std::string attributes_left_out(const std::string &extension, const MeshData &data,
                                const FileInfo &attributes) {
    std::vector<std::string> lost = attributes.dropped;
    const bool any = !attributes.vertex_properties.empty() || !attributes.vertex_extras.empty() ||
                     attributes.vertex_normals || !attributes.texture_lines.empty() ||
                     !attributes.other_lines.empty() || !attributes.comments.empty();
    if (any && !fitting(&attributes, data, extension)) {
        const std::string why = attributes.format != extension
                                    ? "." + extension + " is not the input's format"
                                    : "the vertex or triangle count changed";
        std::string what;
        for (const VertexProperty &p : attributes.vertex_properties)
            append_item(what, p.name, ", ");
        if (!attributes.vertex_extras.empty()) append_item(what, "vertex colours", ", ");
        if (!attributes.texture_lines.empty()) append_item(what, "texture coordinates", ", ");
        if (!attributes.other_lines.empty()) append_item(what, "groups and materials", ", ");
        if (!attributes.comments.empty()) append_item(what, "comments", ", ");
        if (what.empty()) what = "normals";
        lost.push_back(what + " (" + why + ")");
    }
    std::string out;
    for (const std::string &item : lost)
        append_item(out, item, "; ");
    return out;
}

} // namespace mdn::tools

namespace mdn::tools::ply {

bool scalar_of(std::string_view name, Scalar &out) {
    static const std::map<std::string_view, Scalar> names = {
        {"char", Scalar::Int8},      {"int8", Scalar::Int8},       {"uchar", Scalar::UInt8},
        {"uint8", Scalar::UInt8},    {"short", Scalar::Int16},     {"int16", Scalar::Int16},
        {"ushort", Scalar::UInt16},  {"uint16", Scalar::UInt16},   {"int", Scalar::Int32},
        {"int32", Scalar::Int32},    {"uint", Scalar::UInt32},     {"uint32", Scalar::UInt32},
        {"float", Scalar::Float32},  {"float32", Scalar::Float32}, {"double", Scalar::Float64},
        {"float64", Scalar::Float64}};
    const auto found = names.find(name);
    if (found == names.end()) return false;
    out = found->second;
    return true;
}

std::size_t scalar_bytes(Scalar s) {
    switch (s) {
    case Scalar::Int8:
    case Scalar::UInt8: return 1;
    case Scalar::Int16:
    case Scalar::UInt16: return 2;
    case Scalar::Int32:
    case Scalar::UInt32:
    case Scalar::Float32: return 4;
    case Scalar::Float64: return 8;
    }
    return 8;
}

Header parse_header(const std::string &path, std::string_view text) {
    const std::size_t header_end = text.find("end_header");
    if (text.compare(0, 3, "ply") != 0) fail(path, "line 1", "not a PLY file (no 'ply' magic)");
    if (header_end == std::string::npos) fail(path, "header", "no end_header line");
    std::size_t body = text.find('\n', header_end);
    body = body == std::string::npos ? text.size() : body + 1;
    Lines header(path, std::string_view(text).substr(0, header_end));
    std::string format;
    std::vector<Element> elements;
    std::vector<std::string> comments;
    header.next(); // "ply"
    while (header.next()) {
        const auto &t = header.tokens();
        if (t[0] == "format") {
            header.need(t.size() >= 2, "format without a name");
            format = std::string(t[1]);
        } else if (t[0] == "element") {
            header.need(t.size() == 3, "element needs a name and a count");
            elements.push_back({std::string(t[1]), header.integer(2, "element count"), {}});
            header.need(elements.back().count >= 0 && elements.back().count <= kMostElements,
                        "element count " + std::string(t[2]) + " is out of range");
        } else if (t[0] == "property") {
            header.need(!elements.empty(), "property before any element");
            Property p;
            if (t.size() == 5 && t[1] == "list") {
                p.list = true;
                header.need(scalar_of(t[2], p.count) && scalar_of(t[3], p.value),
                            "unknown list property type");
                header.need(p.count != Scalar::Float32 && p.count != Scalar::Float64,
                            "a list count must be an integer type");
                p.name = std::string(t[4]);
            } else {
                header.need(t.size() == 3 && scalar_of(t[1], p.value), "unknown property type");
                p.name = std::string(t[2]);
                p.type_name = std::string(t[1]);
            }
            elements.back().properties.push_back(p);
        } else if (t[0] == "comment" || t[0] == "obj_info") {
            comments.emplace_back(header.line()); // written back verbatim
        }
    }
    return {format, elements, comments, body};
}

double decode(Scalar s, const unsigned char *bytes, bool swap) {
    unsigned char raw[8];
    const std::size_t n = scalar_bytes(s);
    std::memcpy(raw, bytes, n);
    if (swap) std::reverse(raw, raw + n);
    auto read = [&](auto value) {
        std::memcpy(&value, raw, sizeof value);
        return static_cast<double>(value);
    };
    switch (s) {
    case Scalar::Int8: return read(std::int8_t{});
    case Scalar::UInt8: return read(std::uint8_t{});
    case Scalar::Int16: return read(std::int16_t{});
    case Scalar::UInt16: return read(std::uint16_t{});
    case Scalar::Int32: return read(std::int32_t{});
    case Scalar::UInt32: return read(std::uint32_t{});
    case Scalar::Float32: return read(float{});
    case Scalar::Float64: return read(double{});
    }
    return 0.0;
}

void encode(Scalar s, double x, bool swap, unsigned char *raw) {
    auto put = [&](auto value) { std::memcpy(raw, &value, sizeof value); };
    switch (s) {
    case Scalar::Int8: put(static_cast<std::int8_t>(x)); break;
    case Scalar::UInt8: put(static_cast<std::uint8_t>(x)); break;
    case Scalar::Int16: put(static_cast<std::int16_t>(x)); break;
    case Scalar::UInt16: put(static_cast<std::uint16_t>(x)); break;
    case Scalar::Int32: put(static_cast<std::int32_t>(x)); break;
    case Scalar::UInt32: put(static_cast<std::uint32_t>(x)); break;
    case Scalar::Float32: put(static_cast<float>(x)); break;
    case Scalar::Float64: put(x); break;
    }
    if (swap) std::reverse(raw, raw + scalar_bytes(s));
}

} // namespace mdn::tools::ply
