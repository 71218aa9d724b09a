// URDF mesh visuals in the WebAssembly build: the triangles `mesh_triangles` gives for the
// Collada and STL meshes of the Panda and UR5 fixtures (example-robot-data) equal those of the
// native loader (`cfsr::mesh::load_triangles` through the example native_mesh: count, bounds
// and coordinate sum), and a binary STL's count and bounds read straight from the file's
// bytes; `urdf_mesh_visuals` lists the `<visual><mesh>` elements of the URDF text.
//
//   CFSR_WASM_PKG=<wasm-bindgen --target nodejs output dir> CFSR_NATIVE_MESH=<native_mesh
//   example> CFSR_MESH_ROOT=<example-robot-data/robots directory> node --test tests/wasm/test_mesh.mjs

import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import test from 'node:test';
import { fileURLToPath } from 'node:url';

const env = (name) => {
  const value = process.env[name];
  if (!value) throw new Error(`set ${name} (see the header of ${fileURLToPath(import.meta.url)})`);
  return value;
};
const require = createRequire(import.meta.url);
const { mesh_triangles, urdf_mesh_visuals, Robot } = require(path.resolve(env('CFSR_WASM_PKG'), 'cfsr_wasm.js'));
const FIXTURES = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../fixtures/urdf');
const ROBOTS = env('CFSR_MESH_ROOT');

const MESHES = [
  'panda_description/meshes/visual/link0.dae',
  'panda_description/meshes/visual/link4.dae',
  'panda_description/meshes/collision/link0.stl',
  'ur_description/meshes/ur5/visual/shoulder.dae',
  'ur_description/meshes/ur5/collision/forearm.stl',
];

/** Count, bounds and coordinate sum of 9-per-triangle corner positions. */
function summary(positions) {
  const min = [Infinity, Infinity, Infinity];
  const max = [-Infinity, -Infinity, -Infinity];
  let sum = 0;
  for (let i = 0; i < positions.length; i++) {
    min[i % 3] = Math.min(min[i % 3], positions[i]);
    max[i % 3] = Math.max(max[i % 3], positions[i]);
    sum += positions[i];
  }
  return { triangles: positions.length / 9, min, max, sum };
}

for (const scale of [[1, 1, 1], [2, 0.5, 1.25]]) {
  test(`mesh_triangles equals the native loader for Collada and STL files, scale ${scale}`, () => {
    const files = MESHES.map((m) => path.join(ROBOTS, m));
    const native = execFileSync(env('CFSR_NATIVE_MESH'), [...scale.map(String), ...files], { encoding: 'utf8' })
      .trim()
      .split('\n')
      .map((line) => JSON.parse(line));
    assert.equal(native.length, files.length);
    files.forEach((file, k) => {
      const got = summary(mesh_triangles(readFileSync(file), file, Float64Array.from(scale)));
      const want = native[k];
      assert.ok(want.triangles > 100, `${file}: ${want.triangles} triangles`);
      assert.equal(got.triangles, want.triangles, file);
      assert.deepEqual(got.min, want.min, `${file} min`);
      assert.deepEqual(got.max, want.max, `${file} max`);
      // Both sum the same f32 corners in the same order in f64.
      assert.equal(got.sum, want.sum, `${file} sum`);
    });
  });
}

test('a binary STL gives the triangle count of its header and the bounds of its corners', () => {
  const file = path.join(ROBOTS, 'panda_description/meshes/collision/link0.stl');
  const bytes = readFileSync(file);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const count = view.getUint32(80, true);
  assert.equal(bytes.length, 84 + 50 * count, 'a binary STL');
  const corners = [];
  for (let t = 0; t < count; t++) {
    for (let c = 0; c < 9; c++) corners.push(view.getFloat32(84 + 50 * t + 12 + 4 * c, true));
  }
  const got = summary(mesh_triangles(bytes, 'link0.STL', [1, 1, 1]));
  const want = summary(corners);
  assert.equal(got.triangles, count);
  assert.deepEqual(got.min, want.min);
  assert.deepEqual(got.max, want.max);
});

test('urdf_mesh_visuals lists every visual mesh of the URDF in link order, on the bodies of Robot', () => {
  for (const name of ['panda.urdf', 'ur5_robot.urdf']) {
    const text = readFileSync(path.join(FIXTURES, name), 'utf8');
    const visuals = [...text.matchAll(/<visual>.*?<\/visual>/gs)].map((v) => v[0].match(/<mesh filename="([^"]+)"/)?.[1]);
    const got = urdf_mesh_visuals(text);
    assert.deepEqual(got.map((v) => v.filename), visuals.filter(Boolean), name);
    const robot = Robot.from_urdf_string(text);
    for (const v of got) {
      assert.ok(Number.isInteger(v.body) && v.body >= 0 && v.body < robot.n_bodies, `${name} ${v.link}: body ${v.body}`);
      assert.deepEqual(v.scale, [1, 1, 1]);
      assert.equal(v.placement.length, 16);
      assert.deepEqual(v.placement.slice(12), [0, 0, 0, 1]);
    }
    robot.free();
  }
  // A link with a scaled mesh and an origin: the scale as written and the placement mesh → body.
  const scaled = `<robot name="s"><link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0.1 0.2 0.3" rpy="0 0 1.5707963267948966"/><geometry><mesh filename="m/a.stl" scale="2 3 4"/></geometry></visual>
    <visual><geometry><box size="1 1 1"/></geometry></visual></link></robot>`;
  const [v] = urdf_mesh_visuals(scaled);
  assert.equal(urdf_mesh_visuals(scaled).length, 1, 'the box is no mesh');
  assert.deepEqual([v.link, v.body, v.filename, v.scale], ['base', 0, 'm/a.stl', [2, 3, 4]]);
  // Rz(90°): columns (0, 1, 0), (-1, 0, 0), (0, 0, 1); origin (0.1, 0.2, 0.3).
  const want = [0, -1, 0, 0.1, 1, 0, 0, 0.2, 0, 0, 1, 0.3, 0, 0, 0, 1];
  v.placement.forEach((x, i) => assert.ok(Math.abs(x - want[i]) < 1e-15, `placement ${v.placement}`));
});

test('bad mesh inputs throw Errors naming the file', () => {
  assert.throws(() => mesh_triangles(new Uint8Array([1, 2, 3]), 'part.ply', [1, 1, 1]), /part\.ply/);
  assert.throws(() => mesh_triangles(new TextEncoder().encode('solid x\nendsolid x\n'), 'empty.stl', [1, 1, 1]), /empty\.stl/);
  assert.throws(() => mesh_triangles(new Uint8Array(10), 'short.dae', [1, 1, 1]), /short\.dae/);
  assert.throws(() => mesh_triangles(new Uint8Array(0), 'a.stl', [1, 1]), /scale/);
  assert.throws(() => urdf_mesh_visuals('<robot name="broken"><link name="a"><inertial>'), /URDF/);
});
