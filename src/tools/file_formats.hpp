// Pieces of the file formats shared by the whole-file readers and writers (mesh_formats.cpp) and
// the streamed ones (mesh_stream.cpp): text tokens and numbers, polygons, the PLY header and
// binary values. Failures throw std::runtime_error naming the file and the place.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace mdn::tools {

[[noreturn]] void fail(const std::string &path, const std::string &where, const std::string &what);

// The whitespace-separated tokens of a line up to a '#' (a comment), into tokens (cleared).
void split_tokens(std::string_view line, std::vector<std::string_view> &tokens);
// A decimal (a leading '+' allowed) into the nearest double (inf and nan parse too); an
// integer; false for anything else.
bool parse_real(std::string_view token, double &value);
bool parse_integer(std::string_view token, long long &value);

constexpr long long kMostElements = 0x7fffffffLL; // the library's limit (int indices)

// Appends the fan triangulation of a polygon to triangles, checking its indices against
// vertex_count; failure(message) on a bad one.
template <class Fail>
void add_polygon(std::vector<std::uint32_t> &triangles, const std::vector<long long> &corners,
                 long long vertex_count, Fail &&failure) {
    if (corners.size() < 3) failure("a face needs at least 3 corners");
    for (long long c : corners)
        if (c < 0 || c >= vertex_count)
            failure("vertex index " + std::to_string(c) + " is outside 0.." +
                    std::to_string(vertex_count - 1));
    for (std::size_t k = 1; k + 1 < corners.size(); ++k)
        triangles.insert(triangles.end(), {static_cast<std::uint32_t>(corners[0]),
                                           static_cast<std::uint32_t>(corners[k]),
                                           static_cast<std::uint32_t>(corners[k + 1])});
}

// Reads face f of an OFF file from the current line of lines (a reader's lines: tokens(),
// integer(), fail()), "k i j l ...", and appends its polygon fanned into triangles; returns k.
template <class Lines>
long long read_off_face(const Lines &lines, long long f, long long vertex_count,
                        std::vector<long long> &corners, std::vector<std::uint32_t> &triangles) {
    const long long k = lines.integer(0, "corner count");
    if (k < 3 || k >= static_cast<long long>(lines.tokens().size()))
        lines.fail("face " + std::to_string(f) + " declares " + std::to_string(k) +
                   " corners but its line holds " + std::to_string(lines.tokens().size() - 1) +
                   " values");
    corners.clear();
    for (long long c = 1; c <= k; ++c)
        corners.push_back(lines.integer(static_cast<std::size_t>(c), "vertex index"));
    add_polygon(triangles, corners, vertex_count, [&](const std::string &what) {
        lines.fail("face " + std::to_string(f) + ": " + what);
    });
    return k;
}

} // namespace mdn::tools

namespace mdn::tools::ply {

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool scalar_of(std::string_view name, Scalar &out); // false for an unknown type name
std::size_t scalar_bytes(Scalar s);

struct Property {
    std::string name, type_name; // type_name: the value type as the header spells it
    bool list = false;
    Scalar count{}, value{};
};

struct Element {
    std::string name;
    long long count = 0;
    std::vector<Property> properties;
};

struct Header {
    std::string format; // "ascii", "binary_little_endian" or "binary_big_endian"
    std::vector<Element> elements;
    std::vector<std::string> comments; // comment and obj_info lines, verbatim
    std::size_t body = 0;              // where the elements start in the file
};

// The header of a PLY file whose text (at least up to the line after end_header) is text;
// throws std::runtime_error naming path and the problem.
Header parse_header(const std::string &path, std::string_view text);

// A value of type s from its bytes in the file (swap: big-endian on this little-endian host),
// and back; every value of a PLY scalar type is exact in a double.
double decode(Scalar s, const unsigned char *raw, bool swap);
void encode(Scalar s, double x, bool swap, unsigned char *raw);

} // namespace mdn::tools::ply
