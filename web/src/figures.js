// The demo's numbers, shared by the page and its tests: seeded noise to add to a clean model,
// each vertex's deviation (how far denoising moved it along the input's normal, as the CLI's
// --deviation-map measures it) and the colour scale that shows it.

/** A generator of standard normal numbers from a seed (mulberry32 and Box-Muller): the same
 * sequence in every browser and in Node.js. */
export function gaussian(seed) {
  let state = seed >>> 0;
  const uniform = () => {
    state = (state + 0x6d2b79f5) >>> 0;
    let t = state;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  return () => Math.sqrt(-2 * Math.log(1 - uniform())) * Math.cos(2 * Math.PI * uniform());
}

/** A copy of positions with Gaussian noise of sigma per coordinate. */
export function addNoise(positions, sigma, seed = 1) {
  const next = gaussian(seed);
  return positions.map((value) => value + sigma * next());
}

/** Area-weighted vertex normals (unit length; 0 for an unused vertex). */
export function vertexNormals(positions, triangles) {
  const normals = new Float64Array(positions.length);
  for (let t = 0; t < triangles.length; t += 3) {
    const [a, b, c] = [triangles[t] * 3, triangles[t + 1] * 3, triangles[t + 2] * 3];
    const u = [positions[b] - positions[a], positions[b + 1] - positions[a + 1], positions[b + 2] - positions[a + 2]];
    const v = [positions[c] - positions[a], positions[c + 1] - positions[a + 1], positions[c + 2] - positions[a + 2]];
    const n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    for (const corner of [a, b, c]) for (let k = 0; k < 3; k += 1) normals[corner + k] += n[k];
  }
  for (let i = 0; i < normals.length; i += 3) {
    const length = Math.hypot(normals[i], normals[i + 1], normals[i + 2]);
    if (length > 0) for (let k = 0; k < 3; k += 1) normals[i + k] /= length;
  }
  return normals;
}

/** Per vertex, the signed distance it moved along the input's normal. */
export function deviations(input, output, triangles) {
  const normals = vertexNormals(input, triangles);
  const result = new Float64Array(input.length / 3);
  for (let v = 0; v < result.length; v += 1) {
    let along = 0;
    for (let k = 0; k < 3; k += 1) along += (output[3 * v + k] - input[3 * v + k]) * normals[3 * v + k];
    result[v] = along;
  }
  return result;
}

/** The q-quantile (0..1) of the absolute values. */
export function absoluteQuantile(values, q) {
  const sorted = Float64Array.from(values, Math.abs).sort();
  return sorted.length ? sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))] : 0;
}

/** RGB in [0, 1] per vertex on a symmetric diverging scale: blue inwards, white 0, red
 * outwards, saturated at +-range. */
export function deviationColours(values, range) {
  const colours = new Float32Array(values.length * 3);
  values.forEach((value, v) => {
    const s = range > 0 ? Math.max(-1, Math.min(1, value / range)) : 0;
    const fade = 1 - Math.abs(s);
    colours.set(s >= 0 ? [1, fade, fade] : [fade, fade, 1], 3 * v);
  });
  return colours;
}

/** The figures the page shows for a run, formatted as shown. */
export function summary({ input, output, triangles, meanEdge, noiseBefore, noiseAfter, seconds }) {
  const moved = deviations(input, output, triangles);
  return {
    vertices: String(input.length / 3),
    triangles: String(triangles.length / 3),
    noiseBefore: (noiseBefore / meanEdge).toFixed(4),
    noiseAfter: (noiseAfter / meanEdge).toFixed(4),
    deviationP95: (absoluteQuantile(moved, 0.95) / meanEdge).toFixed(4),
    deviationMax: (absoluteQuantile(moved, 1) / meanEdge).toFixed(4),
    seconds: seconds.toFixed(3),
  };
}
