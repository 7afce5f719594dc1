#include "tools/mesh_stream.hpp"

#include "tools/file_formats.hpp"
#include "tools/mesh_data.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace mdn::tools {
namespace {

constexpr std::size_t kBuffer = std::size_t{1} << 20;
constexpr std::size_t kMostHeader = std::size_t{1} << 20; // a PLY header's bytes at most
constexpr std::size_t kVertexBatch = std::size_t{1} << 16;

[[noreturn]] void cannot(const char *doing, const std::string &path) {
    throw std::runtime_error(std::string("cannot ") + doing + " " + path + ": " +
                             std::strerror(errno));
}

// A file read front to back: bytes, or lines (without their '\n').
class Input {
public:
    explicit Input(const std::string &path) : path_(path), buffer_(kBuffer) {
        errno = 0;
        file_ = std::fopen(path.c_str(), "rb");
        if (!file_) cannot("read", path);
        std::error_code error;
        size_ = static_cast<long long>(std::filesystem::file_size(path, error));
        if (error) size_ = 0;
    }
    ~Input() { std::fclose(file_); }
    Input(const Input &) = delete;
    Input &operator=(const Input &) = delete;

    const std::string &path() const { return path_; }
    // Bytes not read yet.
    long long remaining() const { return size_ - consumed_; }

    bool bytes(unsigned char *out, std::size_t n) {
        while (end_ - begin_ < n) {
            if (!fill()) return false;
        }
        std::memcpy(out, buffer_.data() + begin_, n);
        take(n);
        return true;
    }
    bool line(std::string_view &out) {
        for (std::size_t from = begin_;;) {
            const char *start = buffer_.data() + begin_;
            const void *newline = std::memchr(buffer_.data() + from, '\n', end_ - from);
            if (newline) {
                const std::size_t length = static_cast<const char *>(newline) - start;
                out = std::string_view(start, length);
                take(length + 1);
                return true;
            }
            from = end_ - begin_; // relative: fill() moves the unread bytes to the front
            if (!fill()) {
                if (begin_ == end_) return false;
                out = std::string_view(buffer_.data() + begin_, end_ - begin_);
                take(end_ - begin_);
                return true;
            }
            from += begin_;
        }
    }
    template <class Write> void copy_rest(Write &&write) {
        do {
            write(buffer_.data() + begin_, end_ - begin_);
            take(end_ - begin_);
        } while (fill());
    }

private:
    void take(std::size_t n) {
        begin_ += n;
        consumed_ += static_cast<long long>(n);
    }
    // Moves the unread bytes to the front and reads more (the buffer grows for a long line).
    bool fill() {
        std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
        end_ -= begin_;
        begin_ = 0;
        if (end_ == buffer_.size()) buffer_.resize(2 * buffer_.size());
        const std::size_t got = std::fread(buffer_.data() + end_, 1, buffer_.size() - end_, file_);
        if (got == 0 && std::ferror(file_)) cannot("read", path_);
        end_ += got;
        return got > 0;
    }
    std::string path_;
    std::FILE *file_ = nullptr;
    std::vector<char> buffer_;
    std::size_t begin_ = 0, end_ = 0;
    long long size_ = 0, consumed_ = 0;
};

// A file written front to back beside its target, renamed over it once complete.
class Output {
public:
    explicit Output(const std::string &path) : path_(path), partial_(path + ".partial") {
        errno = 0;
        file_ = std::fopen(partial_.c_str(), "wb");
        if (!file_) cannot("write", path);
        std::setvbuf(file_, nullptr, _IOFBF, kBuffer);
    }
    ~Output() {
        if (!file_) return;
        std::fclose(file_);
        std::remove(partial_.c_str());
    }
    Output(const Output &) = delete;
    Output &operator=(const Output &) = delete;
    void put(const void *data, std::size_t n) {
        if (n && std::fwrite(data, 1, n, file_) != n) cannot("write", path_);
    }
    void put(std::string_view text) { put(text.data(), text.size()); }
    void commit() {
        std::FILE *file = file_;
        file_ = nullptr;
        if (std::fclose(file) != 0) {
            std::remove(partial_.c_str());
            cannot("write", path_);
        }
        if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
            std::remove(partial_.c_str());
            cannot("write", path_);
        }
    }

private:
    std::string path_, partial_;
    std::FILE *file_ = nullptr;
};

// Text lines with their tokens and numbers, failures naming the line.
class TextLines {
public:
    explicit TextLines(Input &in) : in_(in) {}
    // The next line with a token (skipped ones go to skipped, if given).
    bool next(std::string *skipped = nullptr) {
        while (in_.line(line_)) {
            ++number_;
            split_tokens(line_, tokens_);
            if (!tokens_.empty()) return true;
            if (skipped) (*skipped).append(line_).push_back('\n');
        }
        return false;
    }
    std::string_view line() const { return line_; }
    const std::vector<std::string_view> &tokens() const { return tokens_; }
    [[noreturn]] void fail(const std::string &what) const {
        tools::fail(in_.path(), "line " + std::to_string(number_), what);
    }
    void need(bool ok, const std::string &what) const {
        if (!ok) fail(what);
    }
    double real(std::size_t k, const char *what) const {
        double value = 0.0;
        if (k >= tokens_.size()) fail(std::string("missing ") + what);
        if (!parse_real(tokens_[k], value))
            fail(std::string(what) + " '" + std::string(tokens_[k]) + "' is not a number");
        if (!std::isfinite(value))
            fail(std::string(what) + " '" + std::string(tokens_[k]) + "' is not finite");
        return value;
    }
    long long integer(std::size_t k, const char *what) const {
        long long value = 0;
        if (k >= tokens_.size()) fail(std::string("missing ") + what);
        if (!parse_integer(tokens_[k], value))
            fail(std::string(what) + " '" + std::string(tokens_[k]) + "' is not an integer");
        return value;
    }

private:
    Input &in_;
    std::string_view line_;
    std::vector<std::string_view> tokens_;
    std::size_t number_ = 0;
};

// The current line with tokens first.. replaced by values (its other bytes as they were).
template <class Format>
void replace_tokens(std::string &out, std::string_view line,
                    const std::vector<std::string_view> &tokens, const std::vector<int> &which,
                    const double *values, Format &&format) {
    const char *at = line.data();
    for (std::size_t i = 0; i < which.size(); ++i) {
        const std::string_view token = tokens[static_cast<std::size_t>(which[i])];
        out.append(at, token.data());
        format(out, i, values[i]);
        at = token.data() + token.size();
    }
    out.append(at, line.data() + line.size());
    out.push_back('\n');
}

void append_shortest(std::string &out, double x, bool single) {
    char buffer[32];
    const auto r = single ? std::to_chars(buffer, buffer + sizeof buffer, static_cast<float>(x))
                          : std::to_chars(buffer, buffer + sizeof buffer, x);
    out.append(buffer, r.ptr);
}

// Raw files of the spill, written in batches.
template <class T> class RawOut {
public:
    explicit RawOut(const std::string &path) : file_(path) { batch_.reserve(kBuffer / sizeof(T)); }
    void add(const T *items, std::size_t count) {
        batch_.insert(batch_.end(), items, items + count);
        flush_if_full();
    }
    // For a caller that appends to the batch itself, then calls flush_if_full().
    std::vector<T> &batch() { return batch_; }
    void flush_if_full() {
        if (batch_.size() >= kBuffer / sizeof(T)) flush();
    }
    void flush() {
        file_.put(batch_.data(), batch_.size() * sizeof(T));
        batch_.clear();
    }
    void commit() {
        flush();
        file_.commit();
    }

private:
    Output file_;
    std::vector<T> batch_;
};

// The caller's new positions and normals, a batch at a time, one vertex of the file after the
// other; as many as the file's vertices, none left over. (Failures of the caller's positions,
// not of the file: "cannot ...", an argument's error.)
class PositionFeed {
public:
    PositionFeed(const Input &in, const VertexSource &next, long long vertices)
        : in_(in), next_(next), vertices_(vertices), xyz_(3 * kVertexBatch),
          normals_(3 * kVertexBatch) {}
    // Moves to vertex v's position (3) and normal (3).
    void advance(long long v) {
        if (at_ == have_) {
            have_ = next_(xyz_.data(), normals_.data(), kVertexBatch);
            at_ = 0;
            if (have_ == 0)
                throw std::runtime_error("cannot rewrite " + in_.path() +
                                         ": the new positions end after " + std::to_string(v) +
                                         " of its " + std::to_string(vertices_) + " vertices");
        }
        current_ = at_++;
    }
    const double *position() const { return &xyz_[3 * current_]; }
    const double *normal() const { return &normals_[3 * current_]; }
    void finish() {
        double xyz[3], normal[3];
        if (at_ < have_ || next_(xyz, normal, 1) > 0)
            throw std::runtime_error("cannot rewrite " + in_.path() +
                                     ": the new positions hold more than its " +
                                     std::to_string(vertices_) + " vertices");
    }

private:
    const Input &in_;
    const VertexSource &next_;
    long long vertices_;
    std::vector<double> xyz_, normals_;
    std::size_t have_ = 0, at_ = 0, current_ = 0;
};

// ---- OFF ----

struct OffHeader {
    bool normals = false;
    long long vertices = 0, faces = 0;
    std::string text; // the header's lines as the file has them
};

OffHeader read_off_header(Input &in, TextLines &lines) {
    OffHeader h;
    lines.need(lines.next(&h.text), "empty file");
    const std::string_view magic = lines.tokens()[0];
    lines.need(magic.size() >= 3 && magic.substr(magic.size() - 3) == "OFF",
               "not an OFF file (no OFF header)");
    lines.need(magic.find('n') == std::string_view::npos &&
                   magic.find('4') == std::string_view::npos,
               "only 3D OFF is supported");
    h.normals = magic.find('N') != std::string_view::npos;
    std::size_t counts_at = 1;
    if (lines.tokens().size() == 1) {
        h.text.append(lines.line()).push_back('\n');
        lines.need(lines.next(&h.text), "missing vertex and face counts");
        counts_at = 0;
    }
    lines.need(!(lines.tokens().size() > counts_at &&
                 lines.tokens()[counts_at] == std::string_view("BINARY")),
               "binary OFF is not supported");
    h.vertices = lines.integer(counts_at, "vertex count");
    h.faces = lines.integer(counts_at + 1, "face count");
    h.text.append(lines.line()).push_back('\n');
    const long long room = in.remaining();
    lines.need(h.vertices >= 0 && h.vertices <= kMostElements && h.vertices <= room / 6,
               "vertex count " + std::to_string(h.vertices) + " is more than the file holds");
    lines.need(h.faces >= 0 && h.faces <= kMostElements && h.faces <= room / 8,
               "face count " + std::to_string(h.faces) + " is more than the file holds");
    return h;
}

StreamCounts spill_off(Input &in, RawOut<double> &positions, RawOut<std::uint32_t> &triangles) {
    TextLines lines(in);
    const OffHeader h = read_off_header(in, lines);
    for (long long v = 0; v < h.vertices; ++v) {
        if (!lines.next())
            lines.fail("the file ends after " + std::to_string(v) + " of " +
                       std::to_string(h.vertices) + " vertices");
        const double xyz[3] = {lines.real(0, "coordinate"), lines.real(1, "coordinate"),
                               lines.real(2, "coordinate")};
        positions.add(xyz, 3);
    }
    std::vector<long long> corners;
    StreamCounts counts{static_cast<std::uint64_t>(h.vertices), 0};
    for (long long f = 0; f < h.faces; ++f) {
        if (!lines.next())
            lines.fail("the file ends after " + std::to_string(f) + " of " +
                       std::to_string(h.faces) + " faces");
        const std::size_t before = triangles.batch().size();
        read_off_face(lines, f, h.vertices, corners, triangles.batch());
        counts.triangles += (triangles.batch().size() - before) / 3;
        triangles.flush_if_full();
    }
    return counts;
}

void rewrite_off(Input &in, Output &out, const VertexSource &next) {
    TextLines lines(in);
    const OffHeader h = read_off_header(in, lines);
    out.put(h.text);
    PositionFeed feed(in, next, h.vertices);
    std::vector<double> values(6);
    std::vector<int> which = {0, 1, 2};
    if (h.normals) which = {0, 1, 2, 3, 4, 5};
    std::string text, skipped;
    for (long long v = 0; v < h.vertices; ++v) {
        skipped.clear();
        if (!lines.next(&skipped))
            lines.fail("the file ends after " + std::to_string(v) + " of " +
                       std::to_string(h.vertices) + " vertices");
        text += skipped;
        lines.need(lines.tokens().size() >= which.size(), "missing coordinate");
        feed.advance(v);
        std::copy_n(feed.position(), 3, values.begin());
        std::copy_n(feed.normal(), 3, values.begin() + 3);
        replace_tokens(text, lines.line(), lines.tokens(), which, values.data(),
                       [](std::string &o, std::size_t, double x) { append_shortest(o, x, false); });
        if (text.size() >= kBuffer) {
            out.put(text);
            text.clear();
        }
    }
    out.put(text);
    feed.finish();
    in.copy_rest([&](const char *data, std::size_t n) { out.put(data, n); });
}

// ---- PLY ----

struct PlyFile {
    ply::Header header;
    std::string header_text; // the header's bytes as the file has them
    bool ascii = false, swap = false;
};

PlyFile read_ply_header(Input &in) {
    PlyFile f;
    std::string_view line;
    for (;;) {
        if (!in.line(line) || f.header_text.size() > kMostHeader)
            fail(in.path(), "header", "no end_header line");
        f.header_text.append(line).push_back('\n');
        // Where the whole-file reader ends it too: at the first "end_header", the body on the
        // next line (a header of more than kMostHeader bytes is refused here, not there).
        if (line.find("end_header") != std::string_view::npos) break;
    }
    f.header = ply::parse_header(in.path(), f.header_text);
    f.ascii = f.header.format == "ascii";
    f.swap = f.header.format == "binary_big_endian";
    if (!f.ascii && !f.swap && f.header.format != "binary_little_endian")
        fail(in.path(), "header", "unknown format '" + f.header.format + "'");
    return f;
}

// One element's records read (and, for the rewrite, patched) one at a time: a binary record's
// bytes with the place of each property's value (a list's count), or a text record's tokens.
class Records {
public:
    Records(Input &in, const PlyFile &file, const ply::Element &element)
        : in_(in), file_(file), element_(element), lines_(in), offsets_(element.properties.size()) {
    }

    // Reads record i.
    void read(long long i) {
        if (file_.ascii) {
            if (!lines_.next()) fail("the file ends before this element", i);
            token_of_.clear();
            std::size_t token = 0;
            for (const ply::Property &p : element_.properties) {
                token_of_.push_back(token);
                long long items = 1;
                if (p.list) {
                    items = lines_.integer(token++, "count");
                    if (items < 0 || items > static_cast<long long>(lines_.tokens().size() - token))
                        fail("list count " + std::to_string(items) + " is more than the file holds",
                             i);
                }
                token += static_cast<std::size_t>(items);
            }
            if (token > lines_.tokens().size()) fail("the line ends before the element does", i);
            // Every value must read as its type, as the whole-file reader demands.
            for (std::size_t k = 0; k < element_.properties.size(); ++k) {
                if (!element_.properties[k].list) {
                    value(k);
                    continue;
                }
                for (long long j = 0, n = list_size(k); j < n; ++j)
                    value(k, j);
            }
            return;
        }
        bytes_.clear();
        for (std::size_t k = 0; k < element_.properties.size(); ++k) {
            const ply::Property &p = element_.properties[k];
            offsets_[k] = bytes_.size();
            if (!p.list) {
                grab(ply::scalar_bytes(p.value), i);
                continue;
            }
            grab(ply::scalar_bytes(p.count), i);
            const double items = ply::decode(p.count, &bytes_[offsets_[k]], file_.swap);
            if (items < 0 || items * static_cast<double>(ply::scalar_bytes(p.value)) >
                                 static_cast<double>(in_.remaining()))
                fail("list count " + std::to_string(items) + " is more than the file holds", i);
            grab(static_cast<std::size_t>(items) * ply::scalar_bytes(p.value), i);
        }
    }
    // Property k's value (item j of a list).
    double value(std::size_t k, long long j = -1) const {
        const ply::Property &p = element_.properties[k];
        if (file_.ascii) {
            const std::size_t token = token_of_[k] + (p.list ? 1 + static_cast<std::size_t>(j) : 0);
            return p.value == ply::Scalar::Float32
                       ? static_cast<double>(static_cast<float>(lines_.real(token, "value")))
                   : p.value == ply::Scalar::Float64
                       ? lines_.real(token, "value")
                       : static_cast<double>(lines_.integer(token, "value"));
        }
        const std::size_t at =
            offsets_[k] + (p.list ? ply::scalar_bytes(p.count) +
                                        static_cast<std::size_t>(j) * ply::scalar_bytes(p.value)
                                  : 0);
        return ply::decode(p.value, &bytes_[at], file_.swap);
    }
    long long list_size(std::size_t k) const {
        const ply::Property &p = element_.properties[k];
        if (file_.ascii) return lines_.integer(token_of_[k], "count");
        return static_cast<long long>(ply::decode(p.count, &bytes_[offsets_[k]], file_.swap));
    }
    // The record with properties which (scalars) set to values, as the file encodes them.
    void write(std::string &out, const std::vector<int> &which, const double *values) {
        if (file_.ascii) {
            std::vector<int> tokens;
            for (int k : which)
                tokens.push_back(static_cast<int>(token_of_[static_cast<std::size_t>(k)]));
            replace_tokens(out, lines_.line(), lines_.tokens(), tokens, values,
                           [&](std::string &o, std::size_t i, double x) {
                               append_shortest(
                                   o, x,
                                   element_.properties[static_cast<std::size_t>(which[i])].value ==
                                       ply::Scalar::Float32);
                           });
            return;
        }
        for (std::size_t i = 0; i < which.size(); ++i) {
            const auto k = static_cast<std::size_t>(which[i]);
            ply::encode(element_.properties[k].value, values[i], file_.swap, &bytes_[offsets_[k]]);
        }
        out.append(reinterpret_cast<const char *>(bytes_.data()), bytes_.size());
    }
    // A text record's line as the file has it, or a binary record's bytes.
    void copy(std::string &out) const {
        if (file_.ascii)
            out.append(lines_.line()).push_back('\n');
        else
            out.append(reinterpret_cast<const char *>(bytes_.data()), bytes_.size());
    }
    [[noreturn]] void fail(const std::string &what, long long i) const {
        tools::fail(in_.path(), element_.name + " " + std::to_string(i), what);
    }

private:
    void grab(std::size_t n, long long i) {
        const std::size_t at = bytes_.size();
        bytes_.resize(at + n);
        if (!in_.bytes(bytes_.data() + at, n)) fail("the file ends inside the binary data", i);
    }
    Input &in_;
    const PlyFile &file_;
    const ply::Element &element_;
    TextLines lines_;
    std::vector<unsigned char> bytes_;
    std::vector<std::size_t> offsets_;
    std::vector<std::size_t> token_of_;
};

// The vertex element's properties the new positions replace, as the whole-file reader and
// writer take them: x, y and z (the last of each name), and where the file has normals (a
// property nx) every nx, ny and nz; as (property, source) in property order, the source 0-2 a
// coordinate of the position, 3-5 of the normal.
struct VertexLayout {
    int xyz[3] = {-1, -1, -1};
    std::vector<std::pair<int, int>> replaced;
};

VertexLayout vertex_layout(const std::string &path, const ply::Element &e, bool rewriting) {
    VertexLayout layout;
    bool normals = false;
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const ply::Property &p = e.properties[k];
        if (!p.list && p.name.size() == 1 && p.name[0] >= 'x' && p.name[0] <= 'z')
            layout.xyz[p.name[0] - 'x'] = static_cast<int>(k);
        normals = normals || (!p.list && p.name == "nx");
    }
    if (layout.xyz[0] < 0 || layout.xyz[1] < 0 || layout.xyz[2] < 0)
        fail(path, "header", "element vertex has no x, y and z");
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const ply::Property &p = e.properties[k];
        for (int c = 0; c < 3; ++c)
            if (static_cast<int>(k) == layout.xyz[c])
                layout.replaced.emplace_back(static_cast<int>(k), c);
        if (normals && !p.list && p.name.size() == 2 && p.name[0] == 'n' && p.name[1] >= 'x' &&
            p.name[1] <= 'z')
            layout.replaced.emplace_back(static_cast<int>(k), 3 + (p.name[1] - 'x'));
    }
    if (rewriting)
        for (int k : layout.xyz) {
            const ply::Property &p = e.properties[static_cast<std::size_t>(k)];
            if (p.value != ply::Scalar::Float32 && p.value != ply::Scalar::Float64)
                throw std::runtime_error("cannot rewrite " + path + ": coordinate " + p.name +
                                         " is of type " + p.type_name +
                                         ", which cannot hold new positions (float and double "
                                         "can)");
        }
    return layout;
}

StreamCounts spill_ply(Input &in, RawOut<double> &positions, RawOut<std::uint32_t> &triangles) {
    const PlyFile file = read_ply_header(in);
    StreamCounts counts;
    long long vertex_count = -1;
    std::vector<long long> corners;
    for (const ply::Element &e : file.header.elements) {
        const bool vertices = e.name == "vertex", faces = e.name == "face";
        if (!file.ascii && e.properties.empty()) continue; // holds no bytes
        VertexLayout layout;
        int indices = -1;
        if (vertices) {
            layout = vertex_layout(in.path(), e, false);
            vertex_count = e.count;
        }
        if (faces) {
            for (std::size_t k = 0; k < e.properties.size(); ++k)
                if (e.properties[k].list && (e.properties[k].name == "vertex_indices" ||
                                             e.properties[k].name == "vertex_index"))
                    indices = static_cast<int>(k);
            if (indices < 0) fail(in.path(), "header", "element face has no vertex_indices");
            if (vertex_count < 0) fail(in.path(), "header", "faces come before the vertices");
        }
        Records records(in, file, e);
        for (long long i = 0; i < e.count; ++i) {
            records.read(i);
            if (vertices) {
                double xyz[3];
                for (int c = 0; c < 3; ++c) {
                    xyz[c] = records.value(static_cast<std::size_t>(layout.xyz[c]));
                    if (!std::isfinite(xyz[c])) records.fail("coordinate not finite", i);
                }
                positions.add(xyz, 3);
            } else if (faces) {
                const auto k = static_cast<std::size_t>(indices);
                corners.clear();
                for (long long j = 0, n = records.list_size(k); j < n; ++j) {
                    const double value = records.value(k, j);
                    corners.push_back(value == std::floor(value) && std::abs(value) < 9e18
                                          ? static_cast<long long>(value)
                                          : -1);
                }
                const std::size_t before = triangles.batch().size();
                add_polygon(triangles.batch(), corners, vertex_count,
                            [&](const std::string &what) { records.fail(what, i); });
                counts.triangles += (triangles.batch().size() - before) / 3;
                triangles.flush_if_full();
            }
        }
    }
    if (vertex_count < 0) fail(in.path(), "header", "no vertex element");
    counts.vertices = static_cast<std::uint64_t>(vertex_count);
    return counts;
}

void rewrite_ply(Input &in, Output &out, const VertexSource &next) {
    const PlyFile file = read_ply_header(in);
    out.put(file.header_text);
    std::vector<double> values;
    std::string text;
    auto flush = [&] {
        out.put(text);
        text.clear();
    };
    for (const ply::Element &e : file.header.elements) {
        if (!file.ascii && e.properties.empty()) continue;
        if (e.name != "vertex") {
            Records records(in, file, e);
            for (long long i = 0; i < e.count; ++i) {
                records.read(i);
                records.copy(text);
                if (text.size() >= kBuffer) flush();
            }
            continue;
        }
        const VertexLayout layout = vertex_layout(in.path(), e, true);
        std::vector<int> which;
        for (const auto &[property, source] : layout.replaced)
            which.push_back(property);
        values.resize(which.size());
        Records records(in, file, e);
        PositionFeed feed(in, next, e.count);
        for (long long i = 0; i < e.count; ++i) {
            records.read(i);
            feed.advance(i);
            for (std::size_t r = 0; r < layout.replaced.size(); ++r) {
                const int source = layout.replaced[r].second;
                values[r] = source < 3 ? feed.position()[source] : feed.normal()[source - 3];
            }
            records.write(text, which, values.data());
            if (text.size() >= kBuffer) flush();
        }
        flush();
        feed.finish();
        // What follows the vertices is copied as it is.
        in.copy_rest([&](const char *data, std::size_t n) { out.put(data, n); });
        return;
    }
    fail(in.path(), "header", "no vertex element");
}

std::string streamed_extension(const std::string &path) {
    const std::string ext = lower_extension(path);
    if (ext != "ply" && ext != "off")
        throw std::runtime_error("cannot stream " + path +
                                 ": streamed files are PLY or OFF (by extension), not '" + ext +
                                 "'");
    return ext;
}

} // namespace

StreamCounts spill_mesh(const std::string &path, const std::string &positions_path,
                        const std::string &triangles_path) {
    const std::string ext = streamed_extension(path);
    Input in(path);
    RawOut<double> positions(positions_path);
    RawOut<std::uint32_t> triangles(triangles_path);
    const StreamCounts counts =
        ext == "ply" ? spill_ply(in, positions, triangles) : spill_off(in, positions, triangles);
    if (counts.triangles == 0) fail(path, "faces", "the file has no faces");
    positions.commit();
    triangles.commit();
    return counts;
}

void rewrite_vertices(const std::string &path, const std::string &out_path,
                      const VertexSource &next) {
    const std::string ext = streamed_extension(path);
    if (streamed_extension(out_path) != ext)
        throw std::runtime_error("cannot write " + out_path +
                                 ": a streamed rewrite keeps the "
                                 "format of " +
                                 path);
    Input in(path);
    Output out(out_path);
    if (ext == "ply")
        rewrite_ply(in, out, next);
    else
        rewrite_off(in, out, next);
    out.commit();
}

} // namespace mdn::tools
