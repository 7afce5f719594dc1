import { denoise, CancelledError } from 'meshdenoise';

// An octahedron whose top vertex sticks out: a tiny noisy mesh.
const positions = new Float64Array([1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1.4, 0, 0, -1]);
const triangles = new Uint32Array([0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5]);
// In a worker: the calling thread stays free. A new array comes back; positions is unchanged.
const smooth = await denoise(positions, triangles, {
  method: 'taubin',
  params: { iterations: 5, weights: 'cotangent' }, // the C API's names
  onProgress: (fraction, stage) => console.log(`${stage} ${Math.round(100 * fraction)}%`),
});
console.log(`top vertex now at z = ${smooth[14].toFixed(3)}`);
// Cancel with an AbortSignal: the promise rejects with CancelledError.
const controller = new AbortController();
controller.abort();
try {
  await denoise(positions, triangles, { signal: controller.signal });
} catch (error) {
  if (!(error instanceof CancelledError)) throw error;
  console.log(`${error.status}: ${error.message}`);
}
