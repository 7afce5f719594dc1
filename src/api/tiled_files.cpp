#include "api/tiled_files.hpp"

#include "api/handles.hpp"
#include "api/tiled.hpp"
#include "core/locality.hpp"
#include "core/parallel.hpp"
#include "core/tiling.hpp"
#include "geometry/measures.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <future>
#include <limits>
#include <numeric>
#include <random>
#include <unordered_set>
#include <utility>

namespace mdn {
namespace {

// ---- the folder's files ----

constexpr char kPlanMagic[8] = {'M', 'D', 'N', 'P', 'L', 'A', 'N', '1'};
constexpr char kTileMagic[8] = {'M', 'D', 'N', 'T', 'I', 'L', 'E', '1'};
constexpr char kResultMagic[8] = {'M', 'D', 'N', 'R', 'S', 'L', 'T', '1'};
constexpr std::size_t kBucketBytes = std::size_t{32} << 20; // all buckets' buffers together
constexpr int kHistogramBits = 12;

std::string in_folder(const std::string &folder, const std::string &name) {
    return folder + "/" + name;
}
std::string tile_file(const std::string &folder, const char *kind, std::size_t tile) {
    return in_folder(folder, std::string(kind) + "-" + std::to_string(tile));
}

[[noreturn]] void file_error(const std::string &path, const char *doing) {
    throw Error(MDN_ERROR_INVALID_ARGUMENT,
                std::string("cannot ") + doing + " " + path + ": " + std::strerror(errno));
}

class File {
public:
    File(const std::string &path, const char *mode) : path_(path) {
        errno = 0;
        file_ = std::fopen(path.c_str(), mode);
        if (!file_) file_error(path, mode[0] == 'r' ? "read" : "write");
    }
    ~File() {
        if (file_) std::fclose(file_);
    }
    File(const File &) = delete;
    File &operator=(const File &) = delete;

    std::uint64_t size() const {
        std::error_code error;
        const std::uintmax_t bytes = std::filesystem::file_size(path_, error);
        if (error)
            throw Error(MDN_ERROR_INVALID_ARGUMENT,
                        "cannot read " + path_ + ": " + error.message());
        return static_cast<std::uint64_t>(bytes);
    }
    void seek(std::uint64_t offset) {
#if defined(_WIN32)
        const int failed = _fseeki64(file_, static_cast<__int64>(offset), SEEK_SET);
#else
        const int failed = fseeko(file_, static_cast<off_t>(offset), SEEK_SET);
#endif
        if (failed != 0) file_error(path_, "read");
    }
    // Reads exactly count items (a short file is an error).
    template <class T> void get(T *data, std::size_t count) {
        if (count && std::fread(data, sizeof(T), count, file_) != count) {
            if (!std::ferror(file_)) throw Error(MDN_ERROR_INVALID_ARGUMENT, path_ + " ends early");
            file_error(path_, "read");
        }
    }
    template <class T> void put(const T *data, std::size_t count) {
        if (count && std::fwrite(data, sizeof(T), count, file_) != count)
            file_error(path_, "write");
    }
    template <class T> void put(const T &value) { put(&value, 1); }
    void close() {
        std::FILE *file = file_;
        file_ = nullptr;
        if (std::fclose(file) != 0) file_error(path_, "write");
    }

private:
    std::string path_;
    std::FILE *file_ = nullptr;
};

template <class T> std::vector<T> read_whole(const std::string &path) {
    File file(path, "rb");
    const std::uint64_t bytes = file.size();
    if (bytes % sizeof(T) != 0)
        throw Error(MDN_ERROR_INVALID_ARGUMENT, path + " is not a whole number of records");
    std::vector<T> items(static_cast<std::size_t>(bytes / sizeof(T)));
    file.get(items.data(), items.size());
    return items;
}

// Calls f(items, count, first) for the items [first, end) of a file of T, in chunks of at most
// chunk items.
template <class T, class F>
void for_each_chunk(const std::string &path, std::uint64_t first, std::uint64_t end,
                    std::size_t chunk_items, F &&f) {
    const std::uint64_t kChunk = chunk_items;
    File file(path, "rb");
    file.seek(first * sizeof(T));
    std::vector<T> chunk(static_cast<std::size_t>(std::min<std::uint64_t>(kChunk, end - first)));
    for (std::uint64_t at = first; at < end;) {
        const std::size_t count =
            static_cast<std::size_t>(std::min<std::uint64_t>(kChunk, end - at));
        file.get(chunk.data(), count);
        f(chunk.data(), count, at);
        at += count;
    }
}

// from renamed over to (std::filesystem's rename replaces an existing file on Windows too).
void replace_file(const std::string &from, const std::string &to) {
    std::error_code error;
    std::filesystem::rename(from, to, error);
    if (error)
        throw Error(MDN_ERROR_INVALID_ARGUMENT, "cannot write " + to + ": " + error.message());
}

// Written to a temporary name and renamed, so a reader never sees a partial file.
template <class Write> void write_whole(const std::string &path, Write &&write) {
    const std::string partial = path + ".partial";
    {
        File file(partial, "wb");
        write(file);
        file.close();
    }
    replace_file(partial, path);
}

// Records appended to one file per tile, buffered (each buffer flushed by reopening its file,
// so the number of open files does not grow with the tiles).
template <class Record> class Buckets {
public:
    Buckets(const std::string &folder, const char *kind, std::size_t count)
        : folder_(folder), kind_(kind), buffers_(count),
          room_(std::max<std::size_t>(64, kBucketBytes / sizeof(Record) / count)) {
        for (std::size_t k = 0; k < count; ++k)
            File(tile_file(folder_, kind_, k), "wb").close();
    }
    void add(std::size_t bucket, const Record &record) {
        std::vector<Record> &buffer = buffers_[bucket];
        buffer.push_back(record);
        if (buffer.size() >= room_) flush(bucket);
    }
    void flush() {
        for (std::size_t k = 0; k < buffers_.size(); ++k)
            flush(k);
    }

private:
    void flush(std::size_t bucket) {
        std::vector<Record> &buffer = buffers_[bucket];
        if (buffer.empty()) return;
        File file(tile_file(folder_, kind_, bucket), "ab");
        file.put(buffer.data(), buffer.size());
        file.close();
        buffer.clear();
    }
    std::string folder_;
    const char *kind_;
    std::vector<std::vector<Record>> buffers_;
    std::size_t room_;
};

// Every file of a plan carries the plan's id (random), so a tile or result of an earlier plan in
// the same folder is refused instead of read into this one.
struct PlanHeader {
    char magic[8];
    std::uint64_t id;
    char method[24];
    std::uint64_t vertex_count, triangle_count, tile_count;
    std::int64_t rounds, domain_steps, correct_volume;
    double halo_width, noise_level, mean_edge;
};

struct TileHeader {
    char magic[8];
    std::uint64_t plan, vertex_count, core, rim, triangle_count;
};

struct ResultHeader {
    char magic[8];
    std::uint64_t plan, count;
    TileVolume volume; // the tile's part in the volume correction
};

// A vertex of a tile's core, and that tile.
struct VertexRecord {
    double xyz[3];
    std::uint32_t original, tile;
};
// A triangle with its corners' tiles.
struct FaceRecord {
    std::uint32_t original, corner[3], tile[3];
};
struct ResultRecord {
    double xyz[3], normal[3];
    std::uint32_t original, padding;
};

// A vertex's place in the mesh's internal (locality) order: its Morton code, then its index.
struct Entry {
    std::uint64_t key;
    std::uint32_t original;
    bool operator<(const Entry &o) const {
        return key != o.key ? key < o.key : original < o.original;
    }
    bool operator<=(const Entry &o) const { return !(o < *this); }
};

PlanHeader read_plan(const std::string &folder, std::vector<double> *length_scale) {
    const std::string path = in_folder(folder, "plan");
    File file(path, "rb");
    PlanHeader header{};
    file.get(&header, 1);
    if (std::memcmp(header.magic, kPlanMagic, sizeof kPlanMagic) != 0)
        throw Error(MDN_ERROR_INVALID_ARGUMENT, path + " is not a tile plan");
    if (file.size() != sizeof header + header.tile_count * sizeof(double))
        throw Error(MDN_ERROR_INVALID_ARGUMENT, path + " is not a whole tile plan");
    if (length_scale) {
        length_scale->resize(static_cast<std::size_t>(header.tile_count));
        file.get(length_scale->data(), length_scale->size());
    }
    return header;
}

// ---- the planner ----

class Planner {
public:
    Planner(const std::string &folder, const ParamSet &params, Progress &progress,
            const PlanLimits &limits)
        : folder_(folder), params_(params), progress_(progress), limits_(limits),
          positions_(in_folder(folder, "positions")), triangles_(in_folder(folder, "triangles")) {}

    std::size_t run(int tile_vertices, double halo_width);

private:
    void read_counts();
    void mark_used_vertices();
    void find_box();
    Entry entry(const double *xyz, std::uint32_t v) const {
        const bool used = (used_[v >> 6] >> (v & 63)) & 1;
        return {used ? morton_(Vec3(xyz[0], xyz[1], xyz[2])) : kUnusedVertexCode, v};
    }
    std::uint32_t tile_of(const Entry &e) const {
        return static_cast<std::uint32_t>(
            std::upper_bound(thresholds_.begin(), thresholds_.end(), e) - thresholds_.begin());
    }
    std::vector<Entry> entries_at_ranks(const std::vector<std::uint64_t> &ranks) const;
    void bucket_vertices_and_faces();
    double whole_mean_edge();

    // A region of the mesh around tile k's core, in the whole mesh's vertex and triangle order.
    struct Region {
        Mesh mesh;
        std::vector<std::uint32_t> original, tile; // per region vertex: its index, its tile
        int core_begin = 0, core_end = 0;
    };
    Region region(std::uint32_t k, double halo) const;
    // work(k) for every tile, some at once; done(k, work(k)) on the calling thread, in order.
    template <class Work, class Done>
    void for_each_tile(std::uint32_t count, Work &&work, Done &&done) const;
    Region region_of(std::vector<VertexRecord> vertices, const std::vector<FaceRecord> &faces,
                     std::uint32_t k) const;
    void write_tile(std::size_t k, const Region &region, const Tile &tile) const;

    std::string folder_;
    const ParamSet &params_;
    Progress &progress_;
    PlanLimits limits_;
    std::string positions_, triangles_;
    std::uint64_t n_ = 0, m_ = 0;
    std::vector<std::uint64_t> used_; // a bit per vertex
    Vec3 lo_ = Vec3::Constant(INFINITY), hi_ = Vec3::Constant(-INFINITY);
    MortonCode morton_{Vec3::Constant(INFINITY), Vec3::Constant(-INFINITY)};
    std::uint64_t id_ = 0;          // the plan's
    std::vector<int> cores_;        // tile_cores: each core's first internal index, then n
    std::vector<Entry> thresholds_; // each core's first vertex but the first core's
};

void Planner::read_counts() {
    const std::uint64_t position_bytes = File(positions_, "rb").size();
    const std::uint64_t triangle_bytes = File(triangles_, "rb").size();
    if (position_bytes % (3 * sizeof(double)) != 0)
        throw Error(MDN_ERROR_INVALID_MESH,
                    positions_ + " holds " + std::to_string(position_bytes) +
                        " bytes, not a whole number of vertices (3 doubles each)");
    if (triangle_bytes % (3 * sizeof(std::uint32_t)) != 0)
        throw Error(MDN_ERROR_INVALID_MESH,
                    triangles_ + " holds " + std::to_string(triangle_bytes) +
                        " bytes, not a whole number of triangles (3 uint32 each)");
    n_ = position_bytes / (3 * sizeof(double));
    m_ = triangle_bytes / (3 * sizeof(std::uint32_t));
    if (n_ == 0) throw Error(MDN_ERROR_INVALID_MESH, "the mesh has no vertices");
    if (m_ == 0) throw Error(MDN_ERROR_INVALID_MESH, "the mesh has no triangles");
    constexpr std::uint64_t most = std::numeric_limits<int>::max();
    if (n_ > most || m_ > most)
        throw Error(MDN_ERROR_INVALID_MESH,
                    "the mesh has " + std::to_string(n_) + " vertices and " + std::to_string(m_) +
                        " triangles; at most " + std::to_string(most) + " of each are supported");
}

void Planner::mark_used_vertices() {
    used_.assign(static_cast<std::size_t>((n_ + 63) / 64), 0);
    for_each_chunk<std::uint32_t>(
        triangles_, 0, 3 * m_, 3 * limits_.chunk_records,
        [&](const std::uint32_t *index, std::size_t count, std::uint64_t at) {
            for (std::size_t i = 0; i < count; ++i) {
                if (index[i] >= n_)
                    throw Error(MDN_ERROR_INVALID_MESH,
                                "triangle " + std::to_string((at + i) / 3) + " has vertex index " +
                                    std::to_string(index[i]) + ", outside 0.." +
                                    std::to_string(n_ - 1));
                used_[index[i] >> 6] |= std::uint64_t{1} << (index[i] & 63);
            }
        });
}

void Planner::find_box() {
    for_each_chunk<double>(positions_, 0, 3 * n_, 3 * limits_.chunk_records,
                           [&](const double *x, std::size_t count, std::uint64_t at) {
                               for (std::size_t i = 0; i < count; ++i) {
                                   const std::uint64_t v = (at + i) / 3;
                                   if (!std::isfinite(x[i]))
                                       throw Error(MDN_ERROR_INVALID_MESH,
                                                   "vertex " + std::to_string(v) + ": coordinate " +
                                                       "xyz"[(at + i) % 3] + " is not finite");
                                   if ((used_[v >> 6] >> (v & 63)) & 1) {
                                       const int axis = static_cast<int>((at + i) % 3);
                                       lo_[axis] = std::min(lo_[axis], x[i]);
                                       hi_[axis] = std::max(hi_[axis], x[i]);
                                   }
                               }
                           });
    morton_ = MortonCode(lo_, hi_);
}

// The entries of the given ranks in the internal order, without sorting all n: each pass over
// the positions narrows every rank's range of entries by a histogram (kHistogramBits of the key,
// then of the index among equal keys), until a range is small enough to be sorted.
std::vector<Entry> Planner::entries_at_ranks(const std::vector<std::uint64_t> &ranks) const {
    struct Search {
        std::uint64_t rank;
        Entry lo{0, 0}, hi{~std::uint64_t{0}, ~std::uint32_t{0}}; // inclusive
        std::uint64_t below = 0, inside;                          // entries before lo, in range
        bool found = false;
        Entry result{};
    };
    std::vector<Search> searches;
    for (std::uint64_t r : ranks)
        searches.push_back({r, {0, 0}, {~std::uint64_t{0}, ~std::uint32_t{0}}, 0, n_, false, {}});
    constexpr std::uint64_t bins = std::uint64_t{1} << kHistogramBits;
    for (;;) {
        // The distinct ranges still searched (disjoint, or the same).
        struct Range {
            Entry lo, hi;
            bool collect;
            int shift = 0;
            bool by_key = true;
            std::vector<std::uint64_t> histogram;
            std::vector<Entry> entries;
        };
        std::vector<Range> ranges;
        for (const Search &s : searches)
            if (!s.found)
                ranges.push_back({s.lo, s.hi, s.inside <= limits_.sorted_entries, 0, true, {}, {}});
        if (ranges.empty()) break;
        std::sort(ranges.begin(), ranges.end(),
                  [](const Range &a, const Range &b) { return a.lo < b.lo; });
        ranges.erase(std::unique(ranges.begin(), ranges.end(),
                                 [](const Range &a, const Range &b) {
                                     return !(a.lo < b.lo) && !(b.lo < a.lo);
                                 }),
                     ranges.end());
        for (Range &r : ranges) {
            r.by_key = r.lo.key < r.hi.key;
            const std::uint64_t span =
                r.by_key ? r.hi.key - r.lo.key : std::uint64_t{r.hi.original} - r.lo.original;
            while ((span >> r.shift) >= bins)
                ++r.shift;
            if (!r.collect) r.histogram.assign(static_cast<std::size_t>(bins), 0);
        }
        for_each_chunk<double>(
            positions_, 0, 3 * n_, 3 * limits_.chunk_records,
            [&](const double *x, std::size_t count, std::uint64_t at) {
                for (std::size_t i = 0; i < count; i += 3) {
                    const Entry e = entry(x + i, static_cast<std::uint32_t>((at + i) / 3));
                    auto found = std::upper_bound(
                        ranges.begin(), ranges.end(), e,
                        [](const Entry &value, const Range &r) { return value < r.lo; });
                    if (found == ranges.begin()) continue;
                    Range &r = *--found;
                    if (!(e <= r.hi)) continue;
                    if (r.collect)
                        r.entries.push_back(e);
                    else
                        ++r.histogram[static_cast<std::size_t>(
                            (r.by_key ? e.key - r.lo.key
                                      : std::uint64_t{e.original} - r.lo.original) >>
                            r.shift)];
                }
            });
        for (Range &r : ranges)
            if (r.collect) std::sort(r.entries.begin(), r.entries.end());
        for (Search &s : searches) {
            if (s.found) continue;
            const Range &r = *std::find_if(ranges.begin(), ranges.end(), [&](const Range &x) {
                return !(x.lo < s.lo) && !(s.lo < x.lo);
            });
            if (r.collect) {
                s.result = r.entries[static_cast<std::size_t>(s.rank - s.below)];
                s.found = true;
                continue;
            }
            std::uint64_t b = 0;
            while (s.below + r.histogram[b] <= s.rank)
                s.below += r.histogram[b++];
            s.inside = r.histogram[b];
            const std::uint64_t width = (std::uint64_t{1} << r.shift) - 1;
            if (r.by_key) {
                s.lo = {r.lo.key + (b << r.shift), 0};
                s.hi = {std::min(r.hi.key, s.lo.key + width), ~std::uint32_t{0}};
            } else {
                const std::uint64_t first = r.lo.original + (b << r.shift);
                s.lo = {r.lo.key, static_cast<std::uint32_t>(first)};
                s.hi = {r.lo.key, static_cast<std::uint32_t>(
                                      std::min<std::uint64_t>(r.hi.original, first + width))};
            }
        }
    }
    std::vector<Entry> result;
    for (const Search &s : searches)
        result.push_back(s.result);
    return result;
}

// Writes vertices-K (each tile's core, by vertex index) and faces-K (every triangle with a
// corner in tile K's core, with its corners' tiles). The tiles of the vertices are held for
// limits_.map_vertices at a time; with more, the triangles' corner tiles are completed in passes
// through a scratch file.
void Planner::bucket_vertices_and_faces() {
    const std::size_t count = thresholds_.size() + 1;
    Buckets<VertexRecord> vertices(folder_, "vertices", count);
    const std::string corner_tiles = in_folder(folder_, "corner-tiles");
    for (std::uint64_t first = 0; first < n_; first += limits_.map_vertices) {
        const std::uint64_t end = std::min<std::uint64_t>(n_, first + limits_.map_vertices);
        std::vector<std::uint32_t> tile(static_cast<std::size_t>(end - first));
        for_each_chunk<double>(positions_, 3 * first, 3 * end, 3 * limits_.chunk_records,
                               [&](const double *x, std::size_t items, std::uint64_t at) {
                                   for (std::size_t i = 0; i < items; i += 3) {
                                       const auto v = static_cast<std::uint32_t>((at + i) / 3);
                                       const std::uint32_t t = tile_of(entry(x + i, v));
                                       tile[v - first] = t;
                                       vertices.add(t, {{x[i], x[i + 1], x[i + 2]}, v, t});
                                   }
                               });
        const bool last = end == n_;
        const bool earlier = first > 0;
        std::unique_ptr<File> in, out;
        if (earlier) in = std::make_unique<File>(corner_tiles, "rb");
        if (!last) out = std::make_unique<File>(corner_tiles + ".next", "wb");
        std::unique_ptr<Buckets<FaceRecord>> faces;
        if (last) faces = std::make_unique<Buckets<FaceRecord>>(folder_, "faces", count);
        std::vector<std::uint32_t> known(3 * limits_.chunk_records);
        for_each_chunk<std::uint32_t>(
            triangles_, 0, 3 * m_, 3 * limits_.chunk_records,
            [&](const std::uint32_t *corner, std::size_t items, std::uint64_t at) {
                if (in) in->get(known.data(), items);
                for (std::size_t i = 0; i < items; ++i) {
                    if (!in) known[i] = ~std::uint32_t{0};
                    if (corner[i] >= first && corner[i] < end) known[i] = tile[corner[i] - first];
                }
                if (out) out->put(known.data(), items);
                if (!faces) return;
                for (std::size_t i = 0; i < items; i += 3) {
                    const FaceRecord face{static_cast<std::uint32_t>((at + i) / 3),
                                          {corner[i], corner[i + 1], corner[i + 2]},
                                          {known[i], known[i + 1], known[i + 2]}};
                    for (int c = 0; c < 3; ++c)
                        if ((c == 0 || face.tile[c] != face.tile[0]) &&
                            (c < 2 || face.tile[c] != face.tile[1]))
                            faces->add(face.tile[c], face);
                }
            });
        in.reset();
        if (out) {
            out->close();
            out.reset();
            replace_file(corner_tiles + ".next", corner_tiles);
        }
        if (faces) faces->flush();
        progress_.report(0.1 + 0.1 * static_cast<double>(end) / static_cast<double>(n_), "plan");
    }
    vertices.flush();
    std::remove(corner_tiles.c_str());
}

// A tile's vertex file, sorted by vertex index, for lookups.
class TileVertices {
public:
    TileVertices(const std::string &folder) : folder_(folder) {}
    const VertexRecord &find(std::uint32_t tile, std::uint32_t v) {
        const std::vector<VertexRecord> &records = load(tile);
        const auto at = std::lower_bound(
            records.begin(), records.end(), v,
            [](const VertexRecord &r, std::uint32_t value) { return r.original < value; });
        if (at == records.end() || at->original != v)
            throw Error(MDN_ERROR_INTERNAL,
                        "vertex " + std::to_string(v) + " is not in tile " + std::to_string(tile));
        return *at;
    }
    const std::vector<VertexRecord> &load(std::uint32_t tile) {
        auto found = std::find_if(cache_.begin(), cache_.end(),
                                  [&](const auto &entry) { return entry.first == tile; });
        if (found != cache_.end()) return found->second;
        if (cache_.size() >= kCached) cache_.erase(cache_.begin());
        cache_.emplace_back(tile, read_whole<VertexRecord>(tile_file(folder_, "vertices", tile)));
        return cache_.back().second;
    }

private:
    static constexpr std::size_t kCached = 4;
    std::string folder_;
    std::vector<std::pair<std::uint32_t, std::vector<VertexRecord>>> cache_;
};

Planner::Region Planner::region_of(std::vector<VertexRecord> vertices,
                                   const std::vector<FaceRecord> &faces, std::uint32_t k) const {
    Region region;
    std::vector<std::pair<Entry, std::uint32_t>> order(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i)
        order[i] = {entry(vertices[i].xyz, vertices[i].original), static_cast<std::uint32_t>(i)};
    std::sort(order.begin(), order.end());
    const int n = static_cast<int>(order.size());
    region.mesh.positions.resize(n, 3);
    region.original.resize(order.size());
    region.tile.resize(order.size());
    for (int i = 0; i < n; ++i) {
        const VertexRecord &r = vertices[order[static_cast<std::size_t>(i)].second];
        for (int c = 0; c < 3; ++c)
            region.mesh.positions(i, c) = r.xyz[c];
        region.original[static_cast<std::size_t>(i)] = r.original;
        region.tile[static_cast<std::size_t>(i)] = r.tile;
    }
    // Region index by vertex index.
    std::vector<std::pair<std::uint32_t, int>> index(order.size());
    for (int i = 0; i < n; ++i)
        index[static_cast<std::size_t>(i)] = {region.original[static_cast<std::size_t>(i)], i};
    std::sort(index.begin(), index.end());
    auto local = [&](std::uint32_t v) {
        return std::lower_bound(index.begin(), index.end(), std::make_pair(v, -1))->second;
    };
    std::vector<std::pair<Entry, Triangle>> triangles(faces.size());
    for (std::size_t f = 0; f < faces.size(); ++f) {
        const Triangle t = {local(faces[f].corner[0]), local(faces[f].corner[1]),
                            local(faces[f].corner[2])};
        const Vec3 centre =
            (point(region.mesh.positions, t[0]) + point(region.mesh.positions, t[1]) +
             point(region.mesh.positions, t[2])) /
            3.0;
        triangles[f] = {{morton_(centre), faces[f].original}, t};
    }
    std::sort(triangles.begin(), triangles.end(),
              [](const auto &a, const auto &b) { return a.first < b.first; });
    region.mesh.triangles.resize(triangles.size());
    for (std::size_t f = 0; f < triangles.size(); ++f)
        region.mesh.triangles[f] = triangles[f].second;
    region.mesh.topology = build_topology(n, region.mesh.triangles, 1);
    // The core: the region's vertices from the tile's first entry up to the next tile's.
    auto first_of = [&](std::uint32_t tile) {
        if (tile == 0) return 0;
        if (tile > thresholds_.size()) return n;
        const Entry &start = thresholds_[tile - 1];
        return static_cast<int>(
            std::lower_bound(order.begin(), order.end(), start,
                             [](const auto &a, const Entry &b) { return a.first < b; }) -
            order.begin());
    };
    region.core_begin = first_of(k);
    region.core_end = first_of(k + 1);
    return region;
}

// Tile k's core, every vertex within halo (along the edges) of it, and the triangles around
// them: whatever TileBuilder reads when it grows the tile in the whole mesh. A vertex within
// halo of the core or of its one-ring is within halo in space too, so only the vertices in
// cells of side halo next to a cell of the core or its one-ring are kept, from tiles found by
// following the triangles out of the core until no kept vertex has a neighbour in a tile not
// read; the kept vertices' neighbours outside come along (with their positions) as the rim
// TileBuilder checks. halo < 0: the core and its one-ring only (what the core's edges need).
Planner::Region Planner::region(std::uint32_t k, double halo) const {
    TileVertices lookup(folder_);
    const std::vector<VertexRecord> core =
        read_whole<VertexRecord>(tile_file(folder_, "vertices", k));
    const std::vector<FaceRecord> core_faces =
        read_whole<FaceRecord>(tile_file(folder_, "faces", k));
    auto by_index = [](const VertexRecord &a, const VertexRecord &b) {
        return a.original < b.original;
    };
    std::vector<std::uint32_t> tiles = {k}; // the tiles read, sorted
    auto read = [&](std::uint32_t t) { return std::binary_search(tiles.begin(), tiles.end(), t); };
    // Cells of side at least halo (coarse enough for 21 bits an axis), and the set of those next
    // to a cell of the core or its one-ring.
    const Vec3 extent = (hi_ - lo_).cwiseMax(Vec3::Zero());
    const double side = std::max({halo, extent.maxCoeff() / 2.0e6, 1e-300});
    auto cell_of = [&](const double *x, const int *shift) {
        std::uint64_t code = 0;
        for (int c = 0; c < 3; ++c) {
            const double offset = std::floor((x[c] - lo_[c]) / side) + 1.0 + shift[c];
            code = code << 21 | static_cast<std::uint64_t>(std::clamp(offset, 0.0, 2097151.0));
        }
        return code;
    };
    constexpr int kHere[3] = {0, 0, 0};
    struct CellHash {
        std::size_t operator()(std::uint64_t c) const {
            return static_cast<std::size_t>((c * 0x9e3779b97f4a7c15ULL) >> 16);
        }
    };
    std::unordered_set<std::uint64_t, CellHash> near;
    auto add_around = [&](const double *x) {
        for (int d = 0; d < 27; ++d) {
            const int shift[3] = {d % 3 - 1, d / 3 % 3 - 1, d / 9 - 1};
            near.insert(cell_of(x, shift));
        }
    };
    if (halo >= 0.0) {
        for (const VertexRecord &r : core)
            add_around(r.xyz);
        std::vector<std::pair<std::uint32_t, std::uint32_t>> ring; // (tile, vertex)
        for (const FaceRecord &f : core_faces)
            for (int c = 0; c < 3; ++c)
                if (f.tile[c] != k) ring.emplace_back(f.tile[c], f.corner[c]);
        std::sort(ring.begin(), ring.end());
        ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
        for (const auto &[t, v] : ring) {
            add_around(lookup.find(t, v).xyz);
            tiles.push_back(t);
        }
        std::sort(tiles.begin(), tiles.end());
        tiles.erase(std::unique(tiles.begin(), tiles.end()), tiles.end());
    }
    for (;;) {
        std::vector<VertexRecord> kept = core;
        for (std::uint32_t t : tiles)
            if (t != k)
                for (const VertexRecord &r : lookup.load(t))
                    if (near.count(cell_of(r.xyz, kHere))) kept.push_back(r);
        std::sort(kept.begin(), kept.end(), by_index);
        // A bit per vertex of the mesh, as the used vertices': the test runs for every corner
        // of every triangle read.
        std::vector<std::uint64_t> kept_bits(used_.size(), 0);
        for (const VertexRecord &r : kept)
            kept_bits[r.original >> 6] |= std::uint64_t{1} << (r.original & 63);
        auto is_kept = [&](std::uint32_t v) { return (kept_bits[v >> 6] >> (v & 63)) & 1; };
        std::vector<FaceRecord> faces;
        for (std::uint32_t t : tiles) {
            const std::vector<FaceRecord> file =
                t == k ? core_faces : read_whole<FaceRecord>(tile_file(folder_, "faces", t));
            for (const FaceRecord &f : file) {
                if (!is_kept(f.corner[0]) && !is_kept(f.corner[1]) && !is_kept(f.corner[2]))
                    continue;
                // Each triangle once: from the file of its first corner's tile among those read.
                std::uint32_t owner = ~std::uint32_t{0};
                for (int c = 0; c < 3; ++c)
                    if (f.tile[c] < owner && read(f.tile[c])) owner = f.tile[c];
                if (owner == t) faces.push_back(f);
            }
        }
        // The kept vertices' neighbours outside them: in a cell near the core, their tile must
        // be read as well (they may be within the halo); else they are the rim's neighbours.
        std::vector<std::pair<std::uint32_t, std::uint32_t>> outside; // (tile, vertex)
        for (const FaceRecord &f : faces)
            for (int c = 0; c < 3; ++c)
                if (!is_kept(f.corner[c])) outside.emplace_back(f.tile[c], f.corner[c]);
        std::sort(outside.begin(), outside.end());
        outside.erase(std::unique(outside.begin(), outside.end()), outside.end());
        std::vector<VertexRecord> vertices = std::move(kept);
        std::vector<std::uint32_t> more;
        for (const auto &[t, v] : outside) {
            const VertexRecord &r = lookup.find(t, v);
            if (halo >= 0.0 && !read(t) && near.count(cell_of(r.xyz, kHere))) more.push_back(t);
            vertices.push_back(r);
        }
        if (more.empty()) return region_of(std::move(vertices), faces, k);
        tiles.insert(tiles.end(), more.begin(), more.end());
        std::sort(tiles.begin(), tiles.end());
        tiles.erase(std::unique(tiles.begin(), tiles.end()), tiles.end());
    }
}

template <class Work, class Done>
void Planner::for_each_tile(std::uint32_t count, Work &&work, Done &&done) const {
    // Two tiles at a time where two processors are free: the calling thread's, which reports,
    // and one beside it (more would hold more neighbourhoods at once).
    const std::uint32_t lanes = std::min(2, resolve_threads(0));
    for (std::uint32_t k = 0; k < count; k += lanes) {
        std::future<decltype(work(k))> beside;
        if (lanes > 1 && k + 1 < count) beside = std::async(std::launch::async, work, k + 1);
        done(k, work(k));
        if (beside.valid()) done(k + 1, beside.get());
    }
}

double Planner::whole_mean_edge() {
    // mean_edge_length's sum: each vertex's edges to later vertices, summed in blocks of
    // kSumBlock vertices of the internal order, the blocks' sums in order.
    Eigen::Vector2d total(0.0, 0.0), block(0.0, 0.0);
    std::int64_t index = 0;
    const auto count = static_cast<std::uint32_t>(cores_.size() - 1);
    for_each_tile(
        count,
        [&](std::uint32_t k) {
            const Region r = region(k, -1.0);
            std::vector<Eigen::Vector2d> terms;
            for (int v = r.core_begin; v < r.core_end; ++v)
                terms.push_back(edges_to_later(r.mesh, r.mesh.positions, v));
            return terms;
        },
        [&](std::uint32_t k, const std::vector<Eigen::Vector2d> &terms) {
            for (const Eigen::Vector2d &term : terms) {
                if (index % kSumBlock == 0 && index > 0) {
                    total += block;
                    block = Eigen::Vector2d(0.0, 0.0);
                }
                block += term;
                ++index;
            }
            progress_.report(0.2 + 0.2 * (k + 1) / count, "plan");
        });
    total += block;
    return total[1] > 0.0 ? total[0] / total[1] : 0.0;
}

void Planner::write_tile(std::size_t k, const Region &region, const Tile &tile) const {
    write_whole(tile_file(folder_, "tile", k), [&](File &file) {
        TileHeader header{};
        std::memcpy(header.magic, kTileMagic, sizeof kTileMagic);
        header.plan = id_;
        header.vertex_count = tile.vertices.size();
        header.core = static_cast<std::uint64_t>(tile.core);
        header.rim = static_cast<std::uint64_t>(tile.rim);
        header.triangle_count = tile.triangles.size();
        file.put(header);
        std::vector<std::uint32_t> original(tile.vertices.size()), owner(tile.vertices.size());
        std::vector<double> xyz(3 * tile.vertices.size());
        for (std::size_t i = 0; i < tile.vertices.size(); ++i) {
            original[i] = region.original[static_cast<std::size_t>(tile.vertices[i])];
            owner[i] = region.tile[static_cast<std::size_t>(tile.vertices[i])];
            for (int c = 0; c < 3; ++c)
                xyz[3 * i + c] = region.mesh.positions(tile.vertices[i], c);
        }
        file.put(original.data(), original.size());
        file.put(owner.data(), owner.size());
        file.put(xyz.data(), xyz.size());
        std::vector<std::uint32_t> triangles;
        triangles.reserve(3 * tile.triangles.size());
        for (const Triangle &t : tile.triangles)
            for (int c : t)
                triangles.push_back(static_cast<std::uint32_t>(c));
        file.put(triangles.data(), triangles.size());
    });
}

std::size_t Planner::run(int tile_vertices, double halo_width) {
    const gradient_nlm::Options &options =
        std::any_cast<const gradient_nlm::Options &>(params_.options()); // tiled_options checked
    // A plan that fails leaves no plan: the tiles of an earlier one would not match.
    std::remove(in_folder(folder_, "plan").c_str());
    id_ = (static_cast<std::uint64_t>(std::random_device{}()) << 32 ^ std::random_device{}()) ^
          static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
    read_counts();
    mark_used_vertices();
    find_box();
    progress_.report(0.05, "plan");
    // tile_cores of the whole mesh, and each core's first entry.
    const int n = static_cast<int>(n_);
    const int count = std::max(1, (n + tile_vertices - 1) / tile_vertices);
    for (int k = 0; k <= count; ++k)
        cores_.push_back(static_cast<int>(static_cast<long long>(n) * k / count));
    std::vector<std::uint64_t> ranks(cores_.begin() + 1, cores_.end() - 1);
    thresholds_ = entries_at_ranks(ranks);
    progress_.report(0.1, "plan");
    bucket_vertices_and_faces();
    const double mean_edge = whole_mean_edge();

    TilePlan plan;
    plan.rounds = options.iterations;
    PlanFacts facts(params_, mean_edge);
    if (count > 1) {
        if (plan.rounds == 0) {
            const std::uint32_t middle = static_cast<std::uint32_t>(count / 2);
            const double probe_halo = halo_width_for(params_) * mean_edge;
            const Region r = region(middle, probe_halo);
            const Tile probe = TileBuilder(r.mesh).build(r.core_begin, r.core_end, probe_halo);
            const double scale =
                tile_facts(r.mesh, probe, params_, {}, mean_edge, n, cores_[middle]).length_scale;
            plan.rounds = calibrated_rounds(r.mesh, params_, {}, probe, scale, progress_);
        }
        plan.halo_width = halo_width > 0.0 ? halo_width : halo_width_for(params_);
    }
    const double halo = plan.halo_width * mean_edge;
    for_each_tile(
        static_cast<std::uint32_t>(count),
        [&](std::uint32_t k) {
            const Region r = region(k, count > 1 ? halo : -1.0);
            const Tile tile =
                TileBuilder(r.mesh).build(r.core_begin, r.core_end, count > 1 ? halo : 0.0);
            write_tile(k, r, tile);
            return count > 1 ? tile_facts(r.mesh, tile, params_, {}, mean_edge, n, cores_[k])
                             : TileFacts{1.0, {}, {}};
        },
        [&](std::uint32_t k, TileFacts &&tile) {
            plan.length_scale.push_back(tile.length_scale);
            facts.add(std::move(tile));
            progress_.report(0.4 + 0.6 * (k + 1) / count, "plan");
        });
    if (count > 1) facts.finish(plan);
    for (std::uint32_t k = 0; k < static_cast<std::uint32_t>(count); ++k) {
        std::remove(tile_file(folder_, "vertices", k).c_str());
        std::remove(tile_file(folder_, "faces", k).c_str());
    }
    write_whole(in_folder(folder_, "plan"), [&](File &file) {
        PlanHeader header{};
        std::memcpy(header.magic, kPlanMagic, sizeof kPlanMagic);
        header.id = id_;
        std::strncpy(header.method, params_.spec().name, sizeof header.method - 1);
        header.vertex_count = n_;
        header.triangle_count = m_;
        header.tile_count = static_cast<std::uint64_t>(count);
        header.rounds = plan.rounds;
        header.domain_steps = plan.domain_steps;
        header.correct_volume = plan.correct_volume ? 1 : 0;
        header.halo_width = plan.halo_width;
        header.noise_level = plan.noise_level;
        header.mean_edge = mean_edge;
        file.put(header);
        file.put(plan.length_scale.data(), plan.length_scale.size());
    });
    return static_cast<std::size_t>(count);
}

struct TileData {
    TileHeader header{};
    std::vector<std::uint32_t> original, owner; // per vertex: its index, the tile of its core
    std::vector<double> xyz;
    std::vector<std::uint32_t> triangles;
};

TileData read_tile(const std::string &folder, std::size_t k) {
    const std::string path = tile_file(folder, "tile", k);
    File file(path, "rb");
    TileData tile;
    file.get(&tile.header, 1);
    if (std::memcmp(tile.header.magic, kTileMagic, sizeof kTileMagic) != 0)
        throw Error(MDN_ERROR_INVALID_ARGUMENT, path + " is not a tile");
    const auto n = static_cast<std::size_t>(tile.header.vertex_count);
    const std::uint64_t m = tile.header.triangle_count;
    if (n > file.size() || m > file.size() ||
        file.size() != sizeof tile.header + n * (2 * sizeof(std::uint32_t) + 3 * sizeof(double)) +
                           m * 3 * sizeof(std::uint32_t))
        throw Error(MDN_ERROR_INVALID_ARGUMENT, path + " is not a whole tile");
    tile.original.resize(n);
    tile.owner.resize(n);
    tile.xyz.resize(3 * n);
    tile.triangles.resize(3 * static_cast<std::size_t>(tile.header.triangle_count));
    file.get(tile.original.data(), n);
    file.get(tile.owner.data(), n);
    file.get(tile.xyz.data(), tile.xyz.size());
    file.get(tile.triangles.data(), tile.triangles.size());
    const bool indices_in_range = std::all_of(tile.triangles.begin(), tile.triangles.end(),
                                              [&](std::uint32_t v) { return v < n; });
    if (tile.header.core > n || tile.header.rim > n - tile.header.core || !indices_in_range)
        throw Error(MDN_ERROR_INVALID_ARGUMENT, path + " is not a tile of this library");
    return tile;
}

} // namespace

std::size_t plan_tile_files(const std::string &folder, const ParamSet &params, int tile_vertices,
                            double halo_width, Progress &progress, const PlanLimits &limits) {
    tiled_options(params, tile_vertices, halo_width);
    if (limits.map_vertices < 1 || limits.sorted_entries < 1 || limits.chunk_records < 1)
        throw Error(MDN_ERROR_INVALID_ARGUMENT, "the planner's limits must be positive");
    return Planner(folder, params, progress, limits).run(tile_vertices, halo_width);
}

void run_tile_file(const std::string &folder, std::size_t k, const ParamSet &params,
                   Progress &progress) {
    TilePlan plan;
    const PlanHeader header = read_plan(folder, &plan.length_scale);
    if (k >= header.tile_count)
        throw Error(MDN_ERROR_INVALID_ARGUMENT, "tile " + std::to_string(k) +
                                                    " is not in the plan (" +
                                                    std::to_string(header.tile_count) + " tiles)");
    if (std::strncmp(header.method, params.spec().name, sizeof header.method) != 0)
        throw Error(MDN_ERROR_INVALID_ARGUMENT, std::string("the plan is for method ") +
                                                    header.method + ", not " + params.spec().name);
    plan.rounds = static_cast<int>(header.rounds);
    plan.domain_steps = static_cast<int>(header.domain_steps);
    plan.halo_width = header.halo_width;
    plan.noise_level = header.noise_level;
    TileData tile = read_tile(folder, k);
    if (tile.header.plan != header.id)
        throw Error(MDN_ERROR_INVALID_ARGUMENT,
                    tile_file(folder, "tile", k) + " is not of the plan in " + folder);
    const std::size_t n = tile.original.size();
    const std::size_t core = static_cast<std::size_t>(tile.header.core);
    std::vector<double> weights(n, 1.0);
    std::fill(weights.end() - static_cast<std::ptrdiff_t>(tile.header.rim), weights.end(), 0.0);
    Points input(static_cast<Eigen::Index>(n), 3);
    std::copy(tile.xyz.begin(), tile.xyz.end(), input.data());
    try {
        denoise_tile(tile.xyz, tile.triangles, std::move(weights), tile_params(plan, params, k),
                     progress);
    } catch (const Error &e) {
        throw Error(e.status(), "tile " + std::to_string(k) + ": " + e.what());
    }
    // The core's normals and the tile's part in the volume correction, from its result (the
    // tile holds every core vertex's triangles).
    Points denoised(static_cast<Eigen::Index>(n), 3);
    std::copy(tile.xyz.begin(), tile.xyz.end(), denoised.data());
    Triangles triangles(tile.triangles.size() / 3);
    for (std::size_t f = 0; f < triangles.size(); ++f)
        for (int c = 0; c < 3; ++c)
            triangles[f][c] = static_cast<int>(tile.triangles[3 * f + c]);
    const TileOutcome outcome =
        tile_outcome(triangles, static_cast<int>(core), input, denoised, {});
    const Vec3Array &normals = outcome.normals;
    std::vector<ResultRecord> records(core);
    for (std::size_t i = 0; i < core; ++i) {
        records[i] = {{tile.xyz[3 * i], tile.xyz[3 * i + 1], tile.xyz[3 * i + 2]},
                      {normals[i][0], normals[i][1], normals[i][2]},
                      tile.original[i],
                      0};
    }
    std::sort(records.begin(), records.end(),
              [](const ResultRecord &a, const ResultRecord &b) { return a.original < b.original; });
    write_whole(tile_file(folder, "result", k), [&](File &file) {
        ResultHeader result{};
        std::memcpy(result.magic, kResultMagic, sizeof kResultMagic);
        result.plan = header.id;
        result.count = records.size();
        result.volume = outcome.volume;
        file.put(result);
        file.put(records.data(), records.size());
    });
}

struct TileResults::Stream {
    std::string path;
    std::uint64_t offset = 0, size = 0; // in records
    std::vector<ResultRecord> buffer;
    std::size_t at = 0;
};

TileResults::TileResults(const std::string &folder) : folder_(folder) {
    const PlanHeader header = read_plan(folder, nullptr);
    vertex_count_ = static_cast<std::size_t>(header.vertex_count);
    const auto count = static_cast<std::size_t>(header.tile_count);
    streams_.resize(count);
    std::vector<TileVolume> volumes;
    const std::size_t room = std::max<std::size_t>(16, kBucketBytes / sizeof(ResultRecord) /
                                                           std::max<std::size_t>(1, count));
    for (std::size_t k = 0; k < count; ++k) {
        Stream &s = streams_[k];
        s.path = tile_file(folder, "result", k);
        errno = 0;
        std::FILE *probe = std::fopen(s.path.c_str(), "rb");
        if (!probe)
            throw Error(MDN_ERROR_INVALID_ARGUMENT, "tile " + std::to_string(k) +
                                                        " has no result (" + s.path + ": " +
                                                        std::strerror(errno) + "): run it first");
        std::fclose(probe);
        File file(s.path, "rb");
        ResultHeader result{};
        file.get(&result, 1);
        if (std::memcmp(result.magic, kResultMagic, sizeof kResultMagic) != 0 ||
            result.plan != header.id ||
            file.size() != sizeof result + result.count * sizeof(ResultRecord))
            throw Error(MDN_ERROR_INVALID_ARGUMENT, s.path + " is not a result of the plan in " +
                                                        folder + ": run tile " + std::to_string(k) +
                                                        " again");
        s.size = result.count;
        volumes.push_back(result.volume);
        s.buffer.reserve(room);
        refill(s);
        if (s.at < s.buffer.size()) heap_.push_back(static_cast<std::uint32_t>(k));
    }
    auto later = [&](std::uint32_t a, std::uint32_t b) {
        return streams_[a].buffer[streams_[a].at].original >
               streams_[b].buffer[streams_[b].at].original;
    };
    std::make_heap(heap_.begin(), heap_.end(), later);
    if (header.correct_volume) {
        stitched_volumes(folder, volumes);
        offset_ = volume_offset(volumes);
    }
}

// The stitched result's volume over each tile's triangles (correct_volume's in api.cpp): the
// triangles' corners at their own tiles' results, read from those tiles' result files (a few
// held at a time; a tile's triangles reach its neighbours only).
void TileResults::stitched_volumes(const std::string &folder, std::vector<TileVolume> &volumes) {
    std::vector<std::pair<std::uint32_t, std::vector<ResultRecord>>> held;
    auto results_of = [&](std::uint32_t tile) -> const std::vector<ResultRecord> & {
        for (const auto &entry : held)
            if (entry.first == tile) return entry.second;
        if (held.size() >= 8) held.erase(held.begin());
        File file(tile_file(folder, "result", tile), "rb");
        ResultHeader header{};
        file.get(&header, 1);
        std::vector<ResultRecord> records(static_cast<std::size_t>(header.count));
        file.get(records.data(), records.size());
        held.emplace_back(tile, std::move(records));
        return held.back().second;
    };
    for (std::size_t k = 0; k < volumes.size(); ++k) {
        const TileData tile = read_tile(folder, k);
        auto at = [&](std::uint32_t i) {
            const std::vector<ResultRecord> &records = results_of(tile.owner[i]);
            const auto found = std::lower_bound(
                records.begin(), records.end(), tile.original[i],
                [](const ResultRecord &r, std::uint32_t v) { return r.original < v; });
            if (found == records.end() || found->original != tile.original[i])
                throw Error(MDN_ERROR_INVALID_ARGUMENT,
                            "the tiles' results in " + folder + " hold no vertex " +
                                std::to_string(tile.original[i]) + ": they are not this plan's");
            return Vec3(found->xyz[0], found->xyz[1], found->xyz[2]);
        };
        for (std::size_t f = 0; 3 * f < tile.triangles.size(); ++f) {
            const std::uint32_t *t = &tile.triangles[3 * f];
            if (t[0] < tile.header.core) volumes[k].result += volume6(at(t[0]), at(t[1]), at(t[2]));
        }
    }
}

TileResults::~TileResults() = default;

void TileResults::refill(Stream &s) {
    const std::size_t count =
        static_cast<std::size_t>(std::min<std::uint64_t>(s.buffer.capacity(), s.size - s.offset));
    s.buffer.resize(count);
    s.at = 0;
    if (count == 0) return;
    File file(s.path, "rb");
    file.seek(sizeof(ResultHeader) + s.offset * sizeof(ResultRecord));
    file.get(s.buffer.data(), count);
    s.offset += count;
}

std::size_t TileResults::read(double *xyz, double *normals, std::size_t count) {
    auto later = [&](std::uint32_t a, std::uint32_t b) {
        return streams_[a].buffer[streams_[a].at].original >
               streams_[b].buffer[streams_[b].at].original;
    };
    std::size_t done = 0;
    for (; done < count && next_ < vertex_count_; ++done, ++next_) {
        if (heap_.empty() ||
            streams_[heap_.front()].buffer[streams_[heap_.front()].at].original != next_)
            throw Error(MDN_ERROR_INVALID_ARGUMENT, "the tiles' results in " + folder_ +
                                                        " hold no vertex " + std::to_string(next_) +
                                                        ": they are not this plan's");
        std::pop_heap(heap_.begin(), heap_.end(), later);
        Stream &s = streams_[heap_.back()];
        const ResultRecord &r = s.buffer[s.at];
        for (int c = 0; c < 3; ++c) {
            xyz[3 * done + c] = r.xyz[c] + offset_ * r.normal[c]; // as correct_volume (api.cpp)
            if (normals) normals[3 * done + c] = r.normal[c];
        }
        if (++s.at == s.buffer.size()) refill(s);
        if (s.at < s.buffer.size())
            std::push_heap(heap_.begin(), heap_.end(), later);
        else
            heap_.pop_back();
    }
    return done;
}

} // namespace mdn
