// Types of the meshdenoise package (src/index.js). Parameter names, presets, bounds and defaults
// are the C library's (docs/parameters.md); parameters() lists them at run time.

/** x, y, z per vertex. */
export type Positions = Float32Array | Float64Array;

/** The C status names (mdn_status), by code 1..6. */
export type StatusName =
  | 'MDN_ERROR_INVALID_ARGUMENT'
  | 'MDN_ERROR_INVALID_MESH'
  | 'MDN_ERROR_OUT_OF_MEMORY'
  | 'MDN_ERROR_NUMERICAL'
  | 'MDN_ERROR_CANCELLED'
  | 'MDN_ERROR_INTERNAL';

/** A failed call: the C status's name and code (each subclass has its own; the base class
 * takes a code, default 6), the library's message. */
export class MeshdenoiseError extends Error {
  constructor(message: string, code?: number);
  readonly status: StatusName;
  readonly code: number;
}
export class InvalidArgumentError extends MeshdenoiseError { constructor(message: string); }
export class InvalidMeshError extends MeshdenoiseError { constructor(message: string); }
export class OutOfMemoryError extends MeshdenoiseError { constructor(message: string); }
export class NumericalError extends MeshdenoiseError { constructor(message: string); }
export class CancelledError extends MeshdenoiseError { constructor(message: string); }
export class InternalError extends MeshdenoiseError { constructor(message: string); }

export type MethodName = 'gradient-nlm' | 'bilateral' | 'vertex-nlm' | 'taubin' | 'laplacian';

/** One parameter of a method, from the library's table. */
export interface Parameter {
  name: string;
  type: 'int' | 'real' | 'choice';
  /** a number, or for a choice the default option's name */
  default: number | string;
  /** inclusive bounds (a choice: option indices) */
  min: number;
  max: number;
  description: string;
  /** a choice's option names */
  choices?: string[];
}

export interface Settings {
  /** the method's name; default: the library's default (gradient-nlm) */
  method?: MethodName | string;
  /** a preset of the method, applied before params (e.g. "paper") */
  preset?: string;
  /** parameters by their C names, e.g. { iterations: 5, weights: 'cotangent', strength: 0.7 } */
  params?: Record<string, number | string | bigint>;
  /** per-vertex weights in [0, 1]: 0 holds a vertex bit-exactly, 1 frees it */
  weights?: ArrayLike<number>;
}

export interface DenoiseOptions extends Settings {
  /** progress reports: fraction in [0, 1] (non-decreasing) and the stage's name */
  onProgress?: (fraction: number, stage: string) => void;
  /** aborting rejects the promise with CancelledError */
  signal?: AbortSignal;
}

/** Denoised copies of positions (the input's type) for the triangles (three indices each). */
export function denoise<P extends Positions>(positions: P, triangles: Uint32Array, options?: DenoiseOptions): Promise<P>;
/** The noise estimate (the standard deviation along the normal), in the mesh's units. */
export function estimateNoise(positions: Positions, triangles: Uint32Array): Promise<number>;
/** The mean edge length: the unit of the length parameters. */
export function meanEdgeLength(positions: Positions, triangles: Uint32Array): Promise<number>;
export function methods(): Promise<string[]>;
export function defaultMethod(): Promise<string>;
export function parameters(method?: string): Promise<Parameter[]>;
export function presets(method?: string): Promise<string[]>;
export function version(): Promise<string>;

/** A worker of its own with the library (the top-level functions share one). */
export class Denoiser {
  /** terminateOnAbort: an abort terminates the worker even where SharedArrayBuffer would let the
   * library stop by itself. */
  constructor(options?: { terminateOnAbort?: boolean });
  denoise<P extends Positions>(positions: P, triangles: Uint32Array, options?: DenoiseOptions): Promise<P>;
  estimateNoise(positions: Positions, triangles: Uint32Array): Promise<number>;
  meanEdgeLength(positions: Positions, triangles: Uint32Array): Promise<number>;
  methods(): Promise<string[]>;
  defaultMethod(): Promise<string>;
  parameters(method?: string): Promise<Parameter[]>;
  presets(method?: string): Promise<string[]>;
  version(): Promise<string>;
  /** bytes of the worker's WebAssembly heap in use */
  heapInUse(): Promise<number>;
  /** stops the worker; pending requests reject with CancelledError */
  close(): Promise<void>;
}

/** The library on the calling thread (synchronous calls that block it); made by load(). */
export class Library {
  private constructor();
  version(): string;
  isa(): string;
  methods(): string[];
  defaultMethod(): string;
  parameters(method?: string): Parameter[];
  presets(method?: string): string[];
  estimateNoise(positions: Positions, triangles: Uint32Array): number;
  meanEdgeLength(positions: Positions, triangles: Uint32Array): number;
  /** cancelled: polled at each progress report; true stops the run (CancelledError) */
  denoise<P extends Positions>(positions: P, triangles: Uint32Array,
    options?: Settings & { onProgress?: (fraction: number, stage: string) => void; cancelled?: () => boolean }): P;
  heapInUse(): number;
}
/** A new WebAssembly instance of the library on the calling thread. */
export function load(): Promise<Library>;
