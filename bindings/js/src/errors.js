// One Error subclass per mdn_status of the C API (frozen values, new ones only appended), each
// carrying the status's C name and code, so that a caller can compare with the C library.

// Index = the C value.
const STATUS_NAMES = ['MDN_OK', 'MDN_ERROR_INVALID_ARGUMENT', 'MDN_ERROR_INVALID_MESH',
  'MDN_ERROR_OUT_OF_MEMORY', 'MDN_ERROR_NUMERICAL', 'MDN_ERROR_CANCELLED', 'MDN_ERROR_INTERNAL'];
const ERROR_INVALID_ARGUMENT = 1;
const ERROR_CANCELLED = 5;
const ERROR_INTERNAL = 6;

/** A failed call into the library: `status` is the C status name (e.g. "MDN_ERROR_INVALID_MESH"),
 * `code` its value, `message` the library's message (mdn_last_error). */
export class MeshdenoiseError extends Error {
  constructor(message, code = ERROR_INTERNAL) {
    super(message);
    this.name = new.target.name;
    this.code = code;
    this.status = STATUS_NAMES[code];
  }
}
/** MDN_ERROR_INVALID_ARGUMENT: an unknown name, a value out of bounds, wrong array sizes. */
export class InvalidArgumentError extends MeshdenoiseError {
  constructor(message) { super(message, ERROR_INVALID_ARGUMENT); }
}
/** MDN_ERROR_INVALID_MESH: a NaN or infinite coordinate, a bad index, too few elements. */
export class InvalidMeshError extends MeshdenoiseError {
  constructor(message) { super(message, 2); }
}
/** MDN_ERROR_OUT_OF_MEMORY (the module's memory is at most 4 GiB). */
export class OutOfMemoryError extends MeshdenoiseError {
  constructor(message) { super(message, 3); }
}
/** MDN_ERROR_NUMERICAL: the solve failed or produced non-finite values. */
export class NumericalError extends MeshdenoiseError {
  constructor(message) { super(message, 4); }
}
/** MDN_ERROR_CANCELLED: the run was aborted (the options' AbortSignal). */
export class CancelledError extends MeshdenoiseError {
  constructor(message) { super(message, ERROR_CANCELLED); }
}
/** MDN_ERROR_INTERNAL: a bug in the library, or its worker was lost. */
export class InternalError extends MeshdenoiseError {
  constructor(message) { super(message, ERROR_INTERNAL); }
}

// Index = the C value; MDN_OK has none.
const CLASSES = [null, InvalidArgumentError, InvalidMeshError, OutOfMemoryError, NumericalError,
  CancelledError, InternalError];

/** The error of a C status code with the library's message (an unknown code: InternalError). */
export function errorFor(code, message) {
  return new (CLASSES[code] || InternalError)(message);
}

/** The error of a status name (as carried across a worker's message). */
export function errorNamed(status, message) {
  return errorFor(STATUS_NAMES.indexOf(status), message);
}
