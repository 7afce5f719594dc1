// Shared by the tests: meshes made by the native CLI (its --generate shapes with its noise), an
// OFF reader, and the native library's results for comparison.
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

/** The native CLI (scripts/build_wasm.sh sets MESHDENOISE_CLI), or null. */
export const cli = process.env.MESHDENOISE_CLI || null;

/** positions (Float64Array) and triangles (Uint32Array) of an OFF file's text. */
export function parseOff(text) {
  const words = text.split(/\s+/).filter((w) => w.length > 0 && !w.startsWith('#'));
  if (words[0] !== 'OFF') throw new Error('not an OFF file');
  const [vertices, faces] = [Number(words[1]), Number(words[2])];
  const positions = new Float64Array(vertices * 3);
  let at = 4;
  for (let i = 0; i < positions.length; i += 1) positions[i] = Number(words[at++]);
  const triangles = new Uint32Array(faces * 3);
  for (let f = 0; f < faces; f += 1) {
    if (words[at++] !== '3') throw new Error(`face ${f} is not a triangle`);
    for (let k = 0; k < 3; k += 1) triangles[f * 3 + k] = Number(words[at++]);
  }
  return { positions, triangles };
}

/** The length of the bounding box's diagonal. */
export function diagonal(positions) {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < positions.length; i += 3) {
    for (let k = 0; k < 3; k += 1) {
      lo[k] = Math.min(lo[k], positions[i + k]);
      hi[k] = Math.max(hi[k], positions[i + k]);
    }
  }
  return Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
}

/** The largest distance between corresponding vertices. */
export function largestDistance(a, b) {
  let worst = 0;
  for (let i = 0; i < a.length; i += 3) {
    worst = Math.max(worst, Math.hypot(a[i] - b[i], a[i + 1] - b[i + 1], a[i + 2] - b[i + 2]));
  }
  return worst;
}

// Runs the CLI in a temporary folder with the baseline kernels on one thread (the wasm's
// configuration); returns the files it wrote, read back, and its --tsv summary.
function runCli(args, outputs) {
  const folder = mkdtempSync(join(tmpdir(), 'meshdenoise-js-'));
  try {
    const paths = outputs.map((name) => join(folder, name));
    const summary = execFileSync(cli, [...args(paths), '--threads', '1', '--tsv', '-q'],
      { env: { ...process.env, MDN_ISA: 'baseline' }, encoding: 'utf8' });
    const fields = Object.fromEntries(summary.trim().split('\t').map((kv) => kv.split('=')));
    return { meshes: paths.map((path) => parseOff(readFileSync(path, 'utf8'))), fields };
  } finally {
    rmSync(folder, { recursive: true, force: true });
  }
}

/** A noisy mesh made by the CLI: shape box, sphere, torus or uvsphere, Gaussian noise of level
 * mean edges, the given seed. */
export function noisyShape(shape, level = 0.2, seed = 1) {
  return runCli(([noisy, out]) => ['--generate', shape, '--add-noise', String(level), '--seed',
    String(seed), '--noisy-output', noisy, '-o', out, '--method', 'taubin'], ['noisy.off', 'out.off']).meshes[0];
}

/** The native library's result for the mesh (written to OFF and denoised by the CLI) with the
 * method and parameters ({name: value}), and the CLI's summary fields. */
export function nativeDenoise(mesh, method, params = {}) {
  const folder = mkdtempSync(join(tmpdir(), 'meshdenoise-js-in-'));
  try {
    const input = join(folder, 'in.off');
    const lines = [`OFF\n${mesh.positions.length / 3} ${mesh.triangles.length / 3} 0`];
    for (let i = 0; i < mesh.positions.length; i += 3) {
      lines.push(`${mesh.positions[i]} ${mesh.positions[i + 1]} ${mesh.positions[i + 2]}`);
    }
    for (let i = 0; i < mesh.triangles.length; i += 3) {
      lines.push(`3 ${mesh.triangles[i]} ${mesh.triangles[i + 1]} ${mesh.triangles[i + 2]}`);
    }
    writeFileSync(input, `${lines.join('\n')}\n`); // JavaScript prints numbers round-trip exact
    const flags = Object.entries(params).flatMap(([name, value]) => [`--${name}`, String(value)]);
    const { meshes, fields } = runCli(([out]) => [input, '-o', out, '--method', method, ...flags], ['out.off']);
    return { positions: meshes[0].positions, fields };
  } finally {
    rmSync(folder, { recursive: true, force: true });
  }
}
