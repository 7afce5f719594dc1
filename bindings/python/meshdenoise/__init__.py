"""meshdenoise: triangle-mesh denoising (ctypes binding of libmeshdenoise's C API).

    import meshdenoise
    smooth = meshdenoise.denoise(vertices, triangles)                  # gradient-nlm, defaults
    smooth = meshdenoise.denoise(vertices, triangles, "taubin", iterations=20)

Vertices are an (n, 3) numpy array (float32 or float64; the result has the same dtype) or a
sequence of [x, y, z] (the result is a list of lists); triangles an (m, 3) integer array or a
sequence of index triples. See Mesh for repeated runs, Params for parameter sets, methods() and
parameters() for introspection. The library is located as described in meshdenoise._capi
(first the environment variable MESHDENOISE_LIBRARY).
"""

from ._capi import library_path
from ._core import (DEFAULT_METHOD, Mesh, ParameterInfo, Params, denoise, methods, parameters,
                    presets, version)
from ._errors import (CancelledError, InternalError, InvalidArgumentError, InvalidMeshError,
                      MeshDenoiseError, NumericalError, OutOfMemoryError)

__version__ = "0.1.0"

__all__ = [
    "CancelledError", "DEFAULT_METHOD", "InternalError", "InvalidArgumentError",
    "InvalidMeshError", "Mesh", "MeshDenoiseError", "NumericalError", "OutOfMemoryError",
    "ParameterInfo", "Params", "denoise", "library_path", "methods", "parameters", "presets",
    "version",
]
