//! Size of a run before it starts: step count and an upper estimate of its MCAP log, checked
//! against documented limits (`docs/reliability.md#limits`).

use super::{Divergence, MissionError, Scenario, TargetDynamics};
use crate::core::Model;

/// Most RK4 steps a run may take without an explicit allowance (the compliant grasp's substeps
/// included, [`integration_steps`]).
pub const MAX_STEPS: f64 = 1e7;
/// Largest estimated MCAP log (bytes) a run may write without an explicit allowance.
pub const MAX_LOG_BYTES: f64 = 2e9;
/// Farthest the base origin may get from the target (m) before a run is stopped as diverged
/// (`docs/reliability.md#divergence`).
pub const MAX_BASE_DISTANCE_M: f64 = 1e5;
/// Fastest the base origin may move (m/s) before a run is stopped as diverged.
pub const MAX_BASE_SPEED_MPS: f64 = 1e3;
/// Fastest the base may turn (rad/s) before a run is stopped as diverged.
pub const MAX_BASE_RATE_RADPS: f64 = 1e3;
/// Fastest a joint may move (rad/s, m/s for a prismatic joint) before a run is stopped as diverged.
pub const MAX_JOINT_RATE: f64 = 1e3;
/// Most steps a run can represent at all (exact integers in `f64`).
pub(super) const STEP_CEILING: f64 = 9.007_199_254_740_992e15;

/// Bytes per logged sample independent of the robot: the `/errors`, `/wrench` headers, the
/// grasp-point marker and the MCAP record and index overhead of the five messages.
const SAMPLE_BASE_BYTES: f64 = 2500.0;
/// Bytes per frame-tree transform on `/tf` (one per body and operational frame, plus the target).
const TRANSFORM_BYTES: f64 = 330.0;
/// Bytes per number in `/state` and `/wrench` (q, v, tau).
const NUMBER_BYTES: f64 = 25.0;
/// Bytes of the end-effector trail per sample: up to 32 recent points on `/markers`, and a
/// keyframe of at most 1024 points on `/trail` every 32 samples.
const TRAIL_BYTES: f64 = (32.0 + 1024.0 / 32.0) * 75.0;
/// Least zstd compression assumed for the chunks of a log (the default run's log compresses
/// about 6.5 to 1).
const COMPRESSION_RATIO_FLOOR: f64 = 4.0;

/// How big a run is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSize {
    /// RK4 steps, `simulation.duration / simulation.dt` rounded.
    pub steps: f64,
    /// Upper estimate of the MCAP log (bytes).
    pub log_bytes: f64,
}

/// Number of steps of `scenario`; an error naming the keys if it is not a finite count, or if
/// a step of its compliant grasp ([`compliant_substeps`]) is not a countable number of substeps.
pub fn step_count(scenario: &Scenario) -> Result<usize, MissionError> {
    let s = &scenario.simulation;
    let steps = (s.duration / s.dt).round();
    if !(steps.is_finite() && steps <= STEP_CEILING) {
        return Err(MissionError::UncountableSteps { duration_s: s.duration, dt_s: s.dt, ceiling: STEP_CEILING });
    }
    let compliant_dt = scenario.capture.compliant_dt;
    if compliant_steps(scenario) > 0.0 && compliant_substeps(s.dt, compliant_dt).is_none() {
        return Err(MissionError::UncountableSubsteps {
            dt_s: s.dt,
            compliant_dt_s: compliant_dt,
            ceiling: STEP_CEILING,
        });
    }
    Ok(steps as usize)
}

/// Substeps of one step `dt` of the compliant grasp, `ceil(dt / compliant_dt)` and at least 1
/// (docs/capture.md#compliant-grasp); `None` when that is not a countable number (over 2^53).
pub fn compliant_substeps(dt: f64, compliant_dt: f64) -> Option<u64> {
    let n = (dt / compliant_dt).ceil();
    if n.is_nan() || n > STEP_CEILING {
        return None;
    }
    Some(n.max(1.0) as u64)
}

/// Most steps the compliant grasp of `scenario` can last: `ceil(capture.rigid_after /
/// simulation.dt)`, bounded by the steps from `capture.close_time` to the end; 0 when the
/// gripper never closes on a free target.
pub fn compliant_steps(scenario: &Scenario) -> f64 {
    let (s, c) = (&scenario.simulation, &scenario.capture);
    let Some(close) = c.close_time.filter(|_| scenario.target.dynamics == TargetDynamics::Free) else {
        return 0.0;
    };
    let steps = (s.duration / s.dt).round();
    let after_close = (steps - (close / s.dt).floor()).max(0.0);
    // The grasp rigidifies at the end of the first step with `n dt >= rigid_after - 1e-9 dt`.
    (c.rigid_after / s.dt - 1e-9).ceil().max(1.0).min(after_close)
}

/// Integration steps of `scenario`: its steps, those of the compliant grasp counted with their
/// substeps (`steps - compliant + compliant × substeps`); +∞ when the substeps are uncountable.
pub fn integration_steps(scenario: &Scenario) -> f64 {
    let s = &scenario.simulation;
    let steps = (s.duration / s.dt).round();
    let compliant = compliant_steps(scenario);
    if compliant == 0.0 {
        return steps;
    }
    match compliant_substeps(s.dt, scenario.capture.compliant_dt) {
        Some(n) => steps - compliant + compliant * n as f64,
        None => f64::INFINITY,
    }
}

/// Step count and estimated log size of `scenario` flown with `model`.
pub fn run_size(scenario: &Scenario, model: &Model) -> RunSize {
    let s = &scenario.simulation;
    let steps = (s.duration / s.dt).round();
    let samples = (steps / s.log_every.max(1) as f64).floor() + 2.0;
    let transforms = (model.n_bodies() + model.frames().len() + 1) as f64;
    let numbers = (model.nq() + 2 * model.nv()) as f64;
    let per_sample = (SAMPLE_BASE_BYTES + TRANSFORM_BYTES * transforms + NUMBER_BYTES * numbers + TRAIL_BYTES)
        / COMPRESSION_RATIO_FLOOR;
    RunSize { steps, log_bytes: samples * per_sample }
}

/// [`run_size`], or an error naming the keys when the run exceeds [`MAX_STEPS`] (its steps, or
/// its [`integration_steps`] with the compliant grasp's substeps) or [`MAX_LOG_BYTES`].
pub fn check_run_size(scenario: &Scenario, model: &Model) -> Result<RunSize, MissionError> {
    let size = run_size(scenario, model);
    let s = &scenario.simulation;
    if size.steps.is_nan() || size.steps > MAX_STEPS {
        return Err(MissionError::TooManySteps {
            duration_s: s.duration,
            dt_s: s.dt,
            steps: size.steps,
            max_steps: MAX_STEPS,
        });
    }
    let work = integration_steps(scenario);
    if work.is_nan() || work > MAX_STEPS {
        let c = &scenario.capture;
        return Err(MissionError::CompliantWorkTooLarge {
            compliant_dt_s: c.compliant_dt,
            rigid_after_s: c.rigid_after,
            dt_s: s.dt,
            substeps: (s.dt / c.compliant_dt).ceil().max(1.0),
            compliant_steps: compliant_steps(scenario),
            integration_steps: work,
            max_steps: MAX_STEPS,
        });
    }
    if size.log_bytes.is_nan() || size.log_bytes > MAX_LOG_BYTES {
        return Err(MissionError::LogTooLarge {
            duration_s: s.duration,
            dt_s: s.dt,
            log_every: s.log_every,
            log_bytes: size.log_bytes,
            max_log_bytes: MAX_LOG_BYTES,
        });
    }
    Ok(size)
}

/// The first physical bound (`docs/reliability.md#divergence`) that the state `q`, `v` crosses.
pub(super) fn divergence(q: &[f64], v: &[f64]) -> Option<Divergence> {
    let norm = |x: &[f64]| x.iter().map(|a| a * a).sum::<f64>().sqrt();
    let (distance_m, speed_mps, rate_radps) = (norm(&q[..3]), norm(&v[..3]), norm(&v[3..6]));
    if distance_m > MAX_BASE_DISTANCE_M {
        return Some(Divergence::BaseDistance { distance_m, limit_m: MAX_BASE_DISTANCE_M });
    }
    if speed_mps > MAX_BASE_SPEED_MPS {
        return Some(Divergence::BaseSpeed { speed_mps, limit_mps: MAX_BASE_SPEED_MPS });
    }
    if rate_radps > MAX_BASE_RATE_RADPS {
        return Some(Divergence::BaseRate { rate_radps, limit_radps: MAX_BASE_RATE_RADPS });
    }
    let (joint, rate) = v[6..].iter().copied().enumerate().find(|(_, r)| r.abs() > MAX_JOINT_RATE)?;
    Some(Divergence::JointRate { joint, rate, limit: MAX_JOINT_RATE })
}
