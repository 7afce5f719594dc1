"""meshdenoise: triangle-mesh denoising (ctypes binding of libmeshdenoise's C API).

    import meshdenoise
    smooth = meshdenoise.denoise(vertices, triangles)                  # gradient-nlm, defaults
    smooth = meshdenoise.denoise(vertices, triangles, "taubin", iterations=20)

Vertices are an (n, 3) numpy array (float32 or float64; the result has the same dtype) or a
sequence of [x, y, z] (the result is a list of lists); triangles an (m, 3) integer array or a
sequence of index triples. See Mesh for repeated runs, Params for parameter sets, methods() and
parameters() for introspection, denoise_tiled() for meshes too large for one process, and
the modules meshdenoise.batch (a directory of scans on a Dask cluster) and meshdenoise.meshio
(OFF and PLY files in numpy). DEFAULT_METHOD is the name of the method denoise() runs when none
is given (default_method(), read from the library when first asked for). Every failing call
raises a MeshDenoiseError subclass carrying the library's message. The library is located as
described in meshdenoise._capi (first the environment variable MESHDENOISE_LIBRARY).
"""

from ._capi import library_path
from ._core import (Mesh, ParameterInfo, Params, default_method, denoise, deviation, methods,
                    isa, parameters, presets, version)
from ._tiled import denoise_tiled, denoise_tiled_file
from ._errors import (CancelledError, InternalError, InvalidArgumentError, InvalidMeshError,
                      MeshDenoiseError, NumericalError, OutOfMemoryError, WorkerError)

__version__ = "0.2.0"

__all__ = [
    "CancelledError", "DEFAULT_METHOD", "InternalError", "InvalidArgumentError",
    "InvalidMeshError", "Mesh", "MeshDenoiseError", "NumericalError", "OutOfMemoryError",
    "ParameterInfo", "Params", "default_method", "denoise", "denoise_tiled", "denoise_tiled_file", "deviation", "isa", "library_path", "methods", "parameters", "presets",
    "version", "WorkerError",
]


def __getattr__(name):
    # DEFAULT_METHOD is the library's fact (mdn_default_method()), read when first asked for,
    # so that importing the package does not load the library.
    if name == "DEFAULT_METHOD":
        return default_method()
    raise AttributeError("module %r has no attribute %r" % (__name__, name))
