// The capture of a free target flown in WebAssembly as native: `Mission.builtin('capture-detumble')`
// (crates/cfsr-wasm) stepped from Node against the native `cfsr run --scenario capture-detumble`:
// every metric of `--summary` (captured, capture time, detumble, ...) to 1e-9 relative, and the
// free target's CoM position and attitude at every logged step equal to the `--series` CSV columns
// `target_r_T_*_m` and `target_q_TL_*` (docs/capture.md). Plus the accessors' shapes and errors.
//
//   CFSR_WASM_PKG=<wasm-bindgen --target nodejs output dir> CFSR_BIN=<native cfsr>
//   node --test tests/wasm/test_capture.mjs

import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import path from 'node:path';
import test from 'node:test';
import { fileURLToPath } from 'node:url';

const env = (name) => {
  const value = process.env[name];
  if (!value) throw new Error(`set ${name} (see the header of ${fileURLToPath(import.meta.url)})`);
  return value;
};
const { Mission } = createRequire(import.meta.url)(path.resolve(env('CFSR_WASM_PKG'), 'cfsr_wasm.js'));
// Metrics: as tests/wasm/test_mission.mjs (libm vs glibc in the last bit, amplified by the closed loop).
const TOLERANCE = 1e-9;
// Target pose: absolute, m and quaternion components (the target moves by centimetres to metres).
const POSE_TOLERANCE = 1e-8;
const work = mkdtempSync(path.join(tmpdir(), 'cfsr-capture-'));

/** The native run of the built-in scenario: its summary and its series CSV as {column: values}. */
function nativeRun(name) {
  const [summary, series] = [path.join(work, 'summary.json'), path.join(work, 'series.csv')];
  execFileSync(env('CFSR_BIN'), ['run', '--quiet', '--scenario', name, '--mcap', path.join(work, 'run.mcap'),
    '--summary', summary, '--series', series], { stdio: ['ignore', 'ignore', 'inherit'] });
  const [header, ...rows] = readFileSync(series, 'utf8').trim().split('\n').map((l) => l.split(','));
  const columns = Object.fromEntries(header.map((h, i) => [h, rows.map((r) => (i === 1 ? r[i] : Number(r[i])))]));
  return { summary: JSON.parse(readFileSync(summary, 'utf8')), columns };
}

test('capture-detumble: the wasm metrics and the target pose at every logged step are the native ones', () => {
  const native = nativeRun('capture-detumble');
  assert.equal(native.summary.captured, true, 'the native run captures the target');
  const mission = Mission.builtin('capture-detumble');
  assert.equal(mission.name, 'capture-detumble');
  assert.equal(mission.free_target, true);
  assert.equal(mission.target_position.length, 0, 'no pose before the first step');
  const t = native.columns.t_s;
  const every = Math.round((t[1] - t[0]) / mission.dt);
  assert.ok(every >= 1 && t.length > 100, `${t.length} logged steps, every ${every} steps`);
  let worstPose = 0;
  const phases = new Set();
  let wrenchSeen = false;
  // After step(1 + every * k) the last evaluated step is at t = every * k * dt: logged row k.
  for (let k = 0; k < t.length; k++) {
    assert.equal(mission.step(k === 0 ? 1 : every) > 0 || mission.finished, true);
    assert.ok(Math.abs(mission.command_time - t[k]) <= 1e-9, `row ${k}: wasm t ${mission.command_time} vs ${t[k]}`);
    const [r, qt] = [mission.target_position, mission.target_attitude];
    assert.equal(r.length, 3);
    ['x', 'y', 'z'].forEach((a, i) => {
      const d = Math.abs(r[i] - native.columns[`target_r_T_${a}_m`][k]);
      worstPose = Math.max(worstPose, d);
      assert.ok(d <= POSE_TOLERANCE, `t = ${t[k]} s: target r_${a} ${r[i]} vs native ${native.columns[`target_r_T_${a}_m`][k]}`);
    });
    ['x', 'y', 'z', 'w'].forEach((a, i) => {
      const d = Math.abs(qt[i] - native.columns[`target_q_TL_${a}`][k]);
      worstPose = Math.max(worstPose, d);
      assert.ok(d <= POSE_TOLERANCE, `t = ${t[k]} s: target q_${a} ${qt[i]} vs native ${native.columns[`target_q_TL_${a}`][k]}`);
    });
    phases.add(mission.capture_phase);
    const w = mission.grasp_wrench;
    if (w.length) {
      wrenchSeen = true;
      assert.equal(w.length, 9);
      // Applied at the end-effector origin, within the motion of one step (the wrench is that of
      // the step's last integration stage; the end effector moves at mm/s).
      const ee = mission.end_effector;
      assert.ok(Math.hypot(w[0] - ee[0], w[1] - ee[1], w[2] - ee[2]) < 1e-4, 'the wrench acts at the end effector');
      assert.ok(Math.hypot(w[3], w[4], w[5]) <= native.summary.peak_grasp_force_n * (1 + 1e-9));
    }
  }
  while (!mission.finished) mission.step(1000);
  console.log(`worst wasm-vs-native target pose difference: ${worstPose.toExponential(2)} (tolerance ${POSE_TOLERANCE})`);
  // The target moved in LVLH (the pose check is not of a resting body) and the run went through every phase.
  const rx = native.columns.target_r_T_x_m, ry = native.columns.target_r_T_y_m, rz = native.columns.target_r_T_z_m;
  const n = rx.length - 1;
  assert.ok(Math.hypot(rx[n] - rx[0], ry[n] - ry[0], rz[n] - rz[0]) > 1e-3, 'the target moves');
  assert.deepEqual([...phases].sort(), ['approach', 'captured', 'grasp']);
  assert.ok(wrenchSeen, 'the grasp wrench is reported while the grasp is engaged');
  assert.equal(mission.captured, true);
  const summary = JSON.parse(mission.summary_json());
  assert.deepEqual(Object.keys(summary).sort(), Object.keys(native.summary).sort());
  for (const [key, want] of Object.entries(native.summary)) {
    const got = summary[key];
    if (typeof want === 'number') {
      const e = got === want ? 0 : Math.abs(got - want) / Math.abs(want);
      assert.ok(e <= TOLERANCE, `${key}: wasm ${got} vs native ${want} (${e.toExponential(2)} relative)`);
    } else {
      assert.equal(got, want, key);
    }
  }
  assert.equal(summary.capture_time_s, native.summary.capture_time_s);
});

test('the target box: a free target is drawn as its inertia box (closed form), a prescribed one at target.size', () => {
  const section = (toml) => toml.match(/\n\[target\]\n([\s\S]*?)(?=\n\[[a-z_.]+\]\n|$)/)[1];
  const key = (text, name) => text.match(new RegExp(`\\n?${name} = (.+)\\n`))[1];
  const numbers = (text) => text.replace(/[[\]]/g, '').split(',').map(Number);
  const prescribed = new Mission();
  assert.equal(prescribed.free_target, false);
  assert.deepEqual(Array.from(prescribed.target_size), numbers(key(section(Mission.default_scenario()), 'size')));
  prescribed.step(1);
  assert.equal(prescribed.target_position.length, 0, 'a prescribed target has no free pose');
  assert.equal(prescribed.grasp_wrench.length, 0);
  assert.equal(prescribed.capture_phase, 'approach');
  assert.equal(prescribed.captured, false);
  // The homogeneous box of mass m and edges a, b, c has I = m/12 (b² + c², a² + c², a² + b²):
  // the edges drawn reproduce the native scenario's mass and inertia (`cfsr scenario capture-detumble`).
  const target = section(execFileSync(env('CFSR_BIN'), ['scenario', 'capture-detumble'], { encoding: 'utf8' }));
  const [m, inertia] = [Number(key(target, 'mass')), numbers(key(target, 'inertia'))];
  const [a, b, c] = Mission.builtin('capture-detumble').target_size;
  const box = [b * b + c * c, a * a + c * c, a * a + b * b].map((s) => (m * s) / 12);
  box.forEach((got, i) => assert.ok(Math.abs(got - inertia[i]) <= 1e-9 * inertia[i], `I_${i}: box ${got} vs ${inertia[i]}`));
  assert.throws(() => Mission.builtin('capture'), /unknown built-in scenario `capture` \(known: default, capture-detumble\)/);
});
