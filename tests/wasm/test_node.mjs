// The WebAssembly build gives the native numbers: every quantity computed by cfsr-wasm in
// Node is compared with the native `cfsr eval` CLI (dynamics) and the native facade simulator
// (`cargo run -p cfsr-wasm --example native_simulation`), to 1e-12 relative (max-norm of the
// difference over max-norm of the native value). Also the error paths: every failure is a
// thrown Error carrying the core's message.
//
//   CFSR_WASM_PKG=<wasm-bindgen --target nodejs output dir> CFSR_BIN=<native cfsr>
//   CFSR_NATIVE_SIM=<native_simulation example> node --test tests/wasm/test_node.mjs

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
const cfsr = require(path.resolve(env('CFSR_WASM_PKG'), 'cfsr_wasm.js'));
const { Robot, Orbit, Environment, Simulator, DynamicsWorkspace } = cfsr;
const FIXTURES = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../fixtures/urdf');
const TOLERANCE = 1e-12;

/** Max-norm relative difference of two equally long number arrays. */
function relativeError(got, want) {
  assert.equal(got.length, want.length, 'length');
  let diff = 0;
  let scale = 0;
  for (let i = 0; i < want.length; i++) {
    diff = Math.max(diff, Math.abs(got[i] - want[i]));
    scale = Math.max(scale, Math.abs(want[i]));
  }
  return diff / (scale || 1);
}

const worst = new Map();
function assertClose(what, got, want, tolerance = TOLERANCE) {
  const e = relativeError(Array.from(got), Array.from(want).flat(2));
  worst.set(what, Math.max(worst.get(what) ?? 0, e));
  assert.ok(e <= tolerance, `${what}: wasm differs from native by ${e.toExponential(2)} relative`);
}

process.on('exit', () => {
  const rows = [...worst].map(([k, e]) => `  ${k.padEnd(40)} ${e.toExponential(2)}`);
  console.log(`worst wasm-vs-native relative differences (tolerance ${TOLERANCE}):\n${rows.join('\n')}`);
});

/**
 * `x` with 15 significant digits: such decimals travel through JSON exactly (serde_json's
 * default float parser, which the native tools use, is exact only up to 15 or so digits).
 */
const exact = (x) => Number(x.toPrecision(15));

/** Deterministic pseudo-random numbers in [-1, 1) (inputs only; any values would do). */
function lcg(seed) {
  let s = BigInt(seed) + 0x9e3779b97f4a7c15n;
  return () => {
    s = (s * 6364136223846793005n + 1442695040888963407n) & 0xffffffffffffffffn;
    return Number(s >> 11n) / 2 ** 52 - 1;
  };
}

function nativeEval(urdf, frame, states) {
  const args = ['eval', '--frame', frame, ...(urdf ? ['--urdf', urdf] : [])];
  return JSON.parse(execFileSync(env('CFSR_BIN'), args, { input: JSON.stringify({ states }) }));
}

function nativeSimulation(scenario) {
  return JSON.parse(execFileSync(env('CFSR_NATIVE_SIM'), { input: JSON.stringify(scenario) }));
}

const ROBOTS = [
  { name: 'default servicer', urdf: null },
  { name: 'ur5', urdf: path.join(FIXTURES, 'ur5_robot.urdf') },
  { name: 'panda', urdf: path.join(FIXTURES, 'panda.urdf') },
  { name: 'dual-arm servicer', urdf: path.join(FIXTURES, 'dual_arm_servicer.urdf') },
];

async function load(urdf) {
  if (!urdf) return Robot.default();
  const { readFile } = await import('node:fs/promises');
  return Robot.from_urdf_string(await readFile(urdf, 'utf8'));
}

for (const { name, urdf } of ROBOTS) {
  test(`dynamics of the ${name} equal native cfsr eval`, async () => {
    const robot = await load(urdf);
    const rand = lcg(robot.nv);
    const frame = robot.frame_names[robot.frame_names.length - 1];
    const states = [0, 1, 2, 3, 4, 5].map((seed) => ({
      q: Array.from(robot.random_configuration(seed), exact),
      v: Array.from({ length: robot.nv }, () => exact(rand())),
      tau: Array.from({ length: robot.nv }, () => exact(20 * rand())),
    }));
    const native = nativeEval(urdf, frame, states);
    const flat = (key) => Float64Array.from(states.flatMap((s) => s[key]));
    assertClose('forward dynamics batch', robot.forward_dynamics_batch(flat('q'), flat('v'), flat('tau')), native.results.map((r) => r.acceleration));
    assert.equal(native.nq, robot.nq);
    assert.equal(native.nv, robot.nv);
    assertClose('total mass', [robot.total_mass], [native.total_mass]);
    states.forEach(({ q, v, tau }, k) => {
      const n = native.results[k];
      assertClose('mass matrix', robot.mass_matrix(q), n.mass_matrix);
      assertClose('bias forces', robot.bias_forces(q, v), n.bias);
      assertClose('forward dynamics', robot.forward_dynamics(q, v, tau), n.acceleration);
      assertClose('centre of mass', robot.center_of_mass(q), n.com);
      assertClose('momentum', robot.momentum(q, v), [...n.momentum.linear, ...n.momentum.angular]);
      assertClose('kinetic energy', [robot.kinetic_energy(q, v)], [n.kinetic_energy]);
      assertClose('frame Jacobian (aligned)', robot.frame_jacobian(q, frame), n.frame.jacobian);
      const pose = robot.frame_pose(q, frame);
      const rotation = [0, 1, 2].flatMap((r) => [pose[4 * r], pose[4 * r + 1], pose[4 * r + 2]]);
      assertClose('frame rotation', rotation, n.frame.rotation);
      assertClose('frame position', [pose[3], pose[7], pose[11]], n.frame.position);
      assertClose('inverse dynamics at a = 0 (= bias)', robot.inverse_dynamics(q, v, new Float64Array(robot.nv)), n.bias);
      // Not wasm vs native but RNEA vs ABA: the native acceleration gives tau back, to the
      // round-off of the two algorithms (conditioning of H), hence the looser bound.
      assertClose('(RNEA of native ABA) vs tau, 1e-9', robot.inverse_dynamics(q, v, n.acceleration), tau, 1e-9);
    });
    compareWorkspace(robot, states, native);
  });
}

/**
 * The DynamicsWorkspace path (inputs written into its views, outputs read from them) on the
 * states of the `cfsr eval` comparison: forward dynamics, mass matrix and inverse dynamics
 * equal native; external forces checked against an identity (a force on the base in `f_ext`
 * is the same as the base wrench in `tau`: both are [force; moment about the base origin] in
 * base axes).
 */
function compareWorkspace(robot, states, native) {
  const ws = new DynamicsWorkspace(robot);
  const { q, v, tau, ddq, f_ext, mass_matrix } = ws;
  assert.deepEqual([q.length, v.length, tau.length, ddq.length], [robot.nq, robot.nv, robot.nv, robot.nv]);
  assert.deepEqual([f_ext.length, mass_matrix.length], [6 * robot.n_bodies, robot.nv * robot.nv]);
  assert.deepEqual(Array.from(q), Array.from(robot.neutral()), 'a new workspace starts at the neutral q');
  states.forEach((s, k) => {
    const n = native.results[k];
    q.set(s.q);
    v.set(s.v);
    tau.set(s.tau);
    ws.forward_dynamics(robot);
    assertClose('workspace: forward dynamics', ddq, n.acceleration);
    assert.deepEqual(ddq, robot.forward_dynamics(s.q, s.v, s.tau), 'workspace ABA is bit-identical to Robot.forward_dynamics');
    ws.compute_mass_matrix(robot);
    assertClose('workspace: mass matrix', mass_matrix, n.mass_matrix);
    // tau ← RNEA(q, v, ddq = native ABA) gives the input tau back (RNEA vs ABA round-off).
    ddq.set(n.acceleration);
    ws.inverse_dynamics(robot);
    assertClose('workspace: RNEA(native ABA) vs tau, 1e-9', tau, s.tau, 1e-9);
    ddq.fill(0);
    ws.inverse_dynamics(robot);
    assertClose('workspace: inverse dynamics at ddq = 0', tau, n.bias);
    // The base wrench moved from tau into f_ext (base row): the same motion.
    tau.set(s.tau);
    f_ext.fill(0);
    f_ext.set(s.tau.slice(0, 6), 0);
    tau.fill(0, 0, 6);
    ws.forward_dynamics(robot, true);
    assertClose('workspace: base wrench as f_ext', ddq, n.acceleration);
    assert.deepEqual(ddq, robot.forward_dynamics(s.q, s.v, tau, f_ext), 'workspace f_ext path is bit-identical to Robot.forward_dynamics with f_ext');
  });
}

/** A 100-step scenario run by the wasm simulator and natively. */
async function compareSimulation({ urdf, environment, dt, q0, v0, control, useRun }) {
  control = JSON.parse(JSON.stringify(control, (_, x) => (typeof x === 'number' ? exact(x) : x)));
  const robot = await load(urdf);
  let sim;
  if (environment) {
    const orbit = Orbit.circular(environment.altitude);
    const e = new Environment(orbit, environment.relative_gravity, environment.gravity_gradient, environment.j2);
    sim = Simulator.in_orbit(robot, e, dt);
  } else {
    sim = new Simulator(robot, dt);
  }
  [q0, v0] = [q0.map(exact), v0.map(exact)];
  sim.reset(q0, v0);
  // The PD law in the order of operations of native_simulation (bit-identical arithmetic).
  const { pd } = control;
  const input = control.held
    ? control.held
    : (t, q, v) => {
        const tau = new Float64Array(robot.nv);
        pd.q_ref.forEach((ref, k) => {
          tau[6 + k] = pd.kp * (ref - q[robot.q_index(k)]) - pd.kd * v[6 + k] + pd.ramp[k] * t;
        });
        return tau;
      };
  if (useRun) {
    const rec = sim.run(100 * dt, input, 25);
    assert.equal(rec.stop, 'duration');
    assert.equal(rec.len, 5);
  } else {
    for (let k = 0; k < 100; k++) sim.step(input);
  }
  const native = nativeSimulation({ urdf, environment, dt, steps: 100, q0, v0, control });
  assertClose('simulation: t', [sim.t], [native.t]);
  assertClose('simulation: q after 100 steps', sim.q, native.q);
  assertClose('simulation: v after 100 steps', sim.v, native.v);
  assertClose('simulation: CoM', sim.center_of_mass(), native.com);
  assertClose('simulation: momentum', sim.momentum(), native.momentum);
  assertClose('simulation: kinetic energy', [sim.kinetic_energy()], [native.kinetic_energy]);
  // The run moved the state: the comparison is not between two initial states.
  assert.ok(relativeError(sim.v, v0) > 1e-6, 'the simulation did not move');
}

function servicerState(robot) {
  const q = robot.neutral();
  q.set([0.3, -5, 0.2, -Math.SQRT1_2, 0, 0, Math.SQRT1_2], 0);
  q.set([0.2, -0.4, 0.1, 0.9, -0.2, 0.3, 0.1], 7);
  const v = Array.from({ length: robot.nv }, (_, i) => 0.01 * Math.sin(i + 1));
  return { q0: Array.from(q), v0: v };
}

test('100-step orbital simulation of the default servicer under a JS feedback control (PD at the RK4 stages) equals native', async () => {
  const { q0, v0 } = servicerState(Robot.default());
  await compareSimulation({
    urdf: null,
    environment: { altitude: 500e3, relative_gravity: 'nonlinear', gravity_gradient: true, j2: false },
    dt: 0.01,
    q0,
    v0,
    control: { pd: { kp: 2, kd: 0.5, q_ref: [0.5, 0.3, -0.2, 1.2, 0.1, -0.4, 0.2], ramp: [0.1, -0.2, 0.05, 0.3, 0, 0.02, -0.01] } },
  });
});

test('100-step simulation with J2 (perturbed target) and linear gravity, held base wrench and torques, equals native', async () => {
  const { q0, v0 } = servicerState(Robot.default());
  await compareSimulation({
    urdf: null,
    environment: { altitude: 420e3, relative_gravity: 'linear', gravity_gradient: true, j2: true },
    dt: 0.01,
    q0,
    v0,
    control: { held: v0.map((_, i) => (i < 3 ? 2 : i < 6 ? 0.5 : 0.05 * Math.cos(i))) },
  });
});

test('Simulator.run over 100 steps of ur5 in free space equals native stepping', async () => {
  const robot = await load(ROBOTS[1].urdf);
  const q0 = Array.from(robot.random_configuration(7));
  await compareSimulation({
    urdf: ROBOTS[1].urdf,
    environment: null,
    dt: 0.005,
    q0,
    v0: Array.from({ length: robot.nv }, (_, i) => 0.2 * Math.cos(i)),
    control: { held: Array.from({ length: robot.nv }, (_, i) => (i < 6 ? 0 : 3 * Math.sin(i))) },
    useRun: true,
  });
});

// ---- errors: thrown Errors with the core's messages -----------------------------------------

test('bad inputs throw Errors with the core message', () => {
  const robot = Robot.default();
  const q = robot.neutral();
  const v = new Float64Array(robot.nv);
  assert.throws(() => robot.mass_matrix([0, 0, 0]), { name: 'Error', message: `\`q\` has length 3, expected ${robot.nq}` });
  assert.throws(() => robot.forward_dynamics(q, v, new Float64Array(3)), { message: `\`tau\` has length 3, expected ${robot.nv}` });
  const nan = Float64Array.from(q);
  nan[8] = NaN;
  assert.throws(() => robot.forward_dynamics(nan, v, v), { message: '`q[8]` is not finite' });
  const skew = Float64Array.from(q);
  skew[6] = 2;
  assert.throws(() => robot.mass_matrix(skew), /quaternion/i);
  assert.throws(() => robot.frame_pose(q, 'no_such_frame'), /no_such_frame/);
  assert.throws(() => robot.frame_jacobian(q, 'end_effector', 'sideways'), /"aligned" or "local"/);
  assert.throws(() => robot.forward_dynamics(q, v, v, new Float64Array(5)), { message: `\`f_ext\` has length 5, expected ${6 * robot.n_bodies}` });
  assert.throws(() => Orbit.circular(-7e6), /orbit|elements/i);
  const Q = Float64Array.from([...q, ...q]);
  const V = new Float64Array(2 * robot.nv);
  assert.throws(() => robot.forward_dynamics_batch(Q.subarray(1), V, V), { message: `\`Q\` has length ${2 * robot.nq - 1}, not a multiple of nq = ${robot.nq}` });
  assert.throws(() => robot.forward_dynamics_batch(Q, V.subarray(1), V), { message: `\`V\` has length ${2 * robot.nv - 1}, expected ${2 * robot.nv}` });
  Q[robot.nq + 3] = 5;
  assert.throws(() => robot.forward_dynamics_batch(Q, V, V), /^Error: forward_dynamics_batch: row 1: .*quaternion/);
  assert.throws(() => new Environment(Orbit.circular(5e5), 'quadratic'), /`environment.relative_gravity` = "quadratic": expected one of "nonlinear", "linear", "off"/);
  // The drag and SRP sections of a scenario's [environment], checked key by key as there.
  const orbit = Orbit.circular(5e5);
  assert.equal(new Environment(orbit, undefined, undefined, true, { cd: 2.2, area_m2: 4 }, { area_m2: 4 }).j2, true);
  assert.throws(() => new Environment(orbit, 'nonlinear', true, false, { cdd: 1 }), /unknown key `environment.drag.cdd`/);
  assert.throws(() => new Environment(orbit, 'nonlinear', true, false, { area_m2: -1 }), /`environment.drag.area_m2` = -1: expected/);
  assert.throws(() => new Environment(orbit, 'nonlinear', true, false, undefined, 'big'), /`srp` must be an object/);
  assert.throws(() => new Environment(orbit, 'nonlinear', true, false, undefined, { sun_direction_eci: [0, 0, 0] }), /sun direction/);
});

test('DynamicsWorkspace: bad inputs throw Errors with the core message and leave the outputs', () => {
  const robot = Robot.default();
  const ws = new DynamicsWorkspace(robot);
  const { q, v, tau, ddq, f_ext } = ws;
  tau[7] = 3;
  ws.forward_dynamics(robot);
  const good = Float64Array.from(ddq);
  assert.ok(good[7] !== 0, 'the torque moved the joint');
  q[8] = NaN;
  assert.throws(() => ws.forward_dynamics(robot), { name: 'Error', message: '`q[8]` is not finite' });
  assert.throws(() => ws.compute_mass_matrix(robot), { message: '`q[8]` is not finite' });
  q.set(robot.neutral());
  q[6] = 2;
  assert.throws(() => ws.forward_dynamics(robot), /quaternion/i);
  q.set(robot.neutral());
  v[3] = Infinity;
  assert.throws(() => ws.forward_dynamics(robot), { message: '`v[3]` is not finite' });
  v[3] = 0;
  tau[0] = NaN;
  assert.throws(() => ws.forward_dynamics(robot), { message: '`tau[0]` is not finite' });
  tau[0] = 0;
  f_ext[11] = NaN;
  assert.throws(() => ws.forward_dynamics(robot, true), { message: '`f_ext[11]` is not finite' });
  assert.deepEqual(ddq, good, 'failed calls leave ddq as it was');
  ws.forward_dynamics(robot);
  assert.deepEqual(ddq, good, 'without use_f_ext the forces are ignored');
  const tauBefore = Float64Array.from(tau);
  ddq[2] = NaN;
  assert.throws(() => ws.inverse_dynamics(robot), { message: '`a[2]` is not finite' });
  assert.deepEqual(tau, tauBefore, 'a failed inverse dynamics leaves tau as it was');
  // The views have fixed lengths: JavaScript itself refuses a longer write.
  assert.throws(() => q.set(new Float64Array(robot.nq + 1)), RangeError);
  const ur5 = Robot.from_urdf_string(readFileSync(ROBOTS[1].urdf, 'utf8'));
  assert.throws(() => ws.forward_dynamics(ur5), {
    message: `workspace built for nq = 14, nv = 13, 8 bodies; robot \`${ur5.name}\` has nq = ${ur5.nq}, nv = ${ur5.nv}, ${ur5.n_bodies} bodies`,
  });
});

test('DynamicsWorkspace views after a wasm memory growth: detached, detected, refreshed', () => {
  const robot = Robot.default();
  const ws = new DynamicsWorkspace(robot);
  let { q, v, tau, ddq } = ws;
  const state = { q: robot.random_configuration(3), v: Float64Array.from({ length: robot.nv }, (_, i) => Math.sin(i)), tau: Float64Array.from({ length: robot.nv }, (_, i) => 5 * Math.cos(i)) };
  const want = robot.forward_dynamics(state.q, state.v, state.tau);
  const untouched = new DynamicsWorkspace(robot); // its views are never read before the growth
  // Grow the memory: ever larger batch calls (argument copies of n states) until the views
  // detach.
  for (let n = 1 << 12; q.length !== 0; n *= 2) {
    assert.ok(n <= 1 << 22, 'the wasm memory never grew');
    const Q = new Float64Array(n * robot.nq);
    for (let k = 0; k < n; k++) Q.set(state.q, k * robot.nq);
    robot.forward_dynamics_batch(Q, new Float64Array(n * robot.nv), new Float64Array(n * robot.nv));
  }
  assert.deepEqual([v.length, tau.length, ddq.length], [0, 0, 0], 'every old view is detached');
  assert.throws(() => q.set(state.q), TypeError); // a detached view refuses set() ...
  q[0] = 1; // ... and silently drops an indexed write
  assert.equal(q[0], undefined);
  assert.throws(() => ws.forward_dynamics(robot), { message: 'the `q` view is detached (the wasm memory grew since it was read): read `workspace.q` again' });
  ({ q, v, tau } = ws);
  assert.throws(() => ws.forward_dynamics(robot), /the `ddq` view is detached/);
  ddq = ws.ddq;
  q.set(state.q);
  v.set(state.v);
  tau.set(state.tau);
  ws.forward_dynamics(robot);
  assert.deepEqual(ddq, want, 'refreshed views give the result');
  // A workspace whose views were not read before the growth holds no detached view.
  untouched.forward_dynamics(robot);
  assert.ok(untouched.ddq.every((x) => x === 0), 'at rest, no force: no acceleration');
});

test('a malformed URDF throws an Error naming the culprit', () => {
  assert.throws(() => Robot.from_urdf_string('<robot name="r"><link name="a"/>'), /^Error: URDF/);
  assert.throws(() => Robot.from_urdf_string('not xml at all'), { message: /^URDF/ });
  const badMass = `<robot name="r"><link name="base"><inertial><mass value="1"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <link name="arm"><inertial><mass value="-2"/><inertia ixx="1" iyy="1" izz="1" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>`;
  assert.throws(() => Robot.from_urdf_string(badMass), { message: 'URDF link `arm`: <mass>: mass -2 kg is negative' });
});

test('simulator errors: bad control values, a throwing control function, an unstable step', () => {
  const robot = Robot.default();
  const sim = new Simulator(robot, 0.01);
  const tau = new Float64Array(robot.nv);
  tau[7] = NaN;
  assert.throws(() => sim.step(tau), { message: '`tau[7]` is not finite' });
  assert.throws(() => sim.step('twelve'), /must be undefined, an array of nv numbers or a function/);
  assert.throws(() => sim.step(() => [1, 2]), /`tau returned by control` has length 2/);
  class Boom extends Error {}
  assert.throws(() => sim.step(() => { throw new Boom('from the control'); }), Boom);
  assert.equal(sim.t, 0, 'failed steps leave the clock');
  assert.throws(() => new Simulator(robot, -1), /`dt` must be a finite step > 0 s/);

  // Huge steps under huge torques diverge: the step that overflows throws and is undone.
  const wild = new Simulator(robot, 50);
  const big = Float64Array.from({ length: robot.nv }, (_, i) => (i < 6 ? 0 : 1e6));
  let error = null;
  for (let k = 0; k < 200 && !error; k++) {
    try {
      wild.step(big);
    } catch (e) {
      error = e;
    }
  }
  assert.ok(error, 'the wild run never failed');
  assert.match(error.message, /^unstable step at t = [0-9.e+]+ s: .* \(reduce dt or the inputs\); the state is unchanged$/);
  assert.ok([...wild.q, ...wild.v].every(Number.isFinite), 'the state after the failed step is finite');
});

test('drawing geometry: placements, segments and inertia boxes of the default servicer', () => {
  const robot = Robot.default();
  const q = robot.neutral();
  const placements = robot.body_placements(q);
  assert.equal(placements.length, 16 * robot.n_bodies);
  // At the neutral pose the arm is straight up +z from the mount at (0.4, 0, 0.75): the end
  // effector frame is at z = 0.75 + 0.2 + 0.2 + 1.0 + 0.9 + 0.15 + 0.12 + 0.15.
  const ee = robot.frame_pose(q, 'end_effector');
  assertClose('end effector at neutral (closed form)', [ee[3], ee[7], ee[11]], [0.4, 0, 0.75 + 2.72]);
  const segments = robot.link_segments(q);
  assert.equal(segments.length % 7, 0);
  // Each link is drawn with its own cylinder's radius (0.05 m or 0.06 m for the servicer).
  const radii = [];
  for (let s = 6; s < segments.length; s += 7) radii.push(segments[s]);
  assert.ok(radii.length > 0 && radii.every((r) => Math.abs(r - 0.05) < 1e-12 || Math.abs(r - 0.06) < 1e-12), `radii ${radii}`);
  const boxes = robot.inertia_boxes();
  assert.equal(boxes.length, 15 * robot.n_bodies);
  // The bus is a uniform 1.2 × 1.2 × 1.5 m box up to its small products of inertia.
  const half = [...boxes.subarray(12, 15)].sort((a, b) => a - b).map((h) => 2 * h);
  assert.ok(Math.abs(half[0] - 1.2) < 0.05 && Math.abs(half[1] - 1.2) < 0.05 && Math.abs(half[2] - 1.5) < 0.05, `bus box ${half}`);
  assert.deepEqual(robot.body_parents, Int32Array.from([-1, 0, 1, 2, 3, 4, 5, 6]));
  assert.deepEqual(robot.joint_kinds, Array(7).fill('revolute'));
});

test('joint kinds and q layout of a tree with prismatic and continuous joints', async () => {
  const robot = await load(ROBOTS[3].urdf);
  const kinds = robot.joint_kinds;
  assert.ok(kinds.includes('prismatic') && kinds.includes('continuous'), kinds.join());
  kinds.forEach((kind, k) => {
    const next = k + 1 < robot.n_joints ? robot.q_index(k + 1) : robot.nq;
    assert.equal(next - robot.q_index(k), kind === 'continuous' ? 2 : 1, `joint ${k} (${kind})`);
  });
  assert.throws(() => robot.q_index(robot.n_joints), /joint/i);
});
