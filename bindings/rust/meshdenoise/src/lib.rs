//! Safe Rust binding of libmeshdenoise, triangle-mesh denoising (the C API in
//! `include/meshdenoise/meshdenoise.h`; raw declarations in [`meshdenoise_sys`]).
//!
//! ```no_run
//! use meshdenoise::{Mesh, Method, Params};
//! use std::ops::ControlFlow;
//!
//! # fn main() -> Result<(), meshdenoise::Error> {
//! let vertices = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
//! let triangles = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
//! // One call, default parameters:
//! let smooth = meshdenoise::denoise(&vertices, &triangles, Method::GradientNlm)?;
//! // Or a mesh handle, parameters and a progress callback (Break cancels):
//! let mut mesh = Mesh::new(&vertices, &triangles)?;
//! let mut params = Params::new(Method::Taubin)?;
//! params.set_int("iterations", 20)?;
//! params.set_choice("weights", "cotangent")?;
//! mesh.denoise(&params, Some(&mut |fraction: f64, stage: &str| {
//!     eprintln!("{stage}: {:.0}%", 100.0 * fraction);
//!     ControlFlow::Continue(())
//! }))?;
//! let result: Vec<[f64; 3]> = mesh.vertices();
//! # let _ = (smooth, result);
//! # Ok(())
//! # }
//! ```
//!
//! Errors carry the library's [`Status`] and its message (`mdn_last_error()`). A failed or
//! cancelled [`Mesh::denoise`] leaves the vertices exactly as they were. A panic inside the
//! progress callback cancels the C call and is resumed once it has returned. [`Mesh`] and
//! [`Params`] are `Send` (a handle may move between threads) but not `Sync` (the library forbids
//! two threads on one handle at once).
#![deny(missing_docs)]
#![deny(unsafe_op_in_unsafe_fn)]

pub use meshdenoise_sys as sys;

use std::any::Any;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::fmt;
use std::ops::ControlFlow;
use std::panic::{self, AssertUnwindSafe};
use std::ptr::{self, NonNull};
use std::str::FromStr;

// ---- errors -----------------------------------------------------------------------------------

/// An `mdn_status` other than `MDN_OK`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Status {
    /// Null pointer, unknown name, value out of bounds, method not built.
    InvalidArgument,
    /// NaN/Inf, bad index, too few elements, unsupported topology.
    InvalidMesh,
    /// An allocation failed; nothing was changed.
    OutOfMemory,
    /// The solve failed or produced non-finite values.
    Numerical,
    /// The progress callback asked to stop.
    Cancelled,
    /// A bug in the library: please report it with the message.
    Internal,
    /// A status this binding does not know (from a newer library).
    Unknown(i32),
}

impl Status {
    fn from_raw(status: sys::mdn_status) -> Status {
        match status {
            sys::MDN_ERROR_INVALID_ARGUMENT => Status::InvalidArgument,
            sys::MDN_ERROR_INVALID_MESH => Status::InvalidMesh,
            sys::MDN_ERROR_OUT_OF_MEMORY => Status::OutOfMemory,
            sys::MDN_ERROR_NUMERICAL => Status::Numerical,
            sys::MDN_ERROR_CANCELLED => Status::Cancelled,
            sys::MDN_ERROR_INTERNAL => Status::Internal,
            other => Status::Unknown(other),
        }
    }

    /// The C value (`MDN_ERROR_*`).
    pub fn code(self) -> i32 {
        match self {
            Status::InvalidArgument => sys::MDN_ERROR_INVALID_ARGUMENT,
            Status::InvalidMesh => sys::MDN_ERROR_INVALID_MESH,
            Status::OutOfMemory => sys::MDN_ERROR_OUT_OF_MEMORY,
            Status::Numerical => sys::MDN_ERROR_NUMERICAL,
            Status::Cancelled => sys::MDN_ERROR_CANCELLED,
            Status::Internal => sys::MDN_ERROR_INTERNAL,
            Status::Unknown(code) => code,
        }
    }

    /// The library's name of the status ("invalid argument", ...).
    pub fn name(self) -> &'static str {
        // SAFETY: mdn_status_string never fails and returns a static string.
        unsafe { static_str(sys::mdn_status_string(self.code())) }.unwrap_or("unknown status")
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A failed call: the status and the library's message naming the offending value.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    /// What kind of failure (the C `mdn_status`).
    pub status: Status,
    /// The library's message (`mdn_last_error()`), or the binding's own for a check it makes.
    pub message: String,
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.status, self.message)
    }
}

impl std::error::Error for Error {}

/// The error of a failed status, with the calling thread's `mdn_last_error()`.
fn last_error(status: sys::mdn_status) -> Error {
    // SAFETY: mdn_last_error never returns NULL; the text is copied before any other call.
    let message = unsafe { CStr::from_ptr(sys::mdn_last_error()) }.to_string_lossy().into_owned();
    Error { status: Status::from_raw(status), message }
}

fn check(status: sys::mdn_status) -> Result<(), Error> {
    if status == sys::MDN_OK {
        Ok(())
    } else {
        Err(last_error(status))
    }
}

fn c_string(what: &str, text: &str) -> Result<CString, Error> {
    CString::new(text).map_err(|_| Error {
        status: Status::InvalidArgument,
        message: format!("{what} {text:?} contains a NUL byte"),
    })
}

/// # Safety
/// `text` is NULL or a NUL-terminated string that lives for the rest of the program.
unsafe fn static_str(text: *const c_char) -> Option<&'static str> {
    if text.is_null() {
        None
    } else {
        // SAFETY: per the caller; the library's static strings are ASCII.
        unsafe { CStr::from_ptr(text) }.to_str().ok()
    }
}

// ---- versions ---------------------------------------------------------------------------------

/// The run-time library's version (major, minor, patch).
pub fn version() -> (u32, u32, u32) {
    // SAFETY: never fails.
    let v = unsafe { sys::mdn_version() };
    (v >> 16, (v >> 8) & 0xff, v & 0xff)
}

/// The run-time library's version as "major.minor.patch".
pub fn version_string() -> &'static str {
    // SAFETY: never fails, a static string.
    unsafe { static_str(sys::mdn_version_string()) }.unwrap_or("")
}

/// The instruction set of the library's vector kernels in this process: "baseline", "avx2" or
/// "avx512" (the best the CPU runs, or the one the environment variable `MDN_ISA` names).
pub fn isa() -> &'static str {
    // SAFETY: never fails, a static string.
    unsafe { static_str(sys::mdn_isa()) }.unwrap_or("")
}

// ---- methods ----------------------------------------------------------------------------------

/// A denoising method (`mdn_method`); the discriminants are the C values. Some may not be built
/// in a given library version: their [`Mesh::denoise`] fails with [`Status::InvalidArgument`].
/// [`Method::default()`] is the library's default method (`mdn_default_method()`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
#[repr(i32)]
pub enum Method {
    /// Wu, Xu and Xia 2011: non-local means on the gradient field + Poisson reconstruction.
    GradientNlm = sys::MDN_METHOD_GRADIENT_NLM,
    /// Fleishman et al. 2003.
    Bilateral = sys::MDN_METHOD_BILATERAL,
    /// Yoshizawa et al. 2006.
    VertexNlm = sys::MDN_METHOD_VERTEX_NLM,
    /// Taubin 1995, lambda|mu smoothing.
    Taubin = sys::MDN_METHOD_TAUBIN,
    /// Explicit Laplacian smoothing.
    Laplacian = sys::MDN_METHOD_LAPLACIAN,
}

impl Method {
    /// Every method this binding knows, in the order of the C enum.
    pub const ALL: [Method; 5] = [
        Method::GradientNlm,
        Method::Bilateral,
        Method::VertexNlm,
        Method::Taubin,
        Method::Laplacian,
    ];

    /// The C value.
    pub fn raw(self) -> sys::mdn_method {
        self as sys::mdn_method
    }

    /// The method of a C value, if this binding knows it.
    pub fn from_raw(raw: sys::mdn_method) -> Option<Method> {
        Method::ALL.iter().copied().find(|m| m.raw() == raw)
    }

    /// The library's name ("gradient-nlm", "bilateral", "vertex-nlm", "taubin", "laplacian");
    /// empty for a method the run-time library does not have.
    pub fn name(self) -> &'static str {
        // SAFETY: a static string or NULL.
        unsafe { static_str(sys::mdn_method_name(self.raw())) }.unwrap_or("")
    }

    /// Looks a method up by its name; the error lists the valid ones.
    pub fn from_name(name: &str) -> Result<Method, Error> {
        let name = c_string("method name", name)?;
        let mut raw: sys::mdn_method = 0;
        // SAFETY: valid string and out pointer.
        check(unsafe { sys::mdn_method_from_name(name.as_ptr(), &mut raw) })?;
        Method::from_raw(raw).ok_or_else(|| Error {
            status: Status::InvalidArgument,
            message: format!("method {raw} is newer than this binding"),
        })
    }

    /// The methods of the run-time library that this binding knows.
    pub fn all() -> Vec<Method> {
        // SAFETY: never fails.
        let count = unsafe { sys::mdn_method_count() };
        (0..count).filter_map(|i| c_int::try_from(i).ok().and_then(Method::from_raw)).collect()
    }
}

impl Default for Method {
    /// The library's default method (`mdn_default_method()`), the one [`Mesh::denoise_default`]
    /// runs.
    fn default() -> Method {
        // SAFETY: never fails.
        let raw = unsafe { sys::mdn_default_method() };
        // A default newer than this binding cannot be named here; the oldest method stands in.
        Method::from_raw(raw).unwrap_or(Method::ALL[0])
    }
}

impl FromStr for Method {
    type Err = Error;
    fn from_str(name: &str) -> Result<Method, Error> {
        Method::from_name(name)
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

// ---- parameters -------------------------------------------------------------------------------

/// The type of a parameter (`mdn_param_type`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ParamType {
    /// Set with [`Params::set_int`].
    Int,
    /// Set with [`Params::set_double`] (or `set_int`).
    Double,
    /// One of named options: [`Params::set_choice`] (or `set_int` with the option's index).
    Choice,
    /// A type this binding does not know.
    Unknown(i32),
}

/// A parameter's value, typed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// An integer parameter's value.
    Int(i64),
    /// A real parameter's value.
    Double(f64),
    /// A choice parameter's option name.
    Choice(&'static str),
}

/// The description of one parameter, from the C introspection functions.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamInfo {
    /// The parameter's name, as the setters take it.
    pub name: &'static str,
    /// Its type.
    pub kind: ParamType,
    /// The default (a choice: the index of its default option).
    pub default: f64,
    /// Inclusive bounds (a choice: 0 ..= options - 1).
    pub bounds: (f64, f64),
    /// A one-line description including the unit.
    pub description: &'static str,
    /// The option names of a choice, else empty.
    pub choices: Vec<&'static str>,
}

/// A method's parameter set (`mdn_params`), filled with the method's defaults.
pub struct Params {
    raw: NonNull<sys::mdn_params>,
    method: Method,
}

// SAFETY: the library allows moving a handle between threads; &Params is not shared (not Sync).
unsafe impl Send for Params {}

impl Params {
    /// The parameter set of a method, with its defaults.
    pub fn new(method: Method) -> Result<Params, Error> {
        let mut raw = ptr::null_mut();
        // SAFETY: valid out pointer.
        check(unsafe { sys::mdn_params_create(method.raw(), &mut raw) })?;
        let raw = NonNull::new(raw).expect("mdn_params_create succeeded with a NULL handle");
        Ok(Params { raw, method })
    }

    /// Takes ownership of a handle the library created (None for null or an unknown method).
    fn adopt(raw: *mut sys::mdn_params) -> Option<Params> {
        let raw = NonNull::new(raw)?;
        // SAFETY: a live handle, now owned here.
        let method = Method::from_raw(unsafe { sys::mdn_params_method(raw.as_ptr()) });
        match method {
            Some(method) => Some(Params { raw, method }),
            None => {
                // SAFETY: owned handle, released once.
                unsafe { sys::mdn_params_destroy(raw.as_ptr()) };
                None
            }
        }
    }

    /// The raw handle, still owned by self.
    pub fn as_ptr(&self) -> *const sys::mdn_params {
        self.raw.as_ptr()
    }

    /// The method these parameters belong to.
    pub fn method(&self) -> Method {
        self.method
    }

    /// Sets an integer or choice parameter (a choice by its index), or a double one to an
    /// integer value. An unknown name (the message lists the valid ones) or a value outside
    /// the bounds is an error and leaves the parameter as it was.
    pub fn set_int(&mut self, name: &str, value: i64) -> Result<(), Error> {
        let name = c_string("parameter name", name)?;
        // SAFETY: live handle, valid string.
        check(unsafe { sys::mdn_params_set_int(self.raw.as_ptr(), name.as_ptr(), value) })
    }

    /// Sets a double parameter (an integer or choice one is the wrong type).
    pub fn set_double(&mut self, name: &str, value: f64) -> Result<(), Error> {
        let name = c_string("parameter name", name)?;
        // SAFETY: live handle, valid string.
        check(unsafe { sys::mdn_params_set_double(self.raw.as_ptr(), name.as_ptr(), value) })
    }

    /// Sets a choice parameter by the name of the option, e.g. `("weights", "cotangent")`.
    pub fn set_choice(&mut self, name: &str, option: &str) -> Result<(), Error> {
        let name = c_string("parameter name", name)?;
        let option = c_string("option", option)?;
        // SAFETY: live handle, valid strings.
        check(unsafe {
            sys::mdn_params_set_choice(self.raw.as_ptr(), name.as_ptr(), option.as_ptr())
        })
    }

    /// Builder form of the common `strength` (every method; 0 ..= 1, 0.5 = the defaults): one
    /// smoothness knob that moves the method's parameters not set explicitly.
    pub fn with_strength(mut self, strength: f64) -> Result<Params, Error> {
        self.set_double("strength", strength)?;
        Ok(self)
    }

    /// Builder form of the common `max_deviation` (model units, 0 = none): no vertex ends
    /// farther than this from its input position.
    pub fn with_max_deviation(mut self, limit: f64) -> Result<Params, Error> {
        self.set_double("max_deviation", limit)?;
        Ok(self)
    }

    /// Resets every parameter to its default, then applies the named preset (e.g. "paper").
    pub fn preset(&mut self, preset: &str) -> Result<(), Error> {
        let preset = c_string("preset", preset)?;
        // SAFETY: live handle, valid string.
        check(unsafe { sys::mdn_params_apply_preset(self.raw.as_ptr(), preset.as_ptr()) })
    }

    /// Reads an integer or choice parameter (a choice: its index).
    pub fn get_int(&self, name: &str) -> Result<i64, Error> {
        let name = c_string("parameter name", name)?;
        let mut value = 0;
        // SAFETY: live handle, valid string and out pointer.
        check(unsafe { sys::mdn_params_get_int(self.raw.as_ptr(), name.as_ptr(), &mut value) })?;
        Ok(value)
    }

    /// Reads any parameter as a double (a choice: its index).
    pub fn get_double(&self, name: &str) -> Result<f64, Error> {
        let name = c_string("parameter name", name)?;
        let mut value = 0.0;
        // SAFETY: live handle, valid string and out pointer.
        check(unsafe { sys::mdn_params_get_double(self.raw.as_ptr(), name.as_ptr(), &mut value) })?;
        Ok(value)
    }

    /// Reads a choice parameter's current option name.
    pub fn get_choice(&self, name: &str) -> Result<&'static str, Error> {
        let name = c_string("parameter name", name)?;
        let mut option = ptr::null();
        // SAFETY: live handle, valid string and out pointer; the option is a static string.
        unsafe {
            check(sys::mdn_params_get_choice(self.raw.as_ptr(), name.as_ptr(), &mut option))?;
            Ok(static_str(option).unwrap_or(""))
        }
    }

    /// The type of a parameter.
    pub fn kind(&self, name: &str) -> Result<ParamType, Error> {
        let name = c_string("parameter name", name)?;
        let mut kind: sys::mdn_param_type = 0;
        // SAFETY: live handle, valid string and out pointer.
        check(unsafe { sys::mdn_params_type(self.raw.as_ptr(), name.as_ptr(), &mut kind) })?;
        Ok(match kind {
            sys::MDN_PARAM_INT => ParamType::Int,
            sys::MDN_PARAM_DOUBLE => ParamType::Double,
            sys::MDN_PARAM_CHOICE => ParamType::Choice,
            other => ParamType::Unknown(other),
        })
    }

    /// Reads a parameter with the getter of its type.
    pub fn get(&self, name: &str) -> Result<Value, Error> {
        Ok(match self.kind(name)? {
            ParamType::Int => Value::Int(self.get_int(name)?),
            ParamType::Choice => Value::Choice(self.get_choice(name)?),
            ParamType::Double | ParamType::Unknown(_) => Value::Double(self.get_double(name)?),
        })
    }

    /// Sets a parameter with the setter of the value's type.
    pub fn set(&mut self, name: &str, value: Value) -> Result<(), Error> {
        match value {
            Value::Int(v) => self.set_int(name, v),
            Value::Double(v) => self.set_double(name, v),
            Value::Choice(v) => self.set_choice(name, v),
        }
    }

    /// The parameter names, in the library's order.
    pub fn names(&self) -> Vec<&'static str> {
        // SAFETY: live handle; names are static strings.
        let count = unsafe { sys::mdn_params_count(self.raw.as_ptr()) };
        (0..count)
            .filter_map(|i| unsafe { static_str(sys::mdn_params_name(self.raw.as_ptr(), i)) })
            .collect()
    }

    /// The method's preset names.
    pub fn presets(&self) -> Vec<&'static str> {
        let mut presets = Vec::new();
        // SAFETY: live handle; NULL past the end.
        while let Some(name) =
            unsafe { static_str(sys::mdn_params_preset_name(self.raw.as_ptr(), presets.len())) }
        {
            presets.push(name);
        }
        presets
    }

    /// The description of one parameter.
    pub fn info(&self, name: &str) -> Result<ParamInfo, Error> {
        let kind = self.kind(name)?;
        let c_name = c_string("parameter name", name)?;
        let raw = self.raw.as_ptr();
        let (mut lo, mut hi, mut default) = (0.0, 0.0, 0.0);
        // SAFETY: live handle, valid string and out pointers; results are static strings.
        unsafe {
            check(sys::mdn_params_bounds(raw, c_name.as_ptr(), &mut lo, &mut hi))?;
            check(sys::mdn_params_default(raw, c_name.as_ptr(), &mut default))?;
            let mut choices = Vec::new();
            while let Some(option) =
                static_str(sys::mdn_params_choice_name(raw, c_name.as_ptr(), choices.len()))
            {
                choices.push(option);
            }
            let name = self.names().into_iter().find(|n| *n == name).unwrap_or("");
            Ok(ParamInfo {
                name,
                kind,
                default,
                bounds: (lo, hi),
                description: static_str(sys::mdn_params_description(raw, c_name.as_ptr()))
                    .unwrap_or(""),
                choices,
            })
        }
    }

    /// The description of every parameter.
    pub fn infos(&self) -> Vec<ParamInfo> {
        self.names().into_iter().filter_map(|name| self.info(name).ok()).collect()
    }
}

impl Clone for Params {
    /// A copy with the same values (the C API has no copy function: the values are replayed).
    fn clone(&self) -> Params {
        let mut copy = Params::new(self.method).expect("cannot create a parameter set");
        for name in self.names() {
            let value = self.get(name).expect("cannot read a parameter");
            copy.set(name, value).expect("cannot copy a parameter");
        }
        copy
    }
}

impl fmt::Debug for Params {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut s = f.debug_struct("Params");
        s.field("method", &self.method);
        for name in self.names() {
            match self.get(name) {
                Ok(Value::Int(v)) => s.field(name, &v),
                Ok(Value::Double(v)) => s.field(name, &v),
                Ok(Value::Choice(v)) => s.field(name, &v),
                Err(e) => s.field(name, &e.message),
            };
        }
        s.finish()
    }
}

impl Drop for Params {
    fn drop(&mut self) {
        // SAFETY: owned handle, released once.
        unsafe { sys::mdn_params_destroy(self.raw.as_ptr()) }
    }
}

// ---- meshes -----------------------------------------------------------------------------------

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
    impl Sealed for u32 {}
    impl Sealed for u64 {}
}

/// A position type the library reads: f32 (widened exactly) or f64.
pub trait Scalar: sealed::Sealed + Copy {
    /// The C type tag (`MDN_FLOAT32` or `MDN_FLOAT64`).
    const RAW: sys::mdn_scalar;
}
impl Scalar for f32 {
    const RAW: sys::mdn_scalar = sys::MDN_FLOAT32;
}
impl Scalar for f64 {
    const RAW: sys::mdn_scalar = sys::MDN_FLOAT64;
}

/// An index type the library reads: u32 or u64.
pub trait Index: sealed::Sealed + Copy {
    /// The C type tag (`MDN_UINT32` or `MDN_UINT64`).
    const RAW: sys::mdn_index;
}
impl Index for u32 {
    const RAW: sys::mdn_index = sys::MDN_UINT32;
}
impl Index for u64 {
    const RAW: sys::mdn_index = sys::MDN_UINT64;
}

/// A progress callback, `(fraction in [0, 1], stage) -> Break to cancel`, passed as
/// `Some(&mut |fraction, stage| ...)` or `None`: `mesh.denoise(&params, None)`.
pub type Progress<'a> = &'a mut dyn FnMut(f64, &str) -> ControlFlow<()>;

/// A triangle mesh owned by the library (`mdn_mesh`): positions plus fixed connectivity.
pub struct Mesh {
    raw: NonNull<sys::mdn_mesh>,
}

// SAFETY: the library allows moving a handle between threads; &Mesh is not shared (not Sync).
unsafe impl Send for Mesh {}

struct Callback<'a, 'f> {
    function: &'a mut dyn FnMut(f64, &str) -> ControlFlow<()>,
    panic: Option<Box<dyn Any + Send + 'static>>,
    _lifetime: std::marker::PhantomData<&'f ()>,
}

/// The C progress callback: calls the closure, never lets a panic unwind into C.
unsafe extern "C" fn trampoline(user: *mut c_void, fraction: f64, stage: *const c_char) -> c_int {
    // SAFETY: user is the &mut Callback that with_progress passed, alive during the call.
    let state = unsafe { &mut *(user as *mut Callback<'_, '_>) };
    if state.panic.is_some() {
        return 1;
    }
    let stage = if stage.is_null() {
        std::borrow::Cow::Borrowed("")
    } else {
        // SAFETY: the library passes a NUL-terminated static string.
        unsafe { CStr::from_ptr(stage) }.to_string_lossy()
    };
    match panic::catch_unwind(AssertUnwindSafe(|| (state.function)(fraction, &stage))) {
        Ok(ControlFlow::Continue(())) => 0,
        Ok(ControlFlow::Break(())) => 1,
        Err(payload) => {
            state.panic = Some(payload);
            1
        }
    }
}

/// Runs call with the C callback and its user pointer for progress (none for `None`), then
/// resumes a panic the callback caught.
fn with_progress(
    progress: Option<Progress<'_>>,
    call: impl FnOnce(sys::mdn_progress_fn, *mut c_void) -> sys::mdn_status,
) -> Result<(), Error> {
    match progress {
        None => check(call(None, ptr::null_mut())),
        Some(function) => {
            let mut state = Callback { function, panic: None, _lifetime: std::marker::PhantomData };
            let status = call(Some(trampoline), &mut state as *mut Callback<'_, '_> as *mut c_void);
            if let Some(payload) = state.panic.take() {
                panic::resume_unwind(payload);
            }
            check(status)
        }
    }
}

impl Mesh {
    /// A mesh from xyz positions and zero-based triangles (both copied).
    pub fn new(vertices: &[[f64; 3]], triangles: &[[u32; 3]]) -> Result<Mesh, Error> {
        Mesh::from_buffers(vertices, triangles)
    }

    /// A mesh from f32 or f64 positions and u32 or u64 triangles (both copied).
    pub fn from_buffers<S: Scalar, I: Index>(
        vertices: &[[S; 3]],
        triangles: &[[I; 3]],
    ) -> Result<Mesh, Error> {
        let mut raw = ptr::null_mut();
        // SAFETY: both slices are packed arrays of 3 values (stride 0 = packed) of the declared
        // types, read during the call only.
        check(unsafe {
            sys::mdn_mesh_create_strided(
                vertices.as_ptr() as *const c_void,
                S::RAW,
                0,
                vertices.len(),
                triangles.as_ptr() as *const c_void,
                I::RAW,
                0,
                triangles.len(),
                &mut raw,
            )
        })?;
        let raw = NonNull::new(raw).expect("mdn_mesh_create succeeded with a NULL handle");
        Ok(Mesh { raw })
    }

    /// The raw handle, still owned by self.
    pub fn as_ptr(&self) -> *const sys::mdn_mesh {
        self.raw.as_ptr()
    }

    /// The number of vertices.
    pub fn vertex_count(&self) -> usize {
        // SAFETY: live handle.
        unsafe { sys::mdn_mesh_vertex_count(self.raw.as_ptr()) }
    }

    /// The library's estimate of the noise (`mdn_mesh_estimate_noise`): the standard deviation
    /// of the vertices' offsets along the normal, in the mesh's units (0 for a tiny mesh).
    pub fn estimate_noise(&self) -> Result<f64, Error> {
        let mut sigma = 0.0;
        // SAFETY: live handle, valid out pointer.
        check(unsafe { sys::mdn_mesh_estimate_noise(self.raw.as_ptr(), &mut sigma) })?;
        Ok(sigma)
    }

    /// Per-vertex weights in [0, 1] (`mdn_mesh_set_vertex_weights`): 0 keeps a vertex exactly,
    /// 1 leaves it free, w in between scales its displacement; `None` clears them.
    pub fn set_vertex_weights(&mut self, weights: Option<&[f64]>) -> Result<(), Error> {
        let (pointer, count) = weights.map_or((core::ptr::null(), 0), |w| (w.as_ptr(), w.len()));
        // SAFETY: live handle; pointer is null or holds count doubles.
        check(unsafe { sys::mdn_mesh_set_vertex_weights(self.raw.as_ptr(), pointer, count) })
    }

    /// New positions for the same triangles (`mdn_mesh_set_vertices`): a later denoise is
    /// bit-identical to one on a freshly created mesh. On an error the mesh is unchanged.
    pub fn set_vertices(&mut self, vertices: &[[f64; 3]]) -> Result<(), Error> {
        // SAFETY: live handle; the slice holds vertices.len() packed triples.
        check(unsafe {
            sys::mdn_mesh_set_vertices(
                self.raw.as_ptr(),
                vertices.as_ptr() as *const f64,
                vertices.len(),
            )
        })
    }

    /// The number of triangles.
    pub fn triangle_count(&self) -> usize {
        // SAFETY: live handle.
        unsafe { sys::mdn_mesh_triangle_count(self.raw.as_ptr()) }
    }

    /// The current positions.
    pub fn vertices(&self) -> Vec<[f64; 3]> {
        let mut out = vec![[0.0; 3]; self.vertex_count()];
        self.copy_vertices_to(&mut out).expect("mdn_mesh_get_vertices failed");
        out
    }

    /// The current positions rounded to f32.
    pub fn vertices_f32(&self) -> Vec<[f32; 3]> {
        let mut out = vec![[0.0f32; 3]; self.vertex_count()];
        // SAFETY: out holds vertex_count packed f32 triples.
        check(unsafe {
            sys::mdn_mesh_get_vertices_strided(
                self.raw.as_ptr(),
                out.as_mut_ptr() as *mut c_void,
                sys::MDN_FLOAT32,
                0,
                out.len(),
            )
        })
        .expect("mdn_mesh_get_vertices_strided failed");
        out
    }

    /// Copies the current positions into out (at least vertex_count() long).
    pub fn copy_vertices_to(&self, out: &mut [[f64; 3]]) -> Result<(), Error> {
        // SAFETY: out holds out.len() packed f64 triples; the library checks the capacity.
        check(unsafe {
            sys::mdn_mesh_get_vertices(self.raw.as_ptr(), out.as_mut_ptr() as *mut f64, out.len())
        })
    }

    /// Denoises in place with the method and values of params. `progress(fraction, stage)` runs
    /// on this thread; `ControlFlow::Break(())` cancels ([`Status::Cancelled`]); a panic in it
    /// cancels and is resumed after the C call. On any failure the vertices are unchanged.
    pub fn denoise(
        &mut self,
        params: &Params,
        progress: Option<Progress<'_>>,
    ) -> Result<(), Error> {
        let (mesh, params) = (self.raw.as_ptr(), params.raw.as_ptr());
        // SAFETY: live handles; the callback state outlives the call and is only used by the
        // trampoline on this thread.
        with_progress(progress, |function, user| unsafe {
            sys::mdn_denoise(mesh, params, function, user)
        })
    }

    /// Denoises in place as overlapping tiles of at most `tile_vertices` core vertices, one
    /// after the other (`mdn_denoise_tiled`; gradient-nlm only), so the memory is one tile's.
    /// Progress and errors as [`Mesh::denoise`]; 0 tile vertices is an error.
    pub fn denoise_tiled(
        &mut self,
        params: &Params,
        tile_vertices: usize,
        progress: Option<Progress<'_>>,
    ) -> Result<(), Error> {
        let (mesh, params) = (self.raw.as_ptr(), params.raw.as_ptr());
        // SAFETY: as in denoise.
        with_progress(progress, |function, user| unsafe {
            sys::mdn_denoise_tiled(mesh, params, tile_vertices, function, user)
        })
    }

    /// The mean edge length (`mdn_mesh_mean_edge_length`), the unit of every length parameter:
    /// `estimate_noise()? / mean_edge_length()?` is the noise in mean edges.
    pub fn mean_edge_length(&self) -> Result<f64, Error> {
        let mut length = 0.0;
        // SAFETY: live handle, valid out pointer.
        check(unsafe { sys::mdn_mesh_mean_edge_length(self.raw.as_ptr(), &mut length) })?;
        Ok(length)
    }

    /// Denoises in place with the default method ([`Method::default()`]) and its defaults.
    pub fn denoise_default(&mut self) -> Result<(), Error> {
        // SAFETY: live handle; NULL params means the default method.
        check(unsafe { sys::mdn_denoise(self.raw.as_ptr(), ptr::null(), None, ptr::null_mut()) })
    }
}

impl fmt::Debug for Mesh {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Mesh")
            .field("vertex_count", &self.vertex_count())
            .field("triangle_count", &self.triangle_count())
            .finish()
    }
}

impl Drop for Mesh {
    fn drop(&mut self) {
        // SAFETY: owned handle, released once.
        unsafe { sys::mdn_mesh_destroy(self.raw.as_ptr()) }
    }
}

/// Denoised copies of vertices with a method's default parameters.
pub fn denoise(
    vertices: &[[f64; 3]],
    triangles: &[[u32; 3]],
    method: Method,
) -> Result<Vec<[f64; 3]>, Error> {
    let params = Params::new(method)?;
    let mut mesh = Mesh::new(vertices, triangles)?;
    mesh.denoise(&params, None)?;
    Ok(mesh.vertices())
}

/// Per vertex, the signed distance it moved from `input` to `output` along the input's
/// area-weighted vertex normal (positive outwards on an outward-oriented mesh): the values of
/// the CLI's `--deviation-map`. [`Status::InvalidArgument`] for different vertex counts or a
/// triangle index out of range.
pub fn deviation(
    input: &[[f64; 3]],
    output: &[[f64; 3]],
    triangles: &[[u32; 3]],
) -> Result<Vec<f64>, Error> {
    let invalid = |message: String| Error { status: Status::InvalidArgument, message };
    if input.len() != output.len() {
        return Err(invalid(format!(
            "deviation: {} vertices before and {} after",
            input.len(),
            output.len()
        )));
    }
    let mut normals = vec![[0.0f64; 3]; input.len()];
    for t in triangles {
        if t.iter().any(|&i| i as usize >= input.len()) {
            return Err(invalid(format!(
                "deviation: triangle {t:?} has an index out of range for {} vertices",
                input.len()
            )));
        }
        let [a, b, c] = t.map(|i| input[i as usize]);
        let (e, f) =
            ([b[0] - a[0], b[1] - a[1], b[2] - a[2]], [c[0] - a[0], c[1] - a[1], c[2] - a[2]]);
        let n = [e[1] * f[2] - e[2] * f[1], e[2] * f[0] - e[0] * f[2], e[0] * f[1] - e[1] * f[0]];
        for &corner in t {
            for k in 0..3 {
                normals[corner as usize][k] += n[k];
            }
        }
    }
    Ok(input
        .iter()
        .zip(output)
        .zip(&normals)
        .map(|((p, q), n)| {
            let length = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            if length > 0.0 {
                ((q[0] - p[0]) * n[0] + (q[1] - p[1]) * n[1] + (q[2] - p[2]) * n[2]) / length
            } else {
                0.0
            }
        })
        .collect())
}

/// One tile of a [`Tiling`]: what a worker needs to denoise it as a mesh of its own.
#[derive(Debug)]
pub struct Tile {
    /// Indices into the whole mesh (the caller's order), core first.
    pub vertices: Vec<u32>,
    /// The first `core_count` vertices are the tile's core, the rest its halo.
    pub core_count: usize,
    /// Triangles as indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
    /// One weight per vertex, for [`Mesh::set_vertex_weights`].
    pub weights: Vec<f64>,
    /// The tile's run (`mdn_tiling_tile_params`).
    pub params: Params,
}

/// A plan of overlapping tiles (`mdn_tiling`): denoise each [`Tile`] anywhere as a [`Mesh`] of
/// its own and [`Tiling::stitch`] its core back; all tiles stitched, then [`Tiling::finish`], equal
/// [`Mesh::denoise_tiled`].
pub struct Tiling {
    raw: NonNull<sys::mdn_tiling>,
}

// SAFETY: a plan is read-only after creation and may move between threads.
unsafe impl Send for Tiling {}

impl Tiling {
    /// Plans the tiles of mesh for params (`mdn_tiling_create`): at most `tile_vertices` core
    /// vertices per tile, `halo_width` in mean edges (0: derived from the parameters).
    pub fn new(
        mesh: &Mesh,
        params: &Params,
        tile_vertices: usize,
        halo_width: f64,
        progress: Option<Progress<'_>>,
    ) -> Result<Tiling, Error> {
        let mut raw = ptr::null_mut();
        let (mesh, params) = (mesh.raw.as_ptr(), params.raw.as_ptr());
        // SAFETY: live handles, valid out pointer; the callback as in Mesh::denoise.
        with_progress(progress, |function, user| unsafe {
            sys::mdn_tiling_create(
                mesh,
                params,
                tile_vertices,
                halo_width,
                function,
                user,
                &mut raw,
            )
        })?;
        let raw = NonNull::new(raw).expect("mdn_tiling_create succeeded with a NULL plan");
        Ok(Tiling { raw })
    }

    /// The number of tiles.
    pub fn len(&self) -> usize {
        // SAFETY: live handle.
        unsafe { sys::mdn_tiling_count(self.raw.as_ptr()) }
    }

    /// Whether the plan has no tiles (never, for a mesh with vertices).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The halo width used, in mean edges of the whole mesh (0 for a single tile).
    pub fn halo_width(&self) -> f64 {
        // SAFETY: live handle.
        unsafe { sys::mdn_tiling_halo_width(self.raw.as_ptr()) }
    }

    /// Tile k ([`Status::InvalidArgument`] for k >= len()).
    pub fn tile(&self, k: usize) -> Result<Tile, Error> {
        let raw = self.raw.as_ptr();
        let (mut vertex_count, mut core_count, mut triangle_count) = (0, 0, 0);
        // SAFETY: live handle, valid out pointers; each buffer below holds what the sizes say.
        check(unsafe {
            sys::mdn_tiling_tile_size(
                raw,
                k,
                &mut vertex_count,
                &mut core_count,
                &mut triangle_count,
            )
        })?;
        let mut vertices = vec![0u32; vertex_count];
        let mut triangles = vec![[0u32; 3]; triangle_count];
        let mut weights = vec![0.0; vertex_count];
        let mut params = ptr::null_mut();
        // SAFETY: as above.
        unsafe {
            check(sys::mdn_tiling_tile_vertices(raw, k, vertices.as_mut_ptr(), vertex_count))?;
            check(sys::mdn_tiling_tile_triangles(
                raw,
                k,
                triangles.as_mut_ptr() as *mut u32,
                triangle_count,
            ))?;
            check(sys::mdn_tiling_tile_weights(raw, k, weights.as_mut_ptr(), vertex_count))?;
            check(sys::mdn_tiling_tile_params(raw, k, &mut params))?;
        }
        let params = Params::adopt(params).expect("mdn_tiling_tile_params gave no parameter set");
        Ok(Tile { vertices, core_count, triangles, weights, params })
    }

    /// Writes tile k's denoised positions (`tile_xyz`, in the tile's vertex order) for its core
    /// into `xyz`, the whole mesh's positions (`mdn_tiling_stitch`).
    pub fn stitch(
        &self,
        k: usize,
        tile_xyz: &[[f64; 3]],
        xyz: &mut [[f64; 3]],
    ) -> Result<(), Error> {
        // SAFETY: live handle; both slices hold their length in packed triples, which the
        // library checks against the tile's and the mesh's vertex counts.
        check(unsafe {
            sys::mdn_tiling_stitch(
                self.raw.as_ptr(),
                k,
                tile_xyz.as_ptr() as *const f64,
                tile_xyz.len(),
                xyz.as_mut_ptr() as *mut f64,
                xyz.len(),
            )
        })
    }

    /// Completes `xyz` once every tile is stitched: the whole mesh's volume correction
    /// (`mdn_tiling_finish`).
    pub fn finish(&self, xyz: &mut [[f64; 3]]) -> Result<(), Error> {
        // SAFETY: live handle; the slice holds its length in packed triples, which the library
        // checks against the mesh's vertex count.
        check(unsafe {
            sys::mdn_tiling_finish(self.raw.as_ptr(), xyz.as_mut_ptr() as *mut f64, xyz.len())
        })
    }
}

impl fmt::Debug for Tiling {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Tiling")
            .field("len", &self.len())
            .field("halo_width", &self.halo_width())
            .finish()
    }
}

impl Drop for Tiling {
    fn drop(&mut self) {
        // SAFETY: owned handle, released once.
        unsafe { sys::mdn_tiling_destroy(self.raw.as_ptr()) }
    }
}
