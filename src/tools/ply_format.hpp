// The PLY format's header and binary values, shared by the whole-file reader and writer
// (mesh_formats.cpp) and the streamed ones (mesh_stream.cpp).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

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
