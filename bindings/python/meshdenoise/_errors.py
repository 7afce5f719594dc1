"""Exceptions: one class per mdn_status, all derived from MeshDenoiseError."""

# The C enum mdn_status (frozen values; new ones are only appended).
OK = 0
ERROR_INVALID_ARGUMENT = 1
ERROR_INVALID_MESH = 2
ERROR_OUT_OF_MEMORY = 3
ERROR_NUMERICAL = 4
ERROR_CANCELLED = 5
ERROR_INTERNAL = 6


class MeshDenoiseError(Exception):
    """A failed call into libmeshdenoise.

    ``status`` is the C status code (an ``int``, see ``mdn_status``), ``message`` the library's
    message from ``mdn_last_error()``.
    """

    def __init__(self, message, status=None):
        super().__init__(message)
        self.message = message
        self.status = status

    def __str__(self):
        return self.message

    def __reduce__(self):  # across processes (tiles on other workers) with the status kept
        return (type(self), (self.message, self.status))


class InvalidArgumentError(MeshDenoiseError, ValueError):
    """MDN_ERROR_INVALID_ARGUMENT: unknown name, value out of bounds, method not built..."""


class InvalidMeshError(MeshDenoiseError, ValueError):
    """MDN_ERROR_INVALID_MESH: NaN/Inf coordinate, bad index, too few elements, topology."""


class OutOfMemoryError(MeshDenoiseError, MemoryError):
    """MDN_ERROR_OUT_OF_MEMORY."""


class NumericalError(MeshDenoiseError, ArithmeticError):
    """MDN_ERROR_NUMERICAL: the solve failed or produced non-finite values."""


class CancelledError(MeshDenoiseError):
    """MDN_ERROR_CANCELLED: the progress callback asked to stop."""


class InternalError(MeshDenoiseError, RuntimeError):
    """MDN_ERROR_INTERNAL: a bug in the library."""


class WorkerError(InternalError):
    """A tile's worker failed outside the library: killed, lost or cancelled by the cluster
    (denoise_tiled reports it as "tile K: ..." with the cause chained). Status
    MDN_ERROR_INTERNAL."""


_BY_STATUS = {
    ERROR_INVALID_ARGUMENT: InvalidArgumentError,
    ERROR_INVALID_MESH: InvalidMeshError,
    ERROR_OUT_OF_MEMORY: OutOfMemoryError,
    ERROR_NUMERICAL: NumericalError,
    ERROR_CANCELLED: CancelledError,
    ERROR_INTERNAL: InternalError,
}


def error_class(status):
    """The exception class of a status (MeshDenoiseError for unknown ones)."""
    return _BY_STATUS.get(status, MeshDenoiseError)
