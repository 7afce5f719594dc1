#include "core/locality.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace mdn {
namespace {

// Spreads the low 21 bits of x so that two zero bits separate consecutive ones.
std::uint64_t spread_bits(std::uint64_t x) {
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
}

class MortonCode {
public:
    explicit MortonCode(const Points &p) {
        lo_ = p.colwise().minCoeff().transpose();
        const Vec3 extent = p.colwise().maxCoeff().transpose() - lo_;
        const double largest = extent.maxCoeff();
        const double cells = (1 << 21) - 1;
        // A tiny (subnormal) extent would make the scale infinite, and inf or NaN is no
        // integer: the offsets are then first multiplied, exactly, by a power of two that
        // brings the extent to 2^-512 (2^+-1023 is the most a double holds).
        if (largest > 0 && !std::isfinite(cells / largest))
            unit_ = std::ldexp(1.0, -512 - std::ilogb(largest));
        scale_ = largest > 0 ? cells / (largest * unit_) : 0.0;
    }
    std::uint64_t operator()(const Vec3 &x) const {
        std::uint64_t code = 0;
        for (int k = 0; k < 3; ++k)
            code |= spread_bits(cell((x[k] - lo_[k]) * unit_ * scale_)) << k;
        return code;
    }

private:
    // The cell of an offset. A face centre of coordinates near the largest double overflows to
    // +-inf: it lands in the last or the first cell (a cast would be undefined behaviour).
    static std::uint64_t cell(double offset) {
        constexpr std::uint64_t last = (1 << 21) - 1;
        return offset >= static_cast<double>(last) ? last
               : offset > 0.0                      ? static_cast<std::uint64_t>(offset)
                                                   : 0;
    }

    Vec3 lo_;
    double unit_ = 1.0, scale_;
};

// Indices 0..n-1 sorted by key, ties by index (deterministic).
std::vector<int> sorted_by(const std::vector<std::uint64_t> &key) {
    std::vector<int> order(key.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return key[a] != key[b] ? key[a] < key[b] : a < b; });
    return order;
}

} // namespace

Locality reorder_for_locality(Mesh &mesh) {
    const int n = mesh.vertex_count(), m = mesh.triangle_count();
    const MortonCode morton(mesh.positions);
    std::vector<std::uint64_t> key(n);
    for (int v = 0; v < n; ++v)
        key[v] = morton(point(mesh.positions, v));
    const std::vector<int> original = sorted_by(key);
    std::vector<int> renamed(n);
    Points positions(n, 3);
    for (int v = 0; v < n; ++v) {
        renamed[original[v]] = v;
        positions.row(v) = mesh.positions.row(original[v]);
    }

    key.resize(m);
    for (int t = 0; t < m; ++t) {
        const Triangle &tri = mesh.triangles[t];
        key[t] = morton((point(mesh.positions, tri[0]) + point(mesh.positions, tri[1]) +
                         point(mesh.positions, tri[2])) /
                        3.0);
    }
    const std::vector<int> face_order = sorted_by(key);
    std::vector<Triangle> triangles(m);
    for (int t = 0; t < m; ++t)
        for (int k = 0; k < 3; ++k)
            triangles[t][k] = renamed[mesh.triangles[face_order[t]][k]];

    mesh.positions.swap(positions);
    mesh.triangles.swap(triangles);
    return {original, face_order};
}

} // namespace mdn
