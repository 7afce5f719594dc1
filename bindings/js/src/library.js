// The library on the calling thread: the C API of one WebAssembly instance, wrapped like the
// Python binding (parameters by name and type from the library's own table, presets, per-vertex
// weights, the noise estimate). Every call copies its inputs into the module's memory and frees
// them before returning, whatever happens; a result is a new array. The package's denoise()
// runs this inside a worker (src/worker.js); `load()` gives it to callers that run their own.
import { errorFor, InvalidArgumentError, OutOfMemoryError } from './errors.js';
import { instantiate } from './module.js';

const FLOAT32 = 0; // mdn_scalar
const FLOAT64 = 1;
const UINT32 = 0; // mdn_index
const PARAM_TYPES = ['int', 'real', 'choice']; // mdn_param_type, by value

function scalarOf(positions) {
  return positions instanceof Float32Array ? FLOAT32 : FLOAT64;
}

function isFloatArray(array) {
  return array instanceof Float32Array || array instanceof Float64Array;
}

/** The library bound to one module instance. */
export class Library {
  constructor(module) {
    this.m = module;
    this.job = null; // the running denoise's callbacks, read by the one progress trampoline
    // mdn_progress_fn: int (void *user, double fraction, const char *stage)
    this.progressPointer = module.addFunction((user, fraction, stage) => this.onProgress(fraction, stage), 'iidi');
  }

  // ---- memory ----
  alloc(bytes) {
    const pointer = this.m._malloc(Math.max(bytes, 8));
    if (!pointer) throw new OutOfMemoryError(`cannot allocate ${bytes} bytes in the module's memory`);
    return pointer;
  }
  // Views are made at each use: a growing memory detaches the old ones.
  heap(Type, pointer, length) {
    return new Type(this.m.HEAPU8.buffer, pointer, length);
  }
  string(text) {
    const bytes = this.m.lengthBytesUTF8(text) + 1;
    const pointer = this.alloc(bytes);
    this.m.stringToUTF8(text, pointer, bytes);
    return pointer;
  }
  text(pointer) {
    return pointer ? this.m.UTF8ToString(pointer) : null;
  }
  // Runs body(scratch) with 16 bytes for out-parameters and frees everything it allocated.
  withScratch(body) {
    const owned = [];
    const scratch = this.alloc(16);
    owned.push(scratch);
    try {
      return body(scratch, (pointer) => (owned.push(pointer), pointer));
    } finally {
      for (const pointer of owned) this.m._free(pointer);
    }
  }
  check(code) {
    if (code !== 0) throw errorFor(code, this.text(this.m._mdn_last_error()));
  }

  // ---- facts ----
  /** The library's version string (mdn_version_string). */
  version() {
    return this.text(this.m._mdn_version_string());
  }
  /** The kernels' instruction set (mdn_isa): "baseline" in WebAssembly. */
  isa() {
    return this.text(this.m._mdn_isa());
  }
  /** The method names, in the C enum's order. */
  methods() {
    const names = [];
    const count = this.m._mdn_method_count() >>> 0;
    for (let i = 0; i < count; i += 1) names.push(this.text(this.m._mdn_method_name(i)));
    return names;
  }
  /** The method used when none is given. */
  defaultMethod() {
    return this.text(this.m._mdn_method_name(this.m._mdn_default_method()));
  }
  methodId(method) {
    if (method === undefined || method === null) return this.m._mdn_default_method();
    if (typeof method !== 'string') throw new InvalidArgumentError(`method must be a name, got ${typeof method}`);
    return this.withScratch((scratch, own) => {
      this.check(this.m._mdn_method_from_name(own(this.string(method)), scratch));
      return this.heap(Int32Array, scratch, 1)[0];
    });
  }
  // Runs body(params) on a fresh parameter set of the method, destroyed afterwards.
  withParams(method, body) {
    const id = this.methodId(method);
    const params = this.withScratch((scratch) => {
      this.check(this.m._mdn_params_create(id, scratch));
      return this.heap(Uint32Array, scratch, 1)[0];
    });
    try {
      return body(params);
    } finally {
      this.m._mdn_params_destroy(params);
    }
  }
  /** The method's parameters from the library's table: name, type ("int", "real", "choice"),
   * default, bounds, description and, for a choice, its options (the default then a name). */
  parameters(method) {
    return this.withParams(method, (params) =>
      this.withScratch((scratch, own) => {
        const result = [];
        const count = this.m._mdn_params_count(params) >>> 0;
        for (let i = 0; i < count; i += 1) {
          const name = this.text(this.m._mdn_params_name(params, i));
          const cname = own(this.string(name));
          this.check(this.m._mdn_params_type(params, cname, scratch));
          const type = PARAM_TYPES[this.heap(Int32Array, scratch, 1)[0]];
          this.check(this.m._mdn_params_bounds(params, cname, scratch, scratch + 8));
          const [min, max] = this.heap(Float64Array, scratch, 2);
          this.check(this.m._mdn_params_default(params, cname, scratch));
          const defaultValue = this.heap(Float64Array, scratch, 1)[0];
          const entry = { name, type, default: defaultValue, min, max,
                          description: this.text(this.m._mdn_params_description(params, cname)) };
          if (type === 'choice') {
            entry.choices = [];
            for (let k = 0; ; k += 1) {
              const option = this.text(this.m._mdn_params_choice_name(params, cname, k));
              if (option === null) break;
              entry.choices.push(option);
            }
            entry.default = entry.choices[defaultValue];
          }
          result.push(entry);
        }
        return result;
      }));
  }
  /** The method's preset names (e.g. ["paper"]). */
  presets(method) {
    return this.withParams(method, (params) => {
      const names = [];
      for (let i = 0; ; i += 1) {
        const name = this.text(this.m._mdn_params_preset_name(params, i));
        if (name === null) return names;
        names.push(name);
      }
    });
  }

  // ---- parameters ----
  setParameter(params, name, value, own) {
    const cname = own(this.string(name));
    const type = this.withScratch((scratch) => {
      this.check(this.m._mdn_params_type(params, cname, scratch)); // an unknown name fails here
      return PARAM_TYPES[this.heap(Int32Array, scratch, 1)[0]];
    });
    if (type === 'choice' && typeof value === 'string') {
      this.check(this.m._mdn_params_set_choice(params, cname, own(this.string(value))));
    } else if (type === 'int' || type === 'choice') {
      if (!Number.isInteger(value) && typeof value !== 'bigint') {
        throw new InvalidArgumentError(`parameter "${name}" takes an integer${type === 'choice' ? ' or an option name' : ''}, got ${String(value)}`);
      }
      this.check(this.m._mdn_params_set_int(params, cname, BigInt(value)));
    } else {
      if (typeof value !== 'number') throw new InvalidArgumentError(`parameter "${name}" takes a number, got ${typeof value}`);
      this.check(this.m._mdn_params_set_double(params, cname, value));
    }
  }
  configure(params, options, own) {
    if (options.preset !== undefined && options.preset !== null) {
      this.check(this.m._mdn_params_apply_preset(params, own(this.string(String(options.preset)))));
    }
    const values = options.params || {};
    if (typeof values !== 'object') throw new InvalidArgumentError('params must be an object of name: value');
    for (const [name, value] of Object.entries(values)) this.setParameter(params, name, value, own);
  }

  // ---- meshes ----
  // Copies the arrays into a new mdn_mesh (positions of either float type, uint32 triangles).
  createMesh(positions, triangles, own) {
    if (!isFloatArray(positions)) throw new InvalidArgumentError('positions must be a Float32Array or Float64Array');
    if (!(triangles instanceof Uint32Array)) throw new InvalidArgumentError('triangles must be a Uint32Array');
    if (positions.length % 3 !== 0) throw new InvalidArgumentError(`positions has ${positions.length} numbers, not a multiple of 3 (x, y, z per vertex)`);
    if (triangles.length % 3 !== 0) throw new InvalidArgumentError(`triangles has ${triangles.length} indices, not a multiple of 3`);
    const xyz = own(this.alloc(positions.byteLength));
    this.heap(positions.constructor, xyz, positions.length).set(positions);
    const indices = own(this.alloc(triangles.byteLength));
    this.heap(Uint32Array, indices, triangles.length).set(triangles);
    return this.withScratch((scratch) => {
      this.check(this.m._mdn_mesh_create_strided(xyz, scalarOf(positions), 0,
        positions.length / 3, indices, UINT32, 0, triangles.length / 3, scratch));
      return this.heap(Uint32Array, scratch, 1)[0];
    });
  }
  withMesh(positions, triangles, body) {
    return this.withScratch((scratch, own) => {
      const mesh = this.createMesh(positions, triangles, own);
      try {
        return body(mesh, scratch, own);
      } finally {
        this.m._mdn_mesh_destroy(mesh);
      }
    });
  }
  /** The noise estimate (mdn_mesh_estimate_noise), in the mesh's units. */
  estimateNoise(positions, triangles) {
    return this.withMesh(positions, triangles, (mesh, scratch) => {
      this.check(this.m._mdn_mesh_estimate_noise(mesh, scratch));
      return this.heap(Float64Array, scratch, 1)[0];
    });
  }
  /** The mean edge length (mdn_mesh_mean_edge_length): the unit of the length parameters. */
  meanEdgeLength(positions, triangles) {
    return this.withMesh(positions, triangles, (mesh, scratch) => {
      this.check(this.m._mdn_mesh_mean_edge_length(mesh, scratch));
      return this.heap(Float64Array, scratch, 1)[0];
    });
  }

  // ---- denoising ----
  onProgress(fraction, stage) {
    const job = this.job;
    if (!job) return 0;
    try {
      if (job.onProgress) job.onProgress(fraction, this.text(stage));
      return job.cancelled && job.cancelled() ? 1 : 0;
    } catch (error) {
      job.error = error; // rethrown after the library has cancelled and cleaned up
      return 1;
    }
  }
  /** Denoised copies of positions (the input's type); see the package's denoise(). Extra option
   * `cancelled`: a function polled at each progress report, true to stop. */
  denoise(positions, triangles, options = {}) {
    if (this.job) throw new InvalidArgumentError('this library instance is already denoising (a call from onProgress?)');
    return this.withParams(options.method, (params) =>
      this.withMesh(positions, triangles, (mesh, scratch, own) => {
        this.configure(params, options, own);
        if (options.weights !== undefined && options.weights !== null) {
          const weights = Float64Array.from(options.weights);
          const pointer = own(this.alloc(weights.byteLength));
          this.heap(Float64Array, pointer, weights.length).set(weights);
          this.check(this.m._mdn_mesh_set_vertex_weights(mesh, pointer, weights.length));
        }
        const job = { onProgress: options.onProgress, cancelled: options.cancelled, error: null };
        this.job = job;
        let code;
        try {
          code = this.m._mdn_denoise(mesh, params, this.progressPointer, 0);
        } finally {
          this.job = null;
        }
        if (job.error) throw job.error;
        this.check(code);
        const out = own(this.alloc(positions.byteLength));
        this.check(this.m._mdn_mesh_get_vertices_strided(mesh, out, scalarOf(positions),
          0, positions.length / 3));
        return this.heap(positions.constructor, out, positions.length).slice();
      }));
  }
  /** Bytes of the module's heap in use (malloc's count), for leak checks. */
  heapInUse() {
    return this.m._mdnjs_heap_in_use() >>> 0;
  }
}

/** The library on the calling thread, in a new WebAssembly instance of its own. Its calls are
 * synchronous (they block the thread): in a page, call it from a worker. */
export async function load() {
  return new Library(await instantiate());
}
