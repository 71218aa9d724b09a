// Missions in WebAssembly fly as native: `Mission` (crates/cfsr-wasm) stepped from Node in
// each operation mode, switched live, and with a URDF robot, against the native
// `cfsr run --summary` of the same scenario: every metric to 1e-9 relative. Not 1e-12 as
// the single evaluations and 100-step runs of test_node.mjs (bit-identical): sin, cos, acos
// and exp come from glibc natively and from Rust's libm in wasm, which differ in the last bit
// for some arguments, and 7500 closed-loop steps amplify that (the worst difference is
// printed at the end; 1e-11 to 1e-10 measured). Plus the error paths.
//
//   CFSR_WASM_PKG=<wasm-bindgen --target nodejs output dir> CFSR_BIN=<native cfsr>
//   node --test tests/wasm/test_mission.mjs

import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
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
const { Mission, Robot } = createRequire(import.meta.url)(path.resolve(env('CFSR_WASM_PKG'), 'cfsr_wasm.js'));
const UR5 = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../fixtures/urdf/ur5_robot.urdf');
const TOLERANCE = 1e-9;
let worst = 0;
process.on('exit', () => console.log(`worst wasm-vs-native relative difference of a mission metric: ${worst.toExponential(2)} (tolerance ${TOLERANCE})`));
const work = mkdtempSync(path.join(tmpdir(), 'cfsr-mission-'));

/** The native summary of `cfsr run [scenario] [--mode mode]`. */
function nativeSummary(scenarioToml, mode) {
  // The scenarios name fixtures outside the temporary directory (robot.urdf): allowed explicitly.
  const args = ['run', '--quiet', '--allow-outside-paths', '--mcap', path.join(work, 'run.mcap'), '--summary', path.join(work, 'summary.json')];
  if (scenarioToml !== undefined) {
    const file = path.join(work, 'scenario.toml');
    writeFileSync(file, scenarioToml);
    args.splice(1, 0, file);
  }
  if (mode) args.push('--mode', mode);
  execFileSync(env('CFSR_BIN'), args, { stdio: ['ignore', 'ignore', 'inherit'] });
  return JSON.parse(readFileSync(path.join(work, 'summary.json'), 'utf8'));
}

/** Steps `mission` to its end; returns the steps integrated. */
function fly(mission) {
  let steps = 0;
  while (!mission.finished) steps += mission.step(1000);
  return steps;
}

/** Every field of the wasm summary equals the native one (numbers to TOLERANCE relative). */
function assertSameSummary(wasm, native) {
  assert.deepEqual(Object.keys(wasm).sort(), Object.keys(native).sort());
  for (const [key, want] of Object.entries(native)) {
    const got = wasm[key];
    if (typeof want === 'number') {
      const e = got === want ? 0 : Math.abs(got - want) / Math.abs(want);
      worst = Math.max(worst, e);
      assert.ok(got === want || e <= TOLERANCE, `${key}: wasm ${got} vs native ${want} (${e.toExponential(2)} relative)`);
    } else {
      assert.equal(got, want, key);
    }
  }
}

for (const mode of ['controlled_floating', 'free_flying', 'free_floating']) {
  test(`default capture scenario, ${mode}: the wasm metrics are the native ones`, () => {
    const mission = new Mission();
    mission.set_mode(mode);
    const steps = fly(mission);
    assert.equal(steps, Math.round(mission.duration / mission.dt));
    assert.equal(mission.mode, mode);
    const summary = JSON.parse(mission.summary_json());
    assertSameSummary(summary, nativeSummary(undefined, mode));
    assert.match(mission.summary_table(), /final end-effector error/);
    // What each mode is for: controlled-floating approaches and captures (the end effector
    // ends on the grasp point), free-flying holds the base where it started (out of reach),
    // free-floating fires no thruster.
    const [ee, grasp] = [mission.end_effector, mission.grasp_point];
    const error = Math.hypot(ee[0] - grasp[0], ee[1] - grasp[1], ee[2] - grasp[2]);
    assert.ok(Math.abs(error - summary.final_ee_error_m) <= 1e-15 * (1 + error), "the last command is the last step");
    if (mode === 'controlled_floating') assert.ok(error < 1e-3, `end-effector error ${error} m`);
    if (mode === 'free_flying') assert.ok(summary.base_displacement_m < 1e-3 && summary.base_attitude_change_rad < 1e-3);
    if (mode === 'free_floating') assert.equal(summary.base_delta_v_mps, 0);
  });
}

test('a live mode switch flies like the same switch scheduled in the scenario file', () => {
  // Free-floating from the middle of the reach (k = 4025 steps of 20 ms, t = 80.5 s): the
  // scheduled switch at 80.49 s happens at the same step boundary.
  const mission = new Mission();
  assert.equal(mission.dt, 0.02);
  assert.equal(mission.step(4025), 4025);
  assert.equal(mission.mode, 'controlled_floating');
  mission.set_mode('free_floating');
  fly(mission);
  assert.equal(mission.mode, 'free_floating');
  const scheduled = Mission.default_scenario().replace('switches = []', 'switches = [{ t = 80.49, mode = "free_floating" }]');
  assert.notEqual(scheduled, Mission.default_scenario());
  const native = nativeSummary(scheduled);
  assertSameSummary(JSON.parse(mission.summary_json()), native);
  // And it changed the motion: the base turns far more than in the controlled-floating run.
  const controlled = nativeSummary(undefined, 'controlled_floating');
  assert.ok(native.base_attitude_change_rad > 5 * controlled.base_attitude_change_rad);
});

test('Mission.with_robot flies a URDF robot as native `cfsr run` with robot.urdf', () => {
  const robot = Robot.from_urdf_string(readFileSync(UR5, 'utf8'));
  const hold = '[arm]\ntask = "hold"\n[simulation]\nduration = 20.0\n';
  for (const mode of ['controlled_floating', 'free_floating']) {
    const mission = Mission.with_robot(robot, hold);
    mission.set_mode(mode);
    fly(mission);
    const native = nativeSummary(`[robot]\nurdf = ${JSON.stringify(UR5)}\n${hold}`, mode);
    assertSameSummary(JSON.parse(mission.summary_json()), native);
  }
});

test('bad input throws an Error naming the cause and changes nothing', () => {
  const mission = new Mission();
  assert.throws(() => mission.set_mode('drifting'), /`mode` = "drifting": unknown operation mode: expected one of .*"free_floating"/);
  assert.throws(() => new Mission('[simulation]\ndt = -1.0\n'), /simulation\.dt/);
  assert.throws(() => new Mission('[orbit]\nheight = 5.0\n'), /height/);
  assert.throws(() => new Mission('[robot]\nurdf = "arm.urdf"\n'), /Robot\.from_urdf_string/);
  assert.throws(() => new Mission('[arm]\ninitial_joints = [0.0]\n'), /arm\.initial_joints/);
  assert.equal(mission.t, 0);
  assert.equal(mission.tau.length, 0);
  // Joint gains a 50 ms step cannot resolve: refused before the run, naming the step, the gain and the bound.
  assert.throws(() => new Mission('[gains]\njoints_wn = 400.0\n[simulation]\ndt = 0.05\nduration = 20.0\n'),
    /`simulation\.dt` = 0\.05 s is too long .*`gains\.joints_wn` = 400 rad\/s.* at most 0\.5 \/ 400 = 0\.00125 s/);
  const short = new Mission('[simulation]\nduration = 0.1\ndt = 0.02\n');
  assert.equal(fly(short), 5);
  assert.equal(short.step(10), 0, 'a finished mission does not step');
  assert.ok(Math.abs(short.t - 0.1) < 1e-15);
  assert.equal(short.stop, 'duration');
});
