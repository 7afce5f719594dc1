// The demo page in a real browser (Debian's Chromium, headless, over the DevTools protocol): it
// loads, denoises the Fandisk with noise in its worker, shows the figures Node.js computes with
// the same package for the same input, cancels, opens a file through its file input, downloads
// the result, shows the deviation colours; the screenshot goes to bench/results/web-demo.png.
// Needs the CGAL meshes (scripts/fetch_data.sh) and the package (scripts/build_wasm.sh).
import assert from 'node:assert/strict';
import { existsSync, mkdtempSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { test } from 'node:test';
import { Denoiser } from 'meshdenoise';
import { addNoise, summary } from '../src/figures.js';
import { readMesh, writeMesh } from '../src/meshio.js';
import { Chromium, startServer } from './chromium.js';

const root = fileURLToPath(new URL('../..', import.meta.url));
const fandiskPath = join(root, '.cache', 'data', 'meshes', 'fandisk.off');
const chromium = process.env.CHROMIUM || '/usr/bin/chromium';
// Skipped without the browser or the mesh, except in CI (CI set), where that is a failure.
const missing = !existsSync(chromium) ? `no browser at ${chromium}` : !existsSync(fandiskPath) ? 'no Fandisk (scripts/fetch_data.sh)' : false;
const skip = process.env.CI ? false : missing;

const FIGURES = { vertices: 'vertices', triangles: 'triangles', noiseBefore: 'noise-before', noiseAfter: 'noise-after',
  deviationP95: 'deviation-p95', deviationMax: 'deviation-max', seconds: 'seconds' };
const state = (...states) => `${JSON.stringify(states)}.includes(document.body.dataset.state) && document.body.dataset.state`;
const shown = `JSON.stringify(Object.fromEntries(Object.entries(${JSON.stringify(FIGURES)}).map(([k, id]) => [k, document.getElementById(id).textContent])))`;

// What the page must show for the Fandisk with 0.2 mean edges of noise and the default method.
async function expectedFigures() {
  const denoiser = new Denoiser();
  try {
    const mesh = readMesh('fandisk.off', readFileSync(fandiskPath));
    const meanEdge = await denoiser.meanEdgeLength(mesh.positions, mesh.triangles);
    const input = addNoise(mesh.positions, 0.2 * meanEdge, 1);
    const output = await denoiser.denoise(input, mesh.triangles, { params: { strength: 0.5 } });
    return summary({ input, output, triangles: mesh.triangles, meanEdge, seconds: 0,
      noiseBefore: await denoiser.estimateNoise(input, mesh.triangles),
      noiseAfter: await denoiser.estimateNoise(output, mesh.triangles) });
  } finally {
    await denoiser.close();
  }
}

test('the demo page denoises the Fandisk in Chromium', { skip, timeout: 300000 }, async () => {
  assert.equal(missing, false);
  const expected = await expectedFigures();
  const server = await startServer();
  const browser = await Chromium.launch({ executable: chromium });
  const downloads = mkdtempSync(join(tmpdir(), 'meshdenoise-downloads-'));
  try {
    await browser.navigate(server.url);
    assert.equal(await browser.waitFor(state('idle', 'error'), { timeout: 30000 }), 'idle', await browser.evaluate("document.getElementById('status').textContent"));
    assert.equal(await browser.evaluate('crossOriginIsolated'), true, 'npm start serves the page cross-origin isolated');
    assert.match(await browser.evaluate("document.getElementById('version').textContent"), /0\.\d+\.\d+/);

    await browser.evaluate("document.getElementById('fandisk').click()");
    assert.equal(await browser.waitFor(state('loaded', 'error')), 'loaded');
    await browser.evaluate("document.getElementById('denoise').click()");
    assert.equal(await browser.waitFor(state('done', 'error')), 'done', await browser.evaluate("document.getElementById('status').textContent"));
    const figures = JSON.parse(await browser.evaluate(shown));
    assert.ok(Number(figures.seconds) > 0, `time shown: ${figures.seconds}`);
    assert.deepEqual({ ...figures, seconds: '-' }, { ...expected, seconds: '-' });
    assert.equal(figures.vertices, '6475');
    assert.ok(Number(figures.noiseAfter) < Number(figures.noiseBefore) / 5, 'the noise went down');
    assert.equal(await browser.evaluate("document.getElementById('progress').value"), 1);

    // Cancel: the run stops, the page says so, and the next run completes.
    await browser.evaluate(`(() => {
      const progress = document.getElementById('progress');
      document.getElementById('denoise').click();
      const poll = setInterval(() => { if (progress.value > 0.1) { clearInterval(poll); document.getElementById('cancel').click(); } }, 1);
    })()`);
    assert.equal(await browser.waitFor(state('cancelled', 'done', 'error')), 'cancelled');

    // A file through the file input (an OBJ written from the Fandisk), denoised and downloaded.
    const mesh = readMesh('fandisk.off', readFileSync(fandiskPath));
    const objPath = join(downloads, 'part.obj');
    writeFileSync(objPath, writeMesh('obj', mesh));
    const { root: documentNode } = await browser.page('DOM.getDocument');
    const { nodeId } = await browser.page('DOM.querySelector', { nodeId: documentNode.nodeId, selector: '#file' });
    await browser.page('DOM.setFileInputFiles', { nodeId, files: [objPath] });
    assert.equal(await browser.waitFor(state('loaded', 'error')), 'loaded');
    await browser.evaluate("document.getElementById('method').value = 'taubin'; document.getElementById('denoise').click()");
    assert.equal(await browser.waitFor(state('done', 'error')), 'done');
    await browser.send('Browser.setDownloadBehavior', { behavior: 'allow', downloadPath: downloads });
    await browser.evaluate("document.getElementById('download').click()");
    const saved = join(downloads, 'part-denoised.obj');
    for (let i = 0; i < 200 && !existsSync(saved); i += 1) await new Promise((resolve) => setTimeout(resolve, 50));
    assert.ok(existsSync(saved), `downloaded: ${readdirSync(downloads).join(', ')}`);
    const result = readMesh('part-denoised.obj', readFileSync(saved));
    assert.equal(result.positions.length, mesh.positions.length);
    assert.deepEqual(result.triangles, mesh.triangles);

    // The Fandisk again with the deviation colours, for the screenshot.
    await browser.evaluate("document.getElementById('fandisk').click()");
    assert.equal(await browser.waitFor(state('loaded', 'error')), 'loaded');
    await browser.evaluate("document.getElementById('method').value = 'gradient-nlm'; document.getElementById('denoise').click()");
    assert.equal(await browser.waitFor(state('done', 'error')), 'done');
    await browser.evaluate("document.getElementById('colour-map').click()");
    assert.match(await browser.evaluate("document.getElementById('legend').textContent"), /blue -[0-9.]+, white 0, red \+[0-9.]+/);
    writeFileSync(join(root, 'bench', 'results', 'web-demo.png'), await browser.screenshot());
    assert.deepEqual(browser.errors, [], 'no errors in the page');
  } finally {
    await browser.close();
    server.close();
    rmSync(downloads, { recursive: true, force: true });
  }
});
