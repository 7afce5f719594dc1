"""Mesh files through libmeshdenoise-io: the meshdenoise CLI's own readers and writers (OFF,
OBJ, PLY ASCII and binary, STL), exact and lossless, so Python, meshdenoise-batch and the CLI
read and write every file alike.

``MeshFile.read(path)`` keeps what the file held besides the triangles: PLY vertex properties
in their own types (``properties``: colours, ``confidence``, quality...), PLY comments, float
coordinates as float, OFF/OBJ colours and texture coordinates, OBJ groups and materials.
``MeshFile.write(path, vertices=...)`` writes them back around new positions when the format
and the counts are the same (``left_out(path)`` says what another target would lose).
Polygons are fanned into triangles. Needs numpy.

The functions ``read_mesh``, ``write_mesh``, ``read_off``, ``read_ply``, ``write_off`` and
``write_ply`` are the plain (vertices, triangles) forms.
"""

import ctypes
import os

import numpy as np

from . import _capi

#: The extensions the library reads and writes.
EXTENSIONS = (".off", ".obj", ".ply", ".stl")

# mdn_io_encoding
_DEFAULT, _TEXT, _BINARY = 0, 1, 2


def _path_bytes(path):
    return os.fsencode(os.fspath(path))


class MeshFile:
    """A mesh file's contents: ``vertices`` ((n, 3) float64), ``triangles`` ((m, 3) uint32),
    ``properties`` ({name: (n,) float64} of the PLY vertex properties besides x, y, z, in file
    order), ``property_types`` ({name: the PLY type, "uchar", "float", ...}), ``comments``
    (the PLY header's comment lines), ``format`` ("off", "obj", "ply", "stl"; "" for a new
    one) and ``binary``."""

    def __init__(self, handle):
        self._handle = handle
        lib = _capi.io_lib()
        n, m = lib.mdn_io_vertex_count(handle), lib.mdn_io_triangle_count(handle)
        self.vertices = np.empty((n, 3), dtype=np.float64)
        self.triangles = np.empty((m, 3), dtype=np.uint32)
        _capi.io_check(lib.mdn_io_get_vertices(
            handle, self.vertices.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), n))
        _capi.io_check(lib.mdn_io_get_triangles(
            handle, self.triangles.ctypes.data_as(ctypes.POINTER(ctypes.c_uint32)), m))
        self.properties, self.property_types = {}, {}
        for index in range(lib.mdn_io_property_count(handle)):
            name = lib.mdn_io_property_name(handle, index).decode()
            values = np.empty(n, dtype=np.float64)
            _capi.io_check(lib.mdn_io_get_property(
                handle, index, values.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), n))
            self.properties[name] = values
            self.property_types[name] = lib.mdn_io_property_type(handle, index).decode()
        self.comments = [lib.mdn_io_comment(handle, k).decode("utf-8", "replace")
                         for k in range(lib.mdn_io_comment_count(handle))]
        self.format = lib.mdn_io_format(handle).decode()
        self.binary = bool(lib.mdn_io_is_binary(handle))

    @classmethod
    def read(cls, path):
        """The contents of the file at path (format by extension). A file that cannot be read
        raises InvalidArgumentError, a malformed one InvalidMeshError naming the line or
        element."""
        handle = _capi.io_file_p()
        _capi.io_check(_capi.io_lib().mdn_io_read(_path_bytes(path), ctypes.byref(handle)))
        return cls(handle)

    @classmethod
    def from_arrays(cls, vertices, triangles):
        """New contents (nothing held besides the mesh) of (n, 3) vertices and (m, 3)
        zero-based triangles."""
        xyz = np.ascontiguousarray(vertices, dtype=np.float64).reshape(-1, 3)
        faces = np.asarray(triangles).reshape(-1, 3)
        if faces.size and (faces.min() < 0 or faces.max() >= len(xyz)):
            raise ValueError("a triangle index is out of range for %d vertices" % len(xyz))
        faces = np.ascontiguousarray(faces, dtype=np.uint32)
        handle = _capi.io_file_p()
        _capi.io_check(_capi.io_lib().mdn_io_create(
            xyz.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), len(xyz),
            faces.ctypes.data_as(ctypes.POINTER(ctypes.c_uint32)), len(faces),
            ctypes.byref(handle)))
        return cls(handle)

    def left_out(self, path):
        """In words, what write(path) would leave out of what the file held ("" nothing)."""
        return _capi.io_lib().mdn_io_left_out(self._handle, _path_bytes(path)).decode()

    def write(self, path, vertices=None, binary=None):
        """Writes the contents to path (format by extension), with the positions vertices
        (default: self.vertices) and what the file held when path has its format. binary:
        None = the file's own encoding (else text PLY, binary STL), True or False to choose.
        A failed write leaves an existing file at path as it was."""
        lib = _capi.io_lib()
        xyz = np.ascontiguousarray(self.vertices if vertices is None else vertices,
                                   dtype=np.float64)
        if xyz.shape != self.vertices.shape:
            raise ValueError("vertices must have shape %s; got %s"
                             % (self.vertices.shape, xyz.shape))
        _capi.io_check(lib.mdn_io_set_vertices(
            self._handle, xyz.ctypes.data_as(ctypes.POINTER(ctypes.c_double)), len(xyz)))
        encoding = _DEFAULT if binary is None else _BINARY if binary else _TEXT
        _capi.io_check(lib.mdn_io_write(self._handle, _path_bytes(path), encoding))

    def close(self):
        """Releases the library's copy (also done when the object is collected)."""
        if self._handle:
            _capi.io_lib().mdn_io_destroy(self._handle)
            self._handle = None

    def __del__(self):
        try:
            self.close()
        except Exception:  # pragma: no cover - interpreter shutdown
            pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def read_mesh(path):
    """(vertices (n, 3) float64, triangles (m, 3) int64) of a mesh file."""
    with MeshFile.read(path) as mesh:
        return mesh.vertices, mesh.triangles.astype(np.int64)


def write_mesh(path, vertices, triangles, binary=None):
    """Writes a mesh file of that format (by extension): text PLY and binary STL by default."""
    with MeshFile.from_arrays(vertices, triangles) as mesh:
        mesh.write(path, binary=binary)


def read_off(path):
    """read_mesh for an OFF file."""
    return read_mesh(path)


def read_ply(path):
    """read_mesh for a PLY file."""
    return read_mesh(path)


def write_off(path, vertices, triangles):
    """Writes an OFF file (every coordinate as the shortest exact decimal)."""
    write_mesh(path, vertices, triangles)


def write_ply(path, vertices, triangles):
    """Writes a binary little-endian PLY file (double coordinates, int indices)."""
    write_mesh(path, vertices, triangles, binary=True)
