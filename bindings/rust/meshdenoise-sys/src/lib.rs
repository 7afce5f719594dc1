//! Raw declarations of libmeshdenoise's C API, one for one with
//! `include/meshdenoise/meshdenoise.h` (see there for the contract of every function).
//!
//! The C enums are frozen (values are only appended), so they are plain integer types with
//! constants here: an unknown value coming back from a newer library is then just a number,
//! never undefined behaviour. Use the `meshdenoise` crate for a safe interface.
#![no_std]
#![allow(non_camel_case_types)]

use core::ffi::{c_char, c_double, c_int, c_longlong, c_uint, c_void};
use core::marker::{PhantomData, PhantomPinned};

// ---- versions ---------------------------------------------------------------------------------

pub const MDN_VERSION_MAJOR: c_uint = 0;
pub const MDN_VERSION_MINOR: c_uint = 1;
pub const MDN_VERSION_PATCH: c_uint = 0;
/// The version these declarations belong to, encoded like `mdn_version()`.
pub const MDN_VERSION: c_uint =
    (MDN_VERSION_MAJOR << 16) | (MDN_VERSION_MINOR << 8) | MDN_VERSION_PATCH;

// ---- status -----------------------------------------------------------------------------------

pub type mdn_status = c_int;
pub const MDN_OK: mdn_status = 0;
pub const MDN_ERROR_INVALID_ARGUMENT: mdn_status = 1;
pub const MDN_ERROR_INVALID_MESH: mdn_status = 2;
pub const MDN_ERROR_OUT_OF_MEMORY: mdn_status = 3;
pub const MDN_ERROR_NUMERICAL: mdn_status = 4;
pub const MDN_ERROR_CANCELLED: mdn_status = 5;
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

pub type mdn_scalar = c_int;
pub const MDN_FLOAT32: mdn_scalar = 0;
pub const MDN_FLOAT64: mdn_scalar = 1;
/// Not a value: makes the C enum int-sized.
pub const MDN_SCALAR_MAX_ENUM: mdn_scalar = 0x7fffffff;

pub type mdn_index = c_int;
pub const MDN_UINT32: mdn_index = 0;
pub const MDN_UINT64: mdn_index = 1;
/// Not a value: makes the C enum int-sized.
pub const MDN_INDEX_MAX_ENUM: mdn_index = 0x7fffffff;

// ---- methods and parameters -------------------------------------------------------------------

pub type mdn_method = c_int;
pub const MDN_METHOD_GRADIENT_NLM: mdn_method = 0;
pub const MDN_METHOD_BILATERAL: mdn_method = 1;
pub const MDN_METHOD_VERTEX_NLM: mdn_method = 2;
pub const MDN_METHOD_TAUBIN: mdn_method = 3;
pub const MDN_METHOD_LAPLACIAN: mdn_method = 4;
/// Not a value: makes the C enum int-sized.
pub const MDN_METHOD_MAX_ENUM: mdn_method = 0x7fffffff;

/// Opaque `struct mdn_params`.
#[repr(C)]
pub struct mdn_params {
    _data: [u8; 0],
    _marker: PhantomData<(*mut u8, PhantomPinned)>,
}

pub type mdn_param_type = c_int;
pub const MDN_PARAM_INT: mdn_param_type = 0;
pub const MDN_PARAM_DOUBLE: mdn_param_type = 1;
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

/// `typedef int (*mdn_progress_fn)(void *user, double fraction, const char *stage);`
/// Must not unwind: catch panics inside.
pub type mdn_progress_fn = Option<
    unsafe extern "C" fn(user: *mut c_void, fraction: c_double, stage: *const c_char) -> c_int,
>;

extern "C" {
    pub fn mdn_version() -> c_uint;
    pub fn mdn_version_string() -> *const c_char;

    pub fn mdn_status_string(status: mdn_status) -> *const c_char;
    pub fn mdn_last_error() -> *const c_char;

    pub fn mdn_mesh_create(
        xyz: *const c_double,
        vertex_count: usize,
        triangles: *const u32,
        triangle_count: usize,
        out: *mut *mut mdn_mesh,
    ) -> mdn_status;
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
    pub fn mdn_mesh_destroy(mesh: *mut mdn_mesh);
    pub fn mdn_mesh_vertex_count(mesh: *const mdn_mesh) -> usize;
    pub fn mdn_mesh_triangle_count(mesh: *const mdn_mesh) -> usize;
    pub fn mdn_mesh_get_vertices(
        mesh: *const mdn_mesh,
        xyz: *mut c_double,
        vertex_capacity: usize,
    ) -> mdn_status;
    pub fn mdn_mesh_get_vertices_strided(
        mesh: *const mdn_mesh,
        positions: *mut c_void,
        position_type: mdn_scalar,
        position_stride: usize,
        vertex_capacity: usize,
    ) -> mdn_status;

    pub fn mdn_method_count() -> usize;
    pub fn mdn_method_name(method: mdn_method) -> *const c_char;
    pub fn mdn_method_from_name(name: *const c_char, method: *mut mdn_method) -> mdn_status;
    pub fn mdn_default_method() -> mdn_method;
    pub fn mdn_mesh_estimate_noise(mesh: *const mdn_mesh, sigma: *mut c_double) -> mdn_status;
    pub fn mdn_mesh_set_vertex_weights(
        mesh: *mut mdn_mesh,
        weights: *const c_double,
        vertex_count: usize,
    ) -> mdn_status;
    pub fn mdn_mesh_set_vertices(
        mesh: *mut mdn_mesh,
        xyz: *const c_double,
        vertex_count: usize,
    ) -> mdn_status;
    pub fn mdn_mesh_set_vertices_strided(
        mesh: *mut mdn_mesh,
        xyz: *const c_void,
        scalar: mdn_scalar,
        stride_bytes: usize,
        vertex_count: usize,
    ) -> mdn_status;

    pub fn mdn_params_create(method: mdn_method, out: *mut *mut mdn_params) -> mdn_status;
    pub fn mdn_params_destroy(params: *mut mdn_params);
    pub fn mdn_params_method(params: *const mdn_params) -> mdn_method;
    pub fn mdn_params_set_int(
        params: *mut mdn_params,
        name: *const c_char,
        value: c_longlong,
    ) -> mdn_status;
    pub fn mdn_params_set_double(
        params: *mut mdn_params,
        name: *const c_char,
        value: c_double,
    ) -> mdn_status;
    pub fn mdn_params_set_choice(
        params: *mut mdn_params,
        name: *const c_char,
        option: *const c_char,
    ) -> mdn_status;
    pub fn mdn_params_get_double(
        params: *const mdn_params,
        name: *const c_char,
        value: *mut c_double,
    ) -> mdn_status;
    pub fn mdn_params_get_int(
        params: *const mdn_params,
        name: *const c_char,
        value: *mut c_longlong,
    ) -> mdn_status;
    pub fn mdn_params_get_choice(
        params: *const mdn_params,
        name: *const c_char,
        option: *mut *const c_char,
    ) -> mdn_status;
    pub fn mdn_params_count(params: *const mdn_params) -> usize;
    pub fn mdn_params_name(params: *const mdn_params, index: usize) -> *const c_char;
    pub fn mdn_params_bounds(
        params: *const mdn_params,
        name: *const c_char,
        lo: *mut c_double,
        hi: *mut c_double,
    ) -> mdn_status;
    pub fn mdn_params_type(
        params: *const mdn_params,
        name: *const c_char,
        r#type: *mut mdn_param_type,
    ) -> mdn_status;
    pub fn mdn_params_default(
        params: *const mdn_params,
        name: *const c_char,
        value: *mut c_double,
    ) -> mdn_status;
    pub fn mdn_params_description(params: *const mdn_params, name: *const c_char) -> *const c_char;
    pub fn mdn_params_choice_name(
        params: *const mdn_params,
        name: *const c_char,
        index: usize,
    ) -> *const c_char;
    pub fn mdn_params_preset_name(params: *const mdn_params, index: usize) -> *const c_char;
    pub fn mdn_params_apply_preset(params: *mut mdn_params, preset: *const c_char) -> mdn_status;

    pub fn mdn_denoise(
        mesh: *mut mdn_mesh,
        params: *const mdn_params,
        progress: mdn_progress_fn,
        user: *mut c_void,
    ) -> mdn_status;

    pub fn mdn_tiling_create(
        mesh: *const mdn_mesh,
        params: *const mdn_params,
        tile_vertices: usize,
        halo_width: c_double,
        progress: mdn_progress_fn,
        user: *mut c_void,
        out: *mut *mut mdn_tiling,
    ) -> mdn_status;
    pub fn mdn_tiling_destroy(tiling: *mut mdn_tiling);
    pub fn mdn_tiling_count(tiling: *const mdn_tiling) -> usize;
    pub fn mdn_tiling_halo_width(tiling: *const mdn_tiling) -> c_double;
    pub fn mdn_tiling_tile_size(
        tiling: *const mdn_tiling,
        tile: usize,
        vertex_count: *mut usize,
        core_count: *mut usize,
        triangle_count: *mut usize,
    ) -> mdn_status;
    pub fn mdn_tiling_tile_vertices(
        tiling: *const mdn_tiling,
        tile: usize,
        vertices: *mut u32,
        capacity: usize,
    ) -> mdn_status;
    pub fn mdn_tiling_tile_triangles(
        tiling: *const mdn_tiling,
        tile: usize,
        triangles: *mut u32,
        triangle_capacity: usize,
    ) -> mdn_status;
    pub fn mdn_tiling_tile_weights(
        tiling: *const mdn_tiling,
        tile: usize,
        weights: *mut c_double,
        capacity: usize,
    ) -> mdn_status;
    pub fn mdn_tiling_tile_params(
        tiling: *const mdn_tiling,
        tile: usize,
        out: *mut *mut mdn_params,
    ) -> mdn_status;
    pub fn mdn_tiling_stitch(
        tiling: *const mdn_tiling,
        tile: usize,
        tile_xyz: *const c_double,
        tile_vertex_count: usize,
        xyz: *mut c_double,
        vertex_count: usize,
    ) -> mdn_status;
    pub fn mdn_denoise_tiled(
        mesh: *mut mdn_mesh,
        params: *const mdn_params,
        tile_vertices: usize,
        progress: mdn_progress_fn,
        user: *mut c_void,
    ) -> mdn_status;
}
