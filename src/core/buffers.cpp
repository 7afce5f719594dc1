#include "core/buffers.hpp"

#include "core/error.hpp"
#include "core/fault_injection.hpp"
#include "core/parallel.hpp"

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>

namespace mdn {
namespace {

constexpr std::size_t kMaxElements = static_cast<std::size_t>(std::numeric_limits<int>::max());

std::size_t scalar_size(mdn_scalar type) {
    switch (type) {
    case MDN_FLOAT32: return sizeof(float);
    case MDN_FLOAT64: return sizeof(double);
    case MDN_SCALAR_MAX_ENUM: break;
    }
    throw Error(MDN_ERROR_INVALID_ARGUMENT, "unknown scalar type " +
                                                std::to_string(static_cast<int>(type)) +
                                                " (use MDN_FLOAT32 or MDN_FLOAT64)");
}

std::size_t index_size(mdn_index type) {
    switch (type) {
    case MDN_UINT32: return sizeof(std::uint32_t);
    case MDN_UINT64: return sizeof(std::uint64_t);
    case MDN_INDEX_MAX_ENUM: break;
    }
    throw Error(MDN_ERROR_INVALID_ARGUMENT, "unknown index type " +
                                                std::to_string(static_cast<int>(type)) +
                                                " (use MDN_UINT32 or MDN_UINT64)");
}

// The effective stride of a buffer of count elements of 3 values each, after checking that the
// stride holds an element and that the buffer's byte size fits in size_t.
std::size_t checked_stride(const char *what, std::size_t stride, std::size_t value_size,
                           std::size_t count) {
    const std::size_t element = 3 * value_size;
    if (stride == 0) stride = element;
    if (stride < element) {
        std::ostringstream msg;
        msg << what << " stride " << stride << " is smaller than one element (" << element
            << " bytes)";
        throw Error(MDN_ERROR_INVALID_ARGUMENT, msg.str());
    }
    if (count > 0 && (count - 1) > (std::numeric_limits<std::size_t>::max() - element) / stride) {
        std::ostringstream msg;
        msg << what << " count " << count << " with stride " << stride
            << " bytes overflows the address space";
        throw Error(MDN_ERROR_INVALID_ARGUMENT, msg.str());
    }
    return stride;
}

template <class T> T load(const unsigned char *bytes) {
    T value;
    std::memcpy(&value, bytes, sizeof value); // caller buffers need not be aligned
    return value;
}

const char *axis_name(int axis) { return axis == 0 ? "x" : axis == 1 ? "y" : "z"; }

} // namespace

Mesh copy_mesh(const PositionBuffer &positions, const TriangleBuffer &triangles, int threads) {
    MDN_FAULT_POINT();
    const std::size_t pstride =
        checked_stride("position", positions.stride, scalar_size(positions.type), positions.count);
    const std::size_t tstride =
        checked_stride("triangle", triangles.stride, index_size(triangles.type), triangles.count);
    if (positions.count == 0) throw Error(MDN_ERROR_INVALID_MESH, "the mesh has no vertices");
    if (triangles.count == 0) throw Error(MDN_ERROR_INVALID_MESH, "the mesh has no triangles");
    require_not_null(positions.data, "positions");
    require_not_null(triangles.data, "triangles");
    if (positions.count > kMaxElements || triangles.count > kMaxElements) {
        std::ostringstream msg;
        msg << "the mesh has " << positions.count << " vertices and " << triangles.count
            << " triangles; at most " << kMaxElements << " of each are supported";
        throw Error(MDN_ERROR_INVALID_MESH, msg.str());
    }

    // Copied in parallel loops (their first touch too); the first offending element, in order,
    // is then looked for by the serial check that names it.
    Mesh mesh;
    const int n = static_cast<int>(positions.count);
    mesh.positions.resize(n, 3);
    prefer_huge_pages(mesh.positions.data(), sizeof(double) * mesh.positions.size());
    const auto *pbytes = static_cast<const unsigned char *>(positions.data);
    auto coordinate = [&](int v, int axis) {
        const unsigned char *element = pbytes + static_cast<std::size_t>(v) * pstride;
        return positions.type == MDN_FLOAT64
                   ? load<double>(element + axis * sizeof(double))
                   : static_cast<double>(load<float>(element + axis * sizeof(float)));
    };
    std::atomic<bool> bad{false};
    parallel_for(threads, n, [&](int v) {
        for (int axis = 0; axis < 3; ++axis) {
            const double value = coordinate(v, axis);
            if (!std::isfinite(value)) bad = true;
            mesh.positions(v, axis) = value;
        }
    });
    for (int v = 0; bad && v < n; ++v)
        for (int axis = 0; axis < 3; ++axis) {
            const double value = coordinate(v, axis);
            if (!std::isfinite(value)) {
                std::ostringstream msg;
                msg << "vertex " << v << " has a non-finite coordinate (" << axis_name(axis)
                    << " = " << value << ")";
                throw Error(MDN_ERROR_INVALID_MESH, msg.str());
            }
        }

    const auto *tbytes = static_cast<const unsigned char *>(triangles.data);
    auto index = [&](std::size_t t, int k) -> std::uint64_t {
        const unsigned char *element = tbytes + t * tstride;
        return triangles.type == MDN_UINT64
                   ? load<std::uint64_t>(element + k * sizeof(std::uint64_t))
                   : load<std::uint32_t>(element + k * sizeof(std::uint32_t));
    };
    mesh.triangles.resize(triangles.count);
    bad = false;
    parallel_for(threads, triangles.count, [&](std::size_t t) {
        for (int k = 0; k < 3; ++k) {
            const std::uint64_t at = index(t, k);
            if (at >= positions.count) bad = true;
            mesh.triangles[t][k] = static_cast<int>(at);
        }
        const Triangle &tri = mesh.triangles[t];
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) bad = true;
    });
    for (std::size_t t = 0; bad && t < triangles.count; ++t) {
        for (int k = 0; k < 3; ++k) {
            if (index(t, k) >= positions.count) {
                std::ostringstream msg;
                msg << "triangle " << t << " uses vertex " << index(t, k) << " but the mesh has "
                    << positions.count << " vertices";
                throw Error(MDN_ERROR_INVALID_MESH, msg.str());
            }
        }
        const Triangle &tri = mesh.triangles[t];
        if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) {
            std::ostringstream msg;
            msg << "triangle " << t << " repeats a vertex (" << tri[0] << ", " << tri[1] << ", "
                << tri[2] << ")";
            throw Error(MDN_ERROR_INVALID_MESH, msg.str());
        }
    }
    return mesh;
}

Mesh import_mesh(const PositionBuffer &positions, const TriangleBuffer &triangles) {
    const int threads = resolve_threads(0);
    Mesh mesh = copy_mesh(positions, triangles, threads);
    mesh.topology = build_topology(mesh.vertex_count(), mesh.triangles, threads);
    return mesh;
}

void export_positions(const Points &positions, const std::vector<int> &original, void *data,
                      mdn_scalar type, std::size_t stride, std::size_t capacity) {
    require_not_null(data, "positions");
    const std::size_t n = static_cast<std::size_t>(positions.rows());
    stride = checked_stride("position", stride, scalar_size(type), n); // only n are written
    if (capacity < n) {
        std::ostringstream msg;
        msg << "the buffer holds " << capacity << " vertices but the mesh has " << n;
        throw Error(MDN_ERROR_INVALID_ARGUMENT, msg.str());
    }
    auto *bytes = static_cast<unsigned char *>(data);
    for (std::size_t v = 0; v < n; ++v) {
        unsigned char *element = bytes + (original.empty() ? v : std::size_t(original[v])) * stride;
        for (int axis = 0; axis < 3; ++axis) {
            const double value = positions(static_cast<Eigen::Index>(v), axis);
            if (type == MDN_FLOAT64) {
                std::memcpy(element + axis * sizeof(double), &value, sizeof value);
            } else {
                const float narrow = static_cast<float>(value);
                std::memcpy(element + axis * sizeof(float), &narrow, sizeof narrow);
            }
        }
    }
}

} // namespace mdn
