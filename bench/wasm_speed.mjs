// The WebAssembly build's size and speed against the native library, on one thread:
// the Fandisk with 0.2 mean edges of Gaussian noise (seed 1, web/src/figures.js), each method
// with its defaults, denoised by the native CLI (library time, `seconds`, with the best kernels
// and with MDN_ISA=baseline), by the package in Node.js (load(): the calling thread) and by the
// package in headless Chromium (the same, in the page's main thread); mdn_denoise alone in each.
// The best of --repeat runs.
// Writes a Markdown table to stdout (bench/results/wasm.md holds one).
// Usage: node bench/wasm_speed.mjs [--repeat N] [--cli PATH] [--methods a,b]
//   after scripts/build.sh, scripts/build_wasm.sh and scripts/fetch_data.sh.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir, cpus } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { gzipSync } from 'node:zlib';

const root = fileURLToPath(new URL('..', import.meta.url));
const args = process.argv.slice(2);
const option = (name, fallback) => (args.includes(name) ? args[args.indexOf(name) + 1] : fallback);
const repeat = Number(option('--repeat', '5'));
const cli = option('--cli', join(root, 'build', 'src', 'tools', 'meshdenoise'));
const methods = option('--methods', 'gradient-nlm,bilateral,vertex-nlm,taubin,laplacian').split(',');
const packageDir = join(root, 'build-wasm', 'package');
const fandisk = join(root, '.cache', 'data', 'meshes', 'fandisk.off');
for (const [what, path] of [['the CLI', cli], ['the package', packageDir], ['the Fandisk', fandisk]]) {
  if (!existsSync(path)) throw new Error(`no ${what} at ${path}`);
}

const { load } = await import(join(packageDir, 'src', 'index.js'));
const { addNoise } = await import(join(root, 'web', 'src', 'figures.js'));
const { readMesh, writeMesh } = await import(join(root, 'web', 'src', 'meshio.js'));
const { Chromium, startServer } = await import(join(root, 'web', 'test', 'chromium.js'));

const library = await load();
const clean = readMesh('fandisk.off', readFileSync(fandisk));
const meanEdge = library.meanEdgeLength(clean.positions, clean.triangles);
const noisy = { positions: addNoise(clean.positions, 0.2 * meanEdge, 1), triangles: clean.triangles };
const folder = mkdtempSync(join(tmpdir(), 'meshdenoise-wasm-speed-'));
const input = join(folder, 'noisy.off');
writeFileSync(input, writeMesh('off', noisy));

function native(method, isa) {
  const times = [];
  for (let i = 0; i < repeat; i += 1) {
    const env = { ...process.env };
    if (isa) env.MDN_ISA = isa;
    const tsv = execFileSync(cli, [input, '--method', method, '--threads', '1', '--tsv', '-q'], { env, encoding: 'utf8' });
    times.push(Number(/(?:^|\t)seconds=([0-9.]+)/.exec(tsv)[1]));
  }
  return Math.min(...times);
}

// The best time of mdn_denoise alone (as the CLI's `seconds`: no copies, no mesh creation), each
// run on a fresh mesh. Runs in Node.js and, by its source text, in the page.
function timeDenoise(library, positions, triangles, method, runs) {
  const times = [];
  for (let i = 0; i < runs; i += 1) {
    library.withParams(method, (params) => library.withMesh(positions, triangles, (mesh) => {
      const start = performance.now();
      library.check(library.m._mdn_denoise(mesh, params, 0, 0));
      times.push((performance.now() - start) / 1000);
    }));
  }
  return Math.min(...times);
}

async function chromium() {
  const server = await startServer();
  const browser = await Chromium.launch();
  try {
    await browser.navigate(server.url);
    await browser.waitFor("document.body.dataset.state === 'idle'", { timeout: 30000 });
    const version = await browser.evaluate('navigator.userAgent.match(/Chrome\\/[0-9.]+/)[0]');
    const results = {};
    for (const method of methods) {
      results[method] = await browser.evaluate(`(async () => {
        const { load } = await import('meshdenoise');
        const { addNoise } = await import('./src/figures.js');
        const { readMesh } = await import('./src/meshio.js');
        const library = globalThis.benchLibrary || (globalThis.benchLibrary = await load());
        const clean = readMesh('fandisk.off', await (await fetch('meshes/fandisk.off')).arrayBuffer());
        const positions = addNoise(clean.positions, 0.2 * library.meanEdgeLength(clean.positions, clean.triangles), 1);
        return (${timeDenoise.toString()})(library, positions, clean.triangles, ${JSON.stringify(method)}, ${repeat});
      })()`);
    }
    return { version, results };
  } finally {
    await browser.close();
    server.close();
  }
}

try {
  const wasm = readFileSync(join(packageDir, 'src', 'wasm', 'meshdenoise.wasm'));
  const glue = statSync(join(packageDir, 'src', 'wasm', 'meshdenoise.mjs')).size;
  const browser = await chromium();
  const commit = execFileSync('git', ['-C', root, 'rev-parse', '--short', 'HEAD'], { encoding: 'utf8' }).trim();
  const kernels = execFileSync(cli, ['--version'], { encoding: 'utf8' }).split('\n')[1] || '';
  console.log(`# WebAssembly: size and speed\n`);
  console.log(`Measured at commit ${commit} on ${cpus()[0].model} (${cpus().length} cores), one thread everywhere, `
    + `Node.js ${process.version}, ${browser.version} headless (\`node bench/wasm_speed.mjs --repeat ${repeat}\`).\n`);
  console.log(`- meshdenoise.wasm: ${wasm.length} bytes, ${gzipSync(wasm, { level: 9 }).length} gzipped; `
    + `the JavaScript of the module ${glue} bytes.`);
  console.log(`- Input: the Fandisk (${noisy.positions.length / 3} vertices) with 0.2 mean edges of Gaussian noise; `
    + `each figure the best of ${repeat} runs of mdn_denoise, in milliseconds (native: the CLI's \`seconds\`, printed to 0.1 ms).\n`);
  console.log(`| method | native (${kernels.replace('kernels ', '')}) | native (baseline) | Node.js | Chromium | Node.js / native | Chromium / native |`);
  console.log('|---|---|---|---|---|---|---|');
  for (const method of methods) {
    const inNode = timeDenoise(library, noisy.positions, noisy.triangles, method, repeat);
    const [fast, baseline, inChromium] = [native(method), native(method, 'baseline'), browser.results[method]];
    const ms = (seconds) => (seconds * 1000).toPrecision(3);
    console.log(`| ${method} | ${ms(fast)} | ${ms(baseline)} | ${ms(inNode)} | ${ms(inChromium)} | `
      + `${(inNode / fast).toFixed(2)}x | ${(inChromium / fast).toFixed(2)}x |`);
  }
} finally {
  rmSync(folder, { recursive: true, force: true });
}
