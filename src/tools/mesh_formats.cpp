// The mesh file formats the tools read and write with code of their own: OBJ, OFF, PLY (ASCII
// and binary) and STL. Strict, because OpenMesh's readers could not be made safe for hostile
// input (issue #13: a PLY header without end_header or a face count of 2^31 made them hang or
// allocate gigabytes; out-of-range indices and truncated face lists were dropped silently) and
// cannot hold non-manifold meshes. Every count is checked against what the rest of the file can
// hold before anything is allocated, every index and coordinate is checked, and an error names
// the file, line (or element) and problem. Vertex order and indices are kept exactly as in the
// file; STL, which has no shared vertices, merges corners with identical coordinates. No
// OpenMesh here, so the fuzz targets (tests/fuzz/fuzz_read.cpp) build this file alone.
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
namespace {

[[noreturn]] void fail(const std::string &path, const std::string &where, const std::string &what) {
    throw std::runtime_error(path + ":" + where + ": " + what);
}

// Whitespace-separated tokens of a text file, line by line; '#' starts a comment.
class Lines {
public:
    Lines(const std::string &path, std::string_view text) : path_(path), text_(text) {}

    // The next line with a token; false at the end of the file.
    bool next() {
        while (position_ < text_.size()) {
            const std::size_t end = std::min(text_.find('\n', position_), text_.size());
            std::string_view line = text_.substr(position_, end - position_);
            position_ = end + 1;
            ++number_;
            tokens_.clear();
            std::size_t i = 0;
            while (i < line.size()) {
                while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])))
                    ++i;
                if (i >= line.size() || line[i] == '#') break;
                std::size_t j = i;
                while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j])))
                    ++j;
                tokens_.push_back(line.substr(i, j - i));
                i = j;
            }
            if (!tokens_.empty()) return true;
        }
        return false;
    }
    const std::vector<std::string_view> &tokens() const { return tokens_; }
    std::size_t remaining_bytes() const {
        return position_ < text_.size() ? text_.size() - position_ : 0;
    }
    [[noreturn]] void fail(const std::string &what) const {
        tools::fail(path_, "line " + std::to_string(number_), what);
    }
    void need(bool ok, const std::string &what) const {
        if (!ok) fail(what);
    }
    double real(std::size_t k, const char *what) const {
        need(k < tokens_.size(), std::string("missing ") + what);
        double value = 0.0;
        const std::string_view t = tokens_[k];
        const char *begin = t.data() + (!t.empty() && t[0] == '+');
        const auto [end, error] = std::from_chars(begin, t.data() + t.size(), value);
        need(error == std::errc() && end == t.data() + t.size(),
             std::string(what) + " '" + std::string(t) + "' is not a number");
        need(std::isfinite(value), std::string(what) + " '" + std::string(t) + "' is not finite");
        return value;
    }
    long long integer(std::size_t k, const char *what) const {
        need(k < tokens_.size(), std::string("missing ") + what);
        long long value = 0;
        const std::string_view t = tokens_[k];
        const auto [end, error] = std::from_chars(t.data(), t.data() + t.size(), value);
        need(error == std::errc() && end == t.data() + t.size(),
             std::string(what) + " '" + std::string(t) + "' is not an integer");
        return value;
    }

private:
    const std::string &path_;
    std::string_view text_;
    std::size_t position_ = 0, number_ = 0;
    std::vector<std::string_view> tokens_;
};

// Appends the fan triangulation of a polygon, checking its indices against vertex_count.
template <class Fail>
void add_polygon(MeshData &data, const std::vector<long long> &corners, long long vertex_count,
                 Fail &&failure) {
    if (corners.size() < 3) failure("a face needs at least 3 corners");
    for (long long c : corners)
        if (c < 0 || c >= vertex_count)
            failure("vertex index " + std::to_string(c) + " is outside 0.." +
                    std::to_string(vertex_count - 1));
    for (std::size_t k = 1; k + 1 < corners.size(); ++k)
        data.triangles.insert(data.triangles.end(), {static_cast<std::uint32_t>(corners[0]),
                                                     static_cast<std::uint32_t>(corners[k]),
                                                     static_cast<std::uint32_t>(corners[k + 1])});
}

constexpr long long kMostElements = 0x7fffffffLL; // the library's limit (int indices)

MeshData read_off(const std::string &path, const std::string &text) {
    Lines lines(path, text);
    lines.need(lines.next(), "empty file");
    const std::string_view magic = lines.tokens()[0];
    lines.need(magic.size() >= 3 && magic.substr(magic.size() - 3) == "OFF",
               "not an OFF file (no OFF header)");
    lines.need(magic.find('n') == std::string_view::npos && magic != "4OFF",
               "only 3D OFF is supported");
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
        lines.need(lines.next(), "the file ends after " + std::to_string(v) + " of " +
                                     std::to_string(nv) + " vertices");
        for (std::size_t k = 0; k < 3; ++k)
            data.xyz.push_back(lines.real(k, "coordinate"));
    }
    std::vector<long long> corners;
    for (long long f = 0; f < nf; ++f) {
        lines.need(lines.next(), "the file ends after " + std::to_string(f) + " of " +
                                     std::to_string(nf) + " faces");
        const long long k = lines.integer(0, "corner count");
        lines.need(k >= 3 && k < static_cast<long long>(lines.tokens().size()),
                   "face " + std::to_string(f) + " declares " + std::to_string(k) +
                       " corners but its line holds " + std::to_string(lines.tokens().size() - 1) +
                       " values");
        corners.clear();
        for (long long c = 1; c <= k; ++c)
            corners.push_back(lines.integer(static_cast<std::size_t>(c), "vertex index"));
        add_polygon(data, corners, nv, [&](const std::string &what) {
            lines.fail("face " + std::to_string(f) + ": " + what);
        });
    }
    return data;
}

MeshData read_obj(const std::string &path, const std::string &text) {
    Lines lines(path, text);
    MeshData data;
    std::vector<long long> corners;
    while (lines.next()) {
        const std::string_view kind = lines.tokens()[0];
        if (kind == "v") {
            for (std::size_t k = 1; k <= 3; ++k)
                data.xyz.push_back(lines.real(k, "coordinate"));
        } else if (kind == "f") {
            corners.clear();
            const long long count = static_cast<long long>(data.vertex_count());
            for (std::size_t k = 1; k < lines.tokens().size(); ++k) {
                // v, v/vt, v//vn or v/vt/vn: the vertex is the first number; negative is relative.
                const std::string_view t = lines.tokens()[k];
                long long index = 0;
                const auto [end, error] = std::from_chars(t.data(), t.data() + t.size(), index);
                lines.need(error == std::errc() && (end == t.data() + t.size() || *end == '/'),
                           "face corner '" + std::string(t) + "' is not a vertex index");
                lines.need(index != 0, "vertex index 0 (OBJ counts from 1)");
                corners.push_back(index > 0 ? index - 1 : count + index);
            }
            add_polygon(data, corners, count, [&](const std::string &what) { lines.fail(what); });
        }
        // vt, vn, o, g, s, usemtl, mtllib, l, ...: not geometry the library uses.
    }
    return data;
}

// ---- PLY ----

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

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

struct Property {
    std::string name;
    bool list = false;
    Scalar count{}, value{};
};

struct Element {
    std::string name;
    long long count = 0;
    std::vector<Property> properties;
};

// Values of a binary PLY body, bounds-checked.
class BinaryReader {
public:
    BinaryReader(const std::string &path, std::string_view bytes, bool big_endian)
        : path_(path), bytes_(bytes), swap_(big_endian) {}
    double value(Scalar s, const std::string &element) {
        const std::size_t n = scalar_bytes(s);
        if (position_ + n > bytes_.size())
            fail(path_, element, "the file ends inside the binary data");
        unsigned char raw[8];
        std::memcpy(raw, bytes_.data() + position_, n);
        position_ += n;
        if (swap_) std::reverse(raw, raw + n);
        switch (s) {
        case Scalar::Int8: return static_cast<std::int8_t>(raw[0]);
        case Scalar::UInt8: return raw[0];
        case Scalar::Int16: return read<std::int16_t>(raw);
        case Scalar::UInt16: return read<std::uint16_t>(raw);
        case Scalar::Int32: return read<std::int32_t>(raw);
        case Scalar::UInt32: return read<std::uint32_t>(raw);
        case Scalar::Float32: return read<float>(raw);
        case Scalar::Float64: return read<double>(raw);
        }
        return 0.0;
    }
    std::size_t remaining() const { return bytes_.size() - position_; }

private:
    template <class T> static double read(const unsigned char *raw) {
        T value;
        std::memcpy(&value, raw, sizeof value);
        return static_cast<double>(value);
    }
    const std::string &path_;
    std::string_view bytes_;
    bool swap_;
    std::size_t position_ = 0;
};

MeshData read_ply(const std::string &path, const std::string &text, FileInfo *info) {
    const std::size_t header_end = text.find("end_header");
    if (text.compare(0, 3, "ply") != 0) fail(path, "line 1", "not a PLY file (no 'ply' magic)");
    if (header_end == std::string::npos) fail(path, "header", "no end_header line");
    std::size_t body = text.find('\n', header_end);
    body = body == std::string::npos ? text.size() : body + 1;
    Lines header(path, std::string_view(text).substr(0, header_end));
    std::string format;
    std::vector<Element> elements;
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
            }
            elements.back().properties.push_back(p);
        }
        // comment, obj_info: nothing to read.
    }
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
            vertex_count = e.count;
            data.xyz.resize(3 * static_cast<std::size_t>(e.count));
            if (info)
                for (const Property &p : e.properties)
                    if (!p.list && !(p.name == "x" || p.name == "y" || p.name == "z"))
                        info->vertex_properties[p.name].assign(static_cast<std::size_t>(e.count),
                                                               0.0);
        }
        if (faces && indices < 0) fail(path, "header", "element face has no vertex_indices");
        if (faces && vertex_count < 0) fail(path, "header", "faces come before the vertices");
        // A binary element without properties holds no bytes, whatever its count says.
        if (!ascii && e.properties.empty()) continue;
        for (long long i = 0; i < e.count; ++i) {
            const std::string where = e.name + " " + std::to_string(i);
            if (ascii && !lines.next()) fail(path, where, "the file ends before this element");
            std::size_t token = 0;
            for (std::size_t k = 0; k < e.properties.size(); ++k) {
                const Property &p = e.properties[k];
                const bool wanted = static_cast<int>(k) == indices;
                long long items = 1;
                if (p.list) {
                    const double n = ascii ? static_cast<double>(lines.integer(token++, "count"))
                                           : binary.value(p.count, where);
                    const std::size_t least = ascii ? 1 : scalar_bytes(p.value);
                    const std::size_t left =
                        ascii ? lines.tokens().size() - token : binary.remaining() / least;
                    if (n < 0 || n > static_cast<double>(left))
                        fail(path, where,
                             "list count " + std::to_string(n) + " is more than the file holds");
                    items = static_cast<long long>(n);
                    if (wanted) corners.clear();
                }
                for (long long j = 0; j < items; ++j) {
                    double value = 0.0;
                    if (ascii) {
                        value = p.value == Scalar::Float32 || p.value == Scalar::Float64
                                    ? lines.real(token, "value")
                                    : static_cast<double>(lines.integer(token, "value"));
                        ++token;
                    } else {
                        value = binary.value(p.value, where);
                    }
                    if (wanted) {
                        corners.push_back(value == std::floor(value) && std::abs(value) < 9e18
                                              ? static_cast<long long>(value)
                                              : -1);
                    }
                    bool coordinate = false;
                    for (int c = 0; c < 3; ++c)
                        if (vertices && static_cast<int>(k) == xyz[c]) {
                            if (!std::isfinite(value)) fail(path, where, "coordinate not finite");
                            data.xyz[3 * static_cast<std::size_t>(i) + c] = value;
                            coordinate = true;
                        }
                    if (vertices && !coordinate && !p.list && info)
                        info->vertex_properties[p.name][static_cast<std::size_t>(i)] = value;
                }
            }
            if (faces)
                add_polygon(data, corners, vertex_count,
                            [&](const std::string &what) { fail(path, where, what); });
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

// Three numbers separated by spaces (a vertex or a normal), each the shortest exact decimal.
void append_triple(std::string &out, const double *x) {
    for (int k = 0; k < 3; ++k) {
        if (k) out += ' ';
        append_number(out, x[k]);
    }
}

std::string ascii_body(const MeshData &data, const char *vertex_prefix, const char *face_prefix,
                       std::uint32_t base) {
    std::string out;
    out.reserve(40 * data.vertex_count() + 24 * data.triangle_count());
    for (std::size_t v = 0; v < data.vertex_count(); ++v) {
        out += vertex_prefix;
        append_triple(out, &data.xyz[3 * v]);
        out += '\n';
    }
    for (std::size_t t = 0; t < data.triangle_count(); ++t) {
        out += face_prefix;
        for (int k = 0; k < 3; ++k) {
            if (k) out += ' ';
            out += std::to_string(data.triangles[3 * t + k] + base);
        }
        out += '\n';
    }
    return out;
}

// The unit normal of triangle t (zero for a degenerate one).
std::array<double, 3> face_normal(const MeshData &data, std::size_t t) {
    const double *p[3];
    for (int k = 0; k < 3; ++k)
        p[k] = &data.xyz[3 * data.triangles[3 * t + k]];
    const double n[3] = {
        (p[1][1] - p[0][1]) * (p[2][2] - p[0][2]) - (p[1][2] - p[0][2]) * (p[2][1] - p[0][1]),
        (p[1][2] - p[0][2]) * (p[2][0] - p[0][0]) - (p[1][0] - p[0][0]) * (p[2][2] - p[0][2]),
        (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0])};
    const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(length > 0)) return {0.0, 0.0, 0.0};
    return {n[0] / length, n[1] / length, n[2] / length};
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

// Binary little-endian PLY: doubles for the coordinates, a uchar count and int indices.
std::string ply_binary(const MeshData &data) {
    std::string out = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                      std::to_string(data.vertex_count()) +
                      "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                      std::to_string(data.triangle_count()) +
                      "\nproperty list uchar int vertex_indices\nend_header\n";
    const std::size_t header = out.size();
    out.resize(header + 24 * data.vertex_count() + 13 * data.triangle_count());
    char *at = &out[header];
    std::memcpy(at, data.xyz.data(), 24 * data.vertex_count()); // little-endian hosts
    at += 24 * data.vertex_count();
    for (std::size_t t = 0; t < data.triangle_count(); ++t) {
        *at++ = 3;
        std::memcpy(at, &data.triangles[3 * t], 12);
        at += 12;
    }
    return out;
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
        double n[3] = {
            (p[1][1] - p[0][1]) * (p[2][2] - p[0][2]) - (p[1][2] - p[0][2]) * (p[2][1] - p[0][1]),
            (p[1][2] - p[0][2]) * (p[2][0] - p[0][0]) - (p[1][0] - p[0][0]) * (p[2][2] - p[0][2]),
            (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0])};
        const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (int k = 0; k < 3; ++k)
            record[k] = length > 0 ? static_cast<float>(n[k] / length) : 0.0f;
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
    return extension == "off"   ? read_off(name, text)
           : extension == "obj" ? read_obj(name, text)
           : extension == "ply" ? read_ply(name, text, info)
                                : read_stl(name, text, info);
}

bool has_binary_form(const std::string &extension) {
    return extension == "ply" || extension == "stl";
}

std::string format_mesh(const MeshData &data, const std::string &extension, bool binary) {
    if (binary && !has_binary_form(extension))
        throw std::runtime_error("." + extension + " has no binary form (PLY and STL have)");
    if (extension == "ply" && binary) return ply_binary(data);
    if (extension == "stl") return binary ? stl_bytes(data) : stl_text(data);
    if (extension == "off")
        return "OFF\n" + std::to_string(data.vertex_count()) + " " +
               std::to_string(data.triangle_count()) + " 0\n" + ascii_body(data, "", "3 ", 0);
    if (extension == "obj") return ascii_body(data, "v ", "f ", 1);
    if (extension == "ply")
        return "ply\nformat ascii 1.0\nelement vertex " + std::to_string(data.vertex_count()) +
               "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
               std::to_string(data.triangle_count()) +
               "\nproperty list uchar int vertex_indices\nend_header\n" +
               ascii_body(data, "", "3 ", 0);
    return stl_bytes(data);
}

} // namespace mdn::tools
