// meshdenoise for JavaScript: the C library compiled to WebAssembly, run in a worker so that
// awaiting a denoise never blocks the caller's thread (a page stays responsive, a server keeps
// serving). One worker per Denoiser, one request at a time in it; the functions exported at the
// top level share one Denoiser, started on first use.
//
// Cancelling: with SharedArrayBuffer (Node.js; a page that is cross-origin isolated) the abort
// sets a flag the library reads at its next progress report and the run stops cleanly (status
// MDN_ERROR_CANCELLED from the library); without it the worker is terminated and a new one is
// started for the next request. Either way the promise rejects with CancelledError and the
// caller's arrays are untouched (a request works on copies).
import { CancelledError, InternalError, errorNamed } from './errors.js';

export * from './errors.js';
export { load, Library } from './library.js';

const isNode = typeof process !== 'undefined' && !!(process.versions && process.versions.node);
// Whether an abort can reach a running library through a shared flag (see above).
const sharedCancel = typeof SharedArrayBuffer === 'function' && (isNode || globalThis.crossOriginIsolated === true);

function cancelledError(message = 'cancelled: the AbortSignal was aborted') {
  return new CancelledError(message);
}

async function startWorker() {
  const url = new URL('./worker.js', import.meta.url);
  if (isNode) {
    const { Worker } = await import('node:worker_threads');
    const worker = new Worker(url);
    return {
      post: (message) => worker.postMessage(message),
      onMessage: (handler) => worker.on('message', handler),
      onFailure: (handler) => { worker.on('error', handler); worker.on('exit', (code) => handler(new Error(`worker exited (${code})`))); },
      hold: (busy) => (busy ? worker.ref() : worker.unref()), // an idle worker keeps no process alive
      terminate: () => worker.terminate(),
    };
  }
  const worker = new Worker(url, { type: 'module' });
  return {
    post: (message) => worker.postMessage(message),
    onMessage: (handler) => worker.addEventListener('message', (event) => handler(event.data)),
    onFailure: (handler) => worker.addEventListener('error', (event) => { event.preventDefault(); handler(new Error(event.message || 'worker failed to start')); }),
    hold: () => {},
    terminate: () => worker.terminate(),
  };
}

/** One worker with the library; requests run one after another. options.terminateOnAbort: an
 * abort terminates the worker even where the library could stop by itself (see above). */
export class Denoiser {
  constructor(options = {}) {
    this.terminateOnAbort = !!options.terminateOnAbort;
    this.worker = null;
    this.pending = new Map(); // id -> {resolve, reject, onProgress}
    this.nextId = 1;
    this.queue = Promise.resolve();
  }

  async connect() {
    if (!this.worker) {
      const worker = startWorker();
      this.worker = worker;
      const started = await worker;
      started.onMessage((message) => this.receive(message));
      started.onFailure((error) => this.fail(worker, error));
      started.hold(this.pending.size > 0);
    }
    return this.worker;
  }

  receive({ id, progress, result, error }) {
    const request = this.pending.get(id);
    if (!request) return;
    if (progress) {
      if (request.onProgress) request.onProgress(progress[0], progress[1]);
      return;
    }
    this.pending.delete(id);
    if (error) request.reject(errorNamed(error.status, error.message));
    else request.resolve(result);
  }

  // The worker died (or was terminated): its requests fail, the next one starts a new worker.
  fail(worker, error) {
    if (this.worker !== worker) return;
    this.worker = null;
    for (const request of this.pending.values()) {
      request.reject(new InternalError(`meshdenoise worker lost: ${error.message}`));
    }
    this.pending.clear();
  }

  // Sends one request when the previous ones are done.
  request(op, args, { onProgress, signal } = {}) {
    const run = async () => {
      if (signal && signal.aborted) throw cancelledError();
      const worker = await this.connect();
      const id = this.nextId++;
      const cancel = sharedCancel && !this.terminateOnAbort ? new Int32Array(new SharedArrayBuffer(4)) : null;
      return new Promise((resolve, reject) => {
        const finish = () => { if (signal) signal.removeEventListener('abort', abort); if (this.pending.size === 0) worker.hold(false); };
        const abort = () => {
          if (cancel) { Atomics.store(cancel, 0, 1); return; } // the library stops at its next report
          this.pending.delete(id);
          this.worker = null;
          worker.terminate();
          finish();
          reject(cancelledError());
        };
        this.pending.set(id, {
          onProgress,
          resolve: (value) => { finish(); resolve(value); },
          reject: (error) => { finish(); reject(error); },
        });
        worker.hold(true);
        if (signal) signal.addEventListener('abort', abort, { once: true });
        worker.post({ id, op, args, cancel });
      });
    };
    const result = this.queue.then(run, run);
    this.queue = result.catch(() => {});
    return result;
  }

  /** Denoised copies of positions; see the package's denoise(). */
  denoise(positions, triangles, options = {}) {
    const { onProgress, signal, ...settings } = options;
    return this.request('denoise', [positions, triangles, settings], { onProgress, signal });
  }
  /** The noise estimate (mdn_mesh_estimate_noise), in the mesh's units. */
  estimateNoise(positions, triangles) { return this.request('estimateNoise', [positions, triangles]); }
  /** The mean edge length: the unit of the length parameters. */
  meanEdgeLength(positions, triangles) { return this.request('meanEdgeLength', [positions, triangles]); }
  /** The method names. */
  methods() { return this.request('methods', []); }
  /** The method used when none is given. */
  defaultMethod() { return this.request('defaultMethod', []); }
  /** The method's parameters: name, type, default, min, max, description (and choices). */
  parameters(method) { return this.request('parameters', [method]); }
  /** The method's preset names. */
  presets(method) { return this.request('presets', [method]); }
  /** The library's version string. */
  version() { return this.request('version', []); }
  /** Bytes of the worker's WebAssembly heap in use (for leak checks). */
  heapInUse() { return this.request('heapInUse', []); }

  /** Stops the worker; pending requests fail. The Denoiser starts a new one if used again. */
  close() {
    const worker = this.worker;
    if (!worker) return Promise.resolve();
    this.worker = null;
    for (const request of this.pending.values()) request.reject(cancelledError('cancelled: the Denoiser was closed'));
    this.pending.clear();
    return worker.then((started) => started.terminate()).then(() => {});
  }
}

let shared = null;
function denoiser() {
  if (!shared) shared = new Denoiser();
  return shared;
}

/** Denoised copies of positions (x, y, z per vertex, a Float32Array or Float64Array; the
 * result has the input's type) for the triangles (a Uint32Array, three indices each).
 * options: method (a name, default the library's default), preset (e.g. "paper"), params
 * (name: value, the C API's parameter names), weights (one per vertex in [0, 1]),
 * onProgress(fraction, stage), signal (an AbortSignal). Rejects with a MeshdenoiseError
 * subclass carrying the C status. */
export function denoise(positions, triangles, options = {}) { return denoiser().denoise(positions, triangles, options); }
/** The noise estimate of a mesh, in its units. */
export function estimateNoise(positions, triangles) { return denoiser().estimateNoise(positions, triangles); }
/** The mean edge length of a mesh. */
export function meanEdgeLength(positions, triangles) { return denoiser().meanEdgeLength(positions, triangles); }
/** The method names. */
export function methods() { return denoiser().methods(); }
/** The method used when none is given. */
export function defaultMethod() { return denoiser().defaultMethod(); }
/** A method's parameters. */
export function parameters(method) { return denoiser().parameters(method); }
/** A method's preset names. */
export function presets(method) { return denoiser().presets(method); }
/** The library's version string. */
export function version() { return denoiser().version(); }
