/// @file meshdenoise.hpp
/// @brief The C++17 layer of meshdenoise: RAII handles and exceptions over the C ABI.
///
/// A header-only C++17 layer over the C ABI of meshdenoise.h and nothing else: it links against
/// the same shared library, so one binary serves C and C++ callers.
///
/// @code
///   #include <meshdenoise/meshdenoise.hpp>
///
///   meshdenoise::Mesh mesh(xyz.data(), vertex_count, triangles.data(), triangle_count);
///   meshdenoise::Params params(meshdenoise::Method::Taubin);
///   params.set("iterations", 20).set("weights", "cotangent");
///   mesh.denoise(params, [](double fraction, const char *stage) {
///       std::printf("%s %.0f%%\n", stage, 100 * fraction);
///       return false; // true cancels
///   });
///   std::vector<double> smooth = mesh.vertices();
/// @endcode
///
/// Objects own their handles (RAII; movable, not copyable). Every failing call throws
/// meshdenoise::Error, which carries the mdn_status and the library's message (mdn_last_error());
/// a failed or cancelled denoise leaves the mesh as it was. An exception thrown by a progress
/// callback cancels the run and is rethrown once the library has returned. Buffers are plain
/// pointers with counts, so std::vector, std::array and spans all fit.
#pragma once

#include <meshdenoise/meshdenoise.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

/// The C++ layer: everything here calls the C functions of meshdenoise.h and nothing else.
namespace meshdenoise {

/// A denoising method: the values of the C enum mdn_method.
enum class Method : int {
    GradientNlm = MDN_METHOD_GRADIENT_NLM, ///< Wu et al. 2011, the default
    Bilateral = MDN_METHOD_BILATERAL,      ///< Fleishman et al. 2003
    VertexNlm = MDN_METHOD_VERTEX_NLM,     ///< after Yoshizawa et al. 2006
    Taubin = MDN_METHOD_TAUBIN,            ///< Taubin 1995, lambda|mu smoothing
    Laplacian = MDN_METHOD_LAPLACIAN,      ///< explicit Laplacian smoothing
};

/// A failed library call: status() is the C status, what() the status name and the library's
/// message (mdn_last_error()).
class Error : public std::runtime_error {
public:
    /// An error of the given status; what() is "<status name>: <message>".
    Error(mdn_status status, const std::string &message)
        : std::runtime_error(std::string(mdn_status_string(status)) + ": " + message),
          status_(status) {}
    /// The C status of the failed call (never MDN_OK).
    mdn_status status() const noexcept { return status_; }

private:
    mdn_status status_;
};

namespace detail {
inline void check(mdn_status status) {
    if (status != MDN_OK) throw Error(status, mdn_last_error());
}
inline mdn_method raw(Method method) { return static_cast<mdn_method>(method); }

// Owns one C handle: destroyed with the object, moved but never copied.
template <class T, void (*Destroy)(T *)> class Handle {
public:
    Handle() = default;
    ~Handle() { Destroy(handle_); }
    Handle(Handle &&other) noexcept : handle_(std::exchange(other.handle_, nullptr)) {}
    Handle &operator=(Handle &&other) noexcept {
        std::swap(handle_, other.handle_);
        return *this;
    }
    Handle(const Handle &) = delete;
    Handle &operator=(const Handle &) = delete;

    const T *handle() const noexcept { return handle_; }
    T *handle() noexcept { return handle_; }

protected:
    T *handle_ = nullptr;
};
} // namespace detail

/// The run-time library's version, "major.minor.patch" (mdn_version_string()).
inline std::string version() { return mdn_version_string(); }

/// The method mdn_denoise() runs without parameters (mdn_default_method()).
inline Method default_method() { return static_cast<Method>(mdn_default_method()); }

/// The method's name, e.g. "gradient-nlm" (mdn_method_name()); throws Error for an unknown value.
inline std::string method_name(Method method) {
    const char *name = mdn_method_name(detail::raw(method));
    if (name == nullptr) throw Error(MDN_ERROR_INVALID_ARGUMENT, "unknown method");
    return name;
}

/// The method of that name (mdn_method_from_name()); throws Error for an unknown name.
inline Method method_from_name(const std::string &name) {
    mdn_method method;
    detail::check(mdn_method_from_name(name.c_str(), &method));
    return static_cast<Method>(method);
}

/// Parameters of one method (an mdn_params handle), starting from its defaults. The setters
/// return *this, so settings chain; an unknown name or an out-of-bounds value throws Error (a
/// value is never clamped) and leaves the parameter as it was. Every method has "strength"
/// (one smoothness knob, 0.5 = the defaults; parameters set explicitly win over it) and
/// "max_deviation" (model units, 0 = none), e.g. params.set("strength", 0.7).
class Params : public detail::Handle<mdn_params, mdn_params_destroy> {
public:
    /// The parameters of method, at their defaults (mdn_params_create()).
    explicit Params(Method method = default_method()) {
        detail::check(mdn_params_create(detail::raw(method), &handle_));
    }

    /// Takes ownership of a handle the C API created (e.g. by mdn_tiling_tile_params()).
    explicit Params(mdn_params *adopted) noexcept { handle_ = adopted; }

    /// The method these parameters belong to.
    Method method() const { return static_cast<Method>(mdn_params_method(handle_)); }

    /// Sets an integer, real or choice (by index) parameter (mdn_params_set_int()).
    Params &set(const char *name, int value) { return set(name, static_cast<long long>(value)); }
    /// Sets an integer, real or choice (by index) parameter (mdn_params_set_int()).
    Params &set(const char *name, long long value) {
        detail::check(mdn_params_set_int(handle_, name, value));
        return *this;
    }
    /// Sets a real parameter (mdn_params_set_double()).
    Params &set(const char *name, double value) {
        detail::check(mdn_params_set_double(handle_, name, value));
        return *this;
    }
    /// Sets a choice parameter by the name of its option (mdn_params_set_choice()).
    Params &set(const char *name, const char *option) {
        detail::check(mdn_params_set_choice(handle_, name, option));
        return *this;
    }
    /// Resets every parameter to its default, then applies the named preset, e.g. "paper"
    /// (mdn_params_apply_preset()).
    Params &apply_preset(const char *preset) {
        detail::check(mdn_params_apply_preset(handle_, preset));
        return *this;
    }

    /// Any parameter's value as a double; a choice gives its index (mdn_params_get_double()).
    double get_double(const char *name) const {
        double value = 0.0;
        detail::check(mdn_params_get_double(handle_, name, &value));
        return value;
    }
    /// An integer or choice parameter's value (mdn_params_get_int()).
    long long get_int(const char *name) const {
        long long value = 0;
        detail::check(mdn_params_get_int(handle_, name, &value));
        return value;
    }
    /// A choice parameter's current option name (mdn_params_get_choice()).
    std::string get_choice(const char *name) const {
        const char *option = nullptr;
        detail::check(mdn_params_get_choice(handle_, name, &option));
        return option;
    }

    /// The names of the method's parameters, in the library's order.
    std::vector<std::string> names() const {
        std::vector<std::string> out;
        for (std::size_t i = 0; i < mdn_params_count(handle_); ++i)
            out.emplace_back(mdn_params_name(handle_, i));
        return out;
    }
};

/// progress(fraction in [0, 1], stage name), called on the calling thread; returning true
/// cancels the run. An exception it throws cancels the run too and is rethrown, unchanged, once
/// the library has returned.
using Progress = std::function<bool(double fraction, const char *stage)>;

namespace detail {
// A Progress passed through a C call: the trampoline the library calls, and the exception the
// Progress threw, rethrown by finish() after the call.
class ProgressCall {
public:
    explicit ProgressCall(const Progress &progress) : progress_(&progress) {}
    mdn_progress_fn function() const { return *progress_ ? &ProgressCall::trampoline : nullptr; }
    void *user() { return this; }
    void finish(mdn_status status) const {
        if (error_) std::rethrow_exception(error_);
        check(status);
    }

private:
    static int trampoline(void *user, double fraction, const char *stage) noexcept {
        ProgressCall *call = static_cast<ProgressCall *>(user);
        if (call->error_) return 1;
        try {
            return (*call->progress_)(fraction, stage) ? 1 : 0;
        } catch (...) {
            call->error_ = std::current_exception(); // rethrown after the call: cancel now
            return 1;
        }
    }
    const Progress *progress_;
    std::exception_ptr error_;
};
} // namespace detail

/// A triangle mesh owned by the library (an mdn_mesh handle). Vertices are in the caller's
/// order. A failed or cancelled denoise leaves the vertices as they were.
class Mesh : public detail::Handle<mdn_mesh, mdn_mesh_destroy> {
public:
    /// xyz: 3 doubles per vertex; triangles: 3 zero-based indices per triangle; both copied
    /// (mdn_mesh_create(), whose validation applies).
    Mesh(const double *xyz, std::size_t vertex_count, const std::uint32_t *triangles,
         std::size_t triangle_count) {
        detail::check(mdn_mesh_create(xyz, vertex_count, triangles, triangle_count, &handle_));
    }
    /// Any scalar or index type and stride (bytes between elements; 0 = packed), as
    /// mdn_mesh_create_strided().
    Mesh(const void *positions, mdn_scalar position_type, std::size_t position_stride,
         std::size_t vertex_count, const void *triangles, mdn_index index_type,
         std::size_t triangle_stride, std::size_t triangle_count) {
        detail::check(mdn_mesh_create_strided(positions, position_type, position_stride,
                                              vertex_count, triangles, index_type, triangle_stride,
                                              triangle_count, &handle_));
    }

    /// The number of vertices.
    std::size_t vertex_count() const { return mdn_mesh_vertex_count(handle_); }
    /// The number of triangles.
    std::size_t triangle_count() const { return mdn_mesh_triangle_count(handle_); }

    /// Writes 3 x vertex_count() doubles to out (capacity: the vertices out can hold).
    void get_vertices(double *out, std::size_t capacity) const {
        detail::check(mdn_mesh_get_vertices(handle_, out, capacity));
    }
    /// The current positions, 3 doubles per vertex.
    std::vector<double> vertices() const {
        std::vector<double> out(3 * vertex_count());
        get_vertices(out.data(), vertex_count());
        return out;
    }

    /// New positions, same triangles: a later denoise equals one on a fresh mesh, bit for bit
    /// (mdn_mesh_set_vertices()).
    void set_vertices(const double *xyz, std::size_t vertex_count) {
        detail::check(mdn_mesh_set_vertices(handle_, xyz, vertex_count));
    }
    /// One weight in [0, 1] per vertex: 0 holds it exactly, 1 leaves it free
    /// (mdn_mesh_set_vertex_weights()).
    void set_vertex_weights(const double *weights, std::size_t vertex_count) {
        detail::check(mdn_mesh_set_vertex_weights(handle_, weights, vertex_count));
    }
    /// Removes the weights: every vertex free again.
    void clear_vertex_weights() { detail::check(mdn_mesh_set_vertex_weights(handle_, nullptr, 0)); }

    /// The measured noise, in the mesh's units (mdn_mesh_estimate_noise()).
    double estimate_noise() const {
        double sigma = 0.0;
        detail::check(mdn_mesh_estimate_noise(handle_, &sigma));
        return sigma;
    }

    /// The mean edge length, the unit of every length parameter (mdn_mesh_mean_edge_length()):
    /// estimate_noise() / mean_edge_length() is the noise in mean edges.
    double mean_edge_length() const {
        double length = 0.0;
        detail::check(mdn_mesh_mean_edge_length(handle_, &length));
        return length;
    }

    /// Denoises in place with the default method and its defaults (mdn_denoise() with NULL
    /// params); progress may be empty.
    void denoise(const Progress &progress = {}) { run(nullptr, progress); }
    /// Denoises in place with params' method and values (mdn_denoise()); progress may be empty.
    void denoise(const Params &params, const Progress &progress = {}) {
        run(params.handle(), progress);
    }
    /// Denoises as overlapping tiles of at most tile_vertices core vertices, one after the
    /// other, so the memory is one tile's (mdn_denoise_tiled(); gradient-nlm only).
    void denoise_tiled(const Params &params, std::size_t tile_vertices,
                       const Progress &progress = {}) {
        run(params.handle(), progress, &tile_vertices);
    }

private:
    // tile_vertices null: the whole mesh at once (mdn_denoise); else mdn_denoise_tiled, which
    // rejects 0.
    void run(const mdn_params *params, const Progress &progress,
             const std::size_t *tile_vertices = nullptr) {
        detail::ProgressCall call(progress);
        call.finish(tile_vertices ? mdn_denoise_tiled(handle_, params, *tile_vertices,
                                                      call.function(), call.user())
                                  : mdn_denoise(handle_, params, call.function(), call.user()));
    }
};

/// One tile of a Tiling: what a worker needs to denoise it as a mesh of its own.
struct Tile {
    std::vector<std::uint32_t>
        vertices;               ///< indices into the whole mesh (caller's order), core first
    std::size_t core_count = 0; ///< the first core_count vertices are the tile's core
    std::vector<std::uint32_t> triangles; ///< 3 indices into vertices per triangle
    std::vector<double> weights;          ///< one per vertex, for Mesh::set_vertex_weights()
    Params params{
        static_cast<mdn_params *>(nullptr)}; ///< the tile's run (mdn_tiling_tile_params())
};

/// A plan of overlapping tiles (an mdn_tiling handle): denoise each tile anywhere, as a Mesh of
/// its vertices, triangles, weights and params, and stitch the cores back into the whole mesh's
/// positions; all tiles stitched, then finish(), equal Mesh::denoise_tiled().
class Tiling : public detail::Handle<mdn_tiling, mdn_tiling_destroy> {
public:
    /// Plans the tiles of mesh for params (mdn_tiling_create()); halo_width in mean edges, 0 =
    /// derived from the parameters.
    Tiling(const Mesh &mesh, const Params &params, std::size_t tile_vertices,
           double halo_width = 0.0, const Progress &progress = {}) {
        detail::ProgressCall call(progress);
        call.finish(mdn_tiling_create(mesh.handle(), params.handle(), tile_vertices, halo_width,
                                      call.function(), call.user(), &handle_));
    }

    /// The number of tiles.
    std::size_t size() const { return mdn_tiling_count(handle_); }
    /// The halo width used, in mean edges of the whole mesh (0 for a single tile).
    double halo_width() const { return mdn_tiling_halo_width(handle_); }

    /// Tile k (throws Error for k >= size()).
    Tile tile(std::size_t k) const {
        std::size_t vertex_count = 0, triangle_count = 0;
        Tile tile;
        detail::check(
            mdn_tiling_tile_size(handle_, k, &vertex_count, &tile.core_count, &triangle_count));
        tile.vertices.resize(vertex_count);
        tile.triangles.resize(3 * triangle_count);
        tile.weights.resize(vertex_count);
        detail::check(mdn_tiling_tile_vertices(handle_, k, tile.vertices.data(), vertex_count));
        detail::check(mdn_tiling_tile_triangles(handle_, k, tile.triangles.data(), triangle_count));
        detail::check(mdn_tiling_tile_weights(handle_, k, tile.weights.data(), vertex_count));
        mdn_params *params = nullptr;
        detail::check(mdn_tiling_tile_params(handle_, k, &params));
        tile.params = Params(params);
        return tile;
    }

    /// Writes tile k's denoised core (tile_xyz: 3 doubles per tile vertex, in the tile's order)
    /// into xyz, the whole mesh's positions (3 doubles per vertex; mdn_tiling_stitch()).
    void stitch(std::size_t k, const double *tile_xyz, std::size_t tile_vertex_count, double *xyz,
                std::size_t vertex_count) const {
        detail::check(
            mdn_tiling_stitch(handle_, k, tile_xyz, tile_vertex_count, xyz, vertex_count));
    }

    /// Completes xyz once every tile is stitched: the whole mesh's volume correction
    /// (mdn_tiling_finish()).
    void finish(double *xyz, std::size_t vertex_count) const {
        detail::check(mdn_tiling_finish(handle_, xyz, vertex_count));
    }
};

} // namespace meshdenoise
