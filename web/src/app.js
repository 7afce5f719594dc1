// The demo page: a mesh from a file (opened or dropped) or the Fandisk, optional seeded noise,
// denoised by the meshdenoise package in its Web Worker with progress and Cancel, shown beside
// the input, the deviation colour map, the figures and a download of the result.
// document.body.dataset.state tells where the page is (loaded, running, done, cancelled,
// error), for people and for the browser test (web/test/browser.js).
import { CancelledError, Denoiser } from 'meshdenoise';
import { addNoise, absoluteQuantile, deviationColours, deviations, summary } from './figures.js';
import { readMesh, writeMesh } from './meshio.js';
import { SideBySide } from './viewer.js';

const $ = (id) => document.getElementById(id);
const denoiser = new Denoiser();
const viewer = new SideBySide($('input-view'), $('result-view'));
let source = null; // {name, format, positions, triangles} as read
let current = null; // {input, meanEdge, noiseBefore} with the chosen noise
let result = null; // {positions, colours, range}
let controller = null;

function setState(state, message) {
  document.body.dataset.state = state;
  if (message !== undefined) $('status').textContent = message;
  const running = state === 'running';
  $('denoise').disabled = running || !current;
  $('cancel').disabled = !running;
  $('download').disabled = running || !result;
}

function showFigures(figures) {
  for (const [key, id] of [['vertices', 'vertices'], ['triangles', 'triangles'], ['noiseBefore', 'noise-before'],
    ['noiseAfter', 'noise-after'], ['deviationP95', 'deviation-p95'], ['deviationMax', 'deviation-max'], ['seconds', 'seconds']]) {
    $(id).textContent = figures[key] ?? '-';
  }
}

// The input as denoised: the model with the noise chosen (seed 1, sigma in mean edges).
async function prepare() {
  if (!source) return;
  const level = Number($('noise').value);
  const meanEdge = await denoiser.meanEdgeLength(source.positions, source.triangles);
  const input = level > 0 ? addNoise(source.positions, level * meanEdge, 1) : source.positions;
  const noiseBefore = await denoiser.estimateNoise(input, source.triangles);
  current = { input, meanEdge, noiseBefore };
  result = null;
  viewer.setMeshes(input, input, source.triangles);
  showFigures({ vertices: String(input.length / 3), triangles: String(source.triangles.length / 3),
                noiseBefore: (noiseBefore / meanEdge).toFixed(4) });
  $('legend').textContent = '';
  setState('loaded', `${source.name}: ${input.length / 3} vertices, ${source.triangles.length / 3} triangles`);
}

async function open(name, bytes) {
  try {
    source = { name, ...readMesh(name, bytes) };
    await prepare();
  } catch (error) {
    setState('error', error.message);
  }
}

async function run() {
  controller = new AbortController();
  setState('running', `denoising with ${$('method').value}...`);
  $('progress').value = 0;
  const started = performance.now();
  try {
    const positions = await denoiser.denoise(current.input, source.triangles, {
      method: $('method').value,
      params: { strength: Number($('strength').value) },
      signal: controller.signal,
      onProgress: (fraction, stage) => { $('progress').value = fraction; $('stage').textContent = stage; },
    });
    const seconds = (performance.now() - started) / 1000;
    const noiseAfter = await denoiser.estimateNoise(positions, source.triangles);
    const moved = deviations(current.input, positions, source.triangles);
    const range = absoluteQuantile(moved, 0.99);
    result = { positions, colours: deviationColours(moved, range), range };
    viewer.setResult(positions, source.triangles, $('colour-map').checked ? result.colours : null);
    showLegend();
    showFigures(summary({ input: current.input, output: positions, triangles: source.triangles,
                          meanEdge: current.meanEdge, noiseBefore: current.noiseBefore, noiseAfter, seconds }));
    setState('done', `denoised in ${seconds.toFixed(3)} s`);
  } catch (error) {
    if (error instanceof CancelledError) setState('cancelled', 'cancelled');
    else setState('error', `${error.status || error.name}: ${error.message}`);
  } finally {
    $('stage').textContent = '';
  }
}

function showLegend() {
  $('legend').textContent = result && $('colour-map').checked
    ? `mean edges: blue -${(result.range / current.meanEdge).toFixed(3)}, white 0, red +${(result.range / current.meanEdge).toFixed(3)}` : '';
}

function download() {
  const format = source.format;
  const bytes = writeMesh(format, { positions: result.positions, triangles: source.triangles });
  const link = document.createElement('a');
  link.href = URL.createObjectURL(new Blob([bytes], { type: 'application/octet-stream' }));
  link.download = source.name.replace(/(\.[^.]+)?$/, `-denoised.${format}`);
  link.click();
  setTimeout(() => URL.revokeObjectURL(link.href), 1000);
}

async function start() {
  $('version').textContent = `library ${await denoiser.version()}`;
  for (const method of await denoiser.methods()) $('method').add(new Option(method, method));
  $('method').value = await denoiser.defaultMethod();
  $('file').addEventListener('change', async () => {
    const file = $('file').files[0];
    if (file) await open(file.name, await file.arrayBuffer());
  });
  $('fandisk').addEventListener('click', async () => {
    setState('loading', 'loading the Fandisk...');
    $('file').value = '';
    const response = await fetch('meshes/fandisk.off');
    if (!response.ok) { setState('error', 'meshes/fandisk.off is not served here (npm start serves it after scripts/fetch_data.sh)'); return; }
    await open('fandisk.off', await response.arrayBuffer());
  });
  $('noise').addEventListener('change', prepare);
  $('strength').addEventListener('input', () => { $('strength-value').textContent = $('strength').value; });
  $('denoise').addEventListener('click', run);
  $('cancel').addEventListener('click', () => controller && controller.abort());
  $('download').addEventListener('click', download);
  $('colour-map').addEventListener('change', () => {
    if (result) viewer.setResultColours($('colour-map').checked ? result.colours : null);
    showLegend();
  });
  document.addEventListener('dragover', (event) => { event.preventDefault(); document.body.classList.add('dragging'); });
  document.addEventListener('dragleave', () => document.body.classList.remove('dragging'));
  document.addEventListener('drop', async (event) => {
    event.preventDefault();
    document.body.classList.remove('dragging');
    const file = event.dataTransfer.files[0];
    if (file) await open(file.name, await file.arrayBuffer());
  });
  setState('idle');
}

start().catch((error) => setState('error', error.message));
