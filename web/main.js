// The cfsr browser page: the default scenario (approach and capture of a tumbling target)
// flown live by the WebAssembly build of cfsr (crates/cfsr-wasm `Mission`: the same
// controller, modes and physics as `cfsr run`), drawn by render.js, plotted by plot.js. No
// physics here: every number comes from the wasm module; this file only wires the UI.

import init, { Mission, Robot, mesh_triangles, urdf_mesh_visuals } from './pkg/cfsr_wasm.js';
import { Plot } from './plot.js';
import { Renderer } from './render.js';

/** More steps than this per animation frame and the page drops the backlog (slower than real time). */
const MAX_STEPS_PER_FRAME = 400;
/** Plot sample period, in steps. */
const PLOT_EVERY = 5;
/** Grasp force drawn 1 m long (N; drawing only). */
const GRASP_FORCE_N_PER_M = 2;
/**
 * The scenario a loaded URDF robot flies: the default approach with its modes, the arm holding
 * its initial (zero) joints — a grasp needs an arm sized for the default target.
 */
const URDF_SCENARIO = '[arm]\ntask = "hold"\n';
/** Human names of the modes (the values are those of the wasm `Mission`). */
const MODE_LABELS = {
  controlled_floating: 'controlled-floating',
  free_flying: 'free-flying',
  free_floating: 'free-floating',
};

const $ = (id) => document.getElementById(id);

const app = {
  robot: null,
  defaultRobot: true,
  mission: null,
  /** Scenario TOML from the page's editor (undefined: the built-in scenario `builtin`). */
  scenarioToml: undefined,
  /** The built-in scenario the default robot flies: `default` or `capture-detumble` (?scenario=NAME). */
  builtin: 'default',
  q0: null,
  boxes: null,
  jointKinds: [],
  running: true,
  timeScale: 1,
  mode: 'controlled_floating',
  pending: 0,
  steps: 0,
  frames: 0,
  slowerThanRealTime: false,
  renderer: null,
  /** URDF mesh visuals of the current robot: triangles per drawn mesh, URIs not fetched. */
  meshes: { triangles: [], missing: [] },
};

// ---- messages ------------------------------------------------------------------------------

function showMessage(text, kind = 'error') {
  const box = $('message');
  box.textContent = text;
  box.className = kind;
  box.hidden = false;
}

function clearMessage() {
  $('message').hidden = true;
  $('message').textContent = '';
}

// ---- robot and mission ---------------------------------------------------------------------

/** A fresh run of the scenario (the edited one if any) for the current robot, in the selected mode. */
function startMission() {
  const text = app.scenarioToml ?? (app.defaultRobot ? undefined : URDF_SCENARIO);
  let mission;
  if (!app.defaultRobot) mission = Mission.with_robot(app.robot, text);
  else mission = text === undefined ? Mission.builtin(app.builtin) : new Mission(text);
  mission.set_mode(app.mode);
  app.mission?.free();
  Object.assign(app, { mission, q0: mission.q0, pending: 0, steps: 0 });
  $('summary').hidden = true;
  clearPlots();
  updateSliders();
}

function setRobot(robot, isDefault) {
  app.robot?.free();
  Object.assign(app, { robot, defaultRobot: isDefault, boxes: robot.inertia_boxes(), jointKinds: robot.joint_kinds });
  app.meshes = { triangles: [], missing: [] };
  app.renderer?.setMeshVisuals([]);
  $('robot-name').textContent = `${robot.name}: ${robot.n_joints} joints, nq = ${robot.nq}, nv = ${robot.nv}, ${robot.total_mass.toFixed(1)} kg`;
  buildJointSliders();
  startMission();
  const q = app.q0;
  app.renderer?.frameView([q[0] / 2, q[1] / 2, q[2] / 2], Math.max(8, 1.3 * Math.hypot(q[0], q[1], q[2])));
}

function reset() {
  clearMessage();
  startMission();
}

/** Flies the scenario in the editor: errors (a bad key or value) leave the current run going. */
function flyEditedScenario() {
  const previous = app.scenarioToml;
  app.scenarioToml = $('scenario-text').value;
  try {
    startMission();
  } catch (e) {
    app.scenarioToml = previous;
    showMessage(`Could not fly the edited scenario: ${e.message}\nThe previous run keeps going.`);
    return;
  }
  showMessage(`Flying the edited scenario "${app.mission.name}".`, 'info');
  setRunning(true);
}

// ---- URDF mesh visuals ---------------------------------------------------------------------

/**
 * The URLs a mesh URI may be at, in order, for a URDF at `urdfUrl`, resolved as
 * `cfsr::urdf::package_path` resolves paths (docs/rendering.md#meshes) with the URDF's
 * directory and its ancestors as the only roots: `package://pkg/rest` under each root as
 * `root/rest` when the root is named `pkg`, then `root/pkg/rest`, `root/share/pkg/rest`,
 * `root/robots/pkg/rest`, `root/share/example-robot-data/robots/pkg/rest`; a relative path
 * (or relative `file://` path) relative to the URDF; an absolute `file://` path nowhere.
 */
function meshUrls(uri, urdfUrl) {
  if (uri.startsWith('package://')) {
    const rest = uri.slice('package://'.length);
    const slash = rest.indexOf('/');
    const [pkg, rel] = slash < 0 ? [rest, ''] : [rest.slice(0, slash), rest.slice(slash + 1)];
    if (!pkg) return [];
    const out = [];
    for (let root = new URL('.', urdfUrl); ; root = new URL('..', root)) {
      const name = decodeURIComponent(root.pathname.split('/').filter(Boolean).pop() ?? '');
      const at = (prefix) => new URL(prefix + rel, root).href;
      if (name === pkg) out.push(at(''));
      out.push(at(`${pkg}/`), at(`share/${pkg}/`), at(`robots/${pkg}/`), at(`share/example-robot-data/robots/${pkg}/`));
      if (root.pathname === '/') return out;
    }
  }
  const path = uri.startsWith('file://') ? uri.slice('file://'.length) : uri;
  return path.startsWith('/') ? [] : [new URL(path, urdfUrl).href];
}

/** The bytes at the first of `urls` that the server has, or null. */
async function fetchFirst(urls) {
  for (const url of urls) {
    const response = await fetch(url);
    if (response.ok) return new Uint8Array(await response.arrayBuffer());
  }
  return null;
}

/**
 * Fetches the `<visual>` meshes of the URDF `text` (at `urdfUrl`) and hands their triangles to
 * the renderer; a body whose meshes are all missing keeps its inertia box.
 */
async function loadMeshVisuals(text, urdfUrl, robot) {
  const visuals = urdf_mesh_visuals(text);
  const drawn = [];
  const missing = [];
  for (const v of visuals) {
    const bytes = await fetchFirst(meshUrls(v.filename, urdfUrl));
    if (bytes === null) {
      missing.push(v.filename);
      continue;
    }
    const positions = mesh_triangles(bytes, v.filename, Float64Array.from(v.scale));
    drawn.push({ body: v.body, placement: v.placement, positions });
  }
  if (app.robot !== robot) return;
  app.renderer?.setMeshVisuals(drawn);
  app.meshes = { triangles: drawn.map((d) => d.positions.length / 9), missing };
  if (missing.length) showMessage(`${missing.length} of ${visuals.length} mesh files not found (drawn as boxes): ${missing.join(', ')}`, 'info');
}

/** Loads the URDF at `url` (the page's `?urdf=` parameter) with its mesh visuals. */
async function loadUrdfUrl(url) {
  const response = await fetch(url);
  if (!response.ok) {
    showMessage(`Could not fetch ${url}: HTTP ${response.status}`);
    return;
  }
  const text = await response.text();
  if (!loadUrdf(text, url)) return;
  try {
    await loadMeshVisuals(text, url, app.robot);
  } catch (e) {
    showMessage(`Could not draw the meshes of ${url}: ${e.message}`);
  }
}

/** Loads a URDF robot from its text; its meshes are drawn only for a URDF fetched by URL. */
function loadUrdf(text, fileName) {
  let robot;
  try {
    robot = Robot.from_urdf_string(text);
  } catch (e) {
    showMessage(`Could not load ${fileName}: ${e.message}\nThe previous robot keeps running.`);
    return false;
  }
  try {
    setRobot(robot, false);
  } catch (e) {
    showMessage(`Could not fly ${fileName}: ${e.message}\nLoad the default servicer to go on.`);
    return false;
  }
  showMessage(`Loaded ${fileName}: robot "${robot.name}" on a free-flying base, flying the default approach with its arm held.`, 'info');
  return true;
}

// ---- joint sliders -------------------------------------------------------------------------

/** Joint k's position (rad or m) in q; a continuous joint's (cos, sin) pair becomes an angle. */
function jointPosition(q, k) {
  const i = app.robot.q_index(k);
  return app.jointKinds[k] === 'continuous' ? Math.atan2(q[i + 1], q[i]) : q[i];
}

function buildJointSliders() {
  const box = $('joints');
  box.replaceChildren();
  const lower = app.robot.lower_limits;
  const upper = app.robot.upper_limits;
  app.robot.joint_names.forEach((name, k) => {
    const i = app.robot.q_index(k);
    const lo = Number.isFinite(lower[i]) ? lower[i] : -Math.PI;
    const hi = Number.isFinite(upper[i]) ? upper[i] : Math.PI;
    const label = document.createElement('label');
    const slider = Object.assign(document.createElement('input'), { type: 'range', min: lo, max: hi, step: (hi - lo) / 1000 });
    slider.dataset.joint = k;
    slider.setAttribute('aria-label', name);
    const value = document.createElement('output');
    label.append(Object.assign(document.createElement('span'), { textContent: name }), slider, value);
    slider.addEventListener('input', () => poseJoint(k, Number(slider.value)));
    box.append(label);
  });
}

function updateSliders() {
  if (!app.mission) return;
  const q = app.mission.q;
  for (const slider of $('joints').querySelectorAll('input')) {
    const x = jointPosition(q, Number(slider.dataset.joint));
    slider.disabled = app.running || app.mission.finished;
    if (app.running || document.activeElement !== slider) slider.value = x;
    slider.nextElementSibling.textContent = x.toFixed(3);
  }
}

/** Sets joint k to x while paused, its rate to zero; the controller takes over on play. */
function poseJoint(k, x) {
  if (app.running) return;
  try {
    const q = app.robot.set_joint_position(app.mission.q, k, x);
    const v = app.mission.v;
    v[6 + k] = 0;
    app.mission.set_state(q, v);
  } catch (e) {
    showMessage(`Cannot pose ${app.robot.joint_names[k]}: ${e.message}`);
  }
  updateSliders();
}

// ---- plots and read-outs -------------------------------------------------------------------

const plots = {
  drift: new Plot($('plot-drift'), {
    title: 'Base drift, LVLH',
    unit: 'm',
    span: 150,
    series: [{ name: 'Δx', color: '#e6403a' }, { name: 'Δy', color: '#4cc84c' }, { name: 'Δz', color: '#4d80f2' }],
  }),
  attitude: new Plot($('plot-attitude'), {
    title: 'Base attitude drift',
    unit: 'deg',
    span: 150,
    series: [{ name: 'angle', color: '#e0a040' }],
  }),
  grasp: new Plot($('plot-grasp'), {
    title: 'End effector to grasp point',
    unit: 'm',
    span: 150,
    series: [{ name: '|error|', color: '#60d0c0' }],
  }),
  effort: new Plot($('plot-effort'), {
    title: 'Control effort',
    unit: 'N | N m',
    span: 150,
    series: [{ name: '|f base|', color: '#4d80f2' }, { name: '|n base|', color: '#c070e0' }, { name: '|τ joints|', color: '#e0a040' }],
  }),
};

function clearPlots() {
  Object.values(plots).forEach((p) => p.clear());
}

const norm3 = (a, i = 0) => Math.hypot(a[i], a[i + 1], a[i + 2]);
const distance = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
/** Rotation angle between two unit quaternions [x, y, z, w] (deg). */
const angleBetween = (a, b) => (2 * Math.acos(Math.min(1, Math.abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]))) * 180) / Math.PI;

/** Plots the last evaluated command and the current state. */
function sample() {
  const m = app.mission;
  const tau = m.tau;
  if (tau.length === 0) return;
  const t = m.command_time;
  const q = m.q;
  const q0 = app.q0;
  plots.drift.push(t, [q[0] - q0[0], q[1] - q0[1], q[2] - q0[2]]);
  plots.attitude.push(t, [angleBetween(q.subarray(3, 7), q0.subarray(3, 7))]);
  plots.grasp.push(t, [distance(m.end_effector, m.grasp_point)]);
  plots.effort.push(t, [norm3(tau, 0), norm3(tau, 3), Math.hypot(...tau.subarray(6))]);
}

/** The scenario phase at time t (s). */
function phase(m, t) {
  if (m.finished) return 'complete';
  const [a0, a1] = m.approach_window;
  const [r0, r1] = m.reach_window;
  if (!app.defaultRobot) return t < a1 ? 'approach (arm held)' : 'station keeping (arm held)';
  if (t >= r1) return 'tracking the grasp point';
  if (t >= r0) return 'reaching for the grasp point';
  return t >= a0 && t < a1 ? 'approach' : 'waiting';
}

function readout() {
  const m = app.mission;
  const q = m.q;
  const ee = m.end_effector;
  const rows = [
    ['t', `${m.t.toFixed(2)} s of ${m.duration.toFixed(0)} s`],
    ['phase', phase(m, m.t)],
    ['mode', MODE_LABELS[m.mode] ?? m.mode],
    ...(m.free_target ? [['capture', m.capture_phase]] : []),
    ['base position (LVLH)', `${q[0].toFixed(3)}, ${q[1].toFixed(3)}, ${q[2].toFixed(3)} m`],
    ['end effector → grasp', ee.length ? `${distance(ee, m.grasp_point).toExponential(2)} m` : '—'],
    ['actuators', m.saturated ? 'saturated' : 'within limits'],
    ['steps', `${app.steps}`],
  ];
  $('readout').replaceChildren(
    ...rows.flatMap(([k, v]) => [
      Object.assign(document.createElement('dt'), { textContent: k }),
      Object.assign(document.createElement('dd'), { textContent: v }),
    ]),
  );
}

// ---- the loop ------------------------------------------------------------------------------

function setRunning(running) {
  app.running = running;
  $('play').textContent = running ? 'Pause' : 'Play';
  updateSliders();
}

function finish() {
  setRunning(false);
  $('summary').textContent = app.mission.summary_table();
  $('summary').hidden = false;
  if (app.mission.stop === 'non_finite') {
    showMessage(`Unstable: the state became non-finite after t = ${app.mission.t.toFixed(3)} s (reduce simulation.dt or the gains); the view shows the last finite state. Reset to start again.`);
  } else {
    showMessage(`Scenario complete at t = ${app.mission.t.toFixed(1)} s (summary below). Reset to fly it again.`, 'info');
  }
}

function advance(wallSeconds) {
  const m = app.mission;
  const dt = m.dt;
  app.pending += Math.min(0.1, wallSeconds) * app.timeScale;
  let n = Math.floor(app.pending / dt + 1e-9);
  app.slowerThanRealTime = n > MAX_STEPS_PER_FRAME;
  n = Math.min(n, MAX_STEPS_PER_FRAME);
  app.pending = app.slowerThanRealTime ? 0 : app.pending - n * dt;
  try {
    while (n > 0 && !m.finished) {
      const chunk = Math.min(n, PLOT_EVERY - (app.steps % PLOT_EVERY));
      const done = m.step(chunk);
      app.steps += done;
      n -= chunk;
      if (app.steps % PLOT_EVERY === 0 || m.finished) sample();
    }
  } catch (e) {
    setRunning(false);
    showMessage(`Simulation stopped: ${e.message}\nReset to start again.`);
    return;
  }
  if (m.finished) finish();
}

/** Row-major rotation matrix of a unit quaternion [x, y, z, w] (drawing only). */
function rotationOf([x, y, z, w]) {
  return [
    1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
    2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
    2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y),
  ];
}

function draw() {
  const m = app.mission;
  if (app.renderer) {
    const q = m.q;
    const attitude = m.target_attitude;
    const wrench = m.grasp_wrench;
    app.renderer.render({
      placements: app.robot.body_placements(q),
      boxes: app.boxes,
      segments: app.robot.link_segments(q),
      targetHalfSize: m.target_size.map((s) => s / 2),
      targetRotation: attitude.length ? rotationOf(attitude) : rotationOf([0, 0, 0, 1]),
      targetPosition: m.target_position.length ? Array.from(m.target_position) : [0, 0, 0],
      graspWrench: wrench.length ? { point: Array.from(wrench.subarray(0, 3)),
        force: Array.from(wrench.subarray(3, 6)).map((f) => f / GRASP_FORCE_N_PER_M) } : null,
      graspPoint: m.grasp_point.length ? m.grasp_point : null,
      axesLength: 2,
    });
  }
  Object.values(plots).forEach((p) => p.draw());
  readout();
  if (app.running) updateSliders();
  const speed = app.slowerThanRealTime ? ' (slower than real time)' : '';
  const state = m.finished ? 'complete' : app.running ? 'running' : 'paused';
  $('status').textContent = `${state} · t = ${m.t.toFixed(2)} s · ${app.timeScale.toFixed(2)}×${speed} · ${MODE_LABELS[m.mode] ?? m.mode}`;
  app.frames += 1;
}

let lastFrame = null;
function frame(now) {
  if (app.running && lastFrame !== null) advance((now - lastFrame) / 1000);
  lastFrame = now;
  draw();
  requestAnimationFrame(frame);
}

// ---- wiring --------------------------------------------------------------------------------

function wire() {
  $('play').addEventListener('click', () => {
    if (app.mission.finished) {
      reset();
      setRunning(true);
    } else {
      setRunning(!app.running);
    }
  });
  $('reset').addEventListener('click', reset);
  $('scenario-fly').addEventListener('click', flyEditedScenario);
  $('scenario-default').addEventListener('click', () => {
    $('scenario-text').value = Mission.builtin_scenario(app.builtin);
    app.scenarioToml = undefined;
    reset();
  });
  $('scenario-builtin').addEventListener('change', (e) => {
    app.builtin = e.target.value;
    $('scenario-text').value = Mission.builtin_scenario(app.builtin);
    app.scenarioToml = undefined;
    reset();
  });
  $('time-scale').addEventListener('input', (e) => {
    app.timeScale = 10 ** Number(e.target.value);
    $('time-scale-value').textContent = `${app.timeScale.toFixed(2)}×`;
  });
  $('mode').addEventListener('change', (e) => {
    app.mode = e.target.value;
    try {
      app.mission.set_mode(app.mode);
    } catch (err) {
      showMessage(`Cannot switch mode: ${err.message}`);
    }
  });
  $('urdf-file').addEventListener('change', async (e) => {
    const file = e.target.files[0];
    if (file) loadUrdf(await file.text(), file.name);
    e.target.value = '';
  });
  $('default-robot').addEventListener('click', () => {
    setRobot(Robot.default(), true);
    clearMessage();
  });
  const drop = $('drop');
  document.addEventListener('dragover', (e) => {
    e.preventDefault();
    drop.classList.add('over');
  });
  document.addEventListener('dragleave', () => drop.classList.remove('over'));
  document.addEventListener('drop', async (e) => {
    e.preventDefault();
    drop.classList.remove('over');
    const file = e.dataTransfer?.files[0];
    if (file) loadUrdf(await file.text(), file.name);
  });
}

/** Read-only state for scripts and the browser test (`window.cfsrPage.snapshot()`). */
window.cfsrPage = {
  snapshot: () => {
    const m = app.mission;
    return {
      ready: m !== null,
      t: m?.t ?? 0,
      q: m ? Array.from(m.q) : [],
      v: m ? Array.from(m.v) : [],
      tau: m ? Array.from(m.tau) : [],
      q0: m ? Array.from(app.q0) : [],
      com: m ? Array.from(app.robot.center_of_mass(m.q)) : [],
      dt: m?.dt ?? 0,
      running: app.running,
      finished: m?.finished ?? false,
      mode: m?.mode ?? null,
      scenario: m?.name ?? null,
      capturePhase: m?.capture_phase ?? null,
      captured: m?.captured ?? false,
      targetPosition: m ? Array.from(m.target_position) : [],
      targetAttitude: m ? Array.from(m.target_attitude) : [],
      graspWrench: m ? Array.from(m.grasp_wrench) : [],
      robot: app.robot?.name ?? null,
      nq: app.robot?.nq ?? 0,
      steps: app.steps,
      frames: app.frames,
      renderer: app.renderer !== null,
      meshTriangles: app.meshes.triangles,
      missingMeshes: app.meshes.missing,
      message: $('message').hidden ? null : { kind: $('message').className, text: $('message').textContent },
    };
  },
  /** The built-in scenario the default robot flies, as TOML text. */
  scenario: () => Mission.default_scenario(),
  /** System centre of mass (m, LVLH) of the current robot at configuration `q`. */
  centerOfMass: (q) => app.robot.center_of_mass(Float64Array.from(q)),
};

async function main() {
  try {
    await init();
  } catch (e) {
    showMessage(`Could not load the WebAssembly module (build it with scripts/web.sh): ${e.message}`);
    return;
  }
  try {
    app.renderer = new Renderer($('scene'));
  } catch (e) {
    showMessage(`3-D view unavailable: ${e.message}`);
  }
  wire();
  app.mode = $('mode').value;
  const builtin = new URLSearchParams(location.search).get('scenario');
  if (builtin) {
    try {
      $('scenario-text').value = Mission.builtin_scenario(builtin);
      app.builtin = builtin;
      $('scenario-builtin').value = builtin;
    } catch (e) {
      showMessage(`?scenario=${builtin}: ${e.message}`);
    }
  }
  if (app.builtin === 'default') $('scenario-text').value = Mission.default_scenario();
  setRobot(Robot.default(), true);
  requestAnimationFrame(frame);
  const urdf = new URLSearchParams(location.search).get('urdf');
  if (urdf) await loadUrdfUrl(new URL(urdf, location.href).href);
}

main();
