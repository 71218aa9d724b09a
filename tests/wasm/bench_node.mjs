// Wasm side of the forward-dynamics timing (tests/wasm/bench.sh), on the states of
// crates/cfsr-wasm/examples/forward_dynamics_timing.rs; medians of 201 rounds over 1000
// states, per state, printed as JSON like the native example:
//  * ns_per_call: Robot.forward_dynamics(q, v, tau) from JavaScript, one call per state
//    (argument copies and the new result array included);
//  * ns_per_call_workspace: DynamicsWorkspace, one call per state: JavaScript writes q, v, tau
//    into the workspace's views, calls forward_dynamics(robot) and reads ddq from its view
//    (with the detached-view check a real loop makes);
//  * ns_per_state_batch: Robot.forward_dynamics_batch over all states in one call.
//
//   node tests/wasm/bench_node.mjs <wasm-bindgen nodejs pkg dir> [URDF]

import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';

const [pkg, urdf] = process.argv.slice(2);
const { Robot, DynamicsWorkspace } = createRequire(import.meta.url)(path.resolve(pkg, 'cfsr_wasm.js'));
const robot = urdf ? Robot.from_urdf_string(readFileSync(urdf, 'utf8')) : Robot.default();
const STATES = 1000;
const ROUNDS = 201;
const nv = robot.nv;
const states = Array.from({ length: STATES }, (_, k) => ({
  q: robot.random_configuration(k),
  v: Float64Array.from({ length: nv }, (_, i) => 0.5 * Math.sin(1.3 * i + 0.7 * k)),
  tau: Float64Array.from({ length: nv }, (_, i) => 10 * Math.cos(0.9 * i + 1.1 * k)),
}));
let sink = 0;

/** Median over ROUNDS of the time of `round()` (all states), per state, in ns. */
function medianPerState(round) {
  const times = [];
  for (let r = 0; r < ROUNDS; r++) {
    const start = process.hrtime.bigint();
    round();
    times.push(Number(process.hrtime.bigint() - start));
  }
  return times.sort((a, b) => a - b)[ROUNDS >> 1] / STATES;
}

const perCall = medianPerState(() => {
  for (const { q, v, tau } of states) sink += robot.forward_dynamics(q, v, tau)[0];
});

const ws = new DynamicsWorkspace(robot);
let { q, v, tau, ddq } = ws;
const perCallWorkspace = medianPerState(() => {
  for (const s of states) {
    if (ddq.length === 0) ({ q, v, tau, ddq } = ws); // the wasm memory grew: re-read the views
    q.set(s.q);
    v.set(s.v);
    tau.set(s.tau);
    ws.forward_dynamics(robot);
    sink += ddq[0];
  }
});

const flat = (key) => Float64Array.from(states.flatMap((s) => Array.from(s[key])));
const [Q, V, TAU] = [flat('q'), flat('v'), flat('tau')];
const perStateBatch = medianPerState(() => {
  sink += robot.forward_dynamics_batch(Q, V, TAU)[0];
});

console.log(JSON.stringify({
  robot: robot.name,
  nv,
  ns_per_call: Number(perCall.toFixed(1)),
  ns_per_call_workspace: Number(perCallWorkspace.toFixed(1)),
  ns_per_state_batch: Number(perStateBatch.toFixed(1)),
  rounds: ROUNDS,
  checksum: sink,
}));
