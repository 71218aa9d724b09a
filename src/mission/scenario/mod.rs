//! Scenario files (TOML): robot, orbit and environment, target motion and grasp point, mode
//! schedule, trajectories, gains and limits, duration and step, outputs. Every key is
//! optional (the defaults are the built-in approach-and-capture case); unknown keys and
//! out-of-range values are errors that name the key.

mod actuators;
mod bodies;
mod check;
mod choices;
mod environment;
mod error;
mod fields;
mod reference;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::core::control::OperationMode;

pub use actuators::{ActuatorsSpec, MomentumDump, ReactionWheelSpec, ThrusterSpec};
pub use bodies::{apply_body_overrides, BodyOverride, BASE_BODY_ALIAS};
pub use choices::{ActuatorModel, ArmTaskKind, TargetDynamics};
pub use environment::{DragSpec, EnvironmentSpec, SrpSpec};
pub use error::ScenarioError;
pub use fields::{Field, Kind, Limit, FIELDS, MAX_GRASP_STEP_TIMES_RATE, MAX_STEP_TIMES_RATE};
pub use reference::scenario_reference_markdown;

/// Largest scenario file or text accepted, in bytes.
pub const MAX_SCENARIO_BYTES: u64 = 1 << 20;

/// A whole scenario. Units SI, angles in rad, quaternions `[x, y, z, w]`, positions and
/// velocities in the target's Hill LVLH frame (x radial out, y along-track, z orbit normal).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// Free-text name shown in the summary.
    pub name: String,
    /// The robot.
    pub robot: RobotSpec,
    /// The target's orbit.
    pub orbit: OrbitSpec,
    /// Environment models.
    pub environment: EnvironmentSpec,
    /// The target spacecraft and its grasp point.
    pub target: TargetSpec,
    /// Gripper, grasp and detumble.
    pub capture: CaptureSpec,
    /// Operation mode schedule.
    pub mode: ModeSpec,
    /// Base trajectory (controlled-floating reference).
    pub base: BaseSpec,
    /// The arm's initial configuration and task.
    pub arm: ArmSpec,
    /// Feedback gains.
    pub gains: GainsSpec,
    /// Actuator limits.
    pub limits: LimitsSpec,
    /// What drives the base: the ideal wrench or a thruster layout.
    pub actuators: ActuatorsSpec,
    /// Inverse-kinematics weights.
    pub ik: IkSpec,
    /// Propulsion, for propellant accounting.
    pub propulsion: PropulsionSpec,
    /// Duration and step.
    pub simulation: SimulationSpec,
    /// Output files.
    pub output: OutputSpec,
}

/// `[robot]`: the built-in servicer unless `urdf` is given.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct RobotSpec {
    /// URDF file (a free-flyer root is added); relative paths are relative to the scenario file.
    pub urdf: Option<PathBuf>,
    /// End-effector frame name (default `end_effector`, else the model's last frame).
    pub end_effector: Option<String>,
    /// Mass-property overrides by body name (`base`: the free-flying base), applied to the
    /// model before the run.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub bodies: BTreeMap<String, BodyOverride>,
}

/// `[orbit]`: circular at `altitude`, or Keplerian when `a` is given.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct OrbitSpec {
    /// Circular-orbit altitude above the equatorial radius (m).
    pub altitude: f64,
    /// Semi-major axis (m); selects a Keplerian orbit with the elements below.
    pub a: Option<f64>,
    /// Eccentricity.
    pub e: f64,
    /// Inclination (rad).
    pub i: f64,
    /// Right ascension of the ascending node (rad).
    pub raan: f64,
    /// Argument of periapsis (rad).
    pub argp: f64,
    /// True anomaly at t = 0 (rad).
    pub nu: f64,
    /// UTC instant of t = 0, ISO 8601 (default [`crate::mcap_log::epoch::DEFAULT_EPOCH`]).
    pub epoch: String,
}

impl Default for OrbitSpec {
    fn default() -> Self {
        Self {
            altitude: 500e3,
            a: None,
            e: 0.0,
            i: 0.0,
            raan: 0.0,
            argp: 0.0,
            nu: 0.0,
            epoch: crate::mcap_log::epoch::DEFAULT_EPOCH.to_owned(),
        }
    }
}

/// `[target]`: a tumbling target whose CoM is the LVLH origin.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct TargetSpec {
    /// Attitude at t = 0, target body → LVLH, `[x, y, z, w]`.
    pub attitude: [f64; 4],
    /// Angular velocity relative to LVLH, LVLH axes (rad/s), constant.
    pub angular_velocity: [f64; 3],
    /// Grasp point in the target body frame (m).
    pub grasp_point: [f64; 3],
    /// Box size for drawing (m).
    pub size: [f64; 3],
    /// `"prescribed"` (constant tumble) or `"free"` (rigid body under the environment).
    pub dynamics: TargetDynamics,
    /// Mass of the free target (kg).
    pub mass: f64,
    /// Moments of inertia `[Ixx, Iyy, Izz]` about the CoM, body axes (kg m²).
    pub inertia: [f64; 3],
    /// Products of inertia `[Ixy, Ixz, Iyz]` about the CoM, body axes (kg m²).
    pub inertia_products: [f64; 3],
}

impl Default for TargetSpec {
    fn default() -> Self {
        Self {
            attitude: [0.0, 0.0, 0.0, 1.0],
            angular_velocity: [0.0, 0.0, 0.2f64.to_radians()],
            grasp_point: [0.0, -0.95, 0.0],
            size: [1.5, 1.5, 1.5],
            dynamics: TargetDynamics::Prescribed,
            mass: 300.0,
            inertia: [110.0, 120.0, 130.0],
            inertia_products: [0.0, 0.0, 0.0],
        }
    }
}

/// `[capture]`: gripper command, capture envelope, compliant grasp and detumble
/// (docs/capture.md).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct CaptureSpec {
    /// Time the gripper is commanded closed (s); `None`: it stays open.
    pub close_time: Option<f64>,
    /// Largest end-effector-to-grasp-point distance at contact (m).
    pub position_tolerance: f64,
    /// Largest relative speed at contact (m/s).
    pub speed_tolerance: f64,
    /// Largest relative angular rate at contact (rad/s).
    pub rate_tolerance: f64,
    /// Translational stiffness (N/m).
    pub stiffness: f64,
    /// Translational damping (N s/m).
    pub damping: f64,
    /// Rotational stiffness (N m/rad).
    pub angular_stiffness: f64,
    /// Rotational damping (N m s/rad).
    pub angular_damping: f64,
    /// Force limit of the grasp (N).
    pub max_force: f64,
    /// Torque limit of the grasp (N m).
    pub max_torque: f64,
    /// Duration of the compliant phase (s).
    pub rigid_after: f64,
    /// Largest integration substep of the compliant phase (s).
    pub compliant_dt: f64,
    /// Base velocity gain of the detumble (1/s).
    pub detumble_gain: f64,
    /// Stack rate counted as detumbled (rad/s).
    pub detumbled_rate: f64,
    /// Largest force of the arm on the base once the grasp engaged (N); `None`: no limit.
    pub load_limit_force: Option<f64>,
    /// Largest moment of the arm on the base once the grasp engaged (N m); `None`: no limit.
    pub load_limit_torque: Option<f64>,
}

impl Default for CaptureSpec {
    fn default() -> Self {
        Self {
            close_time: None,
            position_tolerance: 0.05,
            speed_tolerance: 0.05,
            rate_tolerance: 0.1,
            stiffness: 1000.0,
            damping: 200.0,
            angular_stiffness: 10.0,
            angular_damping: 2.0,
            max_force: 200.0,
            max_torque: 100.0,
            rigid_after: 2.0,
            compliant_dt: 5e-4,
            detumble_gain: 0.2,
            detumbled_rate: 0.01f64.to_radians(),
            load_limit_force: None,
            load_limit_torque: None,
        }
    }
}

/// One scheduled mode change.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ModeSwitch {
    /// Time of the switch (s).
    pub t: f64,
    /// New mode.
    pub mode: OperationMode,
}

/// `[mode]`: `"controlled_floating"`, `"free_flying"` (holds the base pose it has when the
/// mode starts) or `"free_floating"`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ModeSpec {
    /// Mode at t = 0.
    pub initial: OperationMode,
    /// Duration (s) over which the command blends from the law before a mode switch or the
    /// start of the reach to the law after it (docs/missions.md#handovers); 0: at once.
    pub handover_time_s: f64,
    /// Later switches, in time order.
    pub switches: Vec<ModeSwitch>,
}

impl Default for ModeSpec {
    fn default() -> Self {
        Self { initial: OperationMode::ControlledFloating, handover_time_s: 5.0, switches: Vec::new() }
    }
}

/// `[base]`: rest-to-rest minimum-jerk trajectory (the initial state is its start).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct BaseSpec {
    /// Start position (m, LVLH).
    pub start_position: [f64; 3],
    /// Start attitude, base → LVLH, `[x, y, z, w]`.
    pub start_attitude: [f64; 4],
    /// End position (m, LVLH).
    pub end_position: [f64; 3],
    /// End attitude `[x, y, z, w]`.
    pub end_attitude: [f64; 4],
    /// Start of the motion (s).
    pub start_time: f64,
    /// End of the motion (s).
    pub end_time: f64,
}

/// The base faces the target with its +z (arm mount) face: base z along LVLH +y.
const FACING_TARGET: [f64; 4] = [-core::f64::consts::FRAC_1_SQRT_2, 0.0, 0.0, core::f64::consts::FRAC_1_SQRT_2];

impl Default for BaseSpec {
    fn default() -> Self {
        Self {
            start_position: [0.6, -9.0, 0.4],
            start_attitude: FACING_TARGET,
            end_position: [0.0, -3.9, 0.0],
            end_attitude: FACING_TARGET,
            start_time: 0.0,
            end_time: 100.0,
        }
    }
}

/// `[arm]`: initial joints, then `task`: `"grasp"` (reach the grasp point by whole-body
/// inverse kinematics between `reach_start` and `reach_end`, then track it), `"hold"` (keep
/// the initial joints) or `"joints"` (quintic to `joint_targets` over the reach window).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ArmSpec {
    /// Initial joint positions (rad or m), one per joint; default folded for the servicer.
    pub initial_joints: Option<Vec<f64>>,
    /// `"grasp"`, `"hold"` or `"joints"`.
    pub task: ArmTaskKind,
    /// Start of the reach (s).
    pub reach_start: f64,
    /// End of the reach (s).
    pub reach_end: f64,
    /// Joint targets of the `"joints"` task.
    pub joint_targets: Option<Vec<f64>>,
}

impl Default for ArmSpec {
    fn default() -> Self {
        Self {
            initial_joints: None,
            task: ArmTaskKind::Grasp,
            reach_start: 70.0,
            reach_end: 125.0,
            joint_targets: None,
        }
    }
}

/// `[gains]`: natural frequencies (rad/s) of critically damped loops and first-order gains.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct GainsSpec {
    /// Base position loop.
    pub base_position_wn: f64,
    /// Base attitude loop.
    pub base_attitude_wn: f64,
    /// Joint trajectory loop.
    pub joints_wn: f64,
    /// Resolved-rate velocity loop (1/s).
    pub velocity: f64,
    /// Task-space position gain (1/s).
    pub task: f64,
    /// Joint-limit avoidance gain (rad/s).
    pub joint_limit: f64,
}

impl Default for GainsSpec {
    fn default() -> Self {
        Self {
            base_position_wn: 0.5,
            base_attitude_wn: 0.5,
            joints_wn: 4.0,
            velocity: 5.0,
            task: 0.5,
            joint_limit: 0.1,
        }
    }
}

/// `[limits]` (absent = unlimited).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct LimitsSpec {
    /// Largest base force (N).
    pub base_force: Option<f64>,
    /// Largest base torque (N m).
    pub base_torque: Option<f64>,
    /// Largest joint torque (N m).
    pub joint_torque: Option<f64>,
    /// Largest commanded joint rate (rad/s).
    pub joint_rate: Option<f64>,
}

impl Default for LimitsSpec {
    fn default() -> Self {
        Self { base_force: Some(20.0), base_torque: Some(5.0), joint_torque: None, joint_rate: Some(0.2) }
    }
}

/// `[ik]`: weights of the whole-body pseudo-inverse (larger = moves less) and damping (m/s).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct IkSpec {
    /// Base translation weight.
    pub base_linear_weight: f64,
    /// Base rotation weight.
    pub base_angular_weight: f64,
    /// Joint weight.
    pub joint_weight: f64,
    /// Damping λ (m/s).
    pub damping: f64,
}

impl Default for IkSpec {
    fn default() -> Self {
        Self { base_linear_weight: 4.0, base_angular_weight: 50.0, joint_weight: 1.0, damping: 0.02 }
    }
}

/// `[propulsion]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct PropulsionSpec {
    /// Specific impulse of the base thrusters (s).
    pub isp: f64,
}

impl Default for PropulsionSpec {
    fn default() -> Self {
        Self { isp: 220.0 }
    }
}

/// `[simulation]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationSpec {
    /// Duration (s).
    pub duration: f64,
    /// RK4 step (s).
    pub dt: f64,
    /// Log one sample every this many steps.
    pub log_every: usize,
}

impl Default for SimulationSpec {
    fn default() -> Self {
        Self { duration: 150.0, dt: 0.02, log_every: 5 }
    }
}

/// `[output]`.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// MCAP log path (default `cfsr_run.mcap` in the working directory).
    pub mcap: Option<PathBuf>,
}

impl Default for Scenario {
    fn default() -> Self {
        Self {
            name: "controlled-floating approach and capture (default)".into(),
            robot: RobotSpec::default(),
            orbit: OrbitSpec::default(),
            environment: EnvironmentSpec::default(),
            target: TargetSpec::default(),
            capture: CaptureSpec::default(),
            mode: ModeSpec::default(),
            base: BaseSpec::default(),
            arm: ArmSpec::default(),
            gains: GainsSpec::default(),
            limits: LimitsSpec::default(),
            actuators: ActuatorsSpec::default(),
            ik: IkSpec::default(),
            propulsion: PropulsionSpec::default(),
            simulation: SimulationSpec::default(),
            output: OutputSpec::default(),
        }
    }
}

impl Scenario {
    /// The capture-only case used by `compare-modes` by default: the base starts at its
    /// stand-off point at rest and the arm reaches the grasp point within 60 s.
    pub fn default_capture() -> Self {
        let mut s = Self { name: "capture from stand-off (mode comparison)".into(), ..Self::default() };
        s.base.start_position = s.base.end_position;
        s.base.end_time = 0.0;
        s.arm.reach_start = 5.0;
        s.arm.reach_end = 45.0;
        s.simulation.duration = 60.0;
        s
    }

    /// The built-in `capture-detumble` case (docs/capture.md#capture-detumble): from stand-off
    /// the arm reaches the grasp point of a free 400 kg target tumbling at 3 deg/s, the gripper
    /// closes at the end of the reach, the compliant grasp becomes rigid after 2 s and the
    /// stack is detumbled in controlled-floating mode.
    pub fn capture_detumble() -> Self {
        let mut s = Self { name: "capture-detumble".into(), ..Self::default_capture() };
        let rate = 3f64.to_radians();
        s.arm.reach_start = 5.0;
        s.arm.reach_end = 45.0;
        // The grasp point faces the servicer (−y) when the reach ends.
        let (sin, cos) = (-0.5 * rate * s.arm.reach_end).sin_cos();
        s.target.attitude = [0.0, 0.0, sin, cos];
        s.target.angular_velocity = [0.0, 0.0, rate];
        s.target.dynamics = TargetDynamics::Free;
        s.target.mass = 400.0;
        s.target.inertia = [180.0, 200.0, 220.0];
        s.capture.close_time = Some(s.arm.reach_end);
        s.simulation.duration = 90.0;
        // The heavy stack under saturated base torque needs the shorter step.
        s.simulation.dt = 0.005;
        s.simulation.log_every = 20;
        s
    }

    /// The built-in scenario called `name` (`"default"`, `"capture-detumble"`), if any.
    pub fn built_in(name: &str) -> Option<Self> {
        match name {
            "default" => Some(Self::default()),
            "capture-detumble" => Some(Self::capture_detumble()),
            _ => None,
        }
    }

    /// Parses TOML text, checking every key (see [`FIELDS`]); `base_dir` resolves relative
    /// URDF paths.
    pub fn from_toml(text: &str, base_dir: Option<&Path>) -> Result<Self, ScenarioError> {
        if text.len() as u64 > MAX_SCENARIO_BYTES {
            return Err(ScenarioError::Syntax {
                line: None,
                message: format!("the text is {} bytes, more than the limit of {MAX_SCENARIO_BYTES}", text.len()),
            });
        }
        let mut table: toml::Table = toml::from_str(text).map_err(|e| ScenarioError::Syntax {
            line: e.span().map(|span| text[..span.start.min(text.len())].matches('\n').count() + 1),
            message: e.message().split_whitespace().collect::<Vec<_>>().join(" "),
        })?;
        check::check_table(&mut table)?;
        let mut s: Scenario = toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| ScenarioError::Syntax { line: None, message: e.message().to_owned() })?;
        if let (Some(dir), Some(urdf)) = (base_dir, &s.robot.urdf) {
            if urdf.is_relative() {
                s.robot.urdf = Some(dir.join(urdf));
            }
        }
        check::check_together(&s)?;
        Ok(s)
    }

    /// Reads and parses a scenario file (a regular file of at most [`MAX_SCENARIO_BYTES`]).
    pub fn from_file(path: &Path) -> Result<Self, ScenarioError> {
        let text = crate::input::read_text_file(path, MAX_SCENARIO_BYTES)
            .map_err(|problem| ScenarioError::File { path: path.to_owned(), problem })?;
        Self::from_toml(&text, path.parent()).map_err(|e| e.in_file(path.to_owned()))
    }

    /// The scenario as TOML (every key, with its value).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Checks every key (type, length, finiteness, range: see [`FIELDS`]) and the rules
    /// between keys; each error names the key and the value.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let value =
            toml::Value::try_from(self).map_err(|e| ScenarioError::Syntax { line: None, message: e.to_string() })?;
        let toml::Value::Table(mut table) = value else {
            return Err(ScenarioError::Syntax { line: None, message: "not a table".into() });
        };
        check::check_table(&mut table)?;
        check::check_together(self)
    }
}
