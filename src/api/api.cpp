// The C entry points: argument checks, one guarded() try/catch each, and delegation to the
// internal C++ code. Nothing else lives here.
#include "api/guarded.hpp"
#include "api/handles.hpp"
#include "api/tiled_files.hpp"
#include "core/buffers.hpp"
#include "core/denoise.hpp"
#include "core/locality.hpp"
#include "core/parallel.hpp"
#include "geometry/measures.hpp"
#include "kernels/kernels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <new>

using mdn::Error;

namespace {

// A C caller may pass any int as an enum. A negative one lies outside the C++ enum's range of
// values (the enumerators span 0 .. 2^31 - 1), so even reading it as the enum type is undefined
// behaviour: the argument's bits are read as an int first, and negative values are refused.
template <class E> bool representable(const E &value, int &raw) {
    static_assert(sizeof(E) == sizeof(int), "the C enums are int-sized");
    std::memcpy(&raw, &value, sizeof raw);
    return raw >= 0;
}

template <class E> E from_caller(const E &value, const char *what) {
    int raw = 0;
    if (!representable(value, raw))
        throw Error(MDN_ERROR_INVALID_ARGUMENT,
                    std::string("unknown ") + what + " " + std::to_string(raw));
    return static_cast<E>(raw);
}

} // namespace

using mdn::guarded;
using mdn::require_not_null;

extern "C" {

unsigned mdn_version(void) { return MDN_VERSION; }

const char *mdn_version_string(void) {
#define MDN_STR2(x) #x
#define MDN_STR(x) MDN_STR2(x)
    return MDN_STR(MDN_VERSION_MAJOR) "." MDN_STR(MDN_VERSION_MINOR) "." MDN_STR(MDN_VERSION_PATCH);
#undef MDN_STR
#undef MDN_STR2
}

const char *mdn_isa(void) { return mdn::kernels::isa_name(mdn::kernels::active_isa()); }

const char *mdn_status_string(mdn_status status_argument) {
    int raw = 0;
    if (!representable(status_argument, raw)) return "unknown status";
    switch (static_cast<mdn_status>(raw)) {
    case MDN_OK: return "ok";
    case MDN_ERROR_INVALID_ARGUMENT: return "invalid argument";
    case MDN_ERROR_INVALID_MESH: return "invalid mesh";
    case MDN_ERROR_OUT_OF_MEMORY: return "out of memory";
    case MDN_ERROR_NUMERICAL: return "numerical failure";
    case MDN_ERROR_CANCELLED: return "cancelled";
    case MDN_ERROR_INTERNAL: return "internal error";
    case MDN_STATUS_MAX_ENUM: break;
    }
    return "unknown status";
}

/* ---- meshes ---- */

} // extern "C"

namespace {

// A mesh handle's contents from validated caller buffers, in locality order: what
// mdn_mesh_create builds and mdn_mesh_set_vertices rebuilds.
mdn_mesh prepared(const mdn::PositionBuffer &positions, const mdn::TriangleBuffer &triangles) {
    // On every processor: the contract has no parameter here, and creation reports no progress,
    // so it must be short (issue #14: 1.66M vertices in about a second on 2 cores).
    const int threads = mdn::resolve_threads(0);
    const mdn::TeamScope team(threads);
    mdn::Mesh mesh = mdn::copy_mesh(positions, triangles, threads);
    mdn::Locality order = mdn::reorder_for_locality(mesh, threads);
    mesh.topology = mdn::build_topology(mesh.vertex_count(), mesh.triangles, threads);
    return {
        std::move(mesh), std::move(order.original_vertex), std::move(order.original_triangle), {}};
}

// The caller's weights in the mesh's internal order (empty: none).
std::vector<double> internal_weights(const mdn_mesh &mesh) {
    std::vector<double> weights;
    if (!mesh.weights.empty()) {
        weights.resize(mesh.weights.size());
        for (std::size_t v = 0; v < weights.size(); ++v)
            weights[v] = mesh.weights[static_cast<std::size_t>(mesh.original_vertex[v])];
    }
    return weights;
}

} // namespace

void denoise_tile(std::vector<double> &xyz, const std::vector<std::uint32_t> &triangles,
                  std::vector<double> weights, const mdn::ParamSet &params,
                  mdn::Progress &progress) {
    const std::size_t n = xyz.size() / 3;
    mdn_mesh piece = prepared({xyz.data(), MDN_FLOAT64, 0, n},
                              {triangles.data(), MDN_UINT32, 0, triangles.size() / 3});
    piece.weights = std::move(weights);
    mdn::denoise(piece.mesh, params.call(), internal_weights(piece), progress);
    mdn::export_positions(piece.mesh.positions, piece.original_vertex, xyz.data(), MDN_FLOAT64, 0,
                          n);
}

namespace {

// Marks the mesh busy for a call that writes it; fails if another such call is under way (from
// the progress callback of a run on this mesh, or from another thread against the contract).
class BusyScope {
public:
    explicit BusyScope(mdn_mesh &mesh) : busy_(mesh.busy) {
        if (busy_.exchange(true, std::memory_order_acquire))
            throw Error(MDN_ERROR_INVALID_ARGUMENT,
                        "mesh is being denoised: a progress callback may read the mesh but not "
                        "change or denoise it");
    }
    ~BusyScope() { busy_.store(false, std::memory_order_release); }
    BusyScope(const BusyScope &) = delete;
    BusyScope &operator=(const BusyScope &) = delete;

private:
    std::atomic<bool> &busy_;
};

// A per-vertex argument must have one entry per vertex of the mesh.
void require_vertex_count(const mdn_mesh &mesh, std::size_t count, const char *what) {
    const std::size_t expected = static_cast<std::size_t>(mesh.mesh.vertex_count());
    if (count != expected)
        throw Error(MDN_ERROR_INVALID_ARGUMENT, "the mesh has " + std::to_string(expected) +
                                                    " vertices; got " + std::to_string(count) +
                                                    " " + what);
}

} // namespace

extern "C" {

mdn_status mdn_mesh_create_strided(const void *positions, mdn_scalar position_type,
                                   size_t position_stride, size_t vertex_count,
                                   const void *triangles, mdn_index index_type,
                                   size_t triangle_stride, size_t triangle_count, mdn_mesh **out) {
    return guarded([&] {
        require_not_null(out, "out");
        *out = nullptr;
        *out = new mdn_mesh(prepared(
            {positions, from_caller(position_type, "scalar type"), position_stride, vertex_count},
            {triangles, from_caller(index_type, "index type"), triangle_stride, triangle_count}));
    });
}

mdn_status mdn_mesh_set_vertices_strided(mdn_mesh *mesh, const void *xyz, mdn_scalar scalar,
                                         size_t stride_bytes, size_t vertex_count) {
    return guarded([&] {
        require_not_null(mesh, "mesh");
        const BusyScope writing(*mesh);
        require_vertex_count(*mesh, vertex_count, "vertices");
        // The caller's triangles, in the caller's order and numbering, as create received them.
        mdn::FillVector<std::uint32_t> triangles(3 * mesh->mesh.triangles.size());
        mdn::parallel_for(mdn::resolve_threads(0), mesh->mesh.triangles.size(), [&](std::size_t t) {
            for (int k = 0; k < 3; ++k)
                triangles[3 * static_cast<std::size_t>(mesh->original_triangle[t]) + k] =
                    static_cast<std::uint32_t>(mesh->original_vertex[mesh->mesh.triangles[t][k]]);
        });
        mdn_mesh rebuilt =
            prepared({xyz, from_caller(scalar, "scalar type"), stride_bytes, vertex_count},
                     {triangles.data(), MDN_UINT32, 0, mesh->mesh.triangles.size()});
        // The only writes: on any failure above the mesh is unchanged. The weights are per
        // caller vertex: they stay with the vertices.
        mesh->mesh = std::move(rebuilt.mesh);
        mesh->original_vertex.swap(rebuilt.original_vertex);
        mesh->original_triangle.swap(rebuilt.original_triangle);
    });
}

mdn_status mdn_mesh_set_vertex_weights(mdn_mesh *mesh, const double *weights, size_t vertex_count) {
    return guarded([&] {
        require_not_null(mesh, "mesh");
        const BusyScope writing(*mesh);
        if (weights == nullptr) {
            mesh->weights.clear();
            return;
        }
        require_vertex_count(*mesh, vertex_count, "weights");
        for (std::size_t v = 0; v < vertex_count; ++v)
            if (!(weights[v] >= 0.0 && weights[v] <= 1.0))
                throw Error(MDN_ERROR_INVALID_ARGUMENT, "weight of vertex " + std::to_string(v) +
                                                            " is " + std::to_string(weights[v]) +
                                                            "; weights lie in [0, 1]");
        mesh->weights.assign(weights, weights + vertex_count);
    });
}

mdn_status mdn_mesh_set_vertices(mdn_mesh *mesh, const double *xyz, size_t vertex_count) {
    return mdn_mesh_set_vertices_strided(mesh, xyz, MDN_FLOAT64, 0, vertex_count);
}

mdn_status mdn_mesh_create(const double *xyz, size_t vertex_count, const uint32_t *triangles,
                           size_t triangle_count, mdn_mesh **out) {
    return mdn_mesh_create_strided(xyz, MDN_FLOAT64, 0, vertex_count, triangles, MDN_UINT32, 0,
                                   triangle_count, out);
}

void mdn_mesh_destroy(mdn_mesh *mesh) { delete mesh; }

size_t mdn_mesh_vertex_count(const mdn_mesh *mesh) {
    return mesh ? static_cast<size_t>(mesh->mesh.vertex_count()) : 0;
}

size_t mdn_mesh_triangle_count(const mdn_mesh *mesh) {
    return mesh ? static_cast<size_t>(mesh->mesh.triangle_count()) : 0;
}

mdn_status mdn_mesh_get_vertices_strided(const mdn_mesh *mesh, void *positions,
                                         mdn_scalar position_type, size_t position_stride,
                                         size_t vertex_capacity) {
    return guarded([&] {
        require_not_null(mesh, "mesh");
        mdn::export_positions(mesh->mesh.positions, mesh->original_vertex, positions,
                              from_caller(position_type, "scalar type"), position_stride,
                              vertex_capacity);
    });
}

mdn_status mdn_mesh_get_vertices(const mdn_mesh *mesh, double *xyz, size_t vertex_capacity) {
    return mdn_mesh_get_vertices_strided(mesh, xyz, MDN_FLOAT64, 0, vertex_capacity);
}

mdn_status mdn_mesh_estimate_noise(const mdn_mesh *mesh, double *sigma) {
    return mdn::guarded([&] {
        require_not_null(mesh, "mesh");
        require_not_null(sigma, "sigma");
        *sigma = mdn::measure_noise(mesh->mesh);
    });
}

mdn_status mdn_mesh_mean_edge_length(const mdn_mesh *mesh, double *length) {
    return mdn::guarded([&] {
        require_not_null(mesh, "mesh");
        require_not_null(length, "length");
        *length = mdn::mean_edge_length(mesh->mesh, mesh->mesh.positions, mdn::resolve_threads(0));
    });
}

/* ---- methods ---- */

size_t mdn_method_count(void) { return mdn::method_table().size(); }

const char *mdn_method_name(mdn_method method) {
    int raw = 0;
    if (!representable(method, raw)) return nullptr;
    const mdn::MethodSpec *spec = mdn::find_method(static_cast<mdn_method>(raw));
    return spec ? spec->name : nullptr;
}

mdn_status mdn_method_from_name(const char *name, mdn_method *method) {
    return guarded([&] {
        require_not_null(name, "name");
        require_not_null(method, "method");
        std::string valid;
        for (const mdn::MethodSpec &spec : mdn::method_table()) {
            if (std::strcmp(spec.name, name) == 0) {
                *method = spec.id;
                return;
            }
            valid += (valid.empty() ? "" : ", ") + std::string(spec.name);
        }
        throw Error(MDN_ERROR_INVALID_ARGUMENT,
                    std::string("unknown method '") + name + "'; valid methods: " + valid);
    });
}

/* ---- parameters ---- */

} // extern "C"

// C++ helpers of the entry points below (C++ linkage).
namespace {

const mdn::MethodSpec &method_spec(mdn_method method) {
    const mdn::MethodSpec *spec = mdn::find_method(method);
    if (spec == nullptr)
        throw Error(MDN_ERROR_INVALID_ARGUMENT,
                    "unknown method " + std::to_string(static_cast<int>(method)));
    return *spec;
}

// The spec of a named parameter without touching the thread's error message on failure.
const mdn::ParamSpec *find_param(const mdn_params *params, const char *name) {
    return params && name ? params->set.spec().find(name) : nullptr;
}

} // namespace

extern "C" {

mdn_status mdn_params_create(mdn_method method, mdn_params **out) {
    return guarded([&] {
        require_not_null(out, "out");
        *out = nullptr;
        *out = new mdn_params{mdn::ParamSet(method_spec(from_caller(method, "method")))};
    });
}

void mdn_params_destroy(mdn_params *params) { delete params; }

mdn_method mdn_default_method(void) { return mdn::default_method().id; }

mdn_method mdn_params_method(const mdn_params *params) {
    return params ? params->set.spec().id : mdn_default_method();
}

mdn_status mdn_params_set_int(mdn_params *params, const char *name, long long value) {
    return guarded([&] {
        require_not_null(params, "params");
        params->set.set_int(name, value);
    });
}

mdn_status mdn_params_set_double(mdn_params *params, const char *name, double value) {
    return guarded([&] {
        require_not_null(params, "params");
        params->set.set_double(name, value);
    });
}

mdn_status mdn_params_set_choice(mdn_params *params, const char *name, const char *option) {
    return guarded([&] {
        require_not_null(params, "params");
        params->set.set_choice(name, option);
    });
}

mdn_status mdn_params_get_double(const mdn_params *params, const char *name, double *value) {
    return guarded([&] {
        require_not_null(params, "params");
        require_not_null(value, "value");
        *value = params->set.value(name);
    });
}

mdn_status mdn_params_get_int(const mdn_params *params, const char *name, long long *value) {
    return guarded([&] {
        require_not_null(params, "params");
        require_not_null(value, "value");
        if (params->set.lookup(name).type == MDN_PARAM_DOUBLE)
            throw Error(MDN_ERROR_INVALID_ARGUMENT, std::string("parameter '") + name +
                                                        "' is a double; read it with "
                                                        "mdn_params_get_double");
        *value = std::llround(params->set.value(name));
    });
}

mdn_status mdn_params_get_choice(const mdn_params *params, const char *name, const char **option) {
    return guarded([&] {
        require_not_null(params, "params");
        require_not_null(option, "option");
        const mdn::ParamSpec &p = params->set.lookup(name);
        if (p.type != MDN_PARAM_CHOICE)
            throw Error(MDN_ERROR_INVALID_ARGUMENT,
                        std::string("parameter '") + name + "' is not a choice");
        *option = p.options[static_cast<size_t>(params->set.value(name))];
    });
}

size_t mdn_params_count(const mdn_params *params) {
    return params ? params->set.spec().params.size() : 0;
}

const char *mdn_params_name(const mdn_params *params, size_t index) {
    if (params == nullptr || index >= params->set.spec().params.size()) return nullptr;
    return params->set.spec().params[index].name;
}

mdn_status mdn_params_bounds(const mdn_params *params, const char *name, double *lo, double *hi) {
    return guarded([&] {
        require_not_null(params, "params");
        require_not_null(lo, "lo");
        require_not_null(hi, "hi");
        const mdn::ParamSpec &p = params->set.lookup(name);
        *lo = p.lo;
        *hi = p.hi;
    });
}

mdn_status mdn_params_type(const mdn_params *params, const char *name, mdn_param_type *type) {
    return guarded([&] {
        require_not_null(params, "params");
        require_not_null(type, "type");
        *type = params->set.lookup(name).type;
    });
}

mdn_status mdn_params_default(const mdn_params *params, const char *name, double *value) {
    return guarded([&] {
        require_not_null(params, "params");
        require_not_null(value, "value");
        *value = params->set.lookup(name).default_value;
    });
}

const char *mdn_params_description(const mdn_params *params, const char *name) {
    const mdn::ParamSpec *p = find_param(params, name);
    return p ? p->description : nullptr;
}

const char *mdn_params_choice_name(const mdn_params *params, const char *name, size_t index) {
    const mdn::ParamSpec *p = find_param(params, name);
    return p && index < p->options.size() ? p->options[index] : nullptr;
}

const char *mdn_params_preset_name(const mdn_params *params, size_t index) {
    if (params == nullptr || index >= params->set.spec().presets.size()) return nullptr;
    return params->set.spec().presets[index].name;
}

mdn_status mdn_params_apply_preset(mdn_params *params, const char *preset) {
    return guarded([&] {
        require_not_null(params, "params");
        params->set.apply_preset(preset);
    });
}

/* ---- denoising ---- */

mdn_status mdn_denoise(mdn_mesh *mesh, const mdn_params *params, mdn_progress_fn progress,
                       void *user) {
    return guarded([&] {
        require_not_null(mesh, "mesh");
        const BusyScope writing(*mesh);
        const mdn::ParamSet defaults(mdn::default_method());
        const mdn::ParamSet &set = params ? params->set : defaults;
        mdn::Progress tracker(progress, user);
        mdn::denoise(mesh->mesh, set.call(), internal_weights(*mesh), tracker);
    });
}

} // extern "C"

/* ---- tiles ---- */

namespace {

const mdn::Tile &tile_of(const mdn_tiling *tiling, std::size_t tile) {
    require_not_null(tiling, "tiling");
    if (tile >= tiling->plan.tiles.size())
        throw Error(MDN_ERROR_INVALID_ARGUMENT,
                    "tile " + std::to_string(tile) + " does not exist; the plan has " +
                        std::to_string(tiling->plan.tiles.size()) + " tiles");
    return tiling->plan.tiles[tile];
}

void require_capacity(std::size_t capacity, std::size_t needed, const char *what) {
    if (capacity < needed)
        throw Error(MDN_ERROR_INVALID_ARGUMENT,
                    std::string("the tile has ") + std::to_string(needed) + " " + what +
                        "; the buffer has room for " + std::to_string(capacity));
}

const mdn::ParamSet &params_or_default(const mdn_params *params, const mdn::ParamSet &defaults) {
    return params ? params->set : defaults;
}

// Reports of one tile's run as the k-th of `count` equal parts of the caller's progress.
struct TileProgress {
    mdn_progress_fn callback;
    void *user;
    std::size_t tile, count;
    static int forward(void *self, double fraction, const char *stage) {
        const TileProgress &p = *static_cast<const TileProgress *>(self);
        return p.callback(p.user, (static_cast<double>(p.tile) + fraction) / p.count, stage);
    }
};

// The tile's outcome (tile_outcome) from its result, tile_xyz in tile order.
mdn::TileOutcome outcome_of(const mdn_tiling &tiling, const mdn::Tile &tile,
                            const double *tile_xyz) {
    const auto n = static_cast<Eigen::Index>(tile.vertices.size());
    mdn::Points input(n, 3), result(n, 3);
    std::vector<double> weights;
    for (Eigen::Index i = 0; i < n; ++i) {
        const int v = tile.vertices[static_cast<std::size_t>(i)];
        input.row(i) = tiling.input.row(v);
        for (int k = 0; k < 3; ++k)
            result(i, k) = tile_xyz[3 * i + k];
        if (!tiling.weights.empty()) weights.push_back(tiling.weights[static_cast<std::size_t>(v)]);
    }
    mdn::Triangles triangles(tile.triangles.begin(), tile.triangles.end());
    return mdn::tile_outcome(triangles, tile.core, input, result, weights);
}

// The whole mesh's volume correction on the stitched xyz (rows in the caller's order, or the
// internal one): every free core vertex moved by the common offset along its tile's normal.
void correct_volume(const mdn_tiling &tiling, double *xyz, bool caller_order) {
    auto row_of = [&](int v) {
        return static_cast<std::size_t>(caller_order ? tiling.original_vertex[v] : v);
    };
    auto at = [&](const mdn::Tile &tile, int i) {
        const double *p = xyz + 3 * row_of(tile.vertices[static_cast<std::size_t>(i)]);
        return mdn::Vec3(p[0], p[1], p[2]);
    };
    std::vector<mdn::TileVolume> volumes;
    for (std::size_t k = 0; k < tiling.plan.tiles.size(); ++k) {
        const mdn::Tile &tile = tiling.plan.tiles[k];
        mdn::TileVolume volume = tiling.outcomes[k].volume;
        for (const mdn::Triangle &t : tile.triangles)
            if (t[0] < tile.core)
                volume.result += mdn::volume6(at(tile, t[0]), at(tile, t[1]), at(tile, t[2]));
        volumes.push_back(volume);
    }
    const double offset = mdn::volume_offset(volumes);
    for (std::size_t k = 0; k < tiling.plan.tiles.size(); ++k) {
        const mdn::Tile &tile = tiling.plan.tiles[k];
        for (int i = 0; i < tile.core; ++i) {
            const int v = tile.vertices[static_cast<std::size_t>(i)];
            if (!tiling.weights.empty() && tiling.weights[static_cast<std::size_t>(v)] == 0.0)
                continue;
            const std::size_t row = row_of(v);
            for (int c = 0; c < 3; ++c)
                xyz[3 * row + c] += offset * tiling.outcomes[k].normals[i][c];
        }
    }
}

// Writes a tile's core (rows in tile order) into positions (rows in internal order).
void stitch_core(const mdn_tiling &tiling, const mdn::Tile &tile, const double *tile_xyz,
                 double *xyz, bool caller_order) {
    for (int i = 0; i < tile.core; ++i) {
        const int v = tile.vertices[i];
        const std::size_t row =
            static_cast<std::size_t>(caller_order ? tiling.original_vertex[v] : v);
        for (int k = 0; k < 3; ++k)
            xyz[3 * row + k] = tile_xyz[3 * static_cast<std::size_t>(i) + k];
    }
}

} // namespace

extern "C" {

mdn_status mdn_tiling_create(const mdn_mesh *mesh, const mdn_params *params, size_t tile_vertices,
                             double halo_width, mdn_progress_fn progress, void *user,
                             mdn_tiling **out) {
    return guarded([&] {
        require_not_null(out, "out");
        *out = nullptr;
        require_not_null(mesh, "mesh");
        const mdn::ParamSet defaults(mdn::default_method());
        const mdn::ParamSet &set = params_or_default(params, defaults);
        mdn::Progress tracker(progress, user);
        std::vector<double> weights = internal_weights(*mesh);
        const int most = static_cast<int>(std::min<std::size_t>(tile_vertices, INT32_MAX));
        mdn::TilePlan plan = mdn::plan_tiles(mesh->mesh, set, weights, most, halo_width, tracker);
        auto tiling = std::make_unique<mdn_tiling>(mdn_tiling{
            set, std::move(plan), mesh->original_vertex, std::move(weights), {}, {}, {}});
        if (tiling->plan.correct_volume) {
            tiling->input = mesh->mesh.positions;
            tiling->outcomes.resize(tiling->plan.tiles.size());
            tiling->stitched.assign(tiling->plan.tiles.size(), 0);
        }
        *out = tiling.release();
    });
}

void mdn_tiling_destroy(mdn_tiling *tiling) { delete tiling; }

size_t mdn_tiling_count(const mdn_tiling *tiling) { return tiling ? tiling->plan.tiles.size() : 0; }

double mdn_tiling_halo_width(const mdn_tiling *tiling) {
    return tiling ? tiling->plan.halo_width : 0.0;
}

mdn_status mdn_tiling_tile_size(const mdn_tiling *tiling, size_t tile, size_t *vertex_count,
                                size_t *core_count, size_t *triangle_count) {
    return guarded([&] {
        const mdn::Tile &t = tile_of(tiling, tile);
        if (vertex_count) *vertex_count = t.vertices.size();
        if (core_count) *core_count = static_cast<size_t>(t.core);
        if (triangle_count) *triangle_count = t.triangles.size();
    });
}

mdn_status mdn_tiling_tile_vertices(const mdn_tiling *tiling, size_t tile, uint32_t *vertices,
                                    size_t capacity) {
    return guarded([&] {
        const mdn::Tile &t = tile_of(tiling, tile);
        require_not_null(vertices, "vertices");
        require_capacity(capacity, t.vertices.size(), "vertices");
        for (std::size_t i = 0; i < t.vertices.size(); ++i)
            vertices[i] = static_cast<uint32_t>(tiling->original_vertex[t.vertices[i]]);
    });
}

mdn_status mdn_tiling_tile_triangles(const mdn_tiling *tiling, size_t tile, uint32_t *triangles,
                                     size_t triangle_capacity) {
    return guarded([&] {
        const mdn::Tile &t = tile_of(tiling, tile);
        require_not_null(triangles, "triangles");
        require_capacity(triangle_capacity, t.triangles.size(), "triangles");
        for (std::size_t f = 0; f < t.triangles.size(); ++f)
            for (int k = 0; k < 3; ++k)
                triangles[3 * f + k] = static_cast<uint32_t>(t.triangles[f][k]);
    });
}

mdn_status mdn_tiling_tile_weights(const mdn_tiling *tiling, size_t tile, double *weights,
                                   size_t capacity) {
    return guarded([&] {
        const mdn::Tile &t = tile_of(tiling, tile);
        require_not_null(weights, "weights");
        require_capacity(capacity, t.vertices.size(), "vertices");
        const std::vector<double> w = mdn::tile_weights(t, tiling->weights);
        std::copy(w.begin(), w.end(), weights);
    });
}

mdn_status mdn_tiling_tile_params(const mdn_tiling *tiling, size_t tile, mdn_params **out) {
    return guarded([&] {
        require_not_null(out, "out");
        *out = nullptr;
        tile_of(tiling, tile);
        *out = new mdn_params{mdn::tile_params(tiling->plan, tiling->params, tile)};
    });
}

mdn_status mdn_tiling_stitch(const mdn_tiling *tiling, size_t tile, const double *tile_xyz,
                             size_t tile_vertex_count, double *xyz, size_t vertex_count) {
    return guarded([&] {
        const mdn::Tile &t = tile_of(tiling, tile);
        require_not_null(tile_xyz, "tile_xyz");
        require_not_null(xyz, "xyz");
        if (tile_vertex_count != t.vertices.size())
            throw Error(MDN_ERROR_INVALID_ARGUMENT, "tile " + std::to_string(tile) + " has " +
                                                        std::to_string(t.vertices.size()) +
                                                        " vertices; got " +
                                                        std::to_string(tile_vertex_count));
        if (vertex_count != tiling->original_vertex.size())
            throw Error(MDN_ERROR_INVALID_ARGUMENT,
                        "the mesh has " + std::to_string(tiling->original_vertex.size()) +
                            " vertices; got " + std::to_string(vertex_count));
        for (int i = 0; i < 3 * t.core; ++i)
            if (!std::isfinite(tile_xyz[i]))
                throw Error(MDN_ERROR_INVALID_ARGUMENT,
                            "coordinate " + std::to_string(i % 3) + " of tile vertex " +
                                std::to_string(i / 3) + " is not finite");
        if (tiling->plan.correct_volume) {
            tiling->outcomes[tile] = outcome_of(*tiling, t, tile_xyz);
            tiling->stitched[tile] = 1;
        }
        stitch_core(*tiling, t, tile_xyz, xyz, true);
    });
}

mdn_status mdn_tiling_finish(const mdn_tiling *tiling, double *xyz, size_t vertex_count) {
    return guarded([&] {
        require_not_null(tiling, "tiling");
        require_not_null(xyz, "xyz");
        if (vertex_count != tiling->original_vertex.size())
            throw Error(MDN_ERROR_INVALID_ARGUMENT,
                        "the mesh has " + std::to_string(tiling->original_vertex.size()) +
                            " vertices; got " + std::to_string(vertex_count));
        if (!tiling->plan.correct_volume) return;
        const auto missing = std::find(tiling->stitched.begin(), tiling->stitched.end(), 0);
        if (missing != tiling->stitched.end())
            throw Error(MDN_ERROR_INVALID_ARGUMENT,
                        "tile " + std::to_string(missing - tiling->stitched.begin()) +
                            " is not stitched: finish after every tile");
        correct_volume(*tiling, xyz, true);
    });
}

mdn_status mdn_denoise_tiled(mdn_mesh *mesh, const mdn_params *params, size_t tile_vertices,
                             mdn_progress_fn progress, void *user) {
    return guarded([&] {
        require_not_null(mesh, "mesh");
        const BusyScope writing(*mesh);
        const mdn::ParamSet defaults(mdn::default_method());
        const mdn::ParamSet &set = params_or_default(params, defaults);
        const std::vector<double> weights = internal_weights(*mesh);
        const int most = static_cast<int>(std::min<std::size_t>(tile_vertices, INT32_MAX));
        const std::size_t count = mdn::tile_cores(mesh->mesh, std::max(most, 1)).size() - 1;
        mdn::TilePlan plan;
        {
            TileProgress share{progress, user, 0, count + 1};
            mdn::Progress tracker(progress ? TileProgress::forward : nullptr, &share);
            plan = mdn::plan_tiles(mesh->mesh, set, weights, most, 0.0, tracker);
        }
        mdn_tiling tiling{set, std::move(plan), mesh->original_vertex, weights, {}, {}, {}};
        if (tiling.plan.correct_volume) {
            tiling.input = mesh->mesh.positions;
            tiling.outcomes.resize(tiling.plan.tiles.size());
        }
        mdn::Points result = mesh->mesh.positions; // internal order; the mesh is kept until the end
        std::vector<double> tile_xyz;
        std::vector<std::uint32_t> triangles;
        for (std::size_t k = 0; k < tiling.plan.tiles.size(); ++k) {
            const mdn::Tile &tile = tiling.plan.tiles[k];
            tile_xyz.resize(3 * tile.vertices.size());
            for (std::size_t i = 0; i < tile.vertices.size(); ++i)
                for (int c = 0; c < 3; ++c)
                    tile_xyz[3 * i + c] = mesh->mesh.positions(tile.vertices[i], c);
            triangles.resize(3 * tile.triangles.size());
            for (std::size_t f = 0; f < tile.triangles.size(); ++f)
                for (int c = 0; c < 3; ++c)
                    triangles[3 * f + c] = static_cast<std::uint32_t>(tile.triangles[f][c]);
            try {
                TileProgress share{progress, user, k + 1, count + 1};
                mdn::Progress tracker(progress ? TileProgress::forward : nullptr, &share);
                denoise_tile(tile_xyz, triangles, mdn::tile_weights(tile, tiling.weights),
                             mdn::tile_params(tiling.plan, set, k), tracker);
            } catch (const Error &e) {
                throw Error(e.status(), "tile " + std::to_string(k) + ": " + e.what());
            }
            if (tiling.plan.correct_volume)
                tiling.outcomes[k] = outcome_of(tiling, tile, tile_xyz.data());
            stitch_core(tiling, tile, tile_xyz.data(), result.data(), false);
        }
        if (tiling.plan.correct_volume) correct_volume(tiling, result.data(), false);
        mesh->mesh.positions.swap(result); // the only write: all or nothing
    });
}

mdn_status mdn_tiling_plan_files(const char *folder, const mdn_params *params, size_t tile_vertices,
                                 double halo_width, mdn_progress_fn progress, void *user,
                                 size_t *tile_count) {
    return guarded([&] {
        require_not_null(folder, "folder");
        const mdn::ParamSet defaults(mdn::default_method());
        mdn::Progress tracker(progress, user);
        const int most = static_cast<int>(std::min<std::size_t>(tile_vertices, INT32_MAX));
        const std::size_t count = mdn::plan_tile_files(folder, params_or_default(params, defaults),
                                                       most, halo_width, tracker);
        if (tile_count) *tile_count = count;
    });
}

mdn_status mdn_tiling_run_file(const char *folder, size_t tile, const mdn_params *params,
                               mdn_progress_fn progress, void *user) {
    return guarded([&] {
        require_not_null(folder, "folder");
        const mdn::ParamSet defaults(mdn::default_method());
        mdn::Progress tracker(progress, user);
        mdn::run_tile_file(folder, tile, params_or_default(params, defaults), tracker);
    });
}

mdn_status mdn_tiling_results_open(const char *folder, mdn_tiling_results **out) {
    return guarded([&] {
        require_not_null(out, "out");
        *out = nullptr;
        require_not_null(folder, "folder");
        *out = new mdn_tiling_results{mdn::TileResults(folder)};
    });
}

void mdn_tiling_results_close(mdn_tiling_results *results) { delete results; }

size_t mdn_tiling_results_vertex_count(const mdn_tiling_results *results) {
    return results ? results->reader.vertex_count() : 0;
}

mdn_status mdn_tiling_results_read(mdn_tiling_results *results, double *xyz, double *normals,
                                   size_t capacity, size_t *count) {
    return guarded([&] {
        require_not_null(results, "results");
        require_not_null(xyz, "xyz");
        const std::size_t done = results->reader.read(xyz, normals, capacity);
        if (count) *count = done;
    });
}

} // extern "C"
