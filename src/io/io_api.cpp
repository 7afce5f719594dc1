// libmeshdenoise-io (meshdenoise_io.h): a thin C layer over the CLI's mesh files
// (tools/mesh_files.cpp, tools/mesh_formats.cpp). Every entry point catches everything.
#include <meshdenoise/meshdenoise_io.h>

#include "tools/mesh_data.hpp"
#include "tools/mesh_stream.hpp"

#include <cmath>
#include <cstring>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>

struct mdn_io_file {
    mdn::tools::MeshData data;
    mdn::tools::FileInfo info;
    std::string left_out; // the last mdn_io_left_out() answer
};

namespace {

thread_local char last_error[1024] = "";

void set_error(const char *message) noexcept {
    std::strncpy(last_error, message, sizeof last_error - 1);
    last_error[sizeof last_error - 1] = '\0';
}

// A failure with the status it maps to.
struct Failure : std::runtime_error {
    Failure(mdn_status code, const std::string &message)
        : std::runtime_error(message), status(code) {}
    mdn_status status;
};

// Runs body; maps exceptions to statuses. The formats throw std::runtime_error for a file that
// cannot be opened or written (the message starts "cannot") and for a malformed one.
template <class Body> mdn_status guarded(Body &&body) noexcept {
    try {
        body();
        return MDN_OK;
    } catch (const Failure &e) {
        set_error(e.what());
        return e.status;
    } catch (const std::bad_alloc &) {
        set_error("out of memory");
        return MDN_ERROR_OUT_OF_MEMORY;
    } catch (const std::exception &e) {
        set_error(e.what());
        return std::strncmp(e.what(), "cannot", 6) == 0 ? MDN_ERROR_INVALID_ARGUMENT
                                                        : MDN_ERROR_INVALID_MESH;
    } catch (...) {
        set_error("unknown internal error");
        return MDN_ERROR_INTERNAL;
    }
}

void require(bool ok, const char *what) {
    if (!ok) throw Failure(MDN_ERROR_INVALID_ARGUMENT, what);
}

// Streamed files are PLY or OFF: anything else is the caller's mistake, not a malformed file.
void require_streamed(const char *path) {
    const std::string extension = mdn::tools::lower_extension(path);
    if (extension != "ply" && extension != "off")
        throw Failure(MDN_ERROR_INVALID_ARGUMENT,
                      std::string("streamed files are PLY or OFF (by extension): ") + path);
}

void require_capacity(std::size_t capacity, std::size_t needed, const char *what) {
    if (capacity < needed)
        throw Failure(MDN_ERROR_INVALID_ARGUMENT, "the file has " + std::to_string(needed) + " " +
                                                      what + "; the buffer has room for " +
                                                      std::to_string(capacity));
}

void require_finite(const double *xyz, std::size_t count) {
    for (std::size_t i = 0; i < 3 * count; ++i)
        if (!std::isfinite(xyz[i]))
            throw Failure(MDN_ERROR_INVALID_MESH, "coordinate " + std::to_string(i % 3) +
                                                      " of vertex " + std::to_string(i / 3) +
                                                      " is not finite");
}

} // namespace

extern "C" {

const char *mdn_io_last_error(void) { return last_error; }

mdn_status mdn_io_read(const char *path, mdn_io_file **out) {
    return guarded([&] {
        require(out != nullptr, "out is NULL");
        *out = nullptr;
        require(path != nullptr, "path is NULL");
        auto *file = new mdn_io_file;
        try {
            file->data = mdn::tools::read_own_mesh(path, &file->info);
        } catch (...) {
            delete file;
            throw;
        }
        *out = file;
    });
}

mdn_status mdn_io_create(const double *xyz, size_t vertex_count, const uint32_t *triangles,
                         size_t triangle_count, mdn_io_file **out) {
    return guarded([&] {
        require(out != nullptr, "out is NULL");
        *out = nullptr;
        require(xyz != nullptr || vertex_count == 0, "xyz is NULL");
        require(triangles != nullptr || triangle_count == 0, "triangles is NULL");
        require_finite(xyz, vertex_count);
        for (std::size_t i = 0; i < 3 * triangle_count; ++i)
            if (triangles[i] >= vertex_count)
                throw Failure(MDN_ERROR_INVALID_MESH,
                              "triangle " + std::to_string(i / 3) + " has vertex index " +
                                  std::to_string(triangles[i]) + " of " +
                                  std::to_string(vertex_count) + " vertices");
        auto *file = new mdn_io_file;
        file->data.xyz.assign(xyz, xyz + 3 * vertex_count);
        file->data.triangles.assign(triangles, triangles + 3 * triangle_count);
        *out = file;
    });
}

void mdn_io_destroy(mdn_io_file *file) { delete file; }

size_t mdn_io_vertex_count(const mdn_io_file *file) { return file ? file->data.vertex_count() : 0; }

size_t mdn_io_triangle_count(const mdn_io_file *file) {
    return file ? file->data.triangle_count() : 0;
}

mdn_status mdn_io_get_vertices(const mdn_io_file *file, double *xyz, size_t vertex_capacity) {
    return guarded([&] {
        require(file != nullptr && xyz != nullptr, "NULL argument");
        require_capacity(vertex_capacity, file->data.vertex_count(), "vertices");
        std::memcpy(xyz, file->data.xyz.data(), sizeof(double) * file->data.xyz.size());
    });
}

mdn_status mdn_io_get_triangles(const mdn_io_file *file, uint32_t *triangles,
                                size_t triangle_capacity) {
    return guarded([&] {
        require(file != nullptr && triangles != nullptr, "NULL argument");
        require_capacity(triangle_capacity, file->data.triangle_count(), "triangles");
        std::memcpy(triangles, file->data.triangles.data(),
                    sizeof(uint32_t) * file->data.triangles.size());
    });
}

mdn_status mdn_io_set_vertices(mdn_io_file *file, const double *xyz, size_t vertex_count) {
    return guarded([&] {
        require(file != nullptr && xyz != nullptr, "NULL argument");
        if (vertex_count != file->data.vertex_count())
            throw Failure(MDN_ERROR_INVALID_ARGUMENT,
                          "the file has " + std::to_string(file->data.vertex_count()) +
                              " vertices; got " + std::to_string(vertex_count));
        require_finite(xyz, vertex_count);
        std::memcpy(file->data.xyz.data(), xyz, sizeof(double) * 3 * vertex_count);
    });
}

const char *mdn_io_format(const mdn_io_file *file) {
    return file ? file->info.format.c_str() : nullptr;
}

int mdn_io_is_binary(const mdn_io_file *file) { return file && file->info.binary ? 1 : 0; }

size_t mdn_io_property_count(const mdn_io_file *file) {
    return file ? file->info.vertex_properties.size() : 0;
}

const char *mdn_io_property_name(const mdn_io_file *file, size_t index) {
    return file && index < file->info.vertex_properties.size()
               ? file->info.vertex_properties[index].name.c_str()
               : nullptr;
}

const char *mdn_io_property_type(const mdn_io_file *file, size_t index) {
    return file && index < file->info.vertex_properties.size()
               ? file->info.vertex_properties[index].type.c_str()
               : nullptr;
}

mdn_status mdn_io_get_property(const mdn_io_file *file, size_t index, double *values,
                               size_t capacity) {
    return guarded([&] {
        require(file != nullptr && values != nullptr, "NULL argument");
        require(index < file->info.vertex_properties.size(), "no vertex property of that index");
        const std::vector<double> &property = file->info.vertex_properties[index].values;
        require_capacity(capacity, property.size(), "values");
        std::memcpy(values, property.data(), sizeof(double) * property.size());
    });
}

size_t mdn_io_comment_count(const mdn_io_file *file) {
    return file ? file->info.comments.size() : 0;
}

const char *mdn_io_comment(const mdn_io_file *file, size_t index) {
    return file && index < file->info.comments.size() ? file->info.comments[index].c_str()
                                                      : nullptr;
}

const char *mdn_io_left_out(mdn_io_file *file, const char *path) {
    if (file == nullptr || path == nullptr) return nullptr;
    const mdn_status status = guarded([&] {
        file->left_out = mdn::tools::attributes_left_out(mdn::tools::lower_extension(path),
                                                         file->data, file->info);
    });
    return status == MDN_OK ? file->left_out.c_str() : nullptr;
}

mdn_status mdn_io_write(const mdn_io_file *file, const char *path, mdn_io_encoding encoding) {
    return guarded([&] {
        require(file != nullptr && path != nullptr, "NULL argument");
        require(encoding >= MDN_IO_ENCODING_DEFAULT && encoding <= MDN_IO_ENCODING_BINARY,
                "unknown encoding");
        const std::string why = mdn::tools::cannot_write_directory(path);
        if (!why.empty()) throw Failure(MDN_ERROR_INVALID_ARGUMENT, why);
        const std::string extension = mdn::tools::lower_extension(path);
        std::optional<bool> binary;
        if (encoding != MDN_IO_ENCODING_DEFAULT)
            binary = encoding == MDN_IO_ENCODING_BINARY;
        else if (file->info.format == extension && mdn::tools::has_binary_form(extension))
            binary = file->info.binary;
        try {
            mdn::tools::write_own_mesh(path, file->data, binary, &file->info);
        } catch (const std::bad_alloc &) {
            throw;
        } catch (const std::exception &e) {
            throw Failure(MDN_ERROR_INVALID_ARGUMENT, e.what()); // nothing of the data is wrong
        }
    });
}

mdn_status mdn_io_spill(const char *path, const char *positions_path, const char *triangles_path,
                        size_t *vertex_count, size_t *triangle_count) {
    return guarded([&] {
        require(path != nullptr && positions_path != nullptr && triangles_path != nullptr,
                "NULL argument");
        require_streamed(path);
        const mdn::tools::StreamCounts counts =
            mdn::tools::spill_mesh(path, positions_path, triangles_path);
        if (vertex_count) *vertex_count = static_cast<size_t>(counts.vertices);
        if (triangle_count) *triangle_count = static_cast<size_t>(counts.triangles);
    });
}

mdn_status mdn_io_rewrite(const char *path, const char *out_path, mdn_io_vertex_source source,
                          void *user) {
    return guarded([&] {
        require(path != nullptr && out_path != nullptr && source != nullptr, "NULL argument");
        require_streamed(path);
        require_streamed(out_path);
        require(mdn::tools::lower_extension(path) == mdn::tools::lower_extension(out_path),
                "a streamed rewrite keeps the file's format: the extensions differ");
        mdn::tools::rewrite_vertices(
            path, out_path, [&](double *xyz, double *normals, std::size_t capacity) {
                size_t count = 0;
                const mdn_status status = source(user, xyz, normals, capacity, &count);
                if (status != MDN_OK)
                    throw Failure(status, "the vertex source failed (status " +
                                              std::to_string(static_cast<int>(status)) + ")");
                if (count > capacity)
                    throw Failure(MDN_ERROR_INVALID_ARGUMENT,
                                  "the vertex source gave more vertices than asked for");
                return static_cast<std::size_t>(count);
            });
    });
}

} // extern "C"
