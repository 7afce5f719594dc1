// Compiled by scripts/build_wasm.sh with tsc --strict --noEmit: the declarations (index.d.ts)
// describe a typical use, and what they forbid stays forbidden.
import { CancelledError, Denoiser, Library, MeshdenoiseError, denoise, load, parameters } from '../../index.js';
import type { Parameter, StatusName } from '../../index.js';

export async function typical(positions: Float32Array, triangles: Uint32Array): Promise<Float32Array> {
  const controller = new AbortController();
  const out: Float32Array = await denoise(positions, triangles, {
    method: 'taubin', preset: undefined, params: { iterations: 5, weights: 'cotangent' },
    onProgress: (fraction: number, stage: string) => void [fraction, stage], signal: controller.signal,
  });
  const table: Parameter[] = await parameters('gradient-nlm');
  const names: string[] = table.map((p) => p.name);
  void names;
  try {
    await new Denoiser({ terminateOnAbort: true }).denoise(new Float64Array(out), triangles);
  } catch (error) {
    if (error instanceof CancelledError || error instanceof MeshdenoiseError) {
      const status: StatusName = error.status;
      void status;
    }
  }
  const library = await load();
  const same: Float64Array = library.denoise(new Float64Array(9), new Uint32Array(3), { cancelled: () => false });
  void same;
  // @ts-expect-error: a Library comes from load()
  void new Library();
  // @ts-expect-error: triangles are a Uint32Array
  await denoise(positions, [0, 1, 2]);
  // @ts-expect-error: onProgress takes (fraction, stage)
  await denoise(positions, triangles, { onProgress: (fraction: string) => fraction });
  return out;
}
