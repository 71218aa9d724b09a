//! [`MissionError`]: why a mission could not be built, sized, flown or written, as one line
//! naming the key, the time or the file.

use std::fmt;

use super::ScenarioError;
use crate::input::quote_number;
use crate::mcap_log::McapLogError;
use crate::output_file::OutputError;
use crate::urdf::UrdfError;

/// Why a run left its physical envelope (`docs/reliability.md#divergence`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Divergence {
    /// The base origin is farther from the target than the bound.
    BaseDistance {
        /// Distance of the base origin from the target (m).
        distance_m: f64,
        /// The bound (m).
        limit_m: f64,
    },
    /// The base origin moves faster than the bound.
    BaseSpeed {
        /// Speed of the base origin (m/s).
        speed_mps: f64,
        /// The bound (m/s).
        limit_mps: f64,
    },
    /// The base turns faster than the bound.
    BaseRate {
        /// Angular rate of the base (rad/s).
        rate_radps: f64,
        /// The bound (rad/s).
        limit_radps: f64,
    },
    /// A joint moves faster than the bound.
    JointRate {
        /// Joint index.
        joint: usize,
        /// Its rate (rad/s, m/s for a prismatic joint).
        rate: f64,
        /// The bound.
        limit: f64,
    },
    /// A substep of the compliant grasp failed (docs/capture.md#stability).
    Grasp {
        /// What failed.
        failure: GraspFailure,
    },
}

/// How a substep of the compliant grasp failed ([`Divergence::Grasp`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GraspFailure {
    /// The core refused the substep: a non-finite grasp wrench or state, a degenerate attitude.
    Refused(crate::core::Error),
    /// The servicer's or the target's state is not finite after the substep.
    NonFinite,
    /// The servicer's or the target's state crossed one of the bounds after the substep.
    Bound {
        /// What crossed it, e.g. `target speed`.
        quantity: &'static str,
        /// Its value (SI).
        value: f64,
        /// The bound (SI).
        limit: f64,
        /// The unit of both.
        unit: &'static str,
    },
}

impl fmt::Display for GraspFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Refused(e) => write!(f, "{e}"),
            Self::NonFinite => f.write_str("the state of servicer and target is not finite"),
            Self::Bound { quantity, value, limit, unit } => {
                write!(f, "the {quantity} reached {:.3e} {unit}, beyond {limit:.0e} {unit}", value.abs())
            }
        }
    }
}

/// The keys that set the compliant grasp's fastest mode, named by a grasp divergence.
const GRASP_KEYS: &str = "`capture.compliant_dt` too long for `capture.stiffness`, `capture.damping`, \
     `capture.angular_stiffness`, `capture.angular_damping` on `target.mass`, `target.inertia` and the end-effector \
     body; reduce capture.compliant_dt or the grasp gains, see docs/capture.md#stability";

impl fmt::Display for Divergence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::BaseDistance { distance_m, limit_m } => {
                write!(f, "the base is {distance_m:.3e} m from the target, beyond {limit_m:.0e} m")
            }
            Self::BaseSpeed { speed_mps, limit_mps } => {
                write!(f, "the base moves at {speed_mps:.3e} m/s, beyond {limit_mps:.0e} m/s")
            }
            Self::BaseRate { rate_radps, limit_radps } => {
                write!(f, "the base turns at {rate_radps:.3e} rad/s, beyond {limit_radps:.0e} rad/s")
            }
            Self::JointRate { joint, rate, limit } => {
                write!(f, "joint {joint} moves at {:.3e} rad/s, beyond {limit:.0e} rad/s", rate.abs())
            }
            Self::Grasp { failure } => write!(f, "a substep of the compliant grasp failed: {failure}"),
        }
    }
}

/// Why a mission failed.
#[derive(Debug)]
pub enum MissionError {
    /// The scenario is invalid.
    Scenario(ScenarioError),
    /// The scenario's robot could not be loaded.
    Urdf(UrdfError),
    /// The dynamics core refused the model, the state or a computation.
    Core(crate::core::Error),
    /// A scenario value the core refused (`key`: what it is, e.g. `` `orbit` ``).
    Refused {
        /// What was refused, e.g. `` `base` ``.
        key: &'static str,
        /// Why.
        source: crate::core::Error,
    },
    /// An attitude quaternion of the scenario is not a rotation (the core's message names the key).
    Attitude(crate::core::Error),
    /// The robot has no frame to act as end effector.
    NoFrames,
    /// A per-joint array of the wrong length.
    JointCount {
        /// Dotted key.
        key: &'static str,
        /// Joints of the robot.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// `simulation.duration / simulation.dt` is not a countable number of steps.
    UncountableSteps {
        /// `simulation.duration` (s).
        duration_s: f64,
        /// `simulation.dt` (s).
        dt_s: f64,
        /// The largest step count a run can have at all.
        ceiling: f64,
    },
    /// The run takes more steps than the limit (`MAX_STEPS` unless `--allow-large`).
    TooManySteps {
        /// `simulation.duration` (s).
        duration_s: f64,
        /// `simulation.dt` (s).
        dt_s: f64,
        /// The step count.
        steps: f64,
        /// The limit.
        max_steps: f64,
    },
    /// `simulation.dt / capture.compliant_dt` is not a countable number of substeps.
    UncountableSubsteps {
        /// `simulation.dt` (s).
        dt_s: f64,
        /// `capture.compliant_dt` (s).
        compliant_dt_s: f64,
        /// The largest substep count a step can have at all.
        ceiling: f64,
    },
    /// The steps plus the compliant grasp's substeps exceed the limit (`MAX_STEPS` unless
    /// `--allow-large`, docs/reliability.md#limits).
    CompliantWorkTooLarge {
        /// `capture.compliant_dt` (s).
        compliant_dt_s: f64,
        /// `capture.rigid_after` (s).
        rigid_after_s: f64,
        /// `simulation.dt` (s).
        dt_s: f64,
        /// Substeps of each compliant step, `ceil(simulation.dt / capture.compliant_dt)`.
        substeps: f64,
        /// Steps of the compliant phase.
        compliant_steps: f64,
        /// Integration steps of the run, the substeps included.
        integration_steps: f64,
        /// The limit.
        max_steps: f64,
    },
    /// The compliant grasp's substep is outside the stability region of RK4 for the grasp
    /// springs and dampers on the two bodies (docs/capture.md#stability).
    UnstableGrasp {
        /// The keys that set the fastest grasp mode and the substep.
        keys: Vec<&'static str>,
        /// The substep, `simulation.dt / ceil(simulation.dt / capture.compliant_dt)` (s).
        substep_s: f64,
        /// Upper bound of the fastest grasp mode's |λ| (1/s).
        rate_per_s: f64,
        /// The largest stable `capture.compliant_dt` (s).
        max_compliant_dt_s: f64,
        /// The values behind the bound, as text.
        detail: String,
    },
    /// The estimated log is larger than the limit (`MAX_LOG_BYTES` unless `--allow-large`).
    LogTooLarge {
        /// `simulation.duration` (s).
        duration_s: f64,
        /// `simulation.dt` (s).
        dt_s: f64,
        /// `simulation.log_every`.
        log_every: usize,
        /// The estimate (bytes).
        log_bytes: f64,
        /// The limit (bytes).
        max_log_bytes: f64,
    },
    /// An RK4 step failed (the state is that before the step).
    Step {
        /// Start time of the step (s).
        t_s: f64,
        /// Why.
        source: crate::core::Error,
    },
    /// The user control law failed.
    Hook {
        /// Time of the evaluation (s).
        t_s: f64,
        /// Its error.
        source: crate::core::Error,
    },
    /// The state left its physical envelope after a step (the state is that before the step).
    Diverged {
        /// Time at the end of the diverging step (s).
        t_s: f64,
        /// Which bound was crossed.
        cause: Divergence,
    },
    /// The run's observer stopped it (interruption, a closed output).
    Stopped {
        /// What stopped it, e.g. `SIGINT`.
        by: String,
    },
    /// [`super::MissionRun::set_state`] outside the gap between two steps.
    StateBetweenSteps,
    /// [`super::MissionRun::evaluate`] after the end.
    Finished,
    /// [`super::MissionRun::advance`] without an evaluated step.
    NotEvaluated,
    /// Writing the MCAP log.
    Log(McapLogError),
    /// Writing an output file.
    Output(OutputError),
}

impl fmt::Display for MissionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Scenario(e) => write!(f, "{e}"),
            Self::Urdf(e) => write!(f, "{e}"),
            Self::Core(e) => write!(f, "{e}"),
            Self::Refused { key, source } => write!(f, "scenario: {key}: {source}"),
            Self::Attitude(e) => write!(f, "scenario: {e}"),
            Self::NoFrames => f.write_str("scenario: the robot has no frames"),
            Self::JointCount { key, expected, got } => {
                write!(f, "scenario: `{key}` needs {expected} values, got {got}")
            }
            Self::UncountableSteps { duration_s, dt_s, ceiling } => write!(
                f,
                "scenario: `simulation.duration` / `simulation.dt` = {} s / {} s is not a countable number of steps (at most {:.0e})",
                quote_number(*duration_s),
                quote_number(*dt_s),
                ceiling
            ),
            Self::TooManySteps { duration_s, dt_s, steps, max_steps } => write!(
                f,
                "scenario: `simulation.duration` / `simulation.dt` = {} s / {} s = {steps:.3e} steps exceeds the limit of {:.0e}",
                quote_number(*duration_s),
                quote_number(*dt_s),
                max_steps
            ),
            Self::LogTooLarge { duration_s, dt_s, log_every, log_bytes, max_log_bytes } => write!(
                f,
                "scenario: the MCAP log of `simulation.duration` = {} s, `simulation.dt` = {} s, `simulation.log_every` = {log_every} is estimated at {:.1} GB, over the limit of {:.0} GB",
                quote_number(*duration_s),
                quote_number(*dt_s),
                log_bytes / 1e9,
                max_log_bytes / 1e9
            ),
            Self::UncountableSubsteps { dt_s, compliant_dt_s, ceiling } => write!(
                f,
                "scenario: `simulation.dt` / `capture.compliant_dt` = {} s / {} s is not a countable number of substeps (at most {:.0e})",
                quote_number(*dt_s),
                quote_number(*compliant_dt_s),
                ceiling
            ),
            Self::CompliantWorkTooLarge {
                compliant_dt_s,
                rigid_after_s,
                dt_s,
                substeps,
                compliant_steps,
                integration_steps,
                max_steps,
            } => write!(
                f,
                "scenario: the compliant grasp takes `simulation.dt` / `capture.compliant_dt` = {} s / {} s = {substeps:.3e} substeps a step for {compliant_steps:.0} steps (`capture.rigid_after` = {} s): {integration_steps:.3e} integration steps in all exceed the limit of {max_steps:.0e}; raise capture.compliant_dt or shorten capture.rigid_after",
                quote_number(*dt_s),
                quote_number(*compliant_dt_s),
                quote_number(*rigid_after_s),
            ),
            Self::UnstableGrasp { keys, substep_s, rate_per_s, max_compliant_dt_s, detail } => {
                let names: Vec<String> = keys.iter().map(|k| format!("`{k}`")).collect();
                write!(
                    f,
                    "scenario: the compliant grasp is unstable with {}: its fastest mode, up to {rate_per_s:.3e} 1/s ({detail}), needs a substep of at most {:.3e} s, not {} s; set `capture.compliant_dt` <= {:.3e} s or lower the grasp gains (docs/capture.md#stability)",
                    names.join(", "),
                    max_compliant_dt_s,
                    quote_number(*substep_s),
                    max_compliant_dt_s
                )
            }
            Self::Step { t_s, source } => write!(f, "step at t = {} s failed: {source}", quote_number(*t_s)),
            Self::Hook { t_s, source } => write!(f, "control hook at t = {} s: {source}", quote_number(*t_s)),
            Self::Diverged { t_s, cause: cause @ Divergence::Grasp { .. } } => {
                write!(f, "the run diverged at t = {t_s:.3} s: {cause} (likely {GRASP_KEYS})")
            }
            Self::Diverged { t_s, cause } => write!(
                f,
                "the run diverged at t = {t_s:.3} s: {cause} (likely `simulation.dt` too large for the gains and dynamics; reduce simulation.dt or the gains)"
            ),
            Self::Stopped { by } => write!(f, "stopped by {by}"),
            Self::StateBetweenSteps => f.write_str("set_state works between steps of an unfinished run"),
            Self::Finished => f.write_str("the run is finished"),
            Self::NotEvaluated => f.write_str("advance needs an evaluated step of an unfinished run"),
            Self::Log(e) => write!(f, "{e}"),
            Self::Output(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for MissionError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Scenario(e) => Some(e),
            Self::Urdf(e) => Some(e),
            Self::Core(e)
            | Self::Attitude(e)
            | Self::Refused { source: e, .. }
            | Self::Step { source: e, .. }
            | Self::Hook { source: e, .. } => Some(e),
            Self::Log(e) => Some(e),
            Self::Output(e) => Some(e),
            _ => None,
        }
    }
}

impl From<ScenarioError> for MissionError {
    /// The scenario was invalid.
    fn from(e: ScenarioError) -> Self {
        Self::Scenario(e)
    }
}

impl From<UrdfError> for MissionError {
    /// The robot could not be loaded.
    fn from(e: UrdfError) -> Self {
        Self::Urdf(e)
    }
}

impl From<crate::core::Error> for MissionError {
    /// The core refused the model, state or computation.
    fn from(e: crate::core::Error) -> Self {
        Self::Core(e)
    }
}

impl From<McapLogError> for MissionError {
    /// Writing the log failed.
    fn from(e: McapLogError) -> Self {
        Self::Log(e)
    }
}

impl From<OutputError> for MissionError {
    /// Writing an output file failed.
    fn from(e: OutputError) -> Self {
        Self::Output(e)
    }
}
