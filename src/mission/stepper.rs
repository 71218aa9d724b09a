//! A mission run advanced one step at a time: [`Mission::run_observed`] loops over it, and
//! the browser page drives it frame by frame (switching the mode live with
//! [`MissionRun::set_mode`]).

use nalgebra::{UnitQuaternion, Vector3};

use super::capture::Capture;
use super::limits::divergence;
use super::{ArmTaskKind, Metrics, Mission, MissionError, Series, Summary};
use crate::core::{
    actuation::{allocate, AxisMask, PulseModulator, PulseTrain, MAX_WHEELS},
    control::{
        joint_angle, min_jerk, ApproachStart, ArmTask, BaseReference, ControlOutput, Controller, Detumble,
        JointTrajectory, OperationMode, Pd, Pose,
    },
    dynamics::{aba, arm_reaction_on_base, ExternalForces, RootMotion},
    integrate::{ForceProvider, StageForces},
    kinematics::forward_kinematics,
    orbit::Environment,
    target::{BodyState, GraspWrench},
    Data, Model, MAX_JOINTS, MAX_NQ, MAX_NV,
};
use crate::sim::{Simulator, Stop};

/// A user control law `(t, q, v, tau)` layered on the built-in controller: it receives the
/// built-in generalized force in `tau` and may change or replace it.
pub type ControlHook<'a> = dyn FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<(), crate::core::Error> + 'a;

/// One logged step. `data` holds the forward kinematics of `q`.
pub struct StepSample<'a> {
    /// Time (s).
    pub t: f64,
    /// Configuration.
    pub q: &'a [f64],
    /// Velocity.
    pub v: &'a [f64],
    /// What the controller commanded at `t` (after saturation).
    pub control: &'a ControlOutput,
    /// The mode in force.
    pub mode: &'static str,
    /// End-effector position (m, LVLH).
    pub end_effector_t: Vector3<f64>,
    /// Grasp point (m, LVLH).
    pub grasp_point_t: Vector3<f64>,
    /// Target attitude, target body → LVLH.
    pub target_attitude: UnitQuaternion<f64>,
    /// Reaction wrench of the arm on the base: force (N) and moment about the base origin
    /// (N m), base axes.
    pub arm_reaction_b: [f64; 6],
    /// The free target's state (`None` with a prescribed target), docs/capture.md.
    pub target: Option<BodyState>,
    /// The compliant grasp's wrench on the target at this state while it is engaged (T axes).
    pub grasp_wrench: Option<GraspWrench>,
    /// The robot (with the target merged into the end-effector body once captured).
    pub model: &'a Model,
    /// Forward kinematics of `q`.
    pub data: &'a Data,
}

/// The control law of a step: the mission's controller, a handover between two of them, or
/// the detumble once captured.
#[derive(Clone, Copy)]
#[allow(clippy::large_enum_variant)]
enum Law {
    Mission(Controller),
    /// The command blends from `from` to `to` over `[t0_s, t1_s]` with the minimum-jerk weight
    /// (docs/missions.md#handovers): continuous in acceleration at both ends.
    Handover {
        from: Controller,
        to: Controller,
        t0_s: f64,
        t1_s: f64,
    },
    Detumble(Detumble),
}

impl Law {
    /// The generalized force at `(t, q, v)`, and whether `forces` holds the provider's action
    /// at that state (the mission's controller evaluates it, the detumble does not).
    #[allow(clippy::too_many_arguments)]
    fn compute(
        &self,
        model: &Model,
        data: &mut Data,
        provider: Option<&dyn ForceProvider>,
        t: f64,
        q: &[f64],
        v: &[f64],
        zero: &[f64],
        forces: &mut StageForces,
    ) -> Result<(ControlOutput, bool), crate::core::Error> {
        match self {
            Law::Mission(c) => Ok((c.compute_sharing(model, data, provider, t, q, v, zero, forces)?, true)),
            Law::Handover { from, to, t0_s, t1_s } => {
                let before = from.compute_sharing(model, data, provider, t, q, v, zero, forces)?;
                let mut after = to.compute_sharing(model, data, provider, t, q, v, zero, forces)?;
                let (s, _, _) = min_jerk(t, *t0_s, *t1_s);
                for (x, b) in after.tau.iter_mut().zip(before.tau).take(model.nv()) {
                    *x = b + s * (*x - b);
                }
                after.saturated |= before.saturated;
                Ok((after, true))
            }
            Law::Detumble(d) => Ok((d.compute(model, data, provider, t, q, v)?, false)),
        }
    }

    /// Whether the command is a blend of two laws (the accelerations it makes are then not
    /// either law's).
    fn is_handover(&self) -> bool {
        matches!(self, Law::Handover { .. })
    }

    /// Name of the mode in force.
    fn mode_name(&self) -> &'static str {
        match self {
            Law::Mission(c) | Law::Handover { to: c, .. } => c.mode.name(),
            Law::Detumble(_) => "controlled_floating",
        }
    }

    /// Whether the law drives the base at `t` (every mode but free-floating; the detumble).
    fn drives_base(&self, t: f64) -> bool {
        match self {
            Law::Mission(c) => c.base_reference(t).is_some(),
            Law::Handover { from, to, .. } => from.base_reference(t).is_some() || to.base_reference(t).is_some(),
            Law::Detumble(_) => true,
        }
    }

    /// The base reference regulated to (none for the detumble, which damps rates).
    fn base_reference(&self, t: f64) -> Option<BaseReference> {
        match self {
            Law::Mission(c) | Law::Handover { to: c, .. } => c.base_reference(t),
            Law::Detumble(_) => None,
        }
    }
}

/// What the controller did at the current step (set by [`MissionRun::evaluate`]).
struct Evaluation {
    law: Law,
    target: Option<BodyState>,
    out: ControlOutput,
    end_effector_t: Vector3<f64>,
    grasp_point_t: Vector3<f64>,
    arm_reaction_b: [f64; 6],
    grasp_wrench: Option<GraspWrench>,
    /// What the actuators do over the step (with an actuator layout).
    actuation: Option<Actuation>,
    /// The law's output at the step's state (no hook): the first RK4 stage at the same
    /// `(t, q, v)` takes it instead of evaluating the law again, with the same result.
    first_stage: Option<FirstStage>,
}

/// The law's output at the step's `(t, q, v)`, for the step's first RK4 stage.
#[derive(Clone, Copy)]
struct FirstStage {
    /// The command (before any hook).
    tau: [f64; MAX_NV],
    /// Whether `forces` holds the environment's action at that state.
    shared: bool,
    /// The environment's action the law evaluated.
    forces: StageForces,
}

/// A scenario being flown: the simulator state, the mode in force, and the metrics so far.
///
/// Each step is [`evaluate`](Self::evaluate) (controller at the current state, recorded in
/// the metrics) then [`advance`](Self::advance) (one RK4 step with that controller evaluated
/// at the stage times) until [`is_finished`](Self::is_finished).
pub struct MissionRun {
    mission: Mission,
    mode_override: Option<OperationMode>,
    sim: Simulator,
    environment: Option<Environment>,
    data: Box<Data>,
    control_data: Box<Data>,
    joints0: Vec<f64>,
    mode: OperationMode,
    hold: Pose,
    reach_from: ApproachStart,
    reaching: bool,
    metrics: Metrics,
    step: usize,
    steps: usize,
    stop: Option<Stop>,
    evaluation: Option<Evaluation>,
    capture: Option<Capture>,
    /// The configuration whose joints the arm holds once the grasp engaged: the one at
    /// engagement, then the one at rigidification (the stack starts its detumble from rest in
    /// the joints, not from the compliant phase's drift, docs/capture.md#detumbling).
    q_hold: Option<Vec<f64>>,
    /// The servicer + target model once rigid.
    stack: Option<Box<Model>>,
    /// The pulse-width modulator of the thruster layout (with one).
    modulator: Option<PulseModulator>,
    /// The mission's controller of the last evaluated step, and the handover in progress
    /// (from that law, since when).
    last_controller: Option<Controller>,
    handover: Option<(Controller, f64)>,
}

/// What the actuators do over one step (docs/actuators.md#missions).
#[derive(Clone, Copy)]
struct Actuation {
    /// The thrusters' on-times (with thrusters).
    pulses: Option<PulseTrain>,
    /// The wheels' motor commands (N m), held over the step (with wheels).
    wheel_command_nm: [f64; MAX_WHEELS],
    /// Whether a wheel limit kept the wheels from the moment asked of them.
    wheels_limited: bool,
}

/// The actuators' answer to the base wrench of `out` at the step's state (docs/actuators.md#missions):
/// the wheels take the moment (with the gyroscopic moment of their momentum and, above the
/// dumping threshold, the unloading), the thrusters the force and the moment the wheels leave;
/// all off when the law does not drive the base. `out`'s base entries become the wrench the
/// actuators deliver over the step (thrusters averaged; wheels' reaction less the gyroscopic
/// moment). `v_plant` is the plant's velocity (wheel speeds last), `frame_rate_b` the
/// reference frame's angular velocity in base axes.
fn actuate(
    mission: &Mission,
    modulator: Option<&mut PulseModulator>,
    out: &mut ControlOutput,
    (v_plant, frame_rate_b): (&[f64], Vector3<f64>),
    driven: bool,
) -> Result<Actuation, crate::core::Error> {
    let dt_s = mission.scenario.simulation.dt;
    let layout = mission.thrusters();
    let mut act = Actuation { pulses: None, wheel_command_nm: [0.0; MAX_WHEELS], wheels_limited: false };
    if !driven {
        if let Some(m) = modulator {
            m.reset();
        }
        act.pulses = layout.map(|l| PulseTrain::off(l.len(), dt_s));
        out.tau[..6].fill(0.0);
        return Ok(act);
    }
    let force = Vector3::new(out.tau[0], out.tau[1], out.tau[2]);
    let moment = Vector3::new(out.tau[3], out.tau[4], out.tau[5]);
    let (mut thruster_moment, mut wheel_moment) = (moment, Vector3::zeros());
    if let Some(wheels) = mission.wheels() {
        let h = wheels.momentum_b(v_plant)?;
        let gyroscopic = (Vector3::new(v_plant[3], v_plant[4], v_plant[5]) + frame_rate_b).cross(&h);
        let dump = match (mission.scenario.actuators.momentum_dump(), layout) {
            (Some(d), Some(_)) if h.norm() > d.threshold_nms => -h * d.gain_per_s,
            _ => Vector3::zeros(),
        };
        let allocation = wheels.allocate(v_plant, &(moment + gyroscopic - dump))?;
        act.wheel_command_nm = allocation.command_nm;
        act.wheels_limited = allocation.limited;
        wheel_moment = allocation.moment_b - gyroscopic;
        thruster_moment = moment - wheel_moment;
    }
    out.tau[..6].fill(0.0);
    match (layout, modulator) {
        (Some(layout), Some(modulator)) => {
            let wrench_b = [force.x, force.y, force.z, thruster_moment.x, thruster_moment.y, thruster_moment.z];
            let allocation = allocate(layout, &wrench_b, AxisMask::ALL)?;
            let train = modulator.modulate(layout, &allocation.thrust_n[..layout.len()])?;
            let miss = allocation.wrench_b.iter().zip(&wrench_b).map(|(a, w)| (a - w) * (a - w)).sum::<f64>().sqrt();
            let size = wrench_b.iter().map(|w| w * w).sum::<f64>().sqrt();
            out.saturated |= miss > 1e-3 * (1.0 + size);
            for (thruster, &on) in layout.thrusters().iter().zip(&train.on_time_s) {
                for (x, f) in out.tau[..6].iter_mut().zip(thruster.firing_wrench_b()) {
                    *x += f * on / dt_s;
                }
            }
            act.pulses = Some(train);
        }
        // Wheels only: the base force is not produced, the translation is free.
        _ => out.saturated |= act.wheels_limited,
    }
    for (x, w) in out.tau[3..6].iter_mut().zip(wheel_moment.iter()) {
        *x += w;
    }
    Ok(act)
}

/// The base pose in `q`.
fn base_pose(q: &[f64]) -> Result<Pose, crate::core::Error> {
    let q_tb = crate::core::config::base_rotation(q)?;
    Ok(Pose { r_bt_t: Vector3::new(q[0], q[1], q[2]), q_tb })
}

/// The metrics of a run of `steps` steps starting in `mode`; with `series` the per-step
/// series, reserved in full so that no step allocates (docs/performance.md#allocations).
fn new_metrics(mission: &Mission, mode: OperationMode, steps: usize, series: bool) -> Metrics {
    let mut metrics = Metrics::new(mission.model(), mode.name(), mission.scenario.propulsion.isp);
    if series {
        metrics.keep_series(steps);
    }
    metrics
}

impl MissionRun {
    /// Starts `mission` at t = 0 (in `mode_override` throughout if given, else on the
    /// scenario's schedule). It keeps no per-step [`Series`]: its memory does not grow with the
    /// steps.
    pub fn new(mission: Mission, mode_override: Option<OperationMode>) -> Result<Self, MissionError> {
        Self::start(mission, mode_override, false)
    }

    /// [`MissionRun::new`] keeping the per-step [`Series`] ([`MissionRun::finish`] returns it),
    /// about 32 bytes a step (more with a free target).
    pub fn with_series(mission: Mission, mode_override: Option<OperationMode>) -> Result<Self, MissionError> {
        Self::start(mission, mode_override, true)
    }

    /// [`MissionRun::new`], keeping the per-step series if `series`.
    fn start(mission: Mission, mode_override: Option<OperationMode>, series: bool) -> Result<Self, MissionError> {
        let model = mission.model();
        let dt = mission.scenario.simulation.dt;
        let steps = super::limits::step_count(&mission.scenario)?;
        let environment = mission.environment().copied();
        let plant = mission.plant_model();
        let mut sim = Simulator::new(plant.clone(), environment, dt)?;
        sim.reset(&mission.plant_initial_configuration(), &vec![0.0; plant.nv()], 0.0)?;
        let q0 = mission.initial_configuration();
        let joints0 = (0..model.n_joints()).map(|k| joint_angle(model, q0, k)).collect();
        let mut data = Box::new(Data::new());
        let reach_from = ApproachStart::Fixed(mission.end_effector_position(&mut data, q0)?);
        let mode = mission.mode_at(0.0, mode_override);
        let hold = base_pose(q0)?;
        let metrics = new_metrics(&mission, mode, steps, series);
        let capture = Capture::new(&mission)?;
        let modulator = match mission.thrusters() {
            Some(layout) => Some(PulseModulator::new(layout, dt)?),
            None => None,
        };
        Ok(Self {
            modulator,
            last_controller: None,
            handover: None,
            capture,
            q_hold: None,
            stack: None,
            mode_override,
            sim,
            environment,
            data,
            control_data: Box::new(Data::new()),
            joints0,
            mode,
            hold,
            reach_from,
            reaching: false,
            metrics,
            step: 0,
            steps,
            stop: None,
            evaluation: None,
            mission,
        })
    }

    /// The mission flown.
    pub fn mission(&self) -> &Mission {
        &self.mission
    }

    /// Index of the current step (its time is `step × dt`).
    pub fn step_index(&self) -> usize {
        self.step
    }

    /// Number of steps of the scenario.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Current time (s).
    pub fn t(&self) -> f64 {
        self.sim.t()
    }

    /// Current configuration of the robot (LVLH relative to the target with an environment;
    /// the wheels' angles are not in it).
    pub fn q(&self) -> &[f64] {
        &self.sim.q()[..self.robot_model().nq()]
    }

    /// Current velocity of the robot (the wheel speeds are [`MissionRun::wheel_speeds_radps`]).
    pub fn v(&self) -> &[f64] {
        &self.sim.v()[..self.robot_model().nv()]
    }

    /// Current speeds of the reaction wheels relative to the base (rad/s; empty without).
    pub fn wheel_speeds_radps(&self) -> &[f64] {
        &self.sim.v()[self.robot_model().nv()..]
    }

    /// The robot the controller sees (the servicer, or the stack once captured; wheels locked).
    fn robot_model(&self) -> &Model {
        self.stack.as_deref().unwrap_or(self.mission.model())
    }

    /// Whether the run is over: the last step was evaluated, or the state became non-finite.
    pub fn is_finished(&self) -> bool {
        self.stop.is_some()
    }

    /// Why the run ended (`None` while it goes on).
    pub fn stop(&self) -> Option<Stop> {
        self.stop
    }

    /// The mode in force.
    pub fn mode(&self) -> OperationMode {
        self.mode
    }

    /// Forces `mode` from the next evaluated step on (`None` returns to the scenario's
    /// schedule). A free-flying phase holds the base pose it starts from.
    pub fn set_mode(&mut self, mode: Option<OperationMode>) {
        self.mode_override = mode;
        if self.step == 0 && self.evaluation.is_none() {
            // Nothing recorded yet: the run starts in the new mode.
            let mission = &self.mission;
            let start = mission.mode_at(0.0, mode);
            self.metrics = new_metrics(mission, start, self.steps, self.metrics.series.is_some());
        }
    }

    /// Replaces the state (`q`, `v`) at the current time between two steps (e.g. a joint posed
    /// by hand); the controller acts on it from the next step.
    pub fn set_state(&mut self, q: &[f64], v: &[f64]) -> Result<(), MissionError> {
        if self.stop.is_some() || self.evaluation.is_some() {
            return Err(MissionError::StateBetweenSteps);
        }
        let clock = self.sim.clock();
        // The wheels keep their state.
        let (mut q_plant, mut v_plant) = (self.sim.q().to_vec(), self.sim.v().to_vec());
        let (nq, nv) = (self.robot_model().nq(), self.robot_model().nv());
        if q.len() != nq || v.len() != nv {
            return Err(
                crate::core::Error::WrongLength { what: "q, v", expected: nq + nv, got: q.len() + v.len() }.into()
            );
        }
        q_plant[..nq].copy_from_slice(q);
        v_plant[..nv].copy_from_slice(v);
        Ok(self.sim.restore(&q_plant, &v_plant, clock)?)
    }

    /// Evaluates the controller at the current state, records the step in the metrics and
    /// returns it; `hook` may change the built-in command.
    pub fn evaluate(&mut self, hook: Option<&mut ControlHook<'_>>) -> Result<StepSample<'_>, MissionError> {
        if self.stop.is_some() {
            return Err(MissionError::Finished);
        }
        let mission = &self.mission;
        let model = self.stack.as_deref().unwrap_or(mission.model());
        let dt = mission.scenario.simulation.dt;
        let t = self.sim.t();
        let (q, v) = (&self.sim.q()[..model.nq()], &self.sim.v()[..model.nv()]);
        let v_plant = self.sim.v();
        let now = mission.mode_at(t, self.mode_override);
        let mut switched = false;
        if now != self.mode {
            self.mode = now;
            self.hold = base_pose(q)?;
            switched = true;
        }
        let arm = &mission.scenario.arm;
        if !self.reaching && arm.task == ArmTaskKind::Grasp && t >= arm.reach_start {
            self.reaching = true;
            // The reach starts from the end effector as the base carries it (the arm still).
            let x_ee = mission.end_effector_position(&mut self.data, q)?;
            let base = base_pose(q)?;
            self.reach_from = ApproachStart::OnBase(base.q_tb.inverse() * (x_ee - base.r_bt_t));
            switched = true;
        }
        if let Some(c) = self.capture.as_mut() {
            c.command_gripper(t, model, &mut self.data, (q, v), mission.end_effector())?;
            if c.is_compliant() && self.q_hold.is_none() {
                self.q_hold = Some(q.to_vec());
                self.hold = base_pose(q)?;
            }
        }
        let target = match &self.capture {
            Some(c) => c.tumbling(t),
            None => *mission.target(),
        };
        let mut controller = mission.controller(t, self.mode, self.hold, self.reach_from, &self.joints0, &target)?;
        let joints = Pd::critical(mission.scenario.gains.joints_wn);
        let detumble = match (&self.capture, &self.q_hold) {
            (Some(c), Some(q_c)) => c.detumble(model, q_c, joints, mission.limits())?,
            _ => None,
        };
        let law = match (detumble, &self.q_hold) {
            (Some(d), _) if self.mode == OperationMode::ControlledFloating => Law::Detumble(d),
            (Some(_), Some(q_c)) => {
                let held: Vec<f64> = (0..model.n_joints()).map(|k| joint_angle(model, q_c, k)).collect();
                controller.arm = ArmTask::Joints(JointTrajectory::new(&held, &held, 0.0, 0.0)?);
                Law::Mission(controller)
            }
            _ => {
                // A switch starts a handover from the law of the step before.
                if let (true, Some(last)) = (switched, self.last_controller) {
                    self.handover = Some((last, t));
                }
                self.last_controller = Some(controller);
                let handover_s = mission.scenario.mode.handover_time_s;
                match self.handover.filter(|&(_, t0)| t < t0 + handover_s) {
                    Some((from, t0_s)) => Law::Handover { from, to: controller, t0_s, t1_s: t0_s + handover_s },
                    None => Law::Mission(controller),
                }
            }
        };
        let provider = self.environment.as_ref().map(|e| e as &dyn ForceProvider);
        let zero = &[0.0; MAX_JOINTS][..model.n_joints()];
        let data = &mut self.data;
        let mut forces = StageForces::default();
        let (mut out, shared) = law.compute(model, data, provider, t, q, v, zero, &mut forces)?;
        // Without a hook the law is a function of (t, q, v): the step's first RK4 stage reuses it.
        let first_stage = hook.is_none().then_some(FirstStage { tau: out.tau, shared, forces });
        let hooked = hook.is_some();
        if let Some(h) = hook {
            h(t, q, v, &mut out.tau[..model.nv()]).map_err(|source| MissionError::Hook { t_s: t, source })?;
        }
        // The arm's reaction on the base, from the RNEA of the accelerations the command makes,
        // with the environment's action at this state (the controller's when it evaluated it).
        let mut accel = data.ddq;
        forward_kinematics(model, data, q)?;
        // Read before the RNEA overwrites the kinematics (the servicer alone once rigidified).
        let end_effector_now = self.stack.is_none().then(|| mission.end_effector_of(data));
        if !shared {
            forces.fext = ExternalForces::zero();
            forces.root = match provider {
                Some(p) => p.forces(model, data, t, v, &mut forces.fext)?,
                None => RootMotion::INERTIAL,
            };
        }
        // The compliant grasp pulls on the end effector: the arm carries that wrench too.
        let grasp_now = match self.capture.as_ref() {
            Some(c) => c.grasp_wrench_now(model, &mut self.control_data, (q, v), mission.end_effector())?,
            None => None,
        };
        if let Some(w) = &grasp_now {
            let frame = model.frames().get(mission.end_effector());
            let body = frame.ok_or(crate::core::Error::UnknownFrame { index: mission.end_effector() })?.body;
            forces.fext.add_in_reference_frame(model, data, body, &w.point_t, &-w.force_t, &-w.torque_t)?;
        }
        // The actuators' answer to the command (with an actuator layout).
        let actuation = if mission.thrusters().is_some() || mission.wheels().is_some() {
            let frame_rate_b = data.placements[0].rotation.transpose() * forces.root.velocity.angular;
            let driven = law.drives_base(t);
            Some(actuate(mission, self.modulator.as_mut(), &mut out, (v_plant, frame_rate_b), driven)?)
        } else {
            None
        };
        let (root, fext) = (&forces.root, &forces.fext);
        if out.saturated || hooked || grasp_now.is_some() || actuation.is_some() || law.is_handover() {
            // A limited or changed command, thrusters, or a grasp the law does not see: the
            // accelerations the command makes, not the ones asked for.
            aba(model, data, q, v, &out.tau[..model.nv()], root, Some(fext))?;
            accel = data.ddq;
        }
        let arm_reaction_b =
            arm_reaction_on_base(model, data, q, v, &accel.as_slice()[..model.nv()], root, Some(fext))?;
        let end_effector_t = match end_effector_now {
            Some(r) => r,
            None => mission.end_effector_position(data, q)?,
        };
        let (grasp_point_t, target) = match &self.capture {
            Some(c) => (c.grasp_point_t(model, data, q, v)?, Some(c.state(model, data, q, v)?)),
            None => (mission.target().grasp_point(t).position_t, None),
        };
        forward_kinematics(model, data, q)?;
        let reference = law.base_reference(t);
        let last = self.step == self.steps;
        let after_reach = t >= mission.scenario.arm.reach_end;
        let (ee, grasp, reaction) = (&end_effector_t, &grasp_point_t, &arm_reaction_b);
        self.metrics.add(t, dt, q, &out, ee, grasp, reference.as_ref(), reaction, after_reach, last)?;
        // The propellant the step burns: its thrusters' firings, or the ideal force's impulse.
        let step_dt = if last { 0.0 } else { dt };
        if let (Some(_), Some(a)) = (mission.wheels(), &actuation) {
            self.metrics.add_wheels(&v_plant[model.nv()..], a.wheels_limited, step_dt);
        }
        let pulses = actuation.as_ref().and_then(|a| a.pulses.as_ref());
        let propellant_kg = match (mission.thrusters(), pulses) {
            (Some(layout), Some(train)) if !last => {
                self.metrics.add_firings(train, layout);
                train.propellant_kg(layout)
            }
            (Some(_), _) => 0.0,
            (None, _) => {
                let force_n = out.tau[..3].iter().map(|x| x * x).sum::<f64>().sqrt();
                crate::core::actuation::propellant_kg(force_n * step_dt, mission.scenario.propulsion.isp)
            }
        };
        if let (Some(b), Some(series)) = (&target, self.metrics.series.as_mut()) {
            let (r, q_tc) = (b.position_t(), b.attitude_tc().coords);
            series.target_position_m.push([r.x, r.y, r.z]);
            series.target_quaternion_xyzw.push([q_tc.x, q_tc.y, q_tc.z, q_tc.w]);
            series.target_velocity_mps.push(b.velocity_t().into());
            series.target_angular_velocity_radps.push(b.angular_velocity_t().into());
            series.grasp_force_n.push(grasp_now.map_or([0.0; 3], |w| w.force_t.into()));
            series.grasp_torque_nm.push(grasp_now.map_or([0.0; 3], |w| w.torque_t.into()));
        }
        if let Some(c) = self.capture.as_mut() {
            c.record(t, propellant_kg, model, &mut self.control_data, (q, v))?;
            c.record_load(&arm_reaction_b);
        }
        if last {
            self.stop = Some(Stop::Duration);
        }
        let (nq, nv) = (model.nq(), model.nv());
        let e = self.evaluation.insert(Evaluation {
            law,
            target,
            out,
            end_effector_t,
            grasp_point_t,
            arm_reaction_b,
            grasp_wrench: grasp_now,
            actuation,
            first_stage,
        });
        Ok(StepSample {
            t,
            q: &self.sim.q()[..nq],
            v: &self.sim.v()[..nv],
            control: &e.out,
            mode: e.law.mode_name(),
            end_effector_t: e.end_effector_t,
            grasp_point_t: e.grasp_point_t,
            target_attitude: match &e.target {
                Some(s) => s.attitude_tc(),
                None => self.mission.target().attitude(t),
            },
            target: e.target,
            grasp_wrench: e.grasp_wrench,
            arm_reaction_b: e.arm_reaction_b,
            model: self.stack.as_deref().unwrap_or(self.mission.model()),
            data: &self.data,
        })
    }

    /// Integrates one step with the controller of the last [`evaluate`](Self::evaluate)
    /// (evaluated at the RK4 stage times, `hook` after it). A non-finite result ends the run
    /// and leaves the last finite state; a failed step, or one that leaves the physical bounds
    /// ([`MissionError::Diverged`]), leaves the state unchanged.
    pub fn advance(&mut self, hook: Option<&mut ControlHook<'_>>) -> Result<(), MissionError> {
        self.advance_polled(hook, &mut |_| Ok(()))
    }

    /// [`advance`](Self::advance), calling `poll(t)` before every substep of a step of the
    /// compliant grasp (docs/reliability.md#signals): an error of `poll` ends the step at once
    /// with that error, the state unchanged.
    pub fn advance_polled(
        &mut self,
        mut hook: Option<&mut ControlHook<'_>>,
        poll: &mut dyn FnMut(f64) -> Result<(), MissionError>,
    ) -> Result<(), MissionError> {
        let Some(e) = self.evaluation.take().filter(|_| self.stop.is_none()) else {
            return Err(MissionError::NotEvaluated);
        };
        let model = self.stack.as_deref().unwrap_or(self.mission.model());
        let (nq, nv) = (model.nq(), model.nv());
        let provider = self.environment.as_ref().map(|e| e as &dyn ForceProvider);
        let zero = &[0.0; MAX_JOINTS][..model.n_joints()];
        let control_data = &mut self.control_data;
        let (clock, t) = (self.sim.clock(), self.sim.t());
        // The state before the step (the plant's: wheels last), on the stack (no allocation
        // per step).
        let (mut q0_buf, mut v0_buf) = ([0.0; MAX_NQ], [0.0; MAX_NV]);
        let (q0, v0) = (&mut q0_buf[..self.sim.q().len()], &mut v0_buf[..self.sim.v().len()]);
        q0.copy_from_slice(self.sim.q());
        v0.copy_from_slice(self.sim.v());
        // The first stage at the evaluated state takes the evaluation (none with a hook).
        let (t0, mut first_stage) = (t, e.first_stage.filter(|_| hook.is_none()));
        let (q_step, v_step) = (&*q0, &*v0);
        // With actuators the base takes their action, not the law's base wrench: the thrusters'
        // firings and the wheels' motor torques, held over the step (their friction at each
        // stage's wheel speeds).
        let thrusters = self.mission.thrusters().zip(e.actuation.as_ref().and_then(|a| a.pulses.as_ref()));
        let actuated = e.actuation.is_some();
        let wheels = self.mission.wheels().zip(e.actuation.as_ref().map(|a| a.wheel_command_nm));
        let actuators = |v: &[f64], tau: &mut [f64]| -> Result<(), crate::core::Error> {
            if actuated {
                tau[..6].fill(0.0);
            }
            if let Some((set, command)) = &wheels {
                set.apply(v, &command[..set.len()], tau)?;
            }
            Ok(())
        };
        // The law hands each stage the environment's action it evaluated (docs/performance.md);
        // not with wheels, whose rotors the law's robot does not hold.
        let share = wheels.is_none();
        let mut law = |t: f64, q: &[f64], v: &[f64], tau: &mut [f64], forces: &mut StageForces| {
            if let Some(s) = first_stage.take().filter(|_| t == t0 && q == q_step && v == v_step) {
                tau[..nv].copy_from_slice(&s.tau[..nv]);
                *forces = s.forces;
                actuators(v, tau)?;
                return Ok(s.shared && share);
            }
            let (q_robot, v_robot) = (&q[..nq], &v[..nv]);
            let (out, shared) = e.law.compute(model, control_data, provider, t, q_robot, v_robot, zero, forces)?;
            tau[..nv].copy_from_slice(&out.tau[..nv]);
            if let Some(h) = hook.as_mut() {
                h(t, q_robot, v_robot, &mut tau[..nv])?;
            }
            actuators(v, tau)?;
            Ok(shared && share)
        };
        let compliant = self.capture.as_ref().is_some_and(Capture::is_compliant);
        let rigidified = match self.capture.as_mut().filter(|_| compliant) {
            Some(c) => {
                let mut scratch = StageForces::default();
                // The firings act in the substeps they cover (resolved to the substep).
                let mut plain = |ts: f64, q: &[f64], v: &[f64], tau: &mut [f64]| {
                    law(ts, q, v, tau, &mut scratch)?;
                    if let Some((layout, train)) = thrusters {
                        tau.iter_mut().zip(train.wrench_b_at(layout, ts - t0)).for_each(|(x, w)| *x += w);
                    }
                    Ok(())
                };
                let ee = self.mission.end_effector();
                c.step_compliant(&mut self.sim, self.environment.as_ref(), ee, &mut plain, poll)
            }
            None => match thrusters {
                Some(pulsed) => {
                    let mut plain = |ts: f64, q: &[f64], v: &[f64], tau: &mut [f64]| {
                        law(ts, q, v, tau, &mut StageForces::default()).map(|_| ())
                    };
                    self.sim.step_pulsed(pulsed, &mut plain)
                }
                None => self.sim.step_sharing(&mut law),
            }
            .map(|()| false)
            .map_err(|source| MissionError::Step { t_s: t, source }),
        }?;
        if rigidified {
            self.stack = Some(Box::new(self.sim.model().clone()));
            self.q_hold = Some(self.sim.q().to_vec());
        }
        if let Some(c) = self.capture.as_mut().filter(|_| !compliant) {
            c.step_free(clock).map_err(|source| MissionError::Step { t_s: t, source })?;
        }
        let finite = self.sim.q().iter().chain(self.sim.v()).all(|x| x.is_finite());
        if let Some(cause) = divergence(self.sim.q(), self.sim.v()).filter(|_| finite) {
            let t_s = self.sim.t();
            self.sim.restore(q0, v0, clock)?;
            return Err(MissionError::Diverged { t_s, cause });
        }
        if let Some(env) = self.environment.as_mut() {
            env.advance_target(self.sim.t());
        }
        if !finite {
            self.stop = Some(Stop::NonFinite);
            return Ok(self.sim.restore(q0, v0, clock)?);
        }
        self.step += 1;
        Ok(())
    }

    /// The summary and series (if kept, [`MissionRun::with_series`]) so far (the final ones
    /// once finished).
    pub fn summary(&self) -> (Summary, Option<Series>) {
        let (mut summary, series) =
            self.metrics.clone().finish(&self.mission.scenario, self.stop.unwrap_or(Stop::Duration));
        if let Some(c) = &self.capture {
            summary.set_capture(c.summary());
        }
        (summary, series)
    }

    /// The summary and series (if kept), consuming the run.
    pub fn finish(self) -> (Summary, Option<Series>) {
        let (mut summary, series) = self.metrics.finish(&self.mission.scenario, self.stop.unwrap_or(Stop::Duration));
        if let Some(c) = &self.capture {
            summary.set_capture(c.summary());
        }
        (summary, series)
    }
}
