#include "core/locality.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>

namespace mdn {
namespace {

// Indices 0..n-1 sorted by key, ties by index (deterministic). One scatter of (key, index)
// pairs into buckets by the highest kBucketBits bits in which keys differ, each of `threads`
// parts scattering its own block of the input (the blocks' offsets keep the buckets in index
// order), then each bucket sorted by std::sort in parallel: cache-friendly where std::sort of
// indices by key read the keys at random (a quarter of mesh creation at 1.66M vertices).
// entries: scratch of at least n elements, reused by the caller's sorts (fresh memory
// page-faults).
struct Entry {
    std::uint64_t key;
    int index;
    bool operator<(const Entry &other) const {
        return key != other.key ? key < other.key : index < other.index;
    }
};

std::vector<int> sorted_by(const FillVector<std::uint64_t> &key, std::size_t n, int threads,
                           FillVector<Entry> &entries) {
    constexpr int kBucketBits = 12, kBuckets = 1 << kBucketBits;
    auto first = [&](int part) { return n * static_cast<std::size_t>(part) / threads; };
    std::vector<std::uint64_t> differ(static_cast<std::size_t>(threads), 0);
    parallel_for(threads, threads, [&](int part) {
        for (std::size_t i = first(part); i < first(part + 1); ++i)
            differ[part] |= key[i] ^ key[0];
    });
    int shift = 0;
    for (std::uint64_t d : differ)
        while (shift < 64 && (d >> shift) >= kBuckets)
            ++shift;
    auto bucket = [shift](std::uint64_t k) { return (k >> shift) & (kBuckets - 1); };
    std::vector<std::size_t> start(static_cast<std::size_t>(threads) * kBuckets, 0);
    parallel_for(threads, threads, [&](int part) {
        std::size_t *count = &start[static_cast<std::size_t>(part) * kBuckets];
        for (std::size_t i = first(part); i < first(part + 1); ++i)
            ++count[bucket(key[i])];
    });
    std::vector<std::size_t> bucket_begin(kBuckets + 1);
    std::size_t offset = 0; // bucket by bucket, part by part within a bucket
    for (int b = 0; b < kBuckets; ++b) {
        bucket_begin[b] = offset;
        for (int part = 0; part < threads; ++part) {
            std::size_t &at = start[static_cast<std::size_t>(part) * kBuckets + b];
            const std::size_t count = at;
            at = offset;
            offset += count;
        }
    }
    bucket_begin[kBuckets] = n;
    parallel_for(threads, threads, [&](int part) {
        std::size_t *at = &start[static_cast<std::size_t>(part) * kBuckets];
        for (std::size_t i = first(part); i < first(part + 1); ++i)
            entries[at[bucket(key[i])]++] = {key[i], static_cast<int>(i)};
    });
    parallel_for(
        threads, kBuckets,
        [&](int b) {
            std::sort(entries.begin() + bucket_begin[b], entries.begin() + bucket_begin[b + 1]);
        },
        64);
    std::vector<int> order(n);
    parallel_for(threads, n, [&](std::size_t i) { order[i] = entries[i].index; });
    return order;
}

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

} // namespace

MortonCode::MortonCode(const Vec3 &lo, const Vec3 &hi) {
    const bool empty = !(lo.array() <= hi.array()).all(); // no used vertex
    lo_ = empty ? Vec3::Zero() : lo;
    const Vec3 extent = empty ? Vec3::Zero() : Vec3(hi - lo);
    const double largest = extent.maxCoeff();
    const double cells = (1 << 21) - 1;
    // A tiny (subnormal) extent would make the scale infinite, and inf or NaN is no
    // integer: the offsets are then first multiplied, exactly, by a power of two that
    // brings the extent to 2^-512 (2^+-1023 is the most a double holds).
    if (largest > 0 && !std::isfinite(cells / largest))
        unit_ = std::ldexp(1.0, -512 - std::ilogb(largest));
    scale_ = largest > 0 ? cells / (largest * unit_) : 0.0;
}

std::uint64_t MortonCode::operator()(const Vec3 &x) const {
    std::uint64_t code = 0;
    for (int k = 0; k < 3; ++k)
        code |= spread_bits(cell((x[k] - lo_[k]) * unit_ * scale_)) << k;
    return code;
}

std::uint64_t MortonCode::cell(double offset) {
    constexpr std::uint64_t last = (1 << 21) - 1;
    return offset >= static_cast<double>(last) ? last
           : offset > 0.0                      ? static_cast<std::uint64_t>(offset)
                                               : 0;
}

Locality reorder_for_locality(Mesh &mesh, int threads) {
    const int n = mesh.vertex_count(), m = mesh.triangle_count();
    std::vector<char> used(static_cast<std::size_t>(n), 0);
    for (const Triangle &t : mesh.triangles)
        for (int v : t)
            used[static_cast<std::size_t>(v)] = 1;
    Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
    for (int v = 0; v < n; ++v)
        if (used[static_cast<std::size_t>(v)]) {
            lo = lo.cwiseMin(point(mesh.positions, v));
            hi = hi.cwiseMax(point(mesh.positions, v));
        }
    const MortonCode morton(lo, hi);
    const std::size_t most = static_cast<std::size_t>(std::max(n, m));
    FillVector<std::uint64_t> key(most);
    FillVector<Entry> entries(most);
    // Unused vertices last, in their order: the used ones are numbered as without them.
    parallel_for(threads, n, [&](int v) {
        key[v] = used[static_cast<std::size_t>(v)] ? morton(point(mesh.positions, v))
                                                   : kUnusedVertexCode;
    });
    std::vector<int> original = sorted_by(key, static_cast<std::size_t>(n), threads, entries);
    std::vector<int> renamed(n);
    Points positions(n, 3);
    prefer_huge_pages(positions.data(), sizeof(double) * positions.size());
    parallel_for(threads, n, [&](int v) {
        renamed[original[v]] = v;
        positions.row(v) = mesh.positions.row(original[v]);
    });

    parallel_for(threads, m, [&](int t) {
        const Triangle &tri = mesh.triangles[t];
        key[t] = morton((point(mesh.positions, tri[0]) + point(mesh.positions, tri[1]) +
                         point(mesh.positions, tri[2])) /
                        3.0);
    });
    std::vector<int> face_order = sorted_by(key, static_cast<std::size_t>(m), threads, entries);
    Triangles triangles(static_cast<std::size_t>(m));
    parallel_for(threads, m, [&](int t) {
        for (int k = 0; k < 3; ++k)
            triangles[t][k] = renamed[mesh.triangles[face_order[t]][k]];
    });

    mesh.positions.swap(positions);
    mesh.triangles.swap(triangles);
    return {std::move(original), std::move(face_order)};
}

} // namespace mdn
