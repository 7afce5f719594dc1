"""ctypes declarations of the C API (include/meshdenoise/meshdenoise.h) and the library loader.

The shared library has a file name per platform (library_names()): ``libmeshdenoise.so.0`` on
Linux and other ELF systems, ``libmeshdenoise.0.dylib`` or ``libmeshdenoise.dylib`` on macOS,
``meshdenoise.dll`` on Windows. It is looked up, in this order:

1. the environment variable ``MESHDENOISE_LIBRARY``: the full path of the library to load;
2. a copy inside this package's directory, which is where a wheel built by
   scripts/build_wheel.sh carries its self-contained library;
3. the installation prefix that contains this package: when the package lives in
   ``<prefix>/lib/python3.X/site-packages/meshdenoise`` (or ``dist-packages``; ``<prefix>`` may
   also be ``<P>/local``, where Debian's pip puts ``--prefix P`` installs, and then ``<P>`` is
   tried too), ``<prefix>/lib/``, ``<prefix>/lib64/`` and ``<prefix>/lib/<multiarch>/`` are
   searched;
4. the system loader with each file name (LD_LIBRARY_PATH, ld.so.cache; DYLD_LIBRARY_PATH; PATH),
   then ``ctypes.util.find_library("meshdenoise")``.
"""

import ctypes
import ctypes.util
import glob
import os
import sys
import threading

from . import _errors

#: The major version of the C API this binding is written for, and the oldest minor it needs.
EXPECTED_MAJOR = 0
MINIMUM_MINOR = 1


def library_names(platform, stem="meshdenoise"):
    """The library's file names on the platform named like sys.platform, preferred first (stem
    "meshdenoise-io": libmeshdenoise-io, the mesh files of meshdenoise.meshio)."""
    if platform == "win32":
        return ["%s.dll" % stem]
    if platform == "darwin":  # the versioned install name first, as on ELF systems the SONAME
        return ["lib%s.0.dylib" % stem, "lib%s.dylib" % stem]
    return ["lib%s.so.0" % stem]


LIBRARY_NAMES = library_names(sys.platform)
IO_LIBRARY_NAMES = library_names(sys.platform, "meshdenoise-io")

# mdn_scalar, mdn_index, mdn_param_type (frozen C enum values).
FLOAT32 = 0
FLOAT64 = 1
UINT32 = 0
UINT64 = 1
PARAM_INT = 0
PARAM_DOUBLE = 1
PARAM_CHOICE = 2

c_status = ctypes.c_int
c_enum = ctypes.c_int
mesh_p = ctypes.c_void_p  # mdn_mesh *
params_p = ctypes.c_void_p  # mdn_params *
tiling_p = ctypes.c_void_p  # mdn_tiling *
results_p = ctypes.c_void_p  # mdn_tiling_results *

#: typedef int (*mdn_progress_fn)(void *user, double fraction, const char *stage);
PROGRESS_FN = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_double, ctypes.c_char_p)

_c_size_p = ctypes.POINTER(ctypes.c_size_t)
_c_double_p = ctypes.POINTER(ctypes.c_double)
_c_uint32_p = ctypes.POINTER(ctypes.c_uint32)

# name: (restype, argtypes), in the header's order.
PROTOTYPES = {
    "mdn_version": (ctypes.c_uint, []),
    "mdn_version_string": (ctypes.c_char_p, []),
    "mdn_isa": (ctypes.c_char_p, []),
    "mdn_status_string": (ctypes.c_char_p, [c_status]),
    "mdn_last_error": (ctypes.c_char_p, []),
    "mdn_mesh_create": (c_status, [_c_double_p, ctypes.c_size_t, _c_uint32_p, ctypes.c_size_t,
                                   ctypes.POINTER(mesh_p)]),
    "mdn_mesh_create_strided": (c_status, [ctypes.c_void_p, c_enum, ctypes.c_size_t,
                                           ctypes.c_size_t, ctypes.c_void_p, c_enum,
                                           ctypes.c_size_t, ctypes.c_size_t,
                                           ctypes.POINTER(mesh_p)]),
    "mdn_mesh_destroy": (None, [mesh_p]),
    "mdn_mesh_vertex_count": (ctypes.c_size_t, [mesh_p]),
    "mdn_mesh_triangle_count": (ctypes.c_size_t, [mesh_p]),
    "mdn_mesh_get_vertices": (c_status, [mesh_p, _c_double_p, ctypes.c_size_t]),
    "mdn_mesh_get_vertices_strided": (c_status, [mesh_p, ctypes.c_void_p, c_enum,
                                                 ctypes.c_size_t, ctypes.c_size_t]),
    "mdn_method_count": (ctypes.c_size_t, []),
    "mdn_method_name": (ctypes.c_char_p, [c_enum]),
    "mdn_method_from_name": (c_status, [ctypes.c_char_p, ctypes.POINTER(c_enum)]),
    "mdn_params_create": (c_status, [c_enum, ctypes.POINTER(params_p)]),
    "mdn_params_destroy": (None, [params_p]),
    "mdn_params_method": (c_enum, [params_p]),
    "mdn_params_set_int": (c_status, [params_p, ctypes.c_char_p, ctypes.c_longlong]),
    "mdn_params_set_double": (c_status, [params_p, ctypes.c_char_p, ctypes.c_double]),
    "mdn_params_set_choice": (c_status, [params_p, ctypes.c_char_p, ctypes.c_char_p]),
    "mdn_params_get_double": (c_status, [params_p, ctypes.c_char_p, _c_double_p]),
    "mdn_params_get_int": (c_status, [params_p, ctypes.c_char_p,
                                      ctypes.POINTER(ctypes.c_longlong)]),
    "mdn_params_get_choice": (c_status, [params_p, ctypes.c_char_p,
                                         ctypes.POINTER(ctypes.c_char_p)]),
    "mdn_params_count": (ctypes.c_size_t, [params_p]),
    "mdn_params_name": (ctypes.c_char_p, [params_p, ctypes.c_size_t]),
    "mdn_params_bounds": (c_status, [params_p, ctypes.c_char_p, _c_double_p, _c_double_p]),
    "mdn_params_type": (c_status, [params_p, ctypes.c_char_p, ctypes.POINTER(c_enum)]),
    "mdn_params_default": (c_status, [params_p, ctypes.c_char_p, _c_double_p]),
    "mdn_params_description": (ctypes.c_char_p, [params_p, ctypes.c_char_p]),
    "mdn_params_choice_name": (ctypes.c_char_p, [params_p, ctypes.c_char_p, ctypes.c_size_t]),
    "mdn_params_preset_name": (ctypes.c_char_p, [params_p, ctypes.c_size_t]),
    "mdn_params_apply_preset": (c_status, [params_p, ctypes.c_char_p]),
    "mdn_denoise": (c_status, [mesh_p, params_p, PROGRESS_FN, ctypes.c_void_p]),
    "mdn_default_method": (c_enum, []),
    "mdn_mesh_estimate_noise": (c_status, [mesh_p, _c_double_p]),
    "mdn_mesh_mean_edge_length": (c_status, [mesh_p, _c_double_p]),
    "mdn_mesh_set_vertex_weights": (c_status, [mesh_p, _c_double_p, ctypes.c_size_t]),
    "mdn_mesh_set_vertices": (c_status, [mesh_p, _c_double_p, ctypes.c_size_t]),
    "mdn_mesh_set_vertices_strided": (c_status, [mesh_p, ctypes.c_void_p, c_enum, ctypes.c_size_t,
                                                 ctypes.c_size_t]),
    "mdn_tiling_create": (c_status, [mesh_p, params_p, ctypes.c_size_t, ctypes.c_double,
                                     PROGRESS_FN, ctypes.c_void_p, ctypes.POINTER(tiling_p)]),
    "mdn_tiling_destroy": (None, [tiling_p]),
    "mdn_tiling_count": (ctypes.c_size_t, [tiling_p]),
    "mdn_tiling_halo_width": (ctypes.c_double, [tiling_p]),
    "mdn_tiling_tile_size": (c_status, [tiling_p, ctypes.c_size_t, _c_size_p, _c_size_p,
                                        _c_size_p]),
    "mdn_tiling_tile_vertices": (c_status, [tiling_p, ctypes.c_size_t, _c_uint32_p,
                                            ctypes.c_size_t]),
    "mdn_tiling_tile_triangles": (c_status, [tiling_p, ctypes.c_size_t, _c_uint32_p,
                                             ctypes.c_size_t]),
    "mdn_tiling_tile_weights": (c_status, [tiling_p, ctypes.c_size_t, _c_double_p,
                                           ctypes.c_size_t]),
    "mdn_tiling_tile_params": (c_status, [tiling_p, ctypes.c_size_t, ctypes.POINTER(params_p)]),
    "mdn_tiling_stitch": (c_status, [tiling_p, ctypes.c_size_t, _c_double_p, ctypes.c_size_t,
                                     _c_double_p, ctypes.c_size_t]),
    "mdn_tiling_finish": (c_status, [tiling_p, _c_double_p, ctypes.c_size_t]),
    "mdn_denoise_tiled": (c_status, [mesh_p, params_p, ctypes.c_size_t, PROGRESS_FN,
                                     ctypes.c_void_p]),
    "mdn_tiling_plan_files": (c_status, [ctypes.c_char_p, params_p, ctypes.c_size_t,
                                         ctypes.c_double, PROGRESS_FN, ctypes.c_void_p,
                                         _c_size_p]),
    "mdn_tiling_run_file": (c_status, [ctypes.c_char_p, ctypes.c_size_t, params_p, PROGRESS_FN,
                                       ctypes.c_void_p]),
    "mdn_tiling_results_open": (c_status, [ctypes.c_char_p, ctypes.POINTER(results_p)]),
    "mdn_tiling_results_close": (None, [results_p]),
    "mdn_tiling_results_vertex_count": (ctypes.c_size_t, [results_p]),
    "mdn_tiling_results_read": (c_status, [results_p, _c_double_p, _c_double_p, ctypes.c_size_t,
                                           _c_size_p]),
}

_lock = threading.Lock()
_lib = None
_lib_path = None


_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))


def _bundled_candidates(names):
    """A library copied into the package's directory (a wheel's)."""
    paths = (os.path.join(_PACKAGE_DIR, name) for name in names)
    return [path for path in paths if os.path.isfile(path)]


def _prefix_candidates(names):
    """Libraries of the prefix this package is installed in, if it is installed in one."""
    site = os.path.dirname(_PACKAGE_DIR)  # <prefix>/lib/python3.X/site-packages
    version = os.path.dirname(site)
    if (os.path.basename(site) not in ("site-packages", "dist-packages")
            or not os.path.basename(version).startswith("python")):
        return []  # in place, or pip --target: no prefix
    prefix = os.path.dirname(os.path.dirname(version))
    prefixes = [prefix]
    if os.path.basename(prefix) == "local":  # Debian: pip --prefix P puts packages in P/local
        prefixes.append(os.path.dirname(prefix))
    found = []
    for directory in prefixes:
        for pattern in ("lib", "lib64", os.path.join("lib", "*-linux-gnu")):
            for name in names:
                found.extend(sorted(glob.glob(os.path.join(directory, pattern, name))))
    return found


def _candidates(variable="MESHDENOISE_LIBRARY", names=None, stem="meshdenoise"):
    """(description, path-or-name) in lookup order."""
    names = LIBRARY_NAMES if names is None else names
    env = os.environ.get(variable)
    if env:
        # An explicit choice: no fallback, so a wrong path is an error and not a silent swap.
        return [(variable, env)]
    result = [("bundled with the package", path) for path in _bundled_candidates(names)]
    result += [("installation prefix", path) for path in _prefix_candidates(names)]
    result += [("system loader", name) for name in names]
    found = ctypes.util.find_library(stem)
    if found:
        result.append(("ctypes.util.find_library", found))
    return result


def _declare(lib):
    for name, (restype, argtypes) in PROTOTYPES.items():
        function = getattr(lib, name)
        function.restype = restype
        function.argtypes = argtypes


def _load():
    errors = []
    for origin, path in _candidates():
        try:
            lib = ctypes.CDLL(path)
        except OSError as error:
            errors.append("%s (%s): %s" % (path, origin, error))
            continue
        try:
            _declare(lib)
        except AttributeError as error:
            errors.append("%s (%s): not libmeshdenoise or too old: %s" % (path, origin, error))
            continue
        version = lib.mdn_version()
        major, minor = version >> 16, (version >> 8) & 0xFF
        if major != EXPECTED_MAJOR or minor < MINIMUM_MINOR:
            raise ImportError(
                "%s has version %s but this meshdenoise binding needs %d.x with x >= %d"
                % (path, lib.mdn_version_string().decode(), EXPECTED_MAJOR, MINIMUM_MINOR))
        return lib, path
    raise ImportError("cannot load libmeshdenoise; set MESHDENOISE_LIBRARY to the full path of "
                      "%s. Tried:\n  %s" % (LIBRARY_NAMES[0], "\n  ".join(errors)))


def lib():
    """The loaded CDLL (loaded and checked on first use)."""
    global _lib, _lib_path
    if _lib is None:
        with _lock:
            if _lib is None:
                _lib, _lib_path = _load()
    return _lib


def library_path():
    """The path (or soname) the library was loaded from."""
    lib()
    return _lib_path


def last_error():
    return lib().mdn_last_error().decode("utf-8", "replace")


def check(status):
    """Raises the exception of a failed status with the calling thread's last error."""
    if status != _errors.OK:
        message = last_error()
        if not message:
            message = lib().mdn_status_string(status).decode()
        raise _errors.error_class(status)(message, status)


# ---- libmeshdenoise-io (include/meshdenoise/meshdenoise_io.h): the CLI's mesh files --------

io_file_p = ctypes.c_void_p  # mdn_io_file *
#: typedef mdn_status (*mdn_io_vertex_source)(void *user, double *xyz, double *normals,
#:                                            size_t capacity, size_t *count);
VERTEX_SOURCE_FN = ctypes.CFUNCTYPE(c_status, ctypes.c_void_p, ctypes.POINTER(ctypes.c_double),
                                    ctypes.POINTER(ctypes.c_double), ctypes.c_size_t,
                                    ctypes.POINTER(ctypes.c_size_t))
_c_uint32_p = ctypes.POINTER(ctypes.c_uint32)

IO_PROTOTYPES = {
    "mdn_io_last_error": (ctypes.c_char_p, []),
    "mdn_io_read": (c_status, [ctypes.c_char_p, ctypes.POINTER(io_file_p)]),
    "mdn_io_create": (c_status, [_c_double_p, ctypes.c_size_t, _c_uint32_p, ctypes.c_size_t,
                                 ctypes.POINTER(io_file_p)]),
    "mdn_io_destroy": (None, [io_file_p]),
    "mdn_io_vertex_count": (ctypes.c_size_t, [io_file_p]),
    "mdn_io_triangle_count": (ctypes.c_size_t, [io_file_p]),
    "mdn_io_get_vertices": (c_status, [io_file_p, _c_double_p, ctypes.c_size_t]),
    "mdn_io_get_triangles": (c_status, [io_file_p, _c_uint32_p, ctypes.c_size_t]),
    "mdn_io_set_vertices": (c_status, [io_file_p, _c_double_p, ctypes.c_size_t]),
    "mdn_io_format": (ctypes.c_char_p, [io_file_p]),
    "mdn_io_is_binary": (ctypes.c_int, [io_file_p]),
    "mdn_io_property_count": (ctypes.c_size_t, [io_file_p]),
    "mdn_io_property_name": (ctypes.c_char_p, [io_file_p, ctypes.c_size_t]),
    "mdn_io_property_type": (ctypes.c_char_p, [io_file_p, ctypes.c_size_t]),
    "mdn_io_get_property": (c_status, [io_file_p, ctypes.c_size_t, _c_double_p, ctypes.c_size_t]),
    "mdn_io_comment_count": (ctypes.c_size_t, [io_file_p]),
    "mdn_io_comment": (ctypes.c_char_p, [io_file_p, ctypes.c_size_t]),
    "mdn_io_left_out": (ctypes.c_char_p, [io_file_p, ctypes.c_char_p]),
    "mdn_io_write": (c_status, [io_file_p, ctypes.c_char_p, c_enum]),
    "mdn_io_spill": (c_status, [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p, _c_size_p,
                                _c_size_p]),
    "mdn_io_rewrite": (c_status, [ctypes.c_char_p, ctypes.c_char_p, VERTEX_SOURCE_FN,
                                  ctypes.c_void_p]),
}

_io_lib = None


def _io_candidates():
    """libmeshdenoise-io: MESHDENOISE_IO_LIBRARY, else beside the libmeshdenoise loaded (a build
    tree or a prefix has both), then as libmeshdenoise is looked up."""
    if os.environ.get("MESHDENOISE_IO_LIBRARY"):
        return _candidates("MESHDENOISE_IO_LIBRARY", IO_LIBRARY_NAMES, "meshdenoise-io")
    beside = []
    if os.path.sep in library_path():
        directory = os.path.dirname(os.path.abspath(library_path()))
        beside = [("beside libmeshdenoise", os.path.join(directory, name))
                  for name in IO_LIBRARY_NAMES
                  if os.path.isfile(os.path.join(directory, name))]
    return beside + _candidates("MESHDENOISE_IO_LIBRARY", IO_LIBRARY_NAMES, "meshdenoise-io")


def io_lib():
    """The loaded libmeshdenoise-io (on first use)."""
    global _io_lib
    if _io_lib is None:
        candidates = _io_candidates()  # loads libmeshdenoise first (under the same lock)
        with _lock:
            if _io_lib is None:
                errors = []
                for origin, path in candidates:
                    try:
                        candidate = ctypes.CDLL(path)
                        for name, (restype, argtypes) in IO_PROTOTYPES.items():
                            function = getattr(candidate, name)
                            function.restype, function.argtypes = restype, argtypes
                    except (OSError, AttributeError) as error:
                        errors.append("%s (%s): %s" % (path, origin, error))
                        continue
                    _io_lib = candidate
                    break
                else:
                    raise ImportError(
                        "cannot load libmeshdenoise-io (mesh files); set MESHDENOISE_IO_LIBRARY "
                        "to the full path of %s. Tried:\n  %s"
                        % (IO_LIBRARY_NAMES[0], "\n  ".join(errors)))
    return _io_lib


def io_check(status):
    """Raises the exception of a failed libmeshdenoise-io status with its message."""
    if status != _errors.OK:
        message = io_lib().mdn_io_last_error().decode("utf-8", "replace")
        raise _errors.error_class(status)(message, status)
