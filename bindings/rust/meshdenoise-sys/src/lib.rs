//! Raw declarations of libmeshdenoise's C API, one for one with
//! `include/meshdenoise/meshdenoise.h` (see there for the contract of every function).
//!
//! The C enums are frozen (values are only appended), so they are plain integer types with
//! constants here: an unknown value coming back from a newer library is then just a number,
//! never undefined behaviour. Use the `meshdenoise` crate for a safe interface.
#![no_std]
#![deny(missing_docs)]
#![allow(non_camel_case_types)]

use core::ffi::{c_char, c_double, c_int, c_longlong, c_uint, c_void};
use core::marker::{PhantomData, PhantomPinned};

// ---- versions ---------------------------------------------------------------------------------

/// The major version of this header: changes only with an incompatible release (and with it the
/// SONAME, libmeshdenoise.so.MAJOR).
pub const MDN_VERSION_MAJOR: c_uint = 0;
/// The minor version of this header: a release that adds to the interface or changes results.
pub const MDN_VERSION_MINOR: c_uint = 2;
/// The patch version of this header: a release that changes no interface.
pub const MDN_VERSION_PATCH: c_uint = 0;
/// The version these declarations belong to, encoded like `mdn_version()`.
pub const MDN_VERSION: c_uint =
    (MDN_VERSION_MAJOR << 16) | (MDN_VERSION_MINOR << 8) | MDN_VERSION_PATCH;

// ---- status -----------------------------------------------------------------------------------

/// The result of every fallible call. On anything but `MDN_OK`, `mdn_last_error()` says why.
pub type mdn_status = c_int;
/// Success.
pub const MDN_OK: mdn_status = 0;
/// Null pointer, unknown name, value out of bounds.
pub const MDN_ERROR_INVALID_ARGUMENT: mdn_status = 1;
/// NaN/Inf, bad index, too few elements.
pub const MDN_ERROR_INVALID_MESH: mdn_status = 2;
/// An allocation failed; nothing was changed.
pub const MDN_ERROR_OUT_OF_MEMORY: mdn_status = 3;
/// The solve failed or produced non-finite values.
pub const MDN_ERROR_NUMERICAL: mdn_status = 4;
/// The progress callback asked to stop.
pub const MDN_ERROR_CANCELLED: mdn_status = 5;
/// A bug in the library: please report it.
pub const MDN_ERROR_INTERNAL: mdn_status = 6;
/// Not a value: makes the C enum int-sized.
pub const MDN_STATUS_MAX_ENUM: mdn_status = 0x7fffffff;

// ---- meshes -----------------------------------------------------------------------------------

/// Opaque `struct mdn_mesh`.
#[repr(C)]
pub struct mdn_mesh {
    _data: [u8; 0],
    _marker: PhantomData<(*mut u8, PhantomPinned)>,
}

/// The type of the coordinates in a caller's vertex buffer (the _strided functions).
pub type mdn_scalar = c_int;
/// `float`, IEEE binary32.
pub const MDN_FLOAT32: mdn_scalar = 0;
/// `double`, IEEE binary64.
pub const MDN_FLOAT64: mdn_scalar = 1;
/// Not a value: makes the C enum int-sized.
pub const MDN_SCALAR_MAX_ENUM: mdn_scalar = 0x7fffffff;

/// The type of the indices in a caller's triangle buffer (`mdn_mesh_create_strided()`).
pub type mdn_index = c_int;
/// `uint32_t`.
pub const MDN_UINT32: mdn_index = 0;
/// `uint64_t` (values above 2^31 - 1 are rejected).
pub const MDN_UINT64: mdn_index = 1;
/// Not a value: makes the C enum int-sized.
pub const MDN_INDEX_MAX_ENUM: mdn_index = 0x7fffffff;

// ---- methods and parameters -------------------------------------------------------------------

/// A denoising method. Its parameters are listed by `mdn_params_count()` and `mdn_params_name()`,
/// and in docs/parameters.md.
pub type mdn_method = c_int;
/// Wu et al. 2011, the default.
pub const MDN_METHOD_GRADIENT_NLM: mdn_method = 0;
/// Fleishman et al. 2003.
pub const MDN_METHOD_BILATERAL: mdn_method = 1;
/// After Yoshizawa et al. 2006.
pub const MDN_METHOD_VERTEX_NLM: mdn_method = 2;
/// Taubin 1995, lambda|mu smoothing.
pub const MDN_METHOD_TAUBIN: mdn_method = 3;
/// Explicit Laplacian smoothing.
pub const MDN_METHOD_LAPLACIAN: mdn_method = 4;
/// Not a value: makes the C enum int-sized.
pub const MDN_METHOD_MAX_ENUM: mdn_method = 0x7fffffff;

/// Opaque `struct mdn_params`.
#[repr(C)]
pub struct mdn_params {
    _data: [u8; 0],
    _marker: PhantomData<(*mut u8, PhantomPinned)>,
}

/// The type of a parameter (`mdn_params_type()`).
pub type mdn_param_type = c_int;
/// An integer; set with `mdn_params_set_int()`.
pub const MDN_PARAM_INT: mdn_param_type = 0;
/// A real number; set with `mdn_params_set_double()` or `mdn_params_set_int()`.
pub const MDN_PARAM_DOUBLE: mdn_param_type = 1;
/// One of named options; set with `mdn_params_set_choice()` or by index with
/// `mdn_params_set_int()`.
pub const MDN_PARAM_CHOICE: mdn_param_type = 2;
/// Not a value: makes the C enum int-sized.
pub const MDN_PARAM_TYPE_MAX_ENUM: mdn_param_type = 0x7fffffff;

// ---- denoising --------------------------------------------------------------------------------

/// Opaque `struct mdn_tiling`: a plan of overlapping tiles.
#[repr(C)]
pub struct mdn_tiling {
    _data: [u8; 0],
    _marker: PhantomData<(*mut u8, PhantomPinned)>,
}

/// Opaque `mdn_tiling_results`: the results of a plan in a folder, read back in vertex order.
#[repr(C)]
pub struct mdn_tiling_results {
    _data: [u8; 0],
    _marker: PhantomData<(*mut u8, PhantomPinned)>,
}

/// `typedef int (*mdn_progress_fn)(void *user, double fraction, const char *stage);`
/// Must not unwind: catch panics inside.
pub type mdn_progress_fn = Option<
    unsafe extern "C" fn(user: *mut c_void, fraction: c_double, stage: *const c_char) -> c_int,
>;

extern "C" {
    /// The run-time library's version, (major << 16) | (minor << 8) | patch. Compare it with
    /// `MDN_VERSION` to detect a header/library mismatch. Never fails.
    pub fn mdn_version() -> c_uint;
    /// The run-time library's version as "major.minor.patch", a static string. Never fails.
    pub fn mdn_version_string() -> *const c_char;
    /// The instruction set of the library's vector kernels in this process, a static string:
    /// "baseline", "avx2" or "avx512" (`MDN_ISA` in the environment may lower it). Never fails.
    pub fn mdn_isa() -> *const c_char;

    /// A static, human-readable name of a status ("ok", "invalid argument", ...). An unknown value
    /// gives "unknown status". Never null, never fails.
    pub fn mdn_status_string(status: mdn_status) -> *const c_char;
    /// The message of the last failed call made by the calling thread (thread-local), or "" if none
    /// failed yet. The string stays valid until the calling thread's next failing call into the
    /// library; successful calls do not clear it. Never null.
    pub fn mdn_last_error() -> *const c_char;

    /// Creates a mesh from tightly packed xyz doubles (3 * vertex_count values) and tightly packed
    /// uint32 triangles (3 * triangle_count indices, zero-based). Both buffers are copied; the
    /// caller keeps ownership. On success `*out` receives a new handle to release with
    /// `mdn_mesh_destroy()`. Errors: `MDN_ERROR_INVALID_ARGUMENT` for a null pointer or a count
    /// whose byte size overflows; `MDN_ERROR_INVALID_MESH` for zero vertices or triangles, a
    /// NaN/Inf coordinate, an index out of range, a triangle that repeats a vertex, or more than
    /// 2^31 - 1 vertices or triangles; `MDN_ERROR_OUT_OF_MEMORY`. On failure `*out` is set to null.
    /// Accepted as they are (never rejected, never silently altered): vertices no triangle uses
    /// (kept, never moved), open boundaries and holes, non-manifold edges (three or more
    /// triangles), bow-tie vertices, duplicate triangles, inconsistently oriented neighbours,
    /// zero-area and needle triangles, several components. The vertices of non-manifold edges and
    /// bow-ties are held fixed by every method; boundary vertices by default (the fix_boundary
    /// parameter).
    pub fn mdn_mesh_create(
        xyz: *const c_double,
        vertex_count: usize,
        triangles: *const u32,
        triangle_count: usize,
        out: *mut *mut mdn_mesh,
    ) -> mdn_status;
    /// Like `mdn_mesh_create()` for any scalar and index type and byte strides, e.g. an interleaved
    /// vertex buffer (position at the start of each element). A stride of 0 means packed (3
    /// elements of the given type). A non-zero stride smaller than 3 elements is
    /// `MDN_ERROR_INVALID_ARGUMENT`. Float32 positions are widened to double exactly. Same errors
    /// and ownership as `mdn_mesh_create()`.
    pub fn mdn_mesh_create_strided(
        positions: *const c_void,
        position_type: mdn_scalar,
        position_stride: usize,
        vertex_count: usize,
        triangles: *const c_void,
        index_type: mdn_index,
        triangle_stride: usize,
        triangle_count: usize,
        out: *mut *mut mdn_mesh,
    ) -> mdn_status;
    /// Releases a mesh. null is a no-op.
    pub fn mdn_mesh_destroy(mesh: *mut mdn_mesh);
    /// Number of vertices (0 for null).
    pub fn mdn_mesh_vertex_count(mesh: *const mdn_mesh) -> usize;
    /// Number of triangles (0 for null).
    pub fn mdn_mesh_triangle_count(mesh: *const mdn_mesh) -> usize;
    /// Copies the current vertex positions into xyz, 3 packed doubles per vertex. vertex_capacity
    /// is the number of vertices xyz has room for; it must be at least `mdn_mesh_vertex_count()`.
    /// Errors: `MDN_ERROR_INVALID_ARGUMENT` for null or a too small capacity (xyz is then
    /// untouched).
    pub fn mdn_mesh_get_vertices(
        mesh: *const mdn_mesh,
        xyz: *mut c_double,
        vertex_capacity: usize,
    ) -> mdn_status;
    /// Copies the current vertex positions as float32 or float64 with a byte stride (0 = packed);
    /// only the 3 position values of each element are written, the rest of a strided element is
    /// left as it was. Float32 output is rounded to nearest. Errors: `MDN_ERROR_INVALID_ARGUMENT`
    /// for null, a too small capacity, a stride smaller than 3 elements or an overflowing byte
    /// size.
    pub fn mdn_mesh_get_vertices_strided(
        mesh: *const mdn_mesh,
        positions: *mut c_void,
        position_type: mdn_scalar,
        position_stride: usize,
        vertex_capacity: usize,
    ) -> mdn_status;

    /// Number of methods (valid `mdn_method` values are 0 .. `mdn_method_count()` - 1).
    pub fn mdn_method_count() -> usize;
    /// The method's static name ("gradient-nlm", "bilateral", "vertex-nlm", "taubin", "laplacian"),
    /// also used by the CLI's --method. null for an unknown value.
    pub fn mdn_method_name(method: mdn_method) -> *const c_char;
    /// Looks a method up by its name. Errors: `MDN_ERROR_INVALID_ARGUMENT` for null or an unknown
    /// name (the message lists the valid ones); `*method` is then untouched.
    pub fn mdn_method_from_name(name: *const c_char, method: *mut mdn_method) -> mdn_status;
    /// The method used when `mdn_denoise()` is given null params (today `MDN_METHOD_GRADIENT_NLM`).
    /// Bindings and tools read it instead of naming a method themselves.
    pub fn mdn_default_method() -> mdn_method;
    /// Measures the mesh's noise: the standard deviation of the vertices' displacement along the
    /// surface normal, in the mesh's units (for isotropic Gaussian noise of sigma per coordinate it
    /// estimates sigma). A robust quadric-residual estimator (docs/method.md, "Noise estimate");
    /// shape the quadric cannot follow (sharp edges, fine detail) biases it upwards. The defaults
    /// of gradient-nlm adapt to it. `*sigma` is 0 for a mesh with fewer than 50 interior vertices,
    /// or whose used vertices coincide. Deterministic, independent of position, scale and threads.
    /// Errors: `MDN_ERROR_INVALID_ARGUMENT` for null arguments; `MDN_ERROR_OUT_OF_MEMORY`.
    pub fn mdn_mesh_estimate_noise(mesh: *const mdn_mesh, sigma: *mut c_double) -> mdn_status;
    /// The mean length of the mesh's edges (each edge once), in the mesh's units: the unit every
    /// length parameter is given in ("mean edges"), so `mdn_mesh_estimate_noise()` divided by it
    /// is the noise in mean edges, as the methods see it. 0 for a mesh without triangles.
    /// Deterministic, independent of threads. Errors: `MDN_ERROR_INVALID_ARGUMENT` for null
    /// arguments.
    pub fn mdn_mesh_mean_edge_length(mesh: *const mdn_mesh, length: *mut c_double) -> mdn_status;
    /// Per-vertex weights in [0, 1], one per vertex in the caller's order (markers, fitted CAD
    /// regions, hole rims, a scanner's confidence): 0 = the vertex keeps its position bit-exactly
    /// and every method treats it as fixed (its neighbours adapt to it); w in (0, 1) = the vertex
    /// moves w times the displacement the method gives it, the same soft constraint for every
    /// method; 1 = free (the default). All ones gives a result bit-identical to none. null clears
    /// them. They stay with their vertices through `mdn_mesh_set_vertices()`. Errors:
    /// `MDN_ERROR_INVALID_ARGUMENT` for a null mesh, vertex_count other than the mesh's, or a value
    /// outside [0, 1] or NaN (naming the vertex); the mesh's weights are then unchanged.
    pub fn mdn_mesh_set_vertex_weights(
        mesh: *mut mdn_mesh,
        weights: *const c_double,
        vertex_count: usize,
    ) -> mdn_status;
    /// New positions for the same connectivity (a sequence of scans of one template): xyz holds
    /// vertex_count vertices in the caller's order, as for `mdn_mesh_create()`; same validation
    /// (`MDN_ERROR_INVALID_MESH` for a NaN or infinite coordinate, naming it). A denoise afterwards
    /// is bit-identical to one on a mesh freshly created from these positions and the original
    /// triangles. Errors: `MDN_ERROR_INVALID_ARGUMENT` for a null mesh or xyz, vertex_count other
    /// than the mesh's, or a bad scalar type or stride; `MDN_ERROR_OUT_OF_MEMORY`. On failure the
    /// mesh is unchanged.
    pub fn mdn_mesh_set_vertices(
        mesh: *mut mdn_mesh,
        xyz: *const c_double,
        vertex_count: usize,
    ) -> mdn_status;
    /// Like `mdn_mesh_set_vertices()` for float32 or float64 coordinates with a byte stride between
    /// vertices (0 = packed), as for `mdn_mesh_create_strided()`. Same validation and errors; a
    /// non-zero stride smaller than 3 elements or an unknown scalar type is
    /// `MDN_ERROR_INVALID_ARGUMENT`. On failure the mesh is unchanged.
    pub fn mdn_mesh_set_vertices_strided(
        mesh: *mut mdn_mesh,
        xyz: *const c_void,
        scalar: mdn_scalar,
        stride_bytes: usize,
        vertex_count: usize,
    ) -> mdn_status;

    /// Creates the parameter set of a method, filled with its defaults. Release it with
    /// `mdn_params_destroy()`. Errors: `MDN_ERROR_INVALID_ARGUMENT` for null out or an unknown
    /// method; `MDN_ERROR_OUT_OF_MEMORY`.
    pub fn mdn_params_create(method: mdn_method, out: *mut *mut mdn_params) -> mdn_status;
    /// Releases a parameter set. null is a no-op.
    pub fn mdn_params_destroy(params: *mut mdn_params);
    /// The method a parameter set belongs to (`MDN_METHOD_GRADIENT_NLM` for null).
    pub fn mdn_params_method(params: *const mdn_params) -> mdn_method;
    /// Sets an integer or choice parameter (a choice by its index), or a double parameter to an
    /// integer value. Errors: `MDN_ERROR_INVALID_ARGUMENT` for null, an unknown name (the message
    /// lists the valid ones) or a value outside the bounds; the parameter is then left as it was.
    pub fn mdn_params_set_int(
        params: *mut mdn_params,
        name: *const c_char,
        value: c_longlong,
    ) -> mdn_status;
    /// Sets a double parameter. An integer or choice parameter given a double is the wrong type:
    /// `MDN_ERROR_INVALID_ARGUMENT`, like an unknown name, NaN or a value outside the bounds. The
    /// parameter is then left as it was.
    pub fn mdn_params_set_double(
        params: *mut mdn_params,
        name: *const c_char,
        value: c_double,
    ) -> mdn_status;
    /// Sets a choice parameter by the name of the option (e.g. "weights" to "cotangent"). Errors:
    /// `MDN_ERROR_INVALID_ARGUMENT` for null, an unknown parameter, a parameter that is not a
    /// choice, or an unknown option (the message lists the valid ones).
    pub fn mdn_params_set_choice(
        params: *mut mdn_params,
        name: *const c_char,
        option: *const c_char,
    ) -> mdn_status;
    /// Reads any parameter as a double (a choice gives its index). Errors:
    /// `MDN_ERROR_INVALID_ARGUMENT` for null or an unknown name; `*value` is then untouched.
    pub fn mdn_params_get_double(
        params: *const mdn_params,
        name: *const c_char,
        value: *mut c_double,
    ) -> mdn_status;
    /// Reads an integer or choice parameter. A double parameter is the wrong type. Errors:
    /// `MDN_ERROR_INVALID_ARGUMENT`; `*value` is then untouched.
    pub fn mdn_params_get_int(
        params: *const mdn_params,
        name: *const c_char,
        value: *mut c_longlong,
    ) -> mdn_status;
    /// Reads a choice parameter's current option name (a static string). Errors:
    /// `MDN_ERROR_INVALID_ARGUMENT` for null, an unknown name or a parameter that is not a choice.
    pub fn mdn_params_get_choice(
        params: *const mdn_params,
        name: *const c_char,
        option: *mut *const c_char,
    ) -> mdn_status;
    /// Number of parameters of the set's method (0 for null); for introspection by bindings.
    pub fn mdn_params_count(params: *const mdn_params) -> usize;
    /// The name of parameter number index (0 .. count - 1), a static string; null past the end.
    pub fn mdn_params_name(params: *const mdn_params, index: usize) -> *const c_char;
    /// The inclusive bounds of a parameter (a choice: 0 .. options - 1). Errors:
    /// `MDN_ERROR_INVALID_ARGUMENT` for null or an unknown name.
    pub fn mdn_params_bounds(
        params: *const mdn_params,
        name: *const c_char,
        lo: *mut c_double,
        hi: *mut c_double,
    ) -> mdn_status;
    /// The type of a parameter. Errors: `MDN_ERROR_INVALID_ARGUMENT` for null or an unknown name.
    pub fn mdn_params_type(
        params: *const mdn_params,
        name: *const c_char,
        r#type: *mut mdn_param_type,
    ) -> mdn_status;
    /// The default of a parameter (a choice: the index of its default option). Errors:
    /// `MDN_ERROR_INVALID_ARGUMENT` for null or an unknown name.
    pub fn mdn_params_default(
        params: *const mdn_params,
        name: *const c_char,
        value: *mut c_double,
    ) -> mdn_status;
    /// A one-line description of a parameter including its unit, a static string; null for null or
    /// an unknown name.
    pub fn mdn_params_description(params: *const mdn_params, name: *const c_char) -> *const c_char;
    /// The name of option number index of a choice parameter, a static string; null past the end,
    /// for an unknown name or a parameter that is not a choice.
    pub fn mdn_params_choice_name(
        params: *const mdn_params,
        name: *const c_char,
        index: usize,
    ) -> *const c_char;
    /// The name of preset number index of the set's method (e.g. "paper"), null past the end.
    pub fn mdn_params_preset_name(params: *const mdn_params, index: usize) -> *const c_char;
    /// Resets every parameter to its default, then applies the named preset (e.g. "paper": the
    /// settings of the method's original publication). Errors: `MDN_ERROR_INVALID_ARGUMENT` for
    /// null or a preset the method does not have (parameters then unchanged).
    pub fn mdn_params_apply_preset(params: *mut mdn_params, preset: *const c_char) -> mdn_status;

    /// Denoises the mesh in place with the method and parameters of params (null params: the
    /// default method, gradient-nlm, with its defaults). progress may be null; user is passed to it
    /// unchanged. Vertices that no triangle uses, and boundary vertices unless the method's
    /// fix_boundary parameter is 0, keep their positions, as do the vertices of non-manifold edges
    /// and bow-tie vertices. Results do not depend on the mesh's position or scale (methods run in
    /// normalised coordinates) nor on the number of threads (bit-identical). A mesh whose used
    /// vertices all coincide is returned unchanged. The progress callback may read the mesh
    /// (`mdn_mesh_get_vertices`): it sees the vertices as they were before the call. Errors:
    /// `MDN_ERROR_INVALID_ARGUMENT` for a null mesh or a method not available in this build;
    /// `MDN_ERROR_CANCELLED` when progress returned non-zero; `MDN_ERROR_NUMERICAL` when the result
    /// would not be finite; `MDN_ERROR_OUT_OF_MEMORY`. On any failure the vertices are exactly as
    /// before.
    pub fn mdn_denoise(
        mesh: *mut mdn_mesh,
        params: *const mdn_params,
        progress: mdn_progress_fn,
        user: *mut c_void,
    ) -> mdn_status;

    /// Plans the tiles of mesh for a denoise with params (null: the default method's defaults; only
    /// gradient-nlm can be tiled today) with at most tile_vertices core vertices per tile.
    /// halo_width in mean edge lengths of the whole mesh; 0 = derived from the method's parameters.
    /// Tiles share the whole mesh's figures: the lengths of the tile's parameters are scaled to the
    /// whole mesh's mean edge length, and an adaptive run (iterations 0) is given one round count
    /// for all tiles, the one the adaptive rule chooses on the middle tile (a calibration denoise
    /// of that tile, reported to progress, which may cancel it). A mesh that fits one tile gives
    /// one tile: the whole mesh, no halo, the parameters unchanged. The mesh's weights
    /// (`mdn_mesh_set_vertex_weights`) carry over to the tiles. Errors:
    /// `MDN_ERROR_INVALID_ARGUMENT` for null mesh or out, tile_vertices 0, a negative or non-finite
    /// halo_width, or a method that cannot be tiled; `MDN_ERROR_CANCELLED`;
    /// `MDN_ERROR_OUT_OF_MEMORY`. On failure `*out` is null.
    pub fn mdn_tiling_create(
        mesh: *const mdn_mesh,
        params: *const mdn_params,
        tile_vertices: usize,
        halo_width: c_double,
        progress: mdn_progress_fn,
        user: *mut c_void,
        out: *mut *mut mdn_tiling,
    ) -> mdn_status;
    /// Releases a plan. null is a no-op.
    pub fn mdn_tiling_destroy(tiling: *mut mdn_tiling);
    /// Number of tiles (0 for null).
    pub fn mdn_tiling_count(tiling: *const mdn_tiling) -> usize;
    /// The halo width the plan used, in mean edge lengths of the whole mesh (0 for null or a single
    /// tile).
    pub fn mdn_tiling_halo_width(tiling: *const mdn_tiling) -> c_double;
    /// The sizes of tile number tile: its vertices (core and halo), its core vertices (the first
    /// core_count of its vertices) and its triangles. Any output pointer may be null. Errors:
    /// `MDN_ERROR_INVALID_ARGUMENT` for a null tiling or tile >= `mdn_tiling_count()`.
    pub fn mdn_tiling_tile_size(
        tiling: *const mdn_tiling,
        tile: usize,
        vertex_count: *mut usize,
        core_count: *mut usize,
        triangle_count: *mut usize,
    ) -> mdn_status;
    /// The tile's vertices as indices into the mesh (the caller's numbering), core first. capacity
    /// is the number of indices vertices has room for (at least the tile's vertex count). Errors:
    /// `MDN_ERROR_INVALID_ARGUMENT` for null, a bad tile or a too small capacity (vertices is then
    /// untouched).
    pub fn mdn_tiling_tile_vertices(
        tiling: *const mdn_tiling,
        tile: usize,
        vertices: *mut u32,
        capacity: usize,
    ) -> mdn_status;
    /// The tile's triangles, 3 tile-local indices each (into the tile's vertex list), every
    /// triangle of the mesh whose corners are all in the tile. triangle_capacity in triangles. Same
    /// errors as `mdn_tiling_tile_vertices()`.
    pub fn mdn_tiling_tile_triangles(
        tiling: *const mdn_tiling,
        tile: usize,
        triangles: *mut u32,
        triangle_capacity: usize,
    ) -> mdn_status;
    /// The tile's vertex weights for `mdn_mesh_set_vertex_weights()`: the mesh's own (1 without), 0
    /// on the halo's outer rim. Same errors as `mdn_tiling_tile_vertices()`.
    pub fn mdn_tiling_tile_weights(
        tiling: *const mdn_tiling,
        tile: usize,
        weights: *mut c_double,
        capacity: usize,
    ) -> mdn_status;
    /// A new parameter set for the tile's run (release with `mdn_params_destroy()`): the plan's,
    /// with the pinned round count and the lengths scaled to the whole mesh's mean edge length.
    /// Bindings copy it by name (`mdn_params_count()`, `mdn_params_name()`,
    /// `mdn_params_get_double()`) to run the tile elsewhere. Errors: `MDN_ERROR_INVALID_ARGUMENT`
    /// for null or a bad tile; `MDN_ERROR_OUT_OF_MEMORY`. On failure `*out` is null.
    pub fn mdn_tiling_tile_params(
        tiling: *const mdn_tiling,
        tile: usize,
        out: *mut *mut mdn_params,
    ) -> mdn_status;
    /// Writes a denoised tile's core into the whole mesh's positions: tile_xyz holds the tile's
    /// tile_vertex_count vertices (3 packed doubles each, in the tile's order, as
    /// `mdn_mesh_get_vertices()` returns them for a mesh created from the tile's vertices); xyz
    /// holds the mesh's vertex_count vertices, of which the tile's core vertices are overwritten
    /// and nothing else. Stitching every tile gives the tiled result. Errors:
    /// `MDN_ERROR_INVALID_ARGUMENT` for null, a bad tile, tile_vertex_count other than the tile's,
    /// vertex_count other than the mesh's, or a non-finite coordinate (xyz is then untouched).
    pub fn mdn_tiling_stitch(
        tiling: *const mdn_tiling,
        tile: usize,
        tile_xyz: *const c_double,
        tile_vertex_count: usize,
        xyz: *mut c_double,
        vertex_count: usize,
    ) -> mdn_status;
    /// Completes the stitched result once every tile is stitched: the whole mesh's volume
    /// correction (a common offset along the normals), where a whole-mesh run makes one.
    pub fn mdn_tiling_finish(
        tiling: *const mdn_tiling,
        xyz: *mut c_double,
        vertex_count: usize,
    ) -> mdn_status;
    /// Denoises mesh as tiles of at most tile_vertices core vertices, one after the other in this
    /// thread, so the memory a denoise needs is one tile's (plus the plan); the result is what
    /// stitching all tiles of `mdn_tiling_create`(mesh, params, tile_vertices, 0, ...) gives.
    /// progress sees the plan, then each tile's run as one k-th of the call (stage as of
    /// `mdn_denoise`). All or nothing like `mdn_denoise()`: on any failure, cancellation included,
    /// the vertices are as they were; a tile's failure is reported as "tile K: " and its message.
    /// Errors as of `mdn_tiling_create()` and `mdn_denoise()`.
    pub fn mdn_denoise_tiled(
        mesh: *mut mdn_mesh,
        params: *const mdn_params,
        tile_vertices: usize,
        progress: mdn_progress_fn,
        user: *mut c_void,
    ) -> mdn_status;

    /// Plans tiles like `mdn_tiling_create()` for a mesh read from the folder's `positions` and
    /// `triangles` (raw) in passes of bounded memory, writing `plan` and `tile-K` there.
    pub fn mdn_tiling_plan_files(
        folder: *const c_char,
        params: *const mdn_params,
        tile_vertices: usize,
        halo_width: c_double,
        progress: mdn_progress_fn,
        user: *mut c_void,
        tile_count: *mut usize,
    ) -> mdn_status;
    /// Denoises tile number `tile` of the plan in folder and writes its `result-K`.
    pub fn mdn_tiling_run_file(
        folder: *const c_char,
        tile: usize,
        params: *const mdn_params,
        progress: mdn_progress_fn,
        user: *mut c_void,
    ) -> mdn_status;
    /// Opens the results of the plan in folder.
    pub fn mdn_tiling_results_open(
        folder: *const c_char,
        out: *mut *mut mdn_tiling_results,
    ) -> mdn_status;
    /// Releases the reader. NULL is a no-op.
    pub fn mdn_tiling_results_close(results: *mut mdn_tiling_results);
    /// The mesh's vertex count (0 for NULL).
    pub fn mdn_tiling_results_vertex_count(results: *const mdn_tiling_results) -> usize;
    /// Reads the next vertices (positions, and normals when not NULL); *count receives how many.
    pub fn mdn_tiling_results_read(
        results: *mut mdn_tiling_results,
        xyz: *mut c_double,
        normals: *mut c_double,
        capacity: usize,
        count: *mut usize,
    ) -> mdn_status;
}
