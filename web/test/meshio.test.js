// The demo's mesh files: each format written and read back, the variants of each format that
// other programs write, and bad files rejected with the line or element named.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { addNoise, deviationColours, deviations, gaussian } from '../src/figures.js';
import { formatOf, readMesh, writeMesh } from '../src/meshio.js';

const encode = (text) => new TextEncoder().encode(text);
const square = { positions: Float64Array.from([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0.1 + 1e-17]), triangles: Uint32Array.from([0, 1, 2, 0, 2, 3]) };

for (const format of ['off', 'obj', 'ply', 'stl']) {
  test(`${format}: written and read back`, () => {
    const back = readMesh(`mesh.${format}`, writeMesh(format, square));
    assert.equal(back.format, format);
    assert.deepEqual(back.triangles, square.triangles);
    if (format === 'stl') {
      assert.deepEqual(back.positions, Float64Array.from(square.positions, Math.fround)); // single precision
    } else {
      assert.deepEqual(back.positions, square.positions); // exact
    }
  });
}

test('polygons become fans; OBJ negative indices and v/vt/vn corners', () => {
  const off = readMesh('q.off', encode('OFF\n# a quad\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n'));
  assert.deepEqual(off.triangles, Uint32Array.from([0, 1, 2, 0, 2, 3]));
  const obj = readMesh('q.obj', encode('v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nf -4/1/1 -3/1/1 -2/1/1 -1/1/1\n'));
  assert.deepEqual(obj.triangles, off.triangles);
  const coff = readMesh('c.off', encode('COFF 3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n'));
  assert.deepEqual(coff.positions, Float64Array.from([0, 0, 0, 1, 0, 0, 0, 1, 0]));
});

test('PLY: ASCII, big-endian binary, extra properties and elements', () => {
  const ascii = readMesh('a.ply', encode('ply\nformat ascii 1.0\ncomment x\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n'
    + 'property uchar red\nelement face 1\nproperty list uchar int vertex_index\nelement edge 1\nproperty int a\nend_header\n'
    + '0 0 0 9\n1 0 0 9\n0 1 0 9\n3 0 1 2\n7\n'));
  assert.deepEqual(ascii.triangles, Uint32Array.from([0, 1, 2]));
  const header = encode('ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n'
    + 'element face 1\nproperty list uchar uint vertex_indices\nend_header\n');
  const body = new DataView(new ArrayBuffer(72 + 13));
  [0, 0, 0, 1, 0, 0, 0, 1, 0.5].forEach((value, i) => body.setFloat64(8 * i, value, false));
  body.setUint8(72, 3);
  [0, 1, 2].forEach((index, k) => body.setUint32(73 + 4 * k, index, false));
  const bytes = new Uint8Array(header.length + 85);
  bytes.set(header);
  bytes.set(new Uint8Array(body.buffer), header.length);
  const big = readMesh('b.ply', bytes);
  assert.deepEqual(big.positions, Float64Array.from([0, 0, 0, 1, 0, 0, 0, 1, 0.5]));
  assert.deepEqual(big.triangles, Uint32Array.from([0, 1, 2]));
});

test('STL: ASCII, and corners merged into shared vertices', () => {
  const facet = (a, b, c) => `facet normal 0 0 1\nouter loop\nvertex ${a}\nvertex ${b}\nvertex ${c}\nendloop\nendfacet\n`;
  const stl = readMesh('s.stl', encode(`solid s\n${facet('0 0 0', '1 0 0', '1 1 0')}${facet('0 0 0', '1 1 0', '0 1 0')}endsolid s\n`));
  assert.equal(stl.positions.length, 12);
  assert.deepEqual(stl.triangles, Uint32Array.from([0, 1, 2, 0, 2, 3]));
});

test('bad files fail with what is wrong', () => {
  assert.throws(() => formatOf('mesh.3ds'), /not an OFF, OBJ, PLY or STL/);
  assert.throws(() => readMesh('x.off', encode('OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n')), /OFF face 0: index 7 but 3 vertices/);
  assert.throws(() => readMesh('x.off', encode('OFF\n3 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n')), /OFF vertex 1/);
  assert.throws(() => readMesh('x.off', encode('OFF\n3 2 0\n0 0 0\n')), /announced/);
  assert.throws(() => readMesh('x.obj', encode('v 0 0 0\nv 1 0 0\nf 1 2\n')), /OBJ line 3: a face with 2 corners/);
  assert.throws(() => readMesh('x.obj', encode('v 0 0 0\n')), /no faces/);
  assert.throws(() => readMesh('x.ply', encode('ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n')), /end_header/);
  assert.throws(() => readMesh('x.ply', encode('ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n0\n')), /ends early/);
});

test('figures: seeded noise is repeatable, deviations are signed along the normal, colours diverge', () => {
  const a = gaussian(7);
  const b = gaussian(7);
  const values = Array.from({ length: 1000 }, a);
  assert.deepEqual(values, Array.from({ length: 1000 }, b));
  const mean = values.reduce((s, v) => s + v, 0) / values.length;
  const sd = Math.sqrt(values.reduce((s, v) => s + (v - mean) ** 2, 0) / values.length);
  assert.ok(Math.abs(mean) < 0.1 && Math.abs(sd - 1) < 0.1, `mean ${mean}, sd ${sd}`);
  assert.notDeepEqual(addNoise(square.positions, 0.1, 1), addNoise(square.positions, 0.1, 2));
  const lifted = square.positions.map((v, i) => (i % 3 === 2 ? v + 0.5 : v));
  const moved = deviations(square.positions, lifted, square.triangles);
  for (const d of moved) assert.ok(Math.abs(Math.abs(d) - 0.5) < 0.01);
  assert.ok(moved[1] > 0); // the square faces +z: lifting moves outwards
  assert.deepEqual(Array.from(deviationColours(Float64Array.from([-1, 0, 2]), 1)), [0, 0, 1, 1, 1, 1, 1, 0, 0]);
});
