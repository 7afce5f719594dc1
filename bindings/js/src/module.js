// Loads the WebAssembly module: the .wasm bytes are read by this loader (a file in Node.js, a
// fetch in a browser or worker) and handed to emscripten's factory, whose own loading code does
// not run under Node.js's ES modules.
import createMeshdenoiseModule from './wasm/meshdenoise.mjs';

const wasmUrl = new URL('./wasm/meshdenoise.wasm', import.meta.url);

async function wasmBytes() {
  if (wasmUrl.protocol === 'file:') {
    const { readFile } = await import('node:fs/promises');
    return readFile(wasmUrl);
  }
  const response = await fetch(wasmUrl);
  if (!response.ok) throw new Error(`meshdenoise: cannot load ${wasmUrl}: HTTP ${response.status}`);
  return new Uint8Array(await response.arrayBuffer());
}

/** A new instance of the emscripten module (its own memory). */
export async function instantiate() {
  return createMeshdenoiseModule({ wasmBinary: await wasmBytes() });
}
