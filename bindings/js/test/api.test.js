// The package's API: the library's table of methods and parameters, typed arrays in and new ones
// out, errors carrying the C status of the same bad input, progress and cancelling.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { after, test } from 'node:test';
import * as meshdenoise from '../src/index.js';
import { CancelledError, Denoiser, InvalidArgumentError, InvalidMeshError, MeshdenoiseError } from '../src/index.js';
import { cli, noisyShape } from './helpers.js';

const skip = cli ? false : 'MESHDENOISE_CLI (the native CLI) is not set';
const denoiser = new Denoiser();
after(() => denoiser.close());

// A 20 x 20 grid with a deterministic bump pattern (no CLI needed).
function grid(n = 20) {
  const positions = new Float64Array(n * n * 3);
  for (let i = 0; i < n; i += 1) {
    for (let j = 0; j < n; j += 1) {
      positions.set([i, j, 0.2 * Math.sin(i * 7.1 + j * 3.3)], (i * n + j) * 3);
    }
  }
  const triangles = [];
  for (let i = 0; i + 1 < n; i += 1) {
    for (let j = 0; j + 1 < n; j += 1) {
      const a = i * n + j;
      triangles.push(a, a + 1, a + n, a + 1, a + n + 1, a + n);
    }
  }
  return { positions, triangles: new Uint32Array(triangles) };
}

test('version and methods come from the library', async () => {
  const pkg = JSON.parse(readFileSync(new URL('../package.json', import.meta.url), 'utf8'));
  assert.equal(await meshdenoise.version(), pkg.version);
  assert.deepEqual(await meshdenoise.methods(), ['gradient-nlm', 'bilateral', 'vertex-nlm', 'taubin', 'laplacian']);
  assert.equal(await meshdenoise.defaultMethod(), 'gradient-nlm');
  assert.deepEqual(await meshdenoise.presets('gradient-nlm'), ['paper']);
});

test('parameters carry the C table: types, defaults, bounds, choices', async () => {
  const taubin = await denoiser.parameters('taubin');
  const byName = Object.fromEntries(taubin.map((p) => [p.name, p]));
  assert.deepEqual(byName.iterations, { name: 'iterations', type: 'int', default: 10, min: 1, max: 10000,
                                         description: 'number of lambda|mu step pairs' });
  assert.deepEqual([byName.lambda.type, byName.lambda.default], ['real', 0.5]);
  assert.equal(byName.weights.type, 'choice');
  assert.deepEqual(byName.weights.choices, ['uniform', 'cotangent']);
  assert.equal(byName.weights.default, 'uniform');
  for (const common of ['strength', 'max_deviation', 'threads']) assert.ok(byName[common], common);
  const shape = (await denoiser.parameters('gradient-nlm')).find((p) => p.name === 'shape');
  assert.deepEqual(shape.choices, ['auto', 'freeform', 'prismatic']);
});

test('a result is a new array of the input type; the inputs are untouched', async () => {
  const { positions, triangles } = grid();
  const before = positions.slice();
  const out64 = await denoiser.denoise(positions, triangles, { method: 'laplacian' });
  assert.ok(out64 instanceof Float64Array);
  assert.notEqual(out64.buffer, positions.buffer);
  assert.deepEqual(positions, before);
  const out32 = await denoiser.denoise(new Float32Array(positions), triangles, { method: 'laplacian' });
  assert.ok(out32 instanceof Float32Array);
  assert.equal(out32.length, positions.length);
  for (let i = 0; i < out32.length; i += 1) assert.ok(Math.abs(out32[i] - out64[i]) < 1e-5);
});

test('bad input fails with the C status and message', async () => {
  const { positions, triangles } = grid();
  const nan = positions.slice();
  nan[7] = NaN;
  await assert.rejects(denoiser.denoise(nan, triangles), (e) =>
    e instanceof InvalidMeshError && e.status === 'MDN_ERROR_INVALID_MESH' && e.code === 2 && /vertex 2/.test(e.message));
  const outOfRange = triangles.slice();
  outOfRange[5] = 400;
  await assert.rejects(denoiser.denoise(positions, outOfRange), (e) =>
    e instanceof InvalidMeshError && /400/.test(e.message));
  await assert.rejects(denoiser.denoise(new Float64Array(0), new Uint32Array(0)), InvalidMeshError);
  const degenerate = new Uint32Array([0, 0, 1]);
  await assert.rejects(denoiser.denoise(positions, degenerate), MeshdenoiseError);
  const argument = (pattern) => (e) => e instanceof InvalidArgumentError && e.status === 'MDN_ERROR_INVALID_ARGUMENT' && e.code === 1 && pattern.test(e.message);
  await assert.rejects(denoiser.denoise(positions.subarray(1), triangles), argument(/multiple of 3/));
  await assert.rejects(denoiser.denoise(Array.from(positions), triangles), argument(/Float32Array or Float64Array/));
  await assert.rejects(denoiser.denoise(positions, triangles, { method: 'median' }), argument(/median/));
  await assert.rejects(denoiser.denoise(positions, triangles, { method: 'taubin', params: { nope: 1 } }), argument(/nope/));
  await assert.rejects(denoiser.denoise(positions, triangles, { method: 'taubin', params: { iterations: -1 } }), argument(/iterations/));
  await assert.rejects(denoiser.denoise(positions, triangles, { method: 'taubin', params: { iterations: 2.5 } }), argument(/integer/));
  await assert.rejects(denoiser.denoise(positions, triangles, { method: 'taubin', params: { weights: 'spline' } }), argument(/spline/));
  await assert.rejects(denoiser.denoise(positions, triangles, { preset: 'fast' }), argument(/fast/));
  await assert.rejects(denoiser.denoise(positions, triangles, { weights: new Float64Array(3) }), argument(/weights|vertices/));
  const weights = new Float64Array(positions.length / 3).fill(1);
  weights[9] = 1.5;
  await assert.rejects(denoiser.denoise(positions, triangles, { weights }), argument(/9/));
  // The worker is still usable after errors.
  assert.ok((await denoiser.denoise(positions, triangles, { method: 'laplacian' })) instanceof Float64Array);
});

test('each error class carries its own C status', () => {
  const cases = [[InvalidArgumentError, 1], [InvalidMeshError, 2], [meshdenoise.OutOfMemoryError, 3],
    [meshdenoise.NumericalError, 4], [CancelledError, 5], [meshdenoise.InternalError, 6]];
  for (const [Type, code] of cases) {
    const error = new Type('why');
    assert.ok(error instanceof MeshdenoiseError && error instanceof Error);
    assert.deepEqual([error.code, error.name, error.message], [code, Type.name, 'why']);
    assert.match(error.status, /^MDN_ERROR_[A-Z_]+$/);
  }
  assert.equal(new CancelledError('x').status, 'MDN_ERROR_CANCELLED');
  assert.equal(new MeshdenoiseError('x').status, 'MDN_ERROR_INTERNAL');
});

test('progress: fractions in [0, 1], non-decreasing, ending at 1, with stage names', async () => {
  const { positions, triangles } = grid(30);
  const reports = [];
  await denoiser.denoise(positions, triangles, { onProgress: (fraction, stage) => reports.push([fraction, stage]) });
  assert.ok(reports.length >= 3);
  for (let i = 1; i < reports.length; i += 1) assert.ok(reports[i][0] >= reports[i - 1][0]);
  assert.equal(reports.at(-1)[0], 1);
  assert.ok(reports.every(([, stage]) => typeof stage === 'string' && stage.length > 0));
});

const cancelling = [['the library stops at its next report', {}], ['the worker is terminated', { terminateOnAbort: true }]];
for (const [how, settings] of cancelling) {
  test(`an abort rejects with CancelledError (${how}); the next run works`, { skip }, async () => {
    const own = new Denoiser(settings);
    try {
      const mesh = noisyShape('torus', 0.2, 5);
      const controller = new AbortController();
      const run = own.denoise(mesh.positions, mesh.triangles, {
        signal: controller.signal, onProgress: (fraction) => { if (fraction > 0.2) controller.abort(); } });
      await assert.rejects(run, (e) => e instanceof CancelledError && e.status === 'MDN_ERROR_CANCELLED' && e.code === 5);
      const before = AbortSignal.abort();
      await assert.rejects(own.denoise(mesh.positions, mesh.triangles, { signal: before }), CancelledError);
      const done = await own.denoise(mesh.positions, mesh.triangles, { method: 'taubin' });
      assert.equal(done.length, mesh.positions.length);
    } finally {
      await own.close();
    }
  });
}

test('requests queue: concurrent calls each get their own result', async () => {
  const { positions, triangles } = grid();
  const [a, b, c] = await Promise.all([
    denoiser.denoise(positions, triangles, { method: 'laplacian' }),
    denoiser.denoise(positions, triangles, { method: 'taubin' }),
    denoiser.denoise(positions, triangles, { method: 'laplacian' }),
  ]);
  assert.deepEqual(a, c);
  assert.notDeepEqual(a, b);
});

test('load(): the library on the calling thread', async () => {
  const library = await meshdenoise.load();
  const { positions, triangles } = grid();
  const reports = [];
  const out = library.denoise(positions, triangles, { method: 'taubin', onProgress: (f) => reports.push(f) });
  assert.deepEqual(out, await denoiser.denoise(positions, triangles, { method: 'taubin' }));
  assert.ok(reports.length > 0);
  assert.throws(() => library.denoise(positions, triangles, { cancelled: () => true }), CancelledError);
  assert.ok(library.meanEdgeLength(positions, triangles) > 1);
});
