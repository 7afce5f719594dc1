// Mesh files for the demo page, in the browser and in Node.js (no DOM): OFF, OBJ, PLY (ASCII and
// binary, either byte order) and STL (ASCII and binary) read into positions (Float64Array, xyz)
// and triangles (Uint32Array; polygons split into fans), and written back in the same format.
// STL stores each triangle's corners, so equal corners are merged into one vertex.

/** The format of a file name: "off", "obj", "ply" or "stl". */
export function formatOf(name) {
  const extension = String(name).toLowerCase().split('.').pop();
  if (!['off', 'obj', 'ply', 'stl'].includes(extension)) {
    throw new Error(`${name}: not an OFF, OBJ, PLY or STL file`);
  }
  return extension;
}

/** Reads a mesh file's bytes (an ArrayBuffer or a typed array). */
export function readMesh(name, data) {
  const bytes = data instanceof ArrayBuffer ? new Uint8Array(data) : new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  const format = formatOf(name);
  const mesh = { off: readOff, obj: readObj, ply: readPly, stl: readStl }[format](bytes);
  if (mesh.triangles.length === 0) throw new Error(`${name}: no faces`);
  return { ...mesh, format };
}

/** The bytes of a mesh in a format (PLY: binary, double coordinates, lossless; STL: binary,
 * single precision as the format has it). */
export function writeMesh(format, mesh) {
  return { off: writeOff, obj: writeObj, ply: writePly, stl: writeStl }[format](mesh);
}

// ---- building ----
class Builder {
  constructor() {
    this.positions = [];
    this.triangles = [];
  }
  vertex(x, y, z) {
    this.positions.push(x, y, z);
  }
  polygon(corners, what) {
    if (corners.length < 3) throw new Error(`${what}: a face with ${corners.length} corners`);
    const count = this.positions.length / 3;
    for (const corner of corners) {
      if (!Number.isInteger(corner) || corner < 0 || corner >= count) {
        throw new Error(`${what}: index ${corner} but ${count} vertices`);
      }
    }
    for (let k = 1; k + 1 < corners.length; k += 1) this.triangles.push(corners[0], corners[k], corners[k + 1]);
  }
  mesh() {
    return { positions: Float64Array.from(this.positions), triangles: Uint32Array.from(this.triangles) };
  }
}

const decoder = new TextDecoder();
function lines(bytes) {
  return decoder.decode(bytes).split(/\r?\n/);
}
function number(text, what) {
  const value = Number(text);
  if (text === undefined || text === '' || Number.isNaN(value)) throw new Error(`${what}: "${text}" is not a number`);
  return value;
}

// ---- OFF ----
function readOff(bytes) {
  // Line by line: a vertex line may carry more than x y z (COFF's colours, NOFF's normals).
  const rows = [];
  for (const line of lines(bytes)) {
    const content = line.split('#')[0].trim();
    if (content) rows.push(content.split(/\s+/));
  }
  const first = rows.shift() || [];
  if (!/^[CN]*OFF$/.test(first[0])) throw new Error('OFF: the file does not start with OFF');
  const counts = first.length > 1 ? first.slice(1) : rows.shift() || [];
  const [vertices, faces] = [number(counts[0], 'OFF header'), number(counts[1], 'OFF header')];
  if (rows.length < vertices + faces) throw new Error(`OFF: ${vertices} vertices and ${faces} faces announced, ${rows.length} lines`);
  const builder = new Builder();
  for (let v = 0; v < vertices; v += 1) {
    builder.vertex(...rows[v].slice(0, 3).map((w) => number(w, `OFF vertex ${v}`)));
  }
  for (let f = 0; f < faces; f += 1) {
    const row = rows[vertices + f];
    const count = number(row[0], `OFF face ${f}`);
    builder.polygon(row.slice(1, 1 + count).map(Number), `OFF face ${f}`);
  }
  return builder.mesh();
}
function writeOff({ positions, triangles }) {
  const out = [`OFF\n${positions.length / 3} ${triangles.length / 3} 0`];
  for (let i = 0; i < positions.length; i += 3) out.push(`${positions[i]} ${positions[i + 1]} ${positions[i + 2]}`);
  for (let i = 0; i < triangles.length; i += 3) out.push(`3 ${triangles[i]} ${triangles[i + 1]} ${triangles[i + 2]}`);
  return new TextEncoder().encode(`${out.join('\n')}\n`);
}

// ---- OBJ ----
function readObj(bytes) {
  const builder = new Builder();
  lines(bytes).forEach((line, index) => {
    const words = line.trim().split(/\s+/);
    if (words[0] === 'v') {
      builder.vertex(...words.slice(1, 4).map((w) => number(w, `OBJ line ${index + 1}`)));
    } else if (words[0] === 'f') {
      const count = builder.positions.length / 3;
      const corners = words.slice(1).map((w) => {
        const reference = parseInt(w.split('/')[0], 10);
        return reference < 0 ? count + reference : reference - 1;
      });
      builder.polygon(corners, `OBJ line ${index + 1}`);
    }
  });
  return builder.mesh();
}
function writeObj({ positions, triangles }) {
  const out = [];
  for (let i = 0; i < positions.length; i += 3) out.push(`v ${positions[i]} ${positions[i + 1]} ${positions[i + 2]}`);
  for (let i = 0; i < triangles.length; i += 3) out.push(`f ${triangles[i] + 1} ${triangles[i + 1] + 1} ${triangles[i + 2] + 1}`);
  return new TextEncoder().encode(`${out.join('\n')}\n`);
}

// ---- PLY ----
const PLY_TYPES = {
  char: ['Int8', 1], int8: ['Int8', 1], uchar: ['Uint8', 1], uint8: ['Uint8', 1],
  short: ['Int16', 2], int16: ['Int16', 2], ushort: ['Uint16', 2], uint16: ['Uint16', 2],
  int: ['Int32', 4], int32: ['Int32', 4], uint: ['Uint32', 4], uint32: ['Uint32', 4],
  float: ['Float32', 4], float32: ['Float32', 4], double: ['Float64', 8], float64: ['Float64', 8],
};
function plyType(name) {
  const type = PLY_TYPES[name];
  if (!type) throw new Error(`PLY: unknown property type ${name}`);
  return type;
}
function readPly(bytes) {
  const end = findHeaderEnd(bytes);
  const header = decoder.decode(bytes.subarray(0, end)).split(/\r?\n/);
  if (header[0].trim() !== 'ply') throw new Error('PLY: the file does not start with ply');
  let format = null;
  const elements = [];
  for (const line of header.slice(1)) {
    const words = line.trim().split(/\s+/);
    if (words[0] === 'format') format = words[1];
    else if (words[0] === 'element') elements.push({ name: words[1], count: number(words[2], 'PLY element'), properties: [] });
    else if (words[0] === 'property') {
      const element = elements.at(-1);
      if (!element) throw new Error('PLY: a property before any element');
      element.properties.push(words[1] === 'list'
        ? { name: words[4], list: true, countType: plyType(words[2]), type: plyType(words[3]) }
        : { name: words[2], list: false, type: plyType(words[1]) });
    }
  }
  if (!['ascii', 'binary_little_endian', 'binary_big_endian'].includes(format)) throw new Error(`PLY: format ${format}`);
  const body = bytes.subarray(end);
  const read = format === 'ascii' ? asciiReader(body) : binaryReader(body, format === 'binary_little_endian');
  const builder = new Builder();
  for (const element of elements) {
    for (let i = 0; i < element.count; i += 1) {
      const row = {};
      for (const property of element.properties) {
        if (property.list) {
          const count = read(property.countType);
          row[property.name] = Array.from({ length: count }, () => read(property.type));
        } else {
          row[property.name] = read(property.type);
        }
      }
      if (element.name === 'vertex') builder.vertex(row.x, row.y, row.z);
      else if (element.name === 'face') builder.polygon(row.vertex_indices || row.vertex_index || [], `PLY face ${i}`);
    }
  }
  return builder.mesh();
}
function findHeaderEnd(bytes) {
  const marker = new TextEncoder().encode('end_header');
  for (let i = 0; i + marker.length <= bytes.length; i += 1) {
    let match = true;
    for (let k = 0; k < marker.length && match; k += 1) match = bytes[i + k] === marker[k];
    if (match) {
      let end = i + marker.length;
      if (bytes[end] === 13) end += 1;
      if (bytes[end] === 10) end += 1;
      return end;
    }
  }
  throw new Error('PLY: no end_header');
}
function asciiReader(body) {
  const words = decoder.decode(body).trim().split(/\s+/);
  let at = 0;
  return () => {
    if (at >= words.length) throw new Error('PLY: the file ends early');
    return Number(words[at++]);
  };
}
function binaryReader(body, little) {
  const view = new DataView(body.buffer, body.byteOffset, body.byteLength);
  let at = 0;
  return ([kind, size]) => {
    if (at + size > view.byteLength) throw new Error('PLY: the file ends early');
    const value = view[`get${kind}`](at, little);
    at += size;
    return value;
  };
}
function writePly({ positions, triangles }) {
  const header = new TextEncoder().encode(`ply\nformat binary_little_endian 1.0\nelement vertex ${positions.length / 3}\n`
    + 'property double x\nproperty double y\nproperty double z\n'
    + `element face ${triangles.length / 3}\nproperty list uchar int vertex_indices\nend_header\n`);
  const out = new Uint8Array(header.length + positions.length * 8 + (triangles.length / 3) * 13);
  out.set(header);
  const view = new DataView(out.buffer);
  let at = header.length;
  for (const value of positions) { view.setFloat64(at, value, true); at += 8; }
  for (let i = 0; i < triangles.length; i += 3) {
    view.setUint8(at, 3);
    for (let k = 0; k < 3; k += 1) view.setInt32(at + 1 + 4 * k, triangles[i + k], true);
    at += 13;
  }
  return out;
}

// ---- STL ----
function readStl(bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const binary = bytes.length >= 84 && 84 + 50 * view.getUint32(80, true) === bytes.length;
  const builder = new Builder();
  const index = new Map(); // "x y z" -> vertex
  const corner = (x, y, z) => {
    const key = `${x} ${y} ${z}`;
    if (!index.has(key)) { index.set(key, index.size); builder.vertex(x, y, z); }
    return index.get(key);
  };
  if (binary) {
    const count = view.getUint32(80, true);
    for (let t = 0; t < count; t += 1) {
      const base = 84 + 50 * t + 12;
      const corners = [0, 1, 2].map((k) => corner(view.getFloat32(base + 12 * k, true), view.getFloat32(base + 12 * k + 4, true), view.getFloat32(base + 12 * k + 8, true)));
      builder.polygon(corners, `STL triangle ${t}`);
    }
  } else {
    let corners = [];
    lines(bytes).forEach((line, at) => {
      const words = line.trim().split(/\s+/);
      if (words[0] === 'vertex') corners.push(corner(...words.slice(1, 4).map((w) => number(w, `STL line ${at + 1}`))));
      else if (words[0] === 'endloop') { builder.polygon(corners, `STL line ${at + 1}`); corners = []; }
    });
  }
  return builder.mesh();
}
function writeStl({ positions, triangles }) {
  const count = triangles.length / 3;
  const out = new Uint8Array(84 + 50 * count);
  const view = new DataView(out.buffer);
  out.set(new TextEncoder().encode('meshdenoise demo'));
  view.setUint32(80, count, true);
  for (let t = 0; t < count; t += 1) {
    const p = [0, 1, 2].map((k) => positions.subarray(triangles[3 * t + k] * 3, triangles[3 * t + k] * 3 + 3));
    const u = [0, 1, 2].map((c) => p[1][c] - p[0][c]);
    const v = [0, 1, 2].map((c) => p[2][c] - p[0][c]);
    const n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    const length = Math.hypot(...n) || 1;
    const base = 84 + 50 * t;
    n.forEach((value, c) => view.setFloat32(base + 4 * c, value / length, true));
    p.forEach((point, k) => point.forEach((value, c) => view.setFloat32(base + 12 + 12 * k + 4 * c, value, true)));
  }
  return out;
}
