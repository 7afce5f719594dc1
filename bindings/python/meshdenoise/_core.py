"""The Python API over the C functions of _capi: Params, Mesh, denoise() and introspection."""

import array
import collections
import ctypes
import keyword
import math
import numbers
import signal
import threading
from typing import Any, Callable, List, Optional, Union

from . import _capi
from . import _errors

try:  # numpy is optional: without it, vertices and triangles are sequences of 3-sequences.
    import numpy as _np
except ImportError:  # pragma: no cover - depends on the interpreter
    _np = None

_LLONG_MIN, _LLONG_MAX = -(2 ** 63), 2 ** 63 - 1
_TYPE_NAMES = {_capi.PARAM_INT: "int", _capi.PARAM_DOUBLE: "double", _capi.PARAM_CHOICE: "choice"}

ParameterInfo = collections.namedtuple("ParameterInfo",
                                       "name type default bounds doc choices")
ParameterInfo.__doc__ = """A parameter's description, from the C introspection functions.

name: the C name; type: "int", "double" or "choice"; default: an int, a float or the name of the
default option; bounds: inclusive (lo, hi) (a choice: option indices); doc: the one-line
description including the unit; choices: the option names of a choice, else ()."""


def _text(value):
    return value.decode("utf-8", "replace") if value is not None else None


def _encode(name, what):
    if not isinstance(name, str):
        raise TypeError("%s must be a str, got %s" % (what, type(name).__name__))
    if "\0" in name:
        raise ValueError("%s contains a NUL character: %r" % (what, name))
    return name.encode("utf-8")


def methods() -> List[str]:
    """The names of all methods, in the order of the C enum mdn_method. Some may not be built in
    this version of the library (mdn_denoise then raises InvalidArgumentError)."""
    lib = _capi.lib()
    return [_text(lib.mdn_method_name(i)) for i in range(lib.mdn_method_count())]


def default_method() -> str:
    """The name of the library's default method (mdn_default_method(), e.g. "gradient-nlm"):
    what every method=None below means."""
    lib = _capi.lib()
    return _text(lib.mdn_method_name(lib.mdn_default_method()))


def _method_id(method):
    if method is None:
        return _capi.lib().mdn_default_method()
    value = _capi.c_enum()
    _capi.check(_capi.lib().mdn_method_from_name(_encode(method, "method"), ctypes.byref(value)))
    return value.value


def parameters(method: Optional[str] = None) -> List[ParameterInfo]:
    """The parameters of a method as a list of ParameterInfo."""
    with Params(method) as params:
        return params.describe()


def presets(method: Optional[str] = None) -> List[str]:
    """The names of a method's presets (e.g. ["paper"])."""
    with Params(method) as params:
        return params.presets()


def version() -> str:
    """The run-time library's version string, "major.minor.patch"."""
    return _text(_capi.lib().mdn_version_string())


def isa() -> str:
    """The instruction set of the library's vector kernels in this process: "baseline", "avx2"
    or "avx512" (the best the CPU runs, or the one the environment variable MDN_ISA names)."""
    return _text(_capi.lib().mdn_isa())


class _Owned:
    """The lifetime of a C handle: close() (idempotent, refused while in use), the finaliser and
    the context manager. Subclasses set _handle and _lock and name their destroy function."""

    def close(self):
        """Releases the handle (idempotent)."""
        with self._lock:
            busy = self._busy_message()
            if busy:
                raise RuntimeError(busy)
            handle, self._handle = self._handle, None
            if handle is not None:
                getattr(_capi.lib(), self._destroy_name)(handle)

    def __del__(self):
        try:
            if getattr(self, "_handle", None) is not None:
                self.close()
        except Exception:  # interpreter shutdown
            pass

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        self.close()

    @property
    def closed(self):
        return self._handle is None

    def _live(self):
        if self._handle is None:
            raise ValueError(self._closed_message)
        return self._handle


class Params(_Owned):
    """A method's parameter set (owns an mdn_params handle), filled with the defaults.

    Parameter names are the C names; ``params["iterations"] = 5`` or ``Params("taubin",
    iterations=5, weights="cotangent")``. A name that is a Python keyword (``lambda``) may also be
    written with a trailing underscore (``lambda_=0.3``). Values: int parameters take ints,
    double parameters ints or floats, choice parameters an option name (or its index).
    The C library forbids using one handle from two threads at once, so runs in several threads
    that share one Params object take turns; give each thread its own (or pass method names).
    """

    def __init__(self, method=None, preset=None, **values):
        self._handle = None
        self._lock = threading.RLock()
        self._in_use = 0
        method_id = _method_id(method)
        handle = _capi.params_p()
        _capi.check(_capi.lib().mdn_params_create(method_id, ctypes.byref(handle)))
        self._handle = handle
        self._method = _text(_capi.lib().mdn_method_name(method_id))
        try:
            if preset is not None:
                self.apply_preset(preset)
            self.update(values)
        except BaseException:
            self.close()
            raise

    # ---- lifetime (see _Owned) ----
    _destroy_name = "mdn_params_destroy"
    _closed_message = "the Params are closed"

    def _busy_message(self):
        return "Params.close() while a denoise() uses them" if self._in_use else None

    def _mutable(self):
        if self._in_use:
            raise RuntimeError("Params cannot change while a denoise() uses them")
        return self._live()

    # ---- introspection ----
    @property
    def method(self):
        """The method's name."""
        return self._method

    def names(self):
        """The parameter names, in the library's order."""
        with self._lock:
            handle, lib = self._live(), _capi.lib()
            return [_text(lib.mdn_params_name(handle, i))
                    for i in range(lib.mdn_params_count(handle))]

    def presets(self):
        """The method's preset names."""
        with self._lock:
            handle, lib, result = self._live(), _capi.lib(), []
            while True:
                name = lib.mdn_params_preset_name(handle, len(result))
                if name is None:
                    return result
                result.append(_text(name))

    def _c_name(self, name):
        """The encoded C name; 'lambda_' stands for 'lambda' (a Python keyword)."""
        if isinstance(name, str) and name.endswith("_") and keyword.iskeyword(name[:-1]):
            name = name[:-1]
        return _encode(name, "parameter name")

    def _type(self, cname):
        value = _capi.c_enum()
        _capi.check(_capi.lib().mdn_params_type(self._live(), cname, ctypes.byref(value)))
        return value.value

    def info(self, name):
        """The ParameterInfo of one parameter."""
        with self._lock:
            handle, lib, cname = self._live(), _capi.lib(), self._c_name(name)
            kind = self._type(cname)
            lo, hi, default = ctypes.c_double(), ctypes.c_double(), ctypes.c_double()
            _capi.check(lib.mdn_params_bounds(handle, cname, ctypes.byref(lo), ctypes.byref(hi)))
            _capi.check(lib.mdn_params_default(handle, cname, ctypes.byref(default)))
            choices = []
            if kind == _capi.PARAM_CHOICE:
                while True:
                    option = lib.mdn_params_choice_name(handle, cname, len(choices))
                    if option is None:
                        break
                    choices.append(_text(option))
            if kind == _capi.PARAM_DOUBLE:
                bounds, default_value = (lo.value, hi.value), default.value
            else:
                bounds, default_value = (int(lo.value), int(hi.value)), int(default.value)
                if kind == _capi.PARAM_CHOICE:
                    default_value = choices[default_value]
            return ParameterInfo(cname.decode(), _TYPE_NAMES.get(kind, str(kind)), default_value,
                                 bounds, _text(lib.mdn_params_description(handle, cname)),
                                 tuple(choices))

    def describe(self):
        """ParameterInfo of every parameter."""
        return [self.info(name) for name in self.names()]

    # ---- values ----
    def __getitem__(self, name):
        """The value of parameter name: an int, a float, or a choice's option name
        (params["iterations"] or params.get("iterations"))."""
        with self._lock:
            handle, lib, cname = self._live(), _capi.lib(), self._c_name(name)
            kind = self._type(cname)
            if kind == _capi.PARAM_DOUBLE:
                value = ctypes.c_double()
                _capi.check(lib.mdn_params_get_double(handle, cname, ctypes.byref(value)))
                return value.value
            if kind == _capi.PARAM_CHOICE:
                option = ctypes.c_char_p()
                _capi.check(lib.mdn_params_get_choice(handle, cname, ctypes.byref(option)))
                return _text(option.value)
            value = ctypes.c_longlong()
            _capi.check(lib.mdn_params_get_int(handle, cname, ctypes.byref(value)))
            return value.value

    get = __getitem__

    def __setitem__(self, name, value):
        """Sets parameter name (params["iterations"] = 20 or params.set("iterations", 20)): an
        integer for int parameters, a number for real ones, an option name or index for a
        choice. A value outside the bounds raises InvalidArgumentError and is never clamped."""
        with self._lock:
            handle, lib, cname = self._mutable(), _capi.lib(), self._c_name(name)
            kind = self._type(cname)
            what = "parameter '%s' of method %s" % (cname.decode(), self._method)
            if kind == _capi.PARAM_CHOICE and isinstance(value, str):
                _capi.check(lib.mdn_params_set_choice(handle, cname, _encode(value, "option")))
            elif isinstance(value, bool):
                raise TypeError("%s is a number; got %r (a bool is not taken as 0 or 1)"
                                % (what, value))
            elif kind in (_capi.PARAM_INT, _capi.PARAM_CHOICE):
                if not isinstance(value, numbers.Integral):
                    raise TypeError("%s is %s; got %r" % (
                        what, "an integer" if kind == _capi.PARAM_INT
                        else "a choice (an option name or index)", value))
                value = min(max(int(value), _LLONG_MIN), _LLONG_MAX)  # the C bounds check rejects
                _capi.check(lib.mdn_params_set_int(handle, cname, value))
            else:
                if isinstance(value, (str, bytes)) or not isinstance(value, numbers.Real):
                    raise TypeError("%s is a real number; got %r" % (what, value))
                try:
                    value = float(value)
                except OverflowError:  # a huge int (10**400): out of bounds anyway, let C say so
                    value = math.inf if value > 0 else -math.inf
                _capi.check(lib.mdn_params_set_double(handle, cname, value))

    set = __setitem__

    def update(self, values=(), **more):
        """Sets several parameters from a mapping or pairs, then keywords."""
        if hasattr(values, "keys"):
            values = [(key, values[key]) for key in values.keys()]
        for name, value in list(values) + list(more.items()):
            self[name] = value

    def apply_preset(self, preset):
        """Resets every parameter to its default, then applies the named preset."""
        with self._lock:
            _capi.check(_capi.lib().mdn_params_apply_preset(self._mutable(),
                                                            _encode(preset, "preset")))

    def as_dict(self):
        """{name: current value}."""
        return {name: self[name] for name in self.names()}

    def copy(self):
        """An independent Params of the same method with the same values."""
        return Params(self._method, **self.as_dict())

    def __iter__(self):
        return iter(self.names())

    def __len__(self):
        return len(self.names())

    def __contains__(self, name):
        return name in self.names()

    def __repr__(self):
        if self._handle is None:
            return "<closed meshdenoise.Params %s>" % self._method
        values = ", ".join("%s=%r" % item for item in self.as_dict().items())
        return "Params(%r, %s)" % (self._method, values)


# ---- buffers ------------------------------------------------------------------------------

class _Buffer:
    """A pointer, its C type and byte stride, the count, and the object that owns the memory."""

    __slots__ = ("pointer", "ctype", "stride", "count", "owner")

    def __init__(self, pointer, ctype, stride, count, owner):
        self.pointer, self.ctype, self.stride, self.count, self.owner = \
            pointer, ctype, stride, count, owner


def _is_ndarray(value):
    return _np is not None and isinstance(value, _np.ndarray)


def _strided_view(a):
    """a itself if the C API can read it in place (the 3 values of a row contiguous, a
    non-negative row stride of at least one row), else a contiguous copy; and its row stride."""
    item = a.itemsize
    rows, (row_stride, col_stride) = a.shape[0], a.strides
    if rows <= 1 and col_stride == item:
        return a, 0  # a single row: its row stride is meaningless, say "packed"
    if col_stride == item and row_stride >= 3 * item:
        return a, row_stride
    a = _np.ascontiguousarray(a)
    return a, 3 * item


def _require_rows_of_3(a, what):
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError("%s must have shape (n, 3), got %s" % (what, a.shape))


def _flatten_rows(rows, what, unit):
    """Nested rows of 3 as one flat list; a row of another length is a ValueError naming it."""
    flat = []
    for index, row in enumerate(rows):
        if len(row) != 3:
            raise ValueError("%s %d has %d %s, expected 3" % (what, index, len(row), unit))
        flat.extend(row)
    return flat


def _vertex_buffer(vertices):
    if _is_ndarray(vertices):
        a = vertices
        _require_rows_of_3(a, "vertices")
        if a.dtype.kind not in "fiub":
            raise TypeError("vertices must be real numbers, got dtype %s" % a.dtype)
        if a.dtype.kind != "f" or a.dtype.itemsize not in (4, 8):
            a = a.astype(_np.float64)
        elif not a.dtype.isnative:
            a = a.astype(a.dtype.newbyteorder("="))
        a, stride = _strided_view(a)
        ctype = _capi.FLOAT32 if a.dtype.itemsize == 4 else _capi.FLOAT64
        return _Buffer(a.ctypes.data, ctype, stride, a.shape[0], a)
    values = array.array("d", _flatten_rows(vertices, "vertex", "coordinates"))
    return _Buffer(values.buffer_info()[0], _capi.FLOAT64, 0, len(values) // 3, values)


def _bad_index(row, value):
    reason = "a negative index" if value < 0 else "beyond any valid index"
    return _errors.InvalidMeshError("triangle %d uses vertex %d, %s" % (row, value, reason),
                                    _errors.ERROR_INVALID_MESH)


def _triangle_buffer(triangles):
    if _is_ndarray(triangles):
        t = triangles
        _require_rows_of_3(t, "triangles")
        if t.dtype.kind not in "iu":
            raise TypeError("triangles must be integers, got dtype %s" % t.dtype)
        if t.dtype.kind == "i" and t.size and t.min() < 0:
            row = int(_np.argmax((t < 0).any(axis=1)))
            raise _bad_index(row, int(t[row][t[row] < 0][0]))
        if t.dtype.itemsize not in (4, 8):
            t = t.astype(_np.uint32)
        elif not t.dtype.isnative:
            t = t.astype(t.dtype.newbyteorder("="))
        if t.dtype.kind == "i":
            t = t.view(_np.uint32 if t.dtype.itemsize == 4 else _np.uint64)  # same bytes
        t, stride = _strided_view(t)
        ctype = _capi.UINT32 if t.dtype.itemsize == 4 else _capi.UINT64
        return _Buffer(t.ctypes.data, ctype, stride, t.shape[0], t)
    flat = _flatten_rows(triangles, "triangle", "indices")
    for position, value in enumerate(flat):
        if not isinstance(value, numbers.Integral):
            raise TypeError("triangle %d has a non-integer index %r" % (position // 3, value))
        if not 0 <= value < 2 ** 64:
            raise _bad_index(position // 3, value)
    indices = array.array("Q", flat)
    return _Buffer(indices.buffer_info()[0], _capi.UINT64, 0, len(indices) // 3, indices)


# ---- progress ------------------------------------------------------------------------------

class _Progress:
    """The C callback around a Python progress(fraction, stage): a true result cancels; an
    exception cancels and is kept to be re-raised once the C call has returned. On the main
    thread it also watches for Ctrl-C (see _CtrlC): an interrupt cancels at the next report."""

    def __init__(self, callback, ctrl_c):
        self.callback = callback
        self.ctrl_c = ctrl_c
        self.exception = None
        watched = callback is not None or ctrl_c.armed
        self.function = _capi.PROGRESS_FN(self) if watched else _capi.PROGRESS_FN()

    def __call__(self, user, fraction, stage):
        if self.exception is not None or self.ctrl_c.pressed:
            return 1
        if self.callback is None:
            return 0
        try:
            return 1 if self.callback(fraction, _text(stage) or "") else 0
        except BaseException as error:  # noqa: B036 - KeyboardInterrupt must not unwind into C
            self.exception = error
            return 1

    def reraise(self):
        error, self.exception = self.exception, None
        if error is not None:
            try:
                raise error
            finally:
                error = None


class _CtrlC:
    """Ctrl-C during a C call on the main thread. Python's own SIGINT handler would raise
    KeyboardInterrupt inside a progress callback (where ctypes may only print "Exception
    ignored"), so while the call runs a handler that only takes note replaces it; the call is
    cancelled at its next progress report (the mesh stays as it was) and KeyboardInterrupt is
    raised once the call has returned. A handler the program installed itself is left alone."""

    def __init__(self):
        self.pressed = False
        self.armed = False
        self._previous = None

    def __enter__(self):
        if threading.current_thread() is threading.main_thread():
            try:
                if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
                    self._previous = signal.signal(signal.SIGINT, self._note)
                    self.armed = True
            except (ValueError, TypeError, OSError):  # no signals here (embedded interpreter)
                self.armed = False
        return self

    def _note(self, signum, frame):
        self.pressed = True

    def __exit__(self, *exc):
        if self.armed:
            signal.signal(signal.SIGINT, self._previous)
            self.armed = False
        if self.pressed and exc[0] is None:
            raise KeyboardInterrupt
        return False


# ---- meshes --------------------------------------------------------------------------------

class Mesh(_Owned):
    """A triangle mesh owned by the library (an mdn_mesh handle).

    ``vertices``: an (n, 3) numpy array (float32 or float64, any layout) or a sequence of
    3-sequences; ``triangles``: an (m, 3) integer numpy array (uint32, uint64, or signed and
    non-negative) or a sequence of 3-sequences of ints. Both are copied. ``vertices`` (the
    property) returns a new array of the kind given: numpy with the input's float dtype
    (float64 for other dtypes), or a list of [x, y, z] lists.
    """

    def __init__(self, vertices, triangles):
        self._handle = None
        self._lock = threading.RLock()
        self._busy = False
        positions = _vertex_buffer(vertices)
        indices = _triangle_buffer(triangles)
        self._numpy_dtype = positions.owner.dtype if _is_ndarray(positions.owner) else None
        handle = _capi.mesh_p()
        _capi.check(_capi.lib().mdn_mesh_create_strided(
            positions.pointer, positions.ctype, positions.stride, positions.count,
            indices.pointer, indices.ctype, indices.stride, indices.count, ctypes.byref(handle)))
        self._handle = handle

    # ---- lifetime (see _Owned) ----
    _destroy_name = "mdn_mesh_destroy"
    _closed_message = "the Mesh is closed"

    def _busy_message(self):
        return "Mesh.close() from the progress callback of its denoise()" if self._busy else None

    # ---- contents ----
    @property
    def vertex_count(self):
        """The number of vertices."""
        with self._lock:
            return _capi.lib().mdn_mesh_vertex_count(self._live())

    def set_vertices(self, vertices: Any) -> None:
        """New positions for the same triangles (mdn_mesh_set_vertices): any form the
        constructor takes, with the mesh's vertex count. A denoise afterwards is bit-identical
        to one on a freshly created Mesh; on an error the mesh is unchanged."""
        positions = _vertex_buffer(vertices)
        with self._lock:
            handle = self._live()
            if self._busy:
                raise RuntimeError("Mesh.set_vertices() called from its own progress callback")
            _capi.check(_capi.lib().mdn_mesh_set_vertices_strided(
                handle, positions.pointer, positions.ctype, positions.stride, positions.count))
            self._numpy_dtype = (positions.owner.dtype if _is_ndarray(positions.owner)
                                 else None)

    def set_vertex_weights(self, weights: Any) -> None:
        """Per-vertex weights in [0, 1] (mdn_mesh_set_vertex_weights), one per vertex: 0 keeps
        a vertex exactly, 1 leaves it free, w in between scales its displacement by w. A
        sequence of numbers or a numpy array; None clears them."""
        with self._lock:
            handle = self._live()
            if self._busy:
                raise RuntimeError("Mesh.set_vertex_weights() called from its own progress "
                                   "callback")
            if weights is None:
                _capi.check(_capi.lib().mdn_mesh_set_vertex_weights(handle, None, 0))
                return
            values = _weights_array(weights)
            pointer = ctypes.cast(values.buffer_info()[0], ctypes.POINTER(ctypes.c_double))
            _capi.check(_capi.lib().mdn_mesh_set_vertex_weights(handle, pointer, len(values)))

    def estimate_noise(self) -> float:
        """The library's estimate of the noise (mdn_mesh_estimate_noise): the standard deviation
        of the vertices' offsets along the normal, in the mesh's units (0 for a tiny mesh)."""
        sigma = ctypes.c_double()
        with self._lock:
            _capi.check(_capi.lib().mdn_mesh_estimate_noise(self._live(), ctypes.byref(sigma)))
        return sigma.value

    def mean_edge_length(self) -> float:
        """The mean edge length (mdn_mesh_mean_edge_length), the unit of every length
        parameter: estimate_noise() / mean_edge_length() is the noise in mean edges."""
        length = ctypes.c_double()
        with self._lock:
            _capi.check(_capi.lib().mdn_mesh_mean_edge_length(self._live(), ctypes.byref(length)))
        return length.value

    @property
    def triangle_count(self):
        """The number of triangles."""
        with self._lock:
            return _capi.lib().mdn_mesh_triangle_count(self._live())

    @property
    def vertices(self):
        """The current positions, a new array of the kind the mesh was created from."""
        return self.get_vertices()

    def get_vertices(self, dtype: Any = None, out: Any = None) -> Any:
        """The current positions. dtype: None (the kind the mesh was created from), "list"
        (a list of [x, y, z] lists), or a numpy float dtype (float32 or float64). out: a
        writable numpy array of shape (n, 3), float32 or float64, whose rows hold 3 contiguous
        values (any row stride): filled in place and returned, no new array."""
        if out is not None:
            return self._fill(out)
        if dtype is None:
            dtype = self._numpy_dtype if self._numpy_dtype is not None else "list"
        with self._lock:
            handle, lib = self._live(), _capi.lib()
            count = lib.mdn_mesh_vertex_count(handle)
            if isinstance(dtype, str) and dtype == "list":
                values = array.array("d", bytes(24 * count))
                _capi.check(lib.mdn_mesh_get_vertices_strided(
                    handle, values.buffer_info()[0], _capi.FLOAT64, 0, count))
                it = iter(values)
                return [[x, y, z] for x, y, z in zip(it, it, it)]
            if _np is None:
                raise TypeError("dtype %r needs numpy, which is not installed" % (dtype,))
            dtype = _np.dtype(dtype)
            if dtype not in (_np.dtype(_np.float32), _np.dtype(_np.float64)):
                raise TypeError("vertices can be fetched as float32 or float64, not %s" % dtype)
            out = _np.empty((count, 3), dtype=dtype)
            ctype = _capi.FLOAT32 if dtype.itemsize == 4 else _capi.FLOAT64
            _capi.check(lib.mdn_mesh_get_vertices_strided(handle, out.ctypes.data, ctype, 0,
                                                          count))
            return out

    def _fill(self, out):
        if not _is_ndarray(out):
            raise TypeError("out must be a numpy array, got %s" % type(out).__name__)
        _require_rows_of_3(out, "out")
        if out.dtype not in (_np.dtype(_np.float32), _np.dtype(_np.float64)):
            raise TypeError("out must be float32 or float64, not %s" % out.dtype)
        if not out.flags.writeable:
            raise ValueError("out is read-only")
        item = out.itemsize
        if out.strides[1] != item or (out.shape[0] > 1 and out.strides[0] < 3 * item):
            raise ValueError("out's rows must hold 3 contiguous values (a non-negative row "
                             "stride of at least one row)")
        with self._lock:
            handle, lib = self._live(), _capi.lib()
            count = lib.mdn_mesh_vertex_count(handle)
            if out.shape[0] != count:
                raise ValueError("out has %d rows; the mesh has %d vertices"
                                 % (out.shape[0], count))
            ctype = _capi.FLOAT32 if item == 4 else _capi.FLOAT64
            stride = out.strides[0] if count > 1 else 0
            _capi.check(lib.mdn_mesh_get_vertices_strided(handle, out.ctypes.data, ctype, stride,
                                                          count))
        return out

    # ---- denoising ----
    def denoise(self, method=None, progress=None, preset=None, **params):
        """Denoises the mesh in place.

        method: a method name (see methods()), None for the library's default method
        (default_method()), or a Params object. preset: a preset name applied
        first; params: parameter values by C name. progress: a callable progress(fraction,
        stage) called on this thread; a true result cancels (CancelledError), an exception
        cancels and propagates. On any error the vertices stay exactly as they were.
        """
        if isinstance(method, Params):
            owned = preset is not None or bool(params)
            settings = method.copy() if owned else method
            if owned:
                if preset is not None:
                    settings.apply_preset(preset)
                settings.update(params)
        else:
            owned, settings = True, Params(method, preset=preset, **params)
        try:
            self._run(settings, progress)
        finally:
            if owned:
                settings.close()

    def _run(self, settings, progress):
        with _CtrlC() as ctrl_c:
            self._run_watched(settings, progress, ctrl_c)

    def _run_watched(self, settings, progress, ctrl_c):
        callback = _Progress(progress, ctrl_c)
        with self._lock, settings._lock:
            handle = self._live()
            if self._busy:
                raise RuntimeError("Mesh.denoise() called from its own progress callback")
            self._busy = True
            settings._in_use += 1
            try:
                status = _capi.lib().mdn_denoise(handle, settings._live(), callback.function,
                                                 None)
                if status != _errors.OK:
                    message = _capi.last_error()  # read on this thread before anything else
            finally:
                settings._in_use -= 1
                self._busy = False
                callback.function = None  # the C call is over: break the callback's cycle
        callback.reraise()
        if ctrl_c.pressed:
            return  # _CtrlC raises KeyboardInterrupt, not CancelledError
        if status != _errors.OK:
            raise _errors.error_class(status)(message, status)

    def __repr__(self):
        if self._handle is None:
            return "<closed meshdenoise.Mesh>"
        return "<meshdenoise.Mesh %d vertices, %d triangles>" % (self.vertex_count,
                                                                 self.triangle_count)


def _weights_array(weights):
    """Per-vertex weights as a packed array of doubles."""
    if _is_ndarray(weights):
        if weights.ndim != 1:
            raise ValueError("vertex weights must be one number per vertex, a 1-d array; got "
                             "shape %s" % (weights.shape,))
        if weights.dtype.kind not in "fiu":
            raise TypeError("vertex weights must be numbers; got dtype %s" % weights.dtype)
        return array.array("d", weights.astype("<f8").tobytes())
    values = array.array("d")
    try:
        for w in weights:
            if isinstance(w, (str, bytes, bool)) or not isinstance(w, numbers.Real):
                raise TypeError
            values.append(float(w))
    except TypeError:
        raise TypeError("vertex weights must be a sequence of numbers; got %r"
                        % (weights,)) from None
    return values


def denoise(vertices: Any, triangles: Any, method: Union[str, "Params", None] = None,
            progress: Optional[Callable[[float, str], Any]] = None, preset: Optional[str] = None,
            weights: Any = None, out: Any = None, **params: Any) -> Any:
    """Returns denoised copies of vertices: a numpy array of the input's float dtype for a numpy
    input (float16 and integer inputs are read exactly and come back as float64), else a list of
    [x, y, z] lists; with out (see Mesh.get_vertices), the result is written into it and out is
    returned. weights: per-vertex weights in [0, 1] (see Mesh.set_vertex_weights); a string is
    the umbrella methods' "weights" parameter (uniform or cotangent) as before. params: the
    method's parameters by name (typed per method in meshdenoise._parameters). See
    Mesh.denoise() for the other arguments."""
    if isinstance(weights, str):
        params["weights"], weights = weights, None
    if isinstance(method, Params):
        settings, owned = method, False
        if preset is not None or params:
            settings, owned = method.copy(), True
            if preset is not None:
                settings.apply_preset(preset)
            settings.update(params)
    else:
        settings, owned = Params(method, preset=preset, **params), True
    try:
        with Mesh(vertices, triangles) as mesh:
            if weights is not None:
                mesh.set_vertex_weights(weights)
            mesh._run(settings, progress)
            return mesh.get_vertices(out=out)
    finally:
        if owned:
            settings.close()


def deviation(vertices_in: Any, vertices_out: Any, triangles: Any) -> Any:
    """Per vertex, the signed distance it moved from vertices_in to vertices_out along the
    input's area-weighted vertex normal (positive outwards on an outward-oriented mesh): the
    values of the CLI's --deviation-map, e.g. deviation(V, denoise(V, F), F). Both vertex
    arrays have one row per vertex; triangles index them. A numpy array in gives a float64
    numpy array out, else a list. Mismatched sizes or an index out of range raise
    InvalidArgumentError."""
    if _np is not None and any(_is_ndarray(a) for a in (vertices_in, vertices_out, triangles)):
        v = _np.asarray(vertices_in, dtype=_np.float64).reshape(-1, 3)
        w = _np.asarray(vertices_out, dtype=_np.float64).reshape(-1, 3)
        t = _np.asarray(triangles, dtype=_np.int64).reshape(-1, 3)
        _check_deviation_sizes(len(v), len(w), t.min(initial=0), t.max(initial=-1))
        a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
        area = _np.cross(b - a, c - a)
        normals = _np.zeros_like(v)
        for k in range(3):
            _np.add.at(normals, t[:, k], area)
        length = _np.linalg.norm(normals, axis=1)
        normals /= _np.where(length > 0, length, 1.0)[:, None]
        return ((w - v) * normals).sum(axis=1)
    v = [tuple(float(x) for x in row) for row in vertices_in]
    w = [tuple(float(x) for x in row) for row in vertices_out]
    t = [tuple(int(i) for i in row) for row in triangles]
    flat = [i for row in t for i in row]
    _check_deviation_sizes(len(v), len(w), min(flat, default=0), max(flat, default=-1))
    normals = [[0.0, 0.0, 0.0] for _ in v]
    for i, j, k in t:
        e = [v[j][c] - v[i][c] for c in range(3)]
        f = [v[k][c] - v[i][c] for c in range(3)]
        n = (e[1] * f[2] - e[2] * f[1], e[2] * f[0] - e[0] * f[2], e[0] * f[1] - e[1] * f[0])
        for corner in (i, j, k):
            for c in range(3):
                normals[corner][c] += n[c]
    out = []
    for p, q, n in zip(v, w, normals):
        length = math.sqrt(sum(x * x for x in n))
        out.append(sum((q[c] - p[c]) * n[c] for c in range(3)) / length if length > 0 else 0.0)
    return out


def _check_deviation_sizes(n_in, n_out, lowest, highest):
    if n_in != n_out:
        raise _errors.InvalidArgumentError(
            "deviation: %d vertices before and %d after" % (n_in, n_out),
            _errors.ERROR_INVALID_ARGUMENT)
    if lowest < 0 or highest >= n_in:
        raise _errors.InvalidArgumentError(
            "deviation: a triangle index is out of range for %d vertices" % n_in,
            _errors.ERROR_INVALID_ARGUMENT)
