// One Error subclass per mdn_status of the C API (frozen values, new ones only appended), each
// carrying the status's C name and code, so that a caller can compare with the C library.

/** A failed call into the library: `status` is the C status name (e.g. "MDN_ERROR_INVALID_MESH"),
 * `code` its value, `message` the library's message (mdn_last_error). */
export class MeshdenoiseError extends Error {
  constructor(message, status = 'MDN_ERROR_INTERNAL', code = 6) {
    super(message);
    this.name = new.target.name;
    this.status = status;
    this.code = code;
  }
}
/** MDN_ERROR_INVALID_ARGUMENT: an unknown name, a value out of bounds, wrong array sizes. */
export class InvalidArgumentError extends MeshdenoiseError {}
/** MDN_ERROR_INVALID_MESH: a NaN or infinite coordinate, a bad index, too few elements. */
export class InvalidMeshError extends MeshdenoiseError {}
/** MDN_ERROR_OUT_OF_MEMORY (the module's memory is at most 4 GiB). */
export class OutOfMemoryError extends MeshdenoiseError {}
/** MDN_ERROR_NUMERICAL: the solve failed or produced non-finite values. */
export class NumericalError extends MeshdenoiseError {}
/** MDN_ERROR_CANCELLED: the run was aborted (the options' AbortSignal). */
export class CancelledError extends MeshdenoiseError {}
/** MDN_ERROR_INTERNAL: a bug in the library, or its worker was lost. */
export class InternalError extends MeshdenoiseError {}

// Index = the C value.
const STATUSES = [
  ['MDN_OK', null],
  ['MDN_ERROR_INVALID_ARGUMENT', InvalidArgumentError],
  ['MDN_ERROR_INVALID_MESH', InvalidMeshError],
  ['MDN_ERROR_OUT_OF_MEMORY', OutOfMemoryError],
  ['MDN_ERROR_NUMERICAL', NumericalError],
  ['MDN_ERROR_CANCELLED', CancelledError],
  ['MDN_ERROR_INTERNAL', InternalError],
];

/** The error of a C status code with the library's message. */
export function errorFor(code, message) {
  const [status, Type] = STATUSES[code] || STATUSES[6];
  return new (Type || InternalError)(message, status, Type ? code : 6);
}

/** The error of a status name (as carried across a worker's message). */
export function errorNamed(status, message) {
  const code = STATUSES.findIndex(([name]) => name === status);
  return errorFor(code > 0 ? code : 6, message);
}

export const INVALID_ARGUMENT = 1;
