// The WebAssembly build gives the native library's results: every method, presets, parameters,
// weights and the noise estimate, within 1e-6 of the bounding box's diagonal (the native run on
// one thread with the baseline kernels; libm and rounding may differ in the last bits).
import assert from 'node:assert/strict';
import { after, test } from 'node:test';
import { Denoiser } from '../src/index.js';
import { cli, diagonal, largestDistance, nativeDenoise, noisyShape } from './helpers.js';

const skip = cli ? false : 'MESHDENOISE_CLI (the native CLI) is not set';
const denoiser = new Denoiser();
after(() => denoiser.close());

const CASES = [
  ['box', 'gradient-nlm', {}],
  ['sphere', 'gradient-nlm', {}],
  ['torus', 'gradient-nlm', { shape: 'prismatic' }],
  ['box', 'gradient-nlm', { strength: 0.8 }],
  ['sphere', 'bilateral', {}],
  ['torus', 'vertex-nlm', {}],
  ['box', 'taubin', { iterations: 7, weights: 'cotangent' }],
  ['uvsphere', 'laplacian', {}],
];

for (const [shape, method, params] of CASES) {
  test(`${method} ${JSON.stringify(params)} on a noisy ${shape} equals the native library`, { skip }, async () => {
    const mesh = noisyShape(shape);
    const native = nativeDenoise(mesh, method, params);
    const wasm = await denoiser.denoise(mesh.positions, mesh.triangles, { method, params: { ...params, threads: 1 } });
    const tolerance = 1e-6 * diagonal(mesh.positions);
    assert.ok(largestDistance(mesh.positions, wasm) > 100 * tolerance, 'the method moved the vertices');
    const distance = largestDistance(native.positions, wasm);
    assert.ok(distance <= tolerance, `largest distance ${distance} > ${tolerance}`);
  });
}

test('the paper preset equals the native library', { skip }, async () => {
  const mesh = noisyShape('box', 0.3, 4);
  const native = nativeDenoise(mesh, 'gradient-nlm', { preset: 'paper' });
  const wasm = await denoiser.denoise(mesh.positions, mesh.triangles, { method: 'gradient-nlm', preset: 'paper' });
  assert.ok(largestDistance(native.positions, wasm) <= 1e-6 * diagonal(mesh.positions));
});

test('the noise estimate equals the native one', { skip }, async () => {
  const mesh = noisyShape('torus', 0.25, 2);
  const native = Number(nativeDenoise(mesh, 'laplacian').fields.noise_sigma);
  const wasm = await denoiser.estimateNoise(mesh.positions, mesh.triangles);
  assert.ok(Math.abs(wasm - native) <= 1e-5 * native, `${wasm} against ${native}`); // printed to 6 digits
});

test('vertex weights: 0 holds a vertex bit-exactly, all ones equal none', { skip }, async () => {
  const mesh = noisyShape('sphere', 0.2, 3);
  const count = mesh.positions.length / 3;
  const held = new Float64Array(count).fill(1);
  for (let v = 0; v < count; v += 7) held[v] = 0;
  const free = await denoiser.denoise(mesh.positions, mesh.triangles, { method: 'taubin' });
  const ones = await denoiser.denoise(mesh.positions, mesh.triangles, { method: 'taubin', weights: new Float64Array(count).fill(1) });
  const weighted = await denoiser.denoise(mesh.positions, mesh.triangles, { method: 'taubin', weights: held });
  assert.deepEqual(ones, free);
  for (let v = 0; v < count; v += 7) {
    assert.deepEqual(weighted.subarray(v * 3, v * 3 + 3), mesh.positions.subarray(v * 3, v * 3 + 3));
  }
  assert.notDeepEqual(weighted.subarray(3, 6), mesh.positions.subarray(3, 6));
});
