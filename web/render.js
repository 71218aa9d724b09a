// A small WebGL2 renderer for the page: Lambert-shaded boxes, spheres, capsules and URDF
// mesh triangles, flat lines, an orbit camera. Works on SwiftShader (headless Chromium with --disable-gpu).
//
// Geometry arrives in the reference frame (the target's Hill LVLH frame: x radial out,
// y along-track, z orbit normal), metres. The camera keeps +x (radial, away from the Earth)
// up on the screen.

const VERTEX_SHADER = `#version 300 es
in vec3 a_position;
in vec3 a_normal;
uniform mat4 u_model;
uniform mat4 u_view_projection;
out vec3 v_normal;
void main() {
  v_normal = mat3(u_model) * a_normal;
  gl_Position = u_view_projection * u_model * vec4(a_position, 1.0);
}`;

const FRAGMENT_SHADER = `#version 300 es
precision mediump float;
in vec3 v_normal;
uniform vec3 u_color;
uniform vec3 u_light;
uniform bool u_unlit;
out vec4 out_color;
void main() {
  if (u_unlit) { out_color = vec4(u_color, 1.0); return; }
  float lambert = max(dot(normalize(v_normal), u_light), 0.0);
  out_color = vec4(u_color * (0.28 + 0.72 * lambert), 1.0);
}`;

/** Background colour (RGB 0..1); the browser test counts pixels that differ from it. */
export const BACKGROUND = [0.035, 0.045, 0.085];
/** Colour of URDF mesh visuals (RGB 0..1, magenta: no other part of the scene has it). */
export const MESH_COLOR = [0.85, 0.4, 0.9];
/** Colour of the target box (tan: no other drawing has its hue). */
export const TARGET_COLOR = [0.62, 0.5, 0.42];
/** Colour of the grasp-force arrow (yellow, apart from the red x axis). */
export const GRASP_FORCE_COLOR = [1.0, 0.85, 0.1];

// ---- 4 × 4 matrices, column-major Float32Array (WebGL's layout) ----------------------------

function multiply(a, b) {
  const out = new Float32Array(16);
  for (let c = 0; c < 4; c++) {
    for (let r = 0; r < 4; r++) {
      let s = 0;
      for (let k = 0; k < 4; k++) s += a[k * 4 + r] * b[c * 4 + k];
      out[c * 4 + r] = s;
    }
  }
  return out;
}

function perspective(fovY, aspect, near, far) {
  const f = 1 / Math.tan(fovY / 2);
  const out = new Float32Array(16);
  out[0] = f / aspect;
  out[5] = f;
  out[10] = (far + near) / (near - far);
  out[11] = -1;
  out[14] = (2 * far * near) / (near - far);
  return out;
}

const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const norm = (a) => Math.hypot(a[0], a[1], a[2]);
const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const normalize = (a) => scale(a, 1 / (norm(a) || 1));

function lookAt(eye, center, up) {
  const f = normalize(sub(center, eye));
  const s = normalize(cross(f, up));
  const u = cross(s, f);
  return new Float32Array([
    s[0], u[0], -f[0], 0,
    s[1], u[1], -f[1], 0,
    s[2], u[2], -f[2], 0,
    -dot(s, eye), -dot(u, eye), dot(f, eye), 1,
  ]);
}

/** Column-major matrix with rotation columns `x, y, z` (already scaled) and origin `p`. */
function frame(x, y, z, p) {
  return new Float32Array([...x, 0, ...y, 0, ...z, 0, ...p, 1]);
}

/** Row-major 4 × 4 at `offset` of `m` (as cfsr-wasm returns them) → column-major. */
export function fromRowMajor(m, offset = 0) {
  const out = new Float32Array(16);
  for (let r = 0; r < 4; r++) for (let c = 0; c < 4; c++) out[c * 4 + r] = m[offset + r * 4 + c];
  return out;
}

/** A transform mapping the z segment [0, 1] of radius 1 onto the segment a → b of radius r. */
function segmentFrame(a, b, r) {
  const d = sub(b, a);
  const z = normalize(d);
  const helper = Math.abs(z[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
  const x = normalize(cross(helper, z));
  const y = cross(z, x);
  return frame(scale(x, r), scale(y, r), d, a);
}

// ---- meshes --------------------------------------------------------------------------------

/** The face normal of each triangle of `positions` (9 per triangle), repeated per corner. */
function faceNormals(positions) {
  const n = new Float32Array(positions.length);
  for (let t = 0; t + 9 <= positions.length; t += 9) {
    const p = (k) => [positions[t + 3 * k], positions[t + 3 * k + 1], positions[t + 3 * k + 2]];
    const normal = normalize(cross(sub(p(1), p(0)), sub(p(2), p(0))));
    for (let k = 0; k < 3; k++) n.set(normal, t + 3 * k);
  }
  return n;
}

function boxMesh() {
  const p = [];
  const n = [];
  const faces = [
    [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
    [[-1, 0, 0], [0, 0, 1], [0, 1, 0]],
    [[0, 1, 0], [0, 0, 1], [1, 0, 0]],
    [[0, -1, 0], [1, 0, 0], [0, 0, 1]],
    [[0, 0, 1], [1, 0, 0], [0, 1, 0]],
    [[0, 0, -1], [0, 1, 0], [1, 0, 0]],
  ];
  for (const [normal, u, v] of faces) {
    const corner = (su, sv) => normal.map((x, i) => x + su * u[i] + sv * v[i]);
    for (const [su, sv] of [[-1, -1], [1, -1], [1, 1], [-1, -1], [1, 1], [-1, 1]]) {
      p.push(...corner(su, sv));
      n.push(...normal);
    }
  }
  return { positions: p, normals: n };
}

function sphereMesh(rings = 12, sectors = 18) {
  const p = [];
  const n = [];
  const at = (i, j) => {
    const theta = (Math.PI * i) / rings;
    const phi = (2 * Math.PI * j) / sectors;
    return [Math.sin(theta) * Math.cos(phi), Math.sin(theta) * Math.sin(phi), Math.cos(theta)];
  };
  for (let i = 0; i < rings; i++) {
    for (let j = 0; j < sectors; j++) {
      for (const [di, dj] of [[0, 0], [1, 0], [1, 1], [0, 0], [1, 1], [0, 1]]) {
        const v = at(i + di, j + dj);
        p.push(...v);
        n.push(...v);
      }
    }
  }
  return { positions: p, normals: n };
}

/** Open cylinder of radius 1 along z from 0 to 1. */
function cylinderMesh(sectors = 18) {
  const p = [];
  const n = [];
  for (let j = 0; j < sectors; j++) {
    const a0 = (2 * Math.PI * j) / sectors;
    const a1 = (2 * Math.PI * (j + 1)) / sectors;
    const c0 = [Math.cos(a0), Math.sin(a0)];
    const c1 = [Math.cos(a1), Math.sin(a1)];
    for (const [c, z] of [[c0, 0], [c1, 0], [c1, 1], [c0, 0], [c1, 1], [c0, 1]]) {
      p.push(c[0], c[1], z);
      n.push(c[0], c[1], 0);
    }
  }
  return { positions: p, normals: n };
}

/** A square grid of lines in the local horizontal plane x = `x` (LVLH y–z), `half` m each way. */
function gridMesh(x, half, spacing) {
  const p = [];
  for (let s = -half; s <= half + 1e-9; s += spacing) {
    p.push(x, s, -half, x, s, half, x, -half, s, x, half, s);
  }
  return { positions: p, normals: p.map(() => 0) };
}

// ---- renderer ------------------------------------------------------------------------------

export class Renderer {
  /** Throws an Error when the canvas cannot give a WebGL2 context. */
  constructor(canvas) {
    const gl = canvas.getContext('webgl2', { antialias: true });
    if (!gl) throw new Error('WebGL2 is not available in this browser; the simulation runs without the 3-D view');
    this.gl = gl;
    this.canvas = canvas;
    this.program = this.#link();
    this.meshes = {
      box: this.#upload(boxMesh()),
      sphere: this.#upload(sphereMesh()),
      cylinder: this.#upload(cylinderMesh()),
      grid: this.#upload(gridMesh(-2.5, 12, 1)),
    };
    /** Uploaded URDF mesh visuals: `{ body, placement (column-major mesh → body), mesh }`. */
    this.visuals = [];
    this.camera = { yaw: -1.95, pitch: 0.3, distance: 12, target: [0, -2.5, 0] };
    this.#bindMouse();
  }

  #link() {
    const gl = this.gl;
    const compile = (type, source) => {
      const s = gl.createShader(type);
      gl.shaderSource(s, source);
      gl.compileShader(s);
      if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(`shader: ${gl.getShaderInfoLog(s)}`);
      return s;
    };
    const program = gl.createProgram();
    gl.attachShader(program, compile(gl.VERTEX_SHADER, VERTEX_SHADER));
    gl.attachShader(program, compile(gl.FRAGMENT_SHADER, FRAGMENT_SHADER));
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(`program: ${gl.getProgramInfoLog(program)}`);
    this.uniforms = Object.fromEntries(
      ['u_model', 'u_view_projection', 'u_color', 'u_light', 'u_unlit'].map((u) => [u, gl.getUniformLocation(program, u)]),
    );
    return program;
  }

  #upload({ positions, normals }) {
    const gl = this.gl;
    const vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    for (const [name, data] of [['a_position', positions], ['a_normal', normals]]) {
      const buffer = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
      gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(data), gl.STATIC_DRAW);
      const loc = gl.getAttribLocation(this.program, name);
      gl.enableVertexAttribArray(loc);
      gl.vertexAttribPointer(loc, 3, gl.FLOAT, false, 0, 0);
    }
    gl.bindVertexArray(null);
    return { vao, count: positions.length / 3 };
  }

  #bindMouse() {
    let last = null;
    this.canvas.addEventListener('pointerdown', (e) => {
      last = [e.clientX, e.clientY];
      this.canvas.setPointerCapture(e.pointerId);
    });
    this.canvas.addEventListener('pointerup', () => (last = null));
    this.canvas.addEventListener('pointermove', (e) => {
      if (!last) return;
      this.camera.yaw -= (e.clientX - last[0]) * 0.008;
      this.camera.pitch = Math.max(-1.5, Math.min(1.5, this.camera.pitch + (e.clientY - last[1]) * 0.008));
      last = [e.clientX, e.clientY];
    });
    this.canvas.addEventListener('wheel', (e) => {
      e.preventDefault();
      this.camera.distance = Math.max(1, Math.min(200, this.camera.distance * Math.exp(e.deltaY * 0.001)));
    }, { passive: false });
  }

  /**
   * Replaces the drawn URDF mesh visuals. `visuals`: `{ body, placement (16, row-major mesh →
   * body), positions (Float32Array, 9 per triangle: the corners in the mesh frame, m) }`; a
   * body with any is drawn by its meshes instead of its inertia box, and with any visual the
   * link capsules are not drawn.
   */
  setMeshVisuals(visuals) {
    const gl = this.gl;
    for (const v of this.visuals) gl.deleteVertexArray(v.mesh.vao);
    this.visuals = visuals.map(({ body, placement, positions }) => ({
      body,
      placement: fromRowMajor(placement),
      mesh: this.#upload({ positions, normals: faceNormals(positions) }),
    }));
  }

  /** Points the camera at `target` (m) from `distance` (m). */
  frameView(target, distance) {
    this.camera.target = target;
    this.camera.distance = distance;
  }

  #draw(mesh, model, color, mode) {
    const gl = this.gl;
    gl.uniformMatrix4fv(this.uniforms.u_model, false, model);
    gl.uniform3fv(this.uniforms.u_color, color);
    gl.uniform1i(this.uniforms.u_unlit, mode === gl.LINES ? 1 : 0);
    gl.bindVertexArray(mesh.vao);
    gl.drawArrays(mode ?? gl.TRIANGLES, 0, mesh.count);
  }

  /** A capsule of radius `r` from `a` to `b`. */
  #capsule(a, b, r, color) {
    this.#draw(this.meshes.cylinder, segmentFrame(a, b, r), color);
    for (const p of [a, b]) this.#draw(this.meshes.sphere, frame([r, 0, 0], [0, r, 0], [0, 0, r], p), color);
  }

  /**
   * Draws one frame. `scene`: `placements` (n_bodies × 16 row-major, body → reference),
   * `boxes` (n_bodies × 15: centre, row-major rotation box → body, half extents),
   * `segments` (k × 7: ends and radius, m), `targetHalfSize` (3, m), `targetRotation` (9,
   * row-major, target → LVLH), `targetPosition` (3, m: the target CoM in LVLH, the origin for a
   * prescribed target), `graspPoint` (3, m, or null), `graspWrench` (`{point, force}`: the
   * grasp force on the target as a vector in m from its application point, or null), `axesLength` (m).
   */
  render(scene) {
    const gl = this.gl;
    const { canvas } = this;
    const width = Math.max(1, Math.round(canvas.clientWidth * devicePixelRatio));
    const height = Math.max(1, Math.round(canvas.clientHeight * devicePixelRatio));
    if (canvas.width !== width || canvas.height !== height) {
      canvas.width = width;
      canvas.height = height;
    }
    gl.viewport(0, 0, width, height);
    gl.clearColor(...BACKGROUND, 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.enable(gl.DEPTH_TEST);
    gl.useProgram(this.program);

    const c = this.camera;
    // Spherical camera about the target; "up" is the LVLH +x axis (radial).
    const dir = [Math.sin(c.pitch), Math.cos(c.pitch) * Math.cos(c.yaw), Math.cos(c.pitch) * Math.sin(c.yaw)];
    const eye = c.target.map((t, i) => t + c.distance * dir[i]);
    const view = lookAt(eye, c.target, [1, 0, 0]);
    const projection = perspective(0.8, width / height, 0.05, 500);
    gl.uniformMatrix4fv(this.uniforms.u_view_projection, false, multiply(projection, view));
    gl.uniform3fv(this.uniforms.u_light, normalize([0.8, 0.35, 0.5]));

    const identity = frame([1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]);
    this.#draw(this.meshes.grid, identity, [0.12, 0.15, 0.23], gl.LINES);

    // LVLH axes at the target: x red (radial), y green (along-track), z blue (orbit normal).
    const L = scene.axesLength;
    const axisColors = [[0.9, 0.25, 0.2], [0.3, 0.8, 0.3], [0.3, 0.5, 0.95]];
    for (let k = 0; k < 3; k++) {
      const tip = [0, 0, 0];
      tip[k] = L;
      this.#capsule([0, 0, 0], tip, 0.025 * L, axisColors[k]);
    }

    // The target: its box at its CoM in its current attitude (drawing only; a prescribed target
    // is no body of the model), and the grasp point on it.
    const h = scene.targetHalfSize;
    const R = scene.targetRotation;
    const column = (k) => [R[k] * h[k], R[3 + k] * h[k], R[6 + k] * h[k]];
    const centre = scene.targetPosition ?? [0, 0, 0];
    this.#draw(this.meshes.box, frame(column(0), column(1), column(2), centre), TARGET_COLOR);
    const w = scene.graspWrench;
    if (w && Math.hypot(...w.force) > 1e-6) {
      const tip = w.point.map((p, i) => p + w.force[i]);
      this.#capsule(w.point, tip, 0.02, GRASP_FORCE_COLOR);
    }
    if (scene.graspPoint) {
      const g = Array.from(scene.graspPoint);
      this.#draw(this.meshes.sphere, frame([0.06, 0, 0], [0, 0.06, 0], [0, 0, 0.06], g), [0.35, 0.95, 0.8]);
    }

    const n = scene.placements.length / 16;
    const meshBodies = new Set(this.visuals.map((v) => v.body));
    for (const v of this.visuals) {
      if (v.body >= n) continue;
      this.#draw(v.mesh, multiply(fromRowMajor(scene.placements, 16 * v.body), v.placement), MESH_COLOR);
    }
    for (let b = 0; b < n; b++) {
      if (meshBodies.has(b)) continue;
      const body = fromRowMajor(scene.placements, 16 * b);
      const bx = scene.boxes.subarray(15 * b, 15 * b + 15);
      const half = [bx[12], bx[13], bx[14]];
      if (half[0] + half[1] + half[2] === 0) continue;
      // Box → body: rotation columns scaled by the half extents, origin at the CoM.
      const col = (k) => [bx[3 + k] * half[k], bx[6 + k] * half[k], bx[9 + k] * half[k]];
      const local = frame(col(0), col(1), col(2), [bx[0], bx[1], bx[2]]);
      const color = b === 0 ? [0.86, 0.66, 0.22] : [0.72, 0.76, 0.84];
      this.#draw(this.meshes.box, multiply(body, local), color);
    }
    // Link capsules are the derived drawing of a robot without meshes: meshes replace them.
    for (let s = 0; this.visuals.length === 0 && s + 7 <= scene.segments.length; s += 7) {
      const a = Array.from(scene.segments.subarray(s, s + 3));
      const b = Array.from(scene.segments.subarray(s + 3, s + 6));
      this.#capsule(a, b, scene.segments[s + 6], [0.95, 0.45, 0.15]);
    }
  }
}
