// Memory is freed: the module's heap in use returns to the same count after every run, over 100
// runs, failed and cancelled ones included (the C handles, the copies of the inputs, the results).
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { Denoiser, load } from '../src/index.js';

function bumpyGrid(n) {
  const positions = new Float64Array(n * n * 3);
  for (let i = 0; i < n; i += 1) {
    for (let j = 0; j < n; j += 1) positions.set([i, j, 0.2 * Math.sin(i * 5.3 + j * 2.9)], (i * n + j) * 3);
  }
  const triangles = [];
  for (let i = 0; i + 1 < n; i += 1) {
    for (let j = 0; j + 1 < n; j += 1) triangles.push(i * n + j, i * n + j + 1, (i + 1) * n + j, i * n + j + 1, (i + 1) * n + j + 1, (i + 1) * n + j);
  }
  return { positions, triangles: new Uint32Array(triangles) };
}

test('no heap growth over 100 runs on the calling thread', async () => {
  const library = await load();
  const { positions, triangles } = bumpyGrid(24);
  const methods = library.methods();
  const bad = positions.slice();
  bad[0] = Infinity;
  const run = (i) => {
    const method = methods[i % methods.length];
    library.denoise(positions, triangles, { method });
    assert.throws(() => library.denoise(bad, triangles, { method }));
    assert.throws(() => library.denoise(positions, triangles, { method, params: { nope: 1 } }));
    assert.throws(() => library.denoise(positions, triangles, { method, cancelled: () => true }));
    library.estimateNoise(positions, triangles);
    library.parameters(method);
  };
  for (let i = 0; i < methods.length; i += 1) run(i); // the first runs may keep caches
  const settled = library.heapInUse();
  for (let i = 0; i < 100; i += 1) {
    run(i);
    assert.equal(library.heapInUse(), settled, `run ${i}`);
  }
});

test('no heap growth in the worker over 100 runs', async () => {
  const denoiser = new Denoiser();
  try {
    const { positions, triangles } = bumpyGrid(16);
    await denoiser.denoise(positions, triangles);
    const settled = await denoiser.heapInUse();
    for (let i = 0; i < 100; i += 1) await denoiser.denoise(positions, triangles);
    assert.equal(await denoiser.heapInUse(), settled);
  } finally {
    await denoiser.close();
  }
});
