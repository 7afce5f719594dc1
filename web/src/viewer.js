// Two WebGL2 views of a mesh side by side (input and result) with one camera: drag to rotate,
// wheel to zoom. Faces are shaded flat (the screen-space derivatives give each face's normal),
// so sharp features and noise show as they are; a view may carry per-vertex colours.

const VERTEX_SHADER = `#version 300 es
in vec3 position;
in vec3 colour;
uniform mat4 view;
uniform mat4 projection;
out vec3 eyePosition;
out vec3 vertexColour;
void main() {
  vec4 eye = view * vec4(position, 1.0);
  eyePosition = eye.xyz;
  vertexColour = colour;
  gl_Position = projection * eye;
}`;
const FRAGMENT_SHADER = `#version 300 es
precision highp float;
in vec3 eyePosition;
in vec3 vertexColour;
out vec4 fragment;
void main() {
  vec3 normal = normalize(cross(dFdx(eyePosition), dFdy(eyePosition)));
  float light = 0.25 + 0.75 * abs(normal.z);
  fragment = vec4(vertexColour * light, 1.0);
}`;

function compile(gl, type, source) {
  const shader = gl.createShader(type);
  gl.shaderSource(shader, source);
  gl.compileShader(shader);
  if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(shader));
  return shader;
}

function multiply(a, b) {
  const out = new Float32Array(16);
  for (let c = 0; c < 4; c += 1) {
    for (let r = 0; r < 4; r += 1) {
      let sum = 0;
      for (let k = 0; k < 4; k += 1) sum += a[k * 4 + r] * b[c * 4 + k];
      out[c * 4 + r] = sum;
    }
  }
  return out;
}

class View {
  constructor(canvas) {
    const gl = canvas.getContext('webgl2', { antialias: true, preserveDrawingBuffer: true });
    if (!gl) throw new Error('this browser has no WebGL2');
    this.canvas = canvas;
    this.gl = gl;
    const program = gl.createProgram();
    gl.attachShader(program, compile(gl, gl.VERTEX_SHADER, VERTEX_SHADER));
    gl.attachShader(program, compile(gl, gl.FRAGMENT_SHADER, FRAGMENT_SHADER));
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(program));
    this.program = program;
    this.buffers = { position: gl.createBuffer(), colour: gl.createBuffer(), index: gl.createBuffer() };
    this.count = 0;
  }
  setMesh(positions, triangles, colours) {
    const { gl } = this;
    gl.bindBuffer(gl.ARRAY_BUFFER, this.buffers.position);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(positions), gl.STATIC_DRAW);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, this.buffers.index);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, triangles, gl.STATIC_DRAW);
    this.count = triangles.length;
    this.setColours(colours, positions.length / 3);
  }
  setColours(colours, vertices = this.vertices) {
    const { gl } = this;
    this.vertices = vertices;
    const rgb = colours || new Float32Array(vertices * 3).fill(0.78);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.buffers.colour);
    gl.bufferData(gl.ARRAY_BUFFER, rgb, gl.STATIC_DRAW);
  }
  draw(viewMatrix, projection) {
    const { gl, canvas } = this;
    const scale = globalThis.devicePixelRatio || 1;
    const [width, height] = [Math.round(canvas.clientWidth * scale), Math.round(canvas.clientHeight * scale)];
    if (canvas.width !== width || canvas.height !== height) [canvas.width, canvas.height] = [width, height];
    gl.viewport(0, 0, canvas.width, canvas.height);
    gl.clearColor(0.13, 0.14, 0.16, 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    if (!this.count) return;
    gl.enable(gl.DEPTH_TEST);
    gl.useProgram(this.program);
    for (const [name, buffer] of [['position', this.buffers.position], ['colour', this.buffers.colour]]) {
      const location = gl.getAttribLocation(this.program, name);
      gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
      gl.enableVertexAttribArray(location);
      gl.vertexAttribPointer(location, 3, gl.FLOAT, false, 0, 0);
    }
    gl.uniformMatrix4fv(gl.getUniformLocation(this.program, 'view'), false, viewMatrix);
    gl.uniformMatrix4fv(gl.getUniformLocation(this.program, 'projection'), false, projection(canvas.width / canvas.height));
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, this.buffers.index);
    gl.drawElements(gl.TRIANGLES, this.count, gl.UNSIGNED_INT, 0);
  }
}

/** Input and result views with a shared camera. */
export class SideBySide {
  constructor(inputCanvas, resultCanvas) {
    this.views = [new View(inputCanvas), new View(resultCanvas)];
    this.yaw = 0.6;
    this.pitch = 0.4;
    this.distance = 2.4;
    this.centre = [0, 0, 0];
    this.radius = 1;
    for (const view of this.views) this.listen(view.canvas);
  }
  listen(canvas) {
    let last = null;
    canvas.addEventListener('pointerdown', (event) => { last = [event.clientX, event.clientY]; canvas.setPointerCapture(event.pointerId); });
    canvas.addEventListener('pointerup', () => { last = null; });
    canvas.addEventListener('pointermove', (event) => {
      if (!last) return;
      this.yaw += (event.clientX - last[0]) * 0.01;
      this.pitch = Math.max(-1.5, Math.min(1.5, this.pitch + (event.clientY - last[1]) * 0.01));
      last = [event.clientX, event.clientY];
      this.draw();
    });
    canvas.addEventListener('wheel', (event) => {
      event.preventDefault();
      this.distance = Math.max(0.5, Math.min(20, this.distance * Math.exp(event.deltaY * 0.001)));
      this.draw();
    }, { passive: false });
  }
  /** Shows a mesh in both views (the camera fitted to it). */
  setMeshes(input, result, triangles) {
    const lo = [Infinity, Infinity, Infinity];
    const hi = [-Infinity, -Infinity, -Infinity];
    for (let i = 0; i < input.length; i += 3) {
      for (let k = 0; k < 3; k += 1) { lo[k] = Math.min(lo[k], input[i + k]); hi[k] = Math.max(hi[k], input[i + k]); }
    }
    this.centre = lo.map((value, k) => (value + hi[k]) / 2);
    this.radius = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2 || 1;
    this.views[0].setMesh(input, triangles);
    this.views[1].setMesh(result, triangles);
    this.draw();
  }
  setResult(result, triangles, colours) {
    this.views[1].setMesh(result, triangles, colours);
    this.draw();
  }
  setResultColours(colours) {
    this.views[1].setColours(colours);
    this.draw();
  }
  draw() {
    const [cy, sy, cp, sp] = [Math.cos(this.yaw), Math.sin(this.yaw), Math.cos(this.pitch), Math.sin(this.pitch)];
    const rotation = multiply(
      new Float32Array([1, 0, 0, 0, 0, cp, sp, 0, 0, -sp, cp, 0, 0, 0, 0, 1]),
      new Float32Array([cy, 0, -sy, 0, 0, 1, 0, 0, sy, 0, cy, 0, 0, 0, 0, 1]));
    const s = 1 / this.radius;
    const [x, y, z] = this.centre;
    const fit = new Float32Array([s, 0, 0, 0, 0, s, 0, 0, 0, 0, s, 0, -x * s, -y * s, -z * s, 1]);
    const back = new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -this.distance, 1]);
    const viewMatrix = multiply(back, multiply(rotation, fit));
    const projection = (aspect) => {
      const f = 1 / Math.tan(0.35);
      const [near, far] = [0.05, 50];
      return new Float32Array([f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) / (near - far), -1, 0, 0, (2 * far * near) / (near - far), 0]);
    };
    for (const view of this.views) view.draw(viewMatrix, projection);
  }
}
