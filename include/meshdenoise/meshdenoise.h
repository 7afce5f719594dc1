/**
 * @file meshdenoise.h
 * @brief meshdenoise: triangle-mesh denoising as a C library (the C11 ABI).
 *
 * The default method is Wu, Xu and Xia, "Surface mesh denoising via diffusing gradient field"
 * (2011): non-local means filtering of the mesh's gradient field followed by a Poisson
 * reconstruction with barycenter constraints. Classic smoothers are offered beside it.
 *
 * Conventions of the whole interface:
 *  - Every fallible function returns an mdn_status. On failure, mdn_last_error() returns a message
 *    for the calling thread that names the offending value.
 *  - Handles are opaque. Whoever creates one destroys it; mdn_*_destroy(NULL) does nothing.
 *  - Caller buffers are copied on create and written only on fetch; the library keeps no pointer
 *    to them.
 *  - A failed or cancelled mdn_denoise() leaves the mesh's vertices exactly as they were.
 *  - Distinct handles may be used from different threads at once; one handle must not be used by
 *    two threads at once (it is safe to move a handle between threads). The library may use its
 *    own threads inside a call; the "threads" parameter caps them. Progress callbacks run on the
 *    calling thread.
 *  - The library never prints, reads no environment variables or files, and keeps no global state
 *    beyond the thread-local error message.
 *  - Enum values are frozen: new ones are only appended. Each enum ends with a *_MAX_ENUM
 *    sentinel (not a value) that makes it int-sized, so any int a caller passes is a defined
 *    value to the library, which rejects the unknown ones.
 *
 * SPDX-License-Identifier: BSD-3-Clause
 */
#ifndef MESHDENOISE_MESHDENOISE_H
#define MESHDENOISE_MESHDENOISE_H

#include <stddef.h>
#include <stdint.h>

/**
 * @def MDN_API
 * Marks the functions the library exports. On ELF platforms it gives them default visibility
 * (everything else in the shared object is hidden). On Windows it is __declspec(dllexport) while
 * the library itself is built (MDN_BUILDING_LIBRARY), nothing for a caller of the static library
 * (who defines MDN_STATIC; CMake's meshdenoise::meshdenoise_static target does it) and
 * __declspec(dllimport) for every other caller of the DLL.
 */
#if defined(_WIN32)
#if defined(MDN_BUILDING_LIBRARY)
#define MDN_API __declspec(dllexport)
#elif defined(MDN_STATIC)
#define MDN_API
#else
#define MDN_API __declspec(dllimport)
#endif
#else
#define MDN_API __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------------------------------ */
/* Versions                                                                                     */
/* ------------------------------------------------------------------------------------------ */

/** The major version of this header: changes only with an incompatible release (and with it the
 * SONAME, libmeshdenoise.so.MAJOR). */
#define MDN_VERSION_MAJOR 0
/** The minor version of this header: a release that adds to the interface or changes results. */
#define MDN_VERSION_MINOR 2
/** The patch version of this header: a release that changes no interface. */
#define MDN_VERSION_PATCH 0
/** The version this header belongs to, encoded like mdn_version(). */
#define MDN_VERSION ((MDN_VERSION_MAJOR << 16) | (MDN_VERSION_MINOR << 8) | MDN_VERSION_PATCH)

/** The run-time library's version, (major << 16) | (minor << 8) | patch. Compare it with
 * MDN_VERSION to detect a header/library mismatch. Never fails. */
MDN_API unsigned mdn_version(void);

/** The run-time library's version as "major.minor.patch", a static string. Never fails. */
MDN_API const char *mdn_version_string(void);

/** The instruction set the library's vector kernels use in this process, a static string:
 *  "baseline", "avx2" (x86-64-v3: AVX2 + FMA) or "avx512" (x86-64-v4). On x86-64 the library
 *  holds all three and picks, on first use, the best the CPU runs, or the one the environment
 *  variable MDN_ISA names (a variant the CPU lacks falls back to the best it has); on other
 *  architectures it is "baseline". Results differ between variants by rounding only; within
 *  one they do not depend on the number of threads. Never fails. */
MDN_API const char *mdn_isa(void);

/* ------------------------------------------------------------------------------------------ */
/* Status and errors                                                                            */
/* ------------------------------------------------------------------------------------------ */

/** The result of every fallible call. On anything but MDN_OK, mdn_last_error() says why. */
typedef enum mdn_status {
    MDN_OK = 0,                      /**< success */
    MDN_ERROR_INVALID_ARGUMENT = 1,  /**< null pointer, unknown name, value out of bounds */
    MDN_ERROR_INVALID_MESH = 2,      /**< NaN/Inf, bad index, too few elements */
    MDN_ERROR_OUT_OF_MEMORY = 3,     /**< an allocation failed; nothing was changed */
    MDN_ERROR_NUMERICAL = 4,         /**< the solve failed or produced non-finite values */
    MDN_ERROR_CANCELLED = 5,         /**< the progress callback asked to stop */
    MDN_ERROR_INTERNAL = 6,          /**< a bug in the library: please report it */
    MDN_STATUS_MAX_ENUM = 0x7fffffff /**< not a value: makes the enum int-sized */
} mdn_status;

/** A static, human-readable name of a status ("ok", "invalid argument", ...). An unknown value
 * gives "unknown status". Never NULL, never fails. */
MDN_API const char *mdn_status_string(mdn_status status);

/** The message of the last failed call made by the calling thread (thread-local), or "" if none
 * failed yet. The string stays valid until the calling thread's next failing call into the
 * library; successful calls do not clear it. Never NULL. */
MDN_API const char *mdn_last_error(void);

/* ------------------------------------------------------------------------------------------ */
/* Meshes                                                                                       */
/* ------------------------------------------------------------------------------------------ */

/** A triangle mesh owned by the library: vertex positions plus fixed connectivity. */
typedef struct mdn_mesh mdn_mesh;

/** The type of the coordinates in a caller's vertex buffer (the _strided functions). */
typedef enum mdn_scalar {
    MDN_FLOAT32 = 0,                 /**< float, IEEE binary32 */
    MDN_FLOAT64 = 1,                 /**< double, IEEE binary64 */
    MDN_SCALAR_MAX_ENUM = 0x7fffffff /**< not a value: makes the enum int-sized */
} mdn_scalar;
/** The type of the indices in a caller's triangle buffer (mdn_mesh_create_strided()). */
typedef enum mdn_index {
    MDN_UINT32 = 0,                 /**< uint32_t */
    MDN_UINT64 = 1,                 /**< uint64_t (values above 2^31 - 1 are rejected) */
    MDN_INDEX_MAX_ENUM = 0x7fffffff /**< not a value: makes the enum int-sized */
} mdn_index;

/** Creates a mesh from tightly packed xyz doubles (3 * vertex_count values) and tightly packed
 * uint32 triangles (3 * triangle_count indices, zero-based). Both buffers are copied; the caller
 * keeps ownership. On success *out receives a new handle to release with mdn_mesh_destroy().
 * Errors: MDN_ERROR_INVALID_ARGUMENT for a NULL pointer or a count whose byte size overflows;
 * MDN_ERROR_INVALID_MESH for zero vertices or triangles, a NaN/Inf coordinate, an index out of
 * range, a triangle that repeats a vertex, or more than 2^31 - 1 vertices or triangles;
 * MDN_ERROR_OUT_OF_MEMORY. On failure *out is set to NULL.
 * Accepted as they are (never rejected, never silently altered): vertices no triangle uses
 * (kept, never moved), open boundaries and holes, non-manifold edges (three or more triangles),
 * bow-tie vertices, duplicate triangles, inconsistently oriented neighbours, zero-area and needle
 * triangles, several components. The vertices of non-manifold edges and bow-ties are held fixed
 * by every method; boundary vertices by default (the fix_boundary parameter). */
MDN_API mdn_status mdn_mesh_create(const double *xyz, size_t vertex_count,
                                   const uint32_t *triangles, size_t triangle_count,
                                   mdn_mesh **out);

/** Like mdn_mesh_create() for any scalar and index type and byte strides, e.g. an interleaved
 * vertex buffer (position at the start of each element). A stride of 0 means packed (3 elements
 * of the given type). A non-zero stride smaller than 3 elements is MDN_ERROR_INVALID_ARGUMENT.
 * Float32 positions are widened to double exactly. Same errors and ownership as
 * mdn_mesh_create(). */
MDN_API mdn_status mdn_mesh_create_strided(const void *positions, mdn_scalar position_type,
                                           size_t position_stride, size_t vertex_count,
                                           const void *triangles, mdn_index index_type,
                                           size_t triangle_stride, size_t triangle_count,
                                           mdn_mesh **out);

/** Releases a mesh. NULL is a no-op. */
MDN_API void mdn_mesh_destroy(mdn_mesh *mesh);

/** Number of vertices (0 for NULL). */
MDN_API size_t mdn_mesh_vertex_count(const mdn_mesh *mesh);

/** Number of triangles (0 for NULL). */
MDN_API size_t mdn_mesh_triangle_count(const mdn_mesh *mesh);

/** Copies the current vertex positions into xyz, 3 packed doubles per vertex. vertex_capacity is
 * the number of vertices xyz has room for; it must be at least mdn_mesh_vertex_count().
 * Errors: MDN_ERROR_INVALID_ARGUMENT for NULL or a too small capacity (xyz is then untouched). */
MDN_API mdn_status mdn_mesh_get_vertices(const mdn_mesh *mesh, double *xyz, size_t vertex_capacity);

/** Copies the current vertex positions as float32 or float64 with a byte stride (0 = packed);
 * only the 3 position values of each element are written, the rest of a strided element is left
 * as it was. Float32 output is rounded to nearest. Errors: MDN_ERROR_INVALID_ARGUMENT for NULL,
 * a too small capacity, a stride smaller than 3 elements or an overflowing byte size. */
MDN_API mdn_status mdn_mesh_get_vertices_strided(const mdn_mesh *mesh, void *positions,
                                                 mdn_scalar position_type, size_t position_stride,
                                                 size_t vertex_capacity);

/* ------------------------------------------------------------------------------------------ */
/* Methods and parameters                                                                       */
/* ------------------------------------------------------------------------------------------ */

/** A denoising method. Its parameters are listed by mdn_params_count() and mdn_params_name(),
 * and in docs/parameters.md. Every method has "strength" (0 .. 1, 0.5 = the defaults bit for
 * bit; higher moves its parameters that were not set towards smoother results, lower towards
 * gentler ones), "max_deviation" (model units, 0 = none: no vertex ends farther than this from
 * its input position, exactly), "fix_boundary" and "threads". mdn_params_get_double() returns
 * a value as a run uses it, the strength applied. */
typedef enum mdn_method {
    MDN_METHOD_GRADIENT_NLM = 0,     /**< Wu et al. 2011, the default */
    MDN_METHOD_BILATERAL = 1,        /**< Fleishman et al. 2003 */
    MDN_METHOD_VERTEX_NLM = 2,       /**< after Yoshizawa et al. 2006 */
    MDN_METHOD_TAUBIN = 3,           /**< Taubin 1995, lambda|mu smoothing */
    MDN_METHOD_LAPLACIAN = 4,        /**< explicit Laplacian smoothing */
    MDN_METHOD_MAX_ENUM = 0x7fffffff /**< not a value: makes the enum int-sized */
} mdn_method;

/** Number of methods (valid mdn_method values are 0 .. mdn_method_count() - 1). */
MDN_API size_t mdn_method_count(void);

/** The method's static name ("gradient-nlm", "bilateral", "vertex-nlm", "taubin", "laplacian"),
 * also used by the CLI's --method. NULL for an unknown value. */
MDN_API const char *mdn_method_name(mdn_method method);

/** Looks a method up by its name. Errors: MDN_ERROR_INVALID_ARGUMENT for NULL or an unknown
 * name (the message lists the valid ones); *method is then untouched. */
MDN_API mdn_status mdn_method_from_name(const char *name, mdn_method *method);

/** A method's parameter set: named, typed values with bounds, filled with defaults on create. */
typedef struct mdn_params mdn_params;

/** The type of a parameter (mdn_params_type()). */
typedef enum mdn_param_type {
    MDN_PARAM_INT = 0,    /**< an integer; set with mdn_params_set_int() */
    MDN_PARAM_DOUBLE = 1, /**< a real number; set with mdn_params_set_double() or _set_int() */
    MDN_PARAM_CHOICE = 2, /**< one of named options; set with mdn_params_set_choice() or by index
                               with mdn_params_set_int() */
    MDN_PARAM_TYPE_MAX_ENUM = 0x7fffffff /**< not a value: makes the enum int-sized */
} mdn_param_type;

/** Creates the parameter set of a method, filled with its defaults. Release it with
 * mdn_params_destroy(). Errors: MDN_ERROR_INVALID_ARGUMENT for NULL out or an unknown method;
 * MDN_ERROR_OUT_OF_MEMORY. */
MDN_API mdn_status mdn_params_create(mdn_method method, mdn_params **out);

/** Releases a parameter set. NULL is a no-op. */
MDN_API void mdn_params_destroy(mdn_params *params);

/** The method a parameter set belongs to (MDN_METHOD_GRADIENT_NLM for NULL). */
MDN_API mdn_method mdn_params_method(const mdn_params *params);

/** Sets an integer or choice parameter (a choice by its index), or a double parameter to an
 * integer value. Errors: MDN_ERROR_INVALID_ARGUMENT for NULL, an unknown name (the message lists
 * the valid ones) or a value outside the bounds; the parameter is then left as it was. */
MDN_API mdn_status mdn_params_set_int(mdn_params *params, const char *name, long long value);

/** Sets a double parameter. An integer or choice parameter given a double is the wrong type:
 * MDN_ERROR_INVALID_ARGUMENT, like an unknown name, NaN or a value outside the bounds. The
 * parameter is then left as it was. */
MDN_API mdn_status mdn_params_set_double(mdn_params *params, const char *name, double value);

/** Sets a choice parameter by the name of the option (e.g. "weights" to "cotangent").
 * Errors: MDN_ERROR_INVALID_ARGUMENT for NULL, an unknown parameter, a parameter that is not a
 * choice, or an unknown option (the message lists the valid ones). */
MDN_API mdn_status mdn_params_set_choice(mdn_params *params, const char *name, const char *option);

/** Reads any parameter as a double (a choice gives its index). Errors:
 * MDN_ERROR_INVALID_ARGUMENT for NULL or an unknown name; *value is then untouched. */
MDN_API mdn_status mdn_params_get_double(const mdn_params *params, const char *name, double *value);

/** Reads an integer or choice parameter. A double parameter is the wrong type. Errors:
 * MDN_ERROR_INVALID_ARGUMENT; *value is then untouched. */
MDN_API mdn_status mdn_params_get_int(const mdn_params *params, const char *name, long long *value);

/** Reads a choice parameter's current option name (a static string). Errors:
 * MDN_ERROR_INVALID_ARGUMENT for NULL, an unknown name or a parameter that is not a choice. */
MDN_API mdn_status mdn_params_get_choice(const mdn_params *params, const char *name,
                                         const char **option);

/** Number of parameters of the set's method (0 for NULL); for introspection by bindings. */
MDN_API size_t mdn_params_count(const mdn_params *params);

/** The name of parameter number index (0 .. count - 1), a static string; NULL past the end. */
MDN_API const char *mdn_params_name(const mdn_params *params, size_t index);

/** The inclusive bounds of a parameter (a choice: 0 .. options - 1). Errors:
 * MDN_ERROR_INVALID_ARGUMENT for NULL or an unknown name. */
MDN_API mdn_status mdn_params_bounds(const mdn_params *params, const char *name, double *lo,
                                     double *hi);

/** The type of a parameter. Errors: MDN_ERROR_INVALID_ARGUMENT for NULL or an unknown name. */
MDN_API mdn_status mdn_params_type(const mdn_params *params, const char *name,
                                   mdn_param_type *type);

/** The default of a parameter (a choice: the index of its default option). Errors:
 * MDN_ERROR_INVALID_ARGUMENT for NULL or an unknown name. */
MDN_API mdn_status mdn_params_default(const mdn_params *params, const char *name, double *value);

/** A one-line description of a parameter including its unit, a static string; NULL for NULL or
 * an unknown name. */
MDN_API const char *mdn_params_description(const mdn_params *params, const char *name);

/** The name of option number index of a choice parameter, a static string; NULL past the end, for
 * an unknown name or a parameter that is not a choice. */
MDN_API const char *mdn_params_choice_name(const mdn_params *params, const char *name,
                                           size_t index);

/** The name of preset number index of the set's method (e.g. "paper"), NULL past the end. */
MDN_API const char *mdn_params_preset_name(const mdn_params *params, size_t index);

/** Resets every parameter to its default, then applies the named preset (e.g. "paper": the
 * settings of the method's original publication). Errors: MDN_ERROR_INVALID_ARGUMENT for NULL or
 * a preset the method does not have (parameters then unchanged). */
MDN_API mdn_status mdn_params_apply_preset(mdn_params *params, const char *preset);

/* ------------------------------------------------------------------------------------------ */
/* Denoising                                                                                    */
/* ------------------------------------------------------------------------------------------ */

/** Progress callback: fraction in [0, 1] (non-decreasing over one call of mdn_denoise; the
 * stages' shares follow their measured time, so elapsed x (1 - f) / f estimates the time to
 * go), stage a short static string naming the step that runs ("measure noise", "smooth
 * domain", "assemble", "factorise" (the direct solver only), "filter", "solve", "smooth",
 * "fuse", "finish", ...). Return non-zero to cancel. It is called on the thread that called
 * mdn_denoise().
 * What a callback may do: read the mesh being denoised (mdn_mesh_get_vertices(), its counts,
 * mdn_mesh_estimate_noise(), mdn_tiling_create()) and use any other handle. Calls that would
 * change that mesh (mdn_mesh_set_vertices(), mdn_mesh_set_vertices_strided(),
 * mdn_mesh_set_vertex_weights(), mdn_denoise(), mdn_denoise_tiled()) fail with
 * MDN_ERROR_INVALID_ARGUMENT ("mesh is being denoised") and change nothing; the run goes on.
 * It must not destroy the mesh or the params of the run. */
typedef int (*mdn_progress_fn)(void *user, double fraction, const char *stage);

/** Denoises the mesh in place with the method and parameters of params (NULL params: the
 * default method, gradient-nlm, with its defaults). progress may be NULL; user is passed to it
 * unchanged. Vertices that no triangle uses, and boundary vertices unless the method's
 * fix_boundary parameter is 0, keep their positions, as do the vertices of non-manifold edges
 * and bow-tie vertices. Results do not depend on the mesh's position or scale (methods run in
 * normalised coordinates) nor on the number of threads (bit-identical). A mesh whose used
 * vertices all coincide is returned unchanged. The progress callback may read the mesh
 * (mdn_mesh_get_vertices): it sees the vertices as they were before the call. A second
 * mdn_denoise() of the same handle keeps the vertex order chosen at creation, so it equals a
 * denoise of a handle freshly created from the first result up to rounding only (last bits);
 * for the fresh handle's bits, pass the result through mdn_mesh_set_vertices() first.
 * Errors: MDN_ERROR_INVALID_ARGUMENT for a NULL mesh, a method not available in this build or a
 * mesh already being denoised (a call from a progress callback, see mdn_progress_fn);
 * MDN_ERROR_CANCELLED when progress returned non-zero; MDN_ERROR_NUMERICAL when the result would
 * not be finite; MDN_ERROR_OUT_OF_MEMORY. On any failure the vertices are exactly as before. */
MDN_API mdn_status mdn_denoise(mdn_mesh *mesh, const mdn_params *params, mdn_progress_fn progress,
                               void *user);

/* ------------------------------------------------------------------------------------------ */
/* Additions (appended before the first release; the declarations above never change)        */
/* ------------------------------------------------------------------------------------------ */

/** The method used when mdn_denoise() is given NULL params (today MDN_METHOD_GRADIENT_NLM).
 * Bindings and tools read it instead of naming a method themselves. */
MDN_API mdn_method mdn_default_method(void);

/** Measures the mesh's noise: the standard deviation of the vertices' displacement along the
 * surface normal, in the mesh's units (for isotropic Gaussian noise of sigma per coordinate it
 * estimates sigma). A robust quadric-residual estimator (docs/method.md, "Noise estimate");
 * shape the quadric cannot follow (sharp edges, fine detail) biases it upwards. The defaults of
 * gradient-nlm adapt to it. *sigma is 0 for a mesh with fewer than 50 interior vertices, or
 * whose used vertices coincide. Deterministic, independent of position, scale and threads.
 * Errors: MDN_ERROR_INVALID_ARGUMENT for NULL arguments; MDN_ERROR_OUT_OF_MEMORY. */
MDN_API mdn_status mdn_mesh_estimate_noise(const mdn_mesh *mesh, double *sigma);

/** Per-vertex weights in [0, 1], one per vertex in the caller's order (markers, fitted CAD
 * regions, hole rims, a scanner's confidence): 0 = the vertex keeps its position bit-exactly and
 * every method treats it as fixed (its neighbours adapt to it); w in (0, 1) = the vertex moves
 * w times the displacement the method gives it, the same soft constraint for every method; 1 =
 * free (the default). All ones gives a result bit-identical to none. NULL clears them. They
 * stay with their vertices through mdn_mesh_set_vertices(). Errors:
 * MDN_ERROR_INVALID_ARGUMENT for a NULL mesh, vertex_count other than the mesh's, a value
 * outside [0, 1] or NaN (naming the vertex), or a mesh being denoised (mdn_progress_fn); the
 * mesh's weights are then unchanged. */
MDN_API mdn_status mdn_mesh_set_vertex_weights(mdn_mesh *mesh, const double *weights,
                                               size_t vertex_count);

/** New positions for the same connectivity (a sequence of scans of one template): xyz holds
 * vertex_count vertices in the caller's order, as for mdn_mesh_create(); same validation
 * (MDN_ERROR_INVALID_MESH for a NaN or infinite coordinate, naming it). A denoise afterwards is
 * bit-identical to one on a mesh freshly created from these positions and the original
 * triangles. Errors: MDN_ERROR_INVALID_ARGUMENT for a NULL mesh or xyz, vertex_count other than
 * the mesh's, a bad scalar type or stride, or a mesh being denoised (mdn_progress_fn);
 * MDN_ERROR_OUT_OF_MEMORY. On failure the mesh is unchanged. */
MDN_API mdn_status mdn_mesh_set_vertices(mdn_mesh *mesh, const double *xyz, size_t vertex_count);

/** Like mdn_mesh_set_vertices() for float32 or float64 coordinates with a byte stride between
 * vertices (0 = packed), as for mdn_mesh_create_strided(). Same validation and errors; a
 * non-zero stride smaller than 3 elements or an unknown scalar type is
 * MDN_ERROR_INVALID_ARGUMENT. On failure the mesh is unchanged. */
MDN_API mdn_status mdn_mesh_set_vertices_strided(mdn_mesh *mesh, const void *xyz, mdn_scalar scalar,
                                                 size_t stride_bytes, size_t vertex_count);

/* ------------------------------------------------------------------------------------------ */
/* Tiled denoising: a mesh too large for one process, denoised as overlapping                 */
/* tiles that any process can run with mdn_mesh_create() and mdn_denoise(), then stitched.     */
/* ------------------------------------------------------------------------------------------ */

/** A plan of tiles. Each tile is a core of the mesh's vertices, which the tile writes back, and a
 * halo: the vertices within halo_width mean edge lengths of the core along the edges, the width
 * the method's support over all its rounds needs (docs/scale.md, "Tiles"). The
 * halo's outer rim is held (weight 0); the core and the rest of the halo move. The cores
 * partition the vertices (each vertex is the core of exactly one tile): consecutive blocks of
 * the mesh's Morton order. Tiles are self-contained: a tile's vertex indices, triangles (in
 * tile-local indices), weights and parameters are all a run needs. The plan does not refer to
 * the mesh afterwards. */
typedef struct mdn_tiling mdn_tiling;

/** Plans the tiles of mesh for a denoise with params (NULL: the default method's defaults; only
 * gradient-nlm can be tiled today) with at most tile_vertices core vertices per tile.
 * halo_width in mean edge lengths of the whole mesh; 0 = derived from the method's parameters.
 * Tiles share the whole mesh's figures: the lengths of the tile's parameters are scaled to the
 * whole mesh's mean edge length, and an adaptive run (iterations 0) is given one round count
 * for all tiles, the one the adaptive rule chooses on the middle tile (a calibration denoise of
 * that tile, reported to progress, which may cancel it). A mesh that fits one tile gives one
 * tile: the whole mesh, no halo, the parameters unchanged. The mesh's weights
 * (mdn_mesh_set_vertex_weights) carry over to the tiles. Errors: MDN_ERROR_INVALID_ARGUMENT
 * for NULL mesh or out, tile_vertices 0, a negative or non-finite halo_width, or a method that
 * cannot be tiled; MDN_ERROR_CANCELLED; MDN_ERROR_OUT_OF_MEMORY. On failure *out is NULL. */
MDN_API mdn_status mdn_tiling_create(const mdn_mesh *mesh, const mdn_params *params,
                                     size_t tile_vertices, double halo_width,
                                     mdn_progress_fn progress, void *user, mdn_tiling **out);

/** Releases a plan. NULL is a no-op. */
MDN_API void mdn_tiling_destroy(mdn_tiling *tiling);

/** Number of tiles (0 for NULL). */
MDN_API size_t mdn_tiling_count(const mdn_tiling *tiling);

/** The halo width the plan used, in mean edge lengths of the whole mesh (0 for NULL or a
 * single tile). */
MDN_API double mdn_tiling_halo_width(const mdn_tiling *tiling);

/** The sizes of tile number tile: its vertices (core and halo), its core vertices (the first
 * core_count of its vertices) and its triangles. Any output pointer may be NULL.
 * Errors: MDN_ERROR_INVALID_ARGUMENT for a NULL tiling or tile >= mdn_tiling_count(). */
MDN_API mdn_status mdn_tiling_tile_size(const mdn_tiling *tiling, size_t tile, size_t *vertex_count,
                                        size_t *core_count, size_t *triangle_count);

/** The tile's vertices as indices into the mesh (the caller's numbering), core first. capacity
 * is the number of indices vertices has room for (at least the tile's vertex count).
 * Errors: MDN_ERROR_INVALID_ARGUMENT for NULL, a bad tile or a too small capacity (vertices is
 * then untouched). */
MDN_API mdn_status mdn_tiling_tile_vertices(const mdn_tiling *tiling, size_t tile,
                                            uint32_t *vertices, size_t capacity);

/** The tile's triangles, 3 tile-local indices each (into the tile's vertex list), every triangle
 * of the mesh whose corners are all in the tile. triangle_capacity in triangles. Same errors as
 * mdn_tiling_tile_vertices(). */
MDN_API mdn_status mdn_tiling_tile_triangles(const mdn_tiling *tiling, size_t tile,
                                             uint32_t *triangles, size_t triangle_capacity);

/** The tile's vertex weights for mdn_mesh_set_vertex_weights(): the mesh's own (1 without), 0 on
 * the halo's outer rim. Same errors as mdn_tiling_tile_vertices(). */
MDN_API mdn_status mdn_tiling_tile_weights(const mdn_tiling *tiling, size_t tile, double *weights,
                                           size_t capacity);

/** A new parameter set for the tile's run (release with mdn_params_destroy()): the plan's, with
 * the pinned round count and the lengths scaled to the whole mesh's mean edge length. Bindings
 * copy it by name (mdn_params_count(), mdn_params_name(), mdn_params_get_double()) to run the
 * tile elsewhere. Errors: MDN_ERROR_INVALID_ARGUMENT for NULL or a bad tile;
 * MDN_ERROR_OUT_OF_MEMORY. On failure *out is NULL. */
MDN_API mdn_status mdn_tiling_tile_params(const mdn_tiling *tiling, size_t tile, mdn_params **out);

/** Writes a denoised tile's core into the whole mesh's positions: tile_xyz holds the tile's
 * tile_vertex_count vertices (3 packed doubles each, in the tile's order, as
 * mdn_mesh_get_vertices() returns them for a mesh created from the tile's vertices); xyz holds
 * the mesh's vertex_count vertices, of which the tile's core vertices are overwritten and
 * nothing else. The plan keeps the tile's share of the volume correction (mdn_tiling_finish();
 * distinct tiles may be stitched from different threads at once). Stitching every tile, then
 * mdn_tiling_finish(), gives the tiled result. Errors: MDN_ERROR_INVALID_ARGUMENT for NULL, a
 * bad tile, tile_vertex_count other than the tile's, vertex_count other than the mesh's, or a
 * non-finite coordinate (xyz is then untouched). */
MDN_API mdn_status mdn_tiling_stitch(const mdn_tiling *tiling, size_t tile, const double *tile_xyz,
                                     size_t tile_vertex_count, double *xyz, size_t vertex_count);

/** Completes the stitched result xyz (the mesh's vertex_count vertices) once every tile is
 * stitched: where a whole-mesh run would restore the input's volume (a closed mesh,
 * preserve_volume), tiles, being open, cannot; the plan sums the tiles' volume changes and
 * free areas over the triangles each owns and moves every free core vertex (weight not 0) by
 * one common offset along its normal (from its tile's result), so the stitched mesh gets the
 * input's volume back. Otherwise nothing changes. Errors: MDN_ERROR_INVALID_ARGUMENT for NULL,
 * vertex_count other than the mesh's, or a tile not stitched yet (xyz is then untouched). */
MDN_API mdn_status mdn_tiling_finish(const mdn_tiling *tiling, double *xyz, size_t vertex_count);

/** Denoises mesh as tiles of at most tile_vertices core vertices, one after the other in this
 * thread, so the memory a denoise needs is one tile's (plus the plan); the result is what
 * stitching all tiles of mdn_tiling_create(mesh, params, tile_vertices, 0, ...), then
 * mdn_tiling_finish(), gives. progress sees the plan, then each tile's run as one k-th of the
 * call (stage as of mdn_denoise). All or
 * nothing like mdn_denoise(): on any failure, cancellation included, the vertices are as they
 * were; a tile's failure is reported as "tile K: " and its message. Errors as of
 * mdn_tiling_create() and mdn_denoise(). */
MDN_API mdn_status mdn_denoise_tiled(mdn_mesh *mesh, const mdn_params *params, size_t tile_vertices,
                                     mdn_progress_fn progress, void *user);

/* ---- tiles through files: meshes larger than the planning process's memory ---- */

/** Plans tiles like mdn_tiling_create() for a mesh that is never held whole: it is read from
 * the folder (a path every worker can read and write: a local disk, or a shared file system
 * for a cluster) in passes of bounded memory, and each tile is written there for
 * mdn_tiling_run_file(). The folder holds the input as `positions` (3 doubles per vertex) and
 * `triangles` (3 uint32 vertex indices per triangle), raw, in the machine's byte order
 * (mdn_io_spill() writes them from a mesh file); the plan adds `plan` and `tile-K` (and scratch
 * it removes). The tiles are the ones mdn_tiling_create(mesh, params, tile_vertices,
 * halo_width, ...) makes of the same mesh without vertex weights, in the same order, with the
 * same parameters, so every tile's result is bit-identical. The planner's memory is two bits
 * per vertex, buffers of bounded size and two tiles' neighbourhoods (an adaptive plan also runs
 * the middle tile, as mdn_tiling_create() does). A plan replaces the folder's former one (its
 * tiles and results are then refused); a failed plan leaves none. *tile_count (may be NULL)
 * receives the number of tiles. Errors: MDN_ERROR_INVALID_ARGUMENT for a NULL folder, files that
 * cannot be read or written, and as of mdn_tiling_create(); MDN_ERROR_INVALID_MESH for input files
 * of a partial record, no vertices or triangles, an index out of range or a non-finite coordinate;
 * MDN_ERROR_CANCELLED; MDN_ERROR_OUT_OF_MEMORY. */
MDN_API mdn_status mdn_tiling_plan_files(const char *folder, const mdn_params *params,
                                         size_t tile_vertices, double halo_width,
                                         mdn_progress_fn progress, void *user, size_t *tile_count);

/** Denoises tile number tile of the plan in folder (mdn_tiling_plan_files()) with params (the
 * plan's: NULL is the default method's defaults) and writes its core's result to
 * `result-K` in the folder (written whole, then renamed: a failed run leaves no partial file).
 * Any process may run any tile, in any order, many at once. progress as of mdn_denoise().
 * Errors: MDN_ERROR_INVALID_ARGUMENT for a NULL folder, a tile not in the plan, a tile file of
 * another plan (every file of a plan carries its id) or not whole, params of another method,
 * files that cannot be read or written; a tile's failure as "tile K: " and its message;
 * MDN_ERROR_CANCELLED; MDN_ERROR_OUT_OF_MEMORY. */
MDN_API mdn_status mdn_tiling_run_file(const char *folder, size_t tile, const mdn_params *params,
                                       mdn_progress_fn progress, void *user);

/** The tiles' results read back in the mesh's vertex order (a merge of every `result-K`, with
 * buffers of bounded size). */
typedef struct mdn_tiling_results mdn_tiling_results;

/** Opens the results of the plan in folder. Errors: MDN_ERROR_INVALID_ARGUMENT for NULL
 * arguments, a folder without a plan, a tile without a result or with a result of another plan;
 * MDN_ERROR_OUT_OF_MEMORY. On failure *out is NULL. */
MDN_API mdn_status mdn_tiling_results_open(const char *folder, mdn_tiling_results **out);

/** Releases the reader. NULL is a no-op. */
MDN_API void mdn_tiling_results_close(mdn_tiling_results *results);

/** The mesh's vertex count (0 for NULL). */
MDN_API size_t mdn_tiling_results_vertex_count(const mdn_tiling_results *results);

/** Reads the next vertices: up to capacity of them, 3 doubles each into xyz, and their unit
 * normals (area-weighted, from the tile's result; zero where no face has area) into normals
 * (may be NULL); *count (may be NULL) receives how many, 0 at the end. Errors:
 * MDN_ERROR_INVALID_ARGUMENT for a NULL results or xyz, or results that are not the plan's (a
 * vertex missing). */
MDN_API mdn_status mdn_tiling_results_read(mdn_tiling_results *results, double *xyz,
                                           double *normals, size_t capacity, size_t *count);

/** The mean length of the mesh's edges (each edge once), in the mesh's units: the unit every
 * length parameter is given in ("mean edges"), so mdn_mesh_estimate_noise() divided by it is the
 * noise in mean edges, as the methods see it. 0 for a mesh without triangles. Deterministic,
 * independent of threads. Errors: MDN_ERROR_INVALID_ARGUMENT for NULL arguments. */
MDN_API mdn_status mdn_mesh_mean_edge_length(const mdn_mesh *mesh, double *length);

#ifdef __cplusplus
}
#endif

#endif /* MESHDENOISE_MESHDENOISE_H */
