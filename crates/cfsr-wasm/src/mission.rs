//! `Mission`: a scenario flown live, step by step, in any operation mode (the facade's
//! `cfsr::mission::MissionRun`, as `cfsr run` and Python's `run_scenario`).

use cfsr::core::control::OperationMode;
use cfsr::mission::{
    summary_table, target_size_m, Mission as CoreMission, MissionError, MissionRun, Scenario, StepSample,
    TargetDynamics,
};
use wasm_bindgen::prelude::*;

use crate::robot::Robot;

/// What the controller commanded at the last evaluated step (copied out of the sample).
struct Command {
    t: f64,
    tau: Vec<f64>,
    saturated: bool,
    end_effector_t: [f64; 3],
    grasp_point_t: [f64; 3],
    target_attitude: [f64; 4],
    target_position_t: Option<[f64; 3]>,
    grasp_wrench_t: Option<[f64; 9]>,
    arm_reaction_b: [f64; 6],
}

impl Command {
    fn of(s: &StepSample) -> Self {
        let a = s.target_attitude.coords;
        Self {
            t: s.t,
            tau: s.control.tau[..s.model.nv()].to_vec(),
            saturated: s.control.saturated,
            end_effector_t: s.end_effector_t.into(),
            grasp_point_t: s.grasp_point_t.into(),
            target_attitude: [a.x, a.y, a.z, a.w],
            target_position_t: s.target.as_ref().map(|b| b.position_t().into()),
            grasp_wrench_t: s.grasp_wrench.as_ref().map(|w| {
                let (p, f, m) = (w.point_t, w.force_t, w.torque_t);
                [p.x, p.y, p.z, f.x, f.y, f.z, m.x, m.y, m.z]
            }),
            arm_reaction_b: s.arm_reaction_b,
        }
    }
}

fn scenario(toml: Option<String>) -> Result<Scenario, JsError> {
    let s = match toml {
        Some(text) => Scenario::from_toml(&text, None).map_err(|e| JsError::new(&e.to_string()))?,
        None => Scenario::default(),
    };
    if s.robot.urdf.is_some() {
        return Err(JsError::new(
            "scenario: `robot.urdf` names a file, which a page cannot read: load the URDF text with \
             Robot.from_urdf_string and fly it with Mission.with_robot(robot, scenario)",
        ));
    }
    Ok(s)
}

/// The error of a built-in scenario name that is none.
fn unknown_builtin(name: &str) -> JsError {
    JsError::new(&format!("unknown built-in scenario `{name}` (known: default, capture-detumble)"))
}

/// A scenario flown live (docs/model.md#operation-modes): the robot relative to a tumbling target in the
/// target's LVLH frame, the model-based controller of base and arm in the mode in force, RK4
/// with the controller evaluated at the stage times, the run's metrics.
///
/// `q`, `v` and every position are relative to the target's Hill LVLH frame (origin at the
/// target's CoM; x radial out, y along-track, z orbit normal), SI units, quaternions
/// `[x, y, z, w]`. Modes: `"controlled_floating"`, `"free_flying"`, `"free_floating"`.
#[wasm_bindgen]
pub struct Mission {
    run: MissionRun,
    last: Option<Command>,
}

impl Mission {
    fn start(mission: Result<CoreMission, MissionError>) -> Result<Mission, JsError> {
        let run = mission.and_then(|m| MissionRun::new(m, None)).map_err(|e| JsError::new(&e.to_string()))?;
        Ok(Self { run, last: None })
    }
}

#[wasm_bindgen]
impl Mission {
    /// The scenario in `scenario` (TOML text, as `cfsr run SCENARIO.toml`; every key optional)
    /// or, when omitted, the built-in approach-and-capture scenario (that of `cfsr run`), on the
    /// built-in servicer.
    /// Throws an `Error` naming the offending key.
    #[wasm_bindgen(constructor)]
    pub fn new(scenario_toml: Option<String>) -> Result<Mission, JsError> {
        Self::start(CoreMission::new(&scenario(scenario_toml)?))
    }

    /// The built-in scenario called `name` (as `cfsr run --scenario NAME`): `"default"` or
    /// `"capture-detumble"` (a free target grasped and detumbled, docs/capture.md), on the
    /// built-in servicer. Throws an `Error` naming the known names.
    pub fn builtin(name: &str) -> Result<Mission, JsError> {
        let s = Scenario::built_in(name).ok_or_else(|| unknown_builtin(name))?;
        Self::start(CoreMission::new(&s))
    }

    /// The built-in scenario called `name` as TOML text (what `cfsr scenario NAME` prints).
    /// Throws an `Error` naming the known names.
    pub fn builtin_scenario(name: &str) -> Result<String, JsError> {
        Scenario::built_in(name).map(|s| s.to_toml()).ok_or_else(|| unknown_builtin(name))
    }

    /// The scenario flown by `robot` (e.g. from `Robot.from_urdf_string`) instead of the
    /// scenario's robot; its joints start at `arm.initial_joints`, else at zero.
    pub fn with_robot(robot: &Robot, scenario_toml: Option<String>) -> Result<Mission, JsError> {
        Self::start(CoreMission::with_model(&scenario(scenario_toml)?, robot.model().clone()))
    }

    /// The built-in scenario as TOML text (what `cfsr scenario` prints).
    pub fn default_scenario() -> String {
        Scenario::default().to_toml()
    }

    /// Advances up to `steps` steps (each: the controller at the current state, then one RK4
    /// step), stopping at the end of the scenario or at a non-finite state (`finished`, and
    /// the summary's `stop` is `"non_finite"`; the state is the last finite one). Returns the
    /// number of steps integrated. Throws an "unstable step" `Error` when a step fails (the
    /// state stays at the last good step).
    pub fn step(&mut self, steps: usize) -> Result<usize, JsError> {
        let unstable = |t: f64, e: MissionError| {
            // A divergence names its cause and the advice itself; other failures get the advice here.
            let advice = match e {
                MissionError::Diverged { .. } => "",
                _ => " (reduce simulation.dt or the gains)",
            };
            JsError::new(&format!(
                "unstable step at t = {t:.3} s: {e}{advice}; the state is that of the last good step"
            ))
        };
        let mut done = 0;
        while done < steps && !self.run.is_finished() {
            let t = self.run.t();
            let sample = self.run.evaluate(None).map_err(|e| unstable(t, e))?;
            self.last = Some(Command::of(&sample));
            if self.run.is_finished() {
                break;
            }
            self.run.advance(None).map_err(|e| unstable(t, e))?;
            done += usize::from(!self.run.is_finished());
        }
        Ok(done)
    }

    /// Why the run ended: `"duration"` or `"non_finite"`; undefined while it goes on.
    #[wasm_bindgen(getter)]
    pub fn stop(&self) -> Option<String> {
        self.run.stop().map(|s| s.name().to_owned())
    }

    /// Forces `mode` from the next step on (`undefined`: back to the scenario's schedule). A
    /// free-flying phase holds the base pose it starts from. Throws on an unknown name.
    pub fn set_mode(&mut self, mode: Option<String>) -> Result<(), JsError> {
        let mode = match mode.as_deref() {
            None => None,
            Some(name) => {
                Some(name.parse::<OperationMode>().map_err(|e| JsError::new(&format!("`mode` = {name:.60?}: {e}")))?)
            }
        };
        self.run.set_mode(mode);
        Ok(())
    }

    /// Replaces the state at the current time, between steps (e.g. a joint posed by hand):
    /// `q` (nq), `v` (nv). The controller acts on it from the next step. Throws on bad input.
    pub fn set_state(&mut self, q: &[f64], v: &[f64]) -> Result<(), JsError> {
        self.run.set_state(q, v).map_err(|e| JsError::new(&e.to_string()))
    }

    /// The mode of the last evaluated step.
    #[wasm_bindgen(getter)]
    pub fn mode(&self) -> String {
        self.run.mode().name().to_owned()
    }

    /// Scenario name.
    #[wasm_bindgen(getter)]
    pub fn name(&self) -> String {
        self.run.mission().scenario.name.clone()
    }

    /// Current time (s).
    #[wasm_bindgen(getter)]
    pub fn t(&self) -> f64 {
        self.run.t()
    }

    /// Current configuration (nq; LVLH).
    #[wasm_bindgen(getter)]
    pub fn q(&self) -> Vec<f64> {
        self.run.q().to_vec()
    }

    /// Current velocity (nv).
    #[wasm_bindgen(getter)]
    pub fn v(&self) -> Vec<f64> {
        self.run.v().to_vec()
    }

    /// The initial configuration (nq).
    #[wasm_bindgen(getter)]
    pub fn q0(&self) -> Vec<f64> {
        self.run.mission().initial_configuration().to_vec()
    }

    /// Step size (s).
    #[wasm_bindgen(getter)]
    pub fn dt(&self) -> f64 {
        self.run.mission().scenario.simulation.dt
    }

    /// Scenario duration (s).
    #[wasm_bindgen(getter)]
    pub fn duration(&self) -> f64 {
        self.run.mission().scenario.simulation.duration
    }

    /// Whether the scenario is over (its duration reached, or the state became non-finite).
    #[wasm_bindgen(getter)]
    pub fn finished(&self) -> bool {
        self.run.is_finished()
    }

    /// Start and end of the arm's reach window (s), as `[start, end]`.
    #[wasm_bindgen(getter)]
    pub fn reach_window(&self) -> Vec<f64> {
        let arm = &self.run.mission().scenario.arm;
        vec![arm.reach_start, arm.reach_end]
    }

    /// Start and end of the base's approach trajectory (s), as `[start, end]`.
    #[wasm_bindgen(getter)]
    pub fn approach_window(&self) -> Vec<f64> {
        let base = &self.run.mission().scenario.base;
        vec![base.start_time, base.end_time]
    }

    /// Edges of the drawn target box (3, m, target axes): a free target's inertia-equivalent
    /// box (as in the MCAP log), else the scenario's `target.size`.
    #[wasm_bindgen(getter)]
    pub fn target_size(&self) -> Vec<f64> {
        target_size_m(&self.run.mission().scenario.target).to_vec()
    }

    /// Whether the target is a free body (`target.dynamics = "free"`, docs/capture.md).
    #[wasm_bindgen(getter)]
    pub fn free_target(&self) -> bool {
        self.run.mission().scenario.target.dynamics == TargetDynamics::Free
    }

    /// The free target's CoM at the last evaluated step (3, m, LVLH); empty with a prescribed
    /// target (its CoM is the LVLH origin) and before the first step.
    #[wasm_bindgen(getter)]
    pub fn target_position(&self) -> Vec<f64> {
        self.last.as_ref().and_then(|c| c.target_position_t).map_or_else(Vec::new, |p| p.to_vec())
    }

    /// The compliant grasp's wrench on the target at the last evaluated step while it is
    /// engaged (9, LVLH axes): application point (the end-effector origin, m), force (N),
    /// moment about that point (N m); empty otherwise.
    #[wasm_bindgen(getter)]
    pub fn grasp_wrench(&self) -> Vec<f64> {
        self.last.as_ref().and_then(|c| c.grasp_wrench_t).map_or_else(Vec::new, |w| w.to_vec())
    }

    /// Whether the target has been captured (fixed to the end effector) so far.
    #[wasm_bindgen(getter)]
    pub fn captured(&self) -> bool {
        self.run.summary().0.capture.is_some_and(|c| c.captured)
    }

    /// Capture phase at the last evaluated step: `"captured"` (rigid, detumbling), `"grasp"`
    /// (the compliant grasp engaged) or `"approach"` (also with a prescribed target).
    #[wasm_bindgen(getter)]
    pub fn capture_phase(&self) -> String {
        let grasping = self.last.as_ref().is_some_and(|c| c.grasp_wrench_t.is_some());
        match (self.captured(), grasping) {
            (true, _) => "captured",
            (false, true) => "grasp",
            (false, false) => "approach",
        }
        .to_owned()
    }

    /// Time of the last evaluated step (s; NaN before the first step).
    #[wasm_bindgen(getter)]
    pub fn command_time(&self) -> f64 {
        self.last.as_ref().map_or(f64::NAN, |c| c.t)
    }

    /// Generalized force commanded at the last evaluated step (nv: base force (N) and moment
    /// about the base origin (N m) in base axes, joint efforts), after saturation; empty before
    /// the first step.
    #[wasm_bindgen(getter)]
    pub fn tau(&self) -> Vec<f64> {
        self.last.as_ref().map_or_else(Vec::new, |c| c.tau.clone())
    }

    /// Whether an actuator limit clipped the last command.
    #[wasm_bindgen(getter)]
    pub fn saturated(&self) -> bool {
        self.last.as_ref().is_some_and(|c| c.saturated)
    }

    /// End-effector position at the last evaluated step (3, m, LVLH); empty before it.
    #[wasm_bindgen(getter)]
    pub fn end_effector(&self) -> Vec<f64> {
        self.last.as_ref().map_or_else(Vec::new, |c| c.end_effector_t.to_vec())
    }

    /// Grasp point at the last evaluated step (3, m, LVLH); empty before it.
    #[wasm_bindgen(getter)]
    pub fn grasp_point(&self) -> Vec<f64> {
        self.last.as_ref().map_or_else(Vec::new, |c| c.grasp_point_t.to_vec())
    }

    /// Target attitude at the last evaluated step, target body → LVLH, `[x, y, z, w]`; empty
    /// before it.
    #[wasm_bindgen(getter)]
    pub fn target_attitude(&self) -> Vec<f64> {
        self.last.as_ref().map_or_else(Vec::new, |c| c.target_attitude.to_vec())
    }

    /// Reaction wrench of the arm on the base at the last evaluated step: force (N) and moment
    /// about the base origin (N m), base axes (6); empty before it.
    #[wasm_bindgen(getter)]
    pub fn arm_reaction(&self) -> Vec<f64> {
        self.last.as_ref().map_or_else(Vec::new, |c| c.arm_reaction_b.to_vec())
    }

    /// The run's metrics so far (the final ones once finished) as JSON text: the fields of
    /// `cfsr run --summary`.
    pub fn summary_json(&self) -> Result<String, JsError> {
        serde_json::to_string(&self.run.summary().0).map_err(|e| JsError::new(&e.to_string()))
    }

    /// The metrics as the aligned table `cfsr run` prints.
    pub fn summary_table(&self) -> String {
        summary_table(&self.run.summary().0)
    }
}
