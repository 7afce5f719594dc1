// The worker the package's async functions run in (a Web Worker, or a Node.js worker thread): one
// library instance, one request at a time. Requests: {id, op, args, cancel} where op names a
// Library method; progress goes back as {id, progress: [fraction, stage]}, the end as
// {id, result} or {id, error: {status, message}}. cancel, when given, is an Int32Array on a
// SharedArrayBuffer that the caller sets to 1 to stop a denoise at its next progress report.
import { load } from './library.js';

const OPERATIONS = new Set(['version', 'isa', 'methods', 'defaultMethod', 'parameters', 'presets',
  'estimateNoise', 'meanEdgeLength', 'denoise', 'heapInUse']);

async function channel() {
  if (typeof self !== 'undefined' && typeof self.postMessage === 'function') {
    return { post: (message, transfer) => self.postMessage(message, transfer),
             listen: (handler) => { self.onmessage = (event) => handler(event.data); } };
  }
  const { parentPort } = await import('node:worker_threads');
  return { post: (message, transfer) => parentPort.postMessage(message, transfer),
           listen: (handler) => parentPort.on('message', handler) };
}

const port = await channel();
const ready = load();

port.listen(async ({ id, op, args, cancel }) => {
  try {
    if (!OPERATIONS.has(op)) throw new Error(`meshdenoise worker: unknown operation ${op}`);
    const library = await ready;
    if (op === 'denoise') {
      const [positions, triangles, options] = args;
      let last = { fraction: -1, stage: null }; // reports thinned to 0.5% steps and new stages
      const result = library.denoise(positions, triangles, {
        ...options,
        onProgress: (fraction, stage) => {
          if (stage === last.stage && fraction - last.fraction < 0.005 && fraction < 1) return;
          last = { fraction, stage };
          port.post({ id, progress: [fraction, stage] });
        },
        cancelled: cancel ? () => Atomics.load(cancel, 0) !== 0 : undefined,
      });
      port.post({ id, result }, [result.buffer]);
    } else {
      port.post({ id, result: library[op](...args) });
    }
  } catch (error) {
    port.post({ id, error: { status: error.status || 'MDN_ERROR_INTERNAL', message: String(error.message || error) } });
  }
});
port.post({ ready: true });
