//! What `cfsr run` and `cfsr compare-modes` produce: the MCAP log (Foxglove 3-D view and
//! numeric topics), the summary table, and the three-mode comparison.

use std::path::Path;
use std::time::{Duration, Instant};

use serde::Serialize;

use super::{Mission, MissionError, RunObserver, Scenario, Series, StepSample, Summary, TargetDynamics};
use crate::core::control::OperationMode;
use crate::mcap_log::{
    target::target_box_m, ArrowScale, BaseWrench, GraspArrows, LogSetup, Markers, McapLog, McapLogError, TargetPose,
};

/// `/state`: time (s), mode, `q` and `v` (public layouts). The fields of the numeric topics
/// are declared in alphabetical order, the order of their JSON keys in the log.
#[derive(Serialize)]
struct StateMessage<'a> {
    mode: &'a str,
    q: &'a [f64],
    t: f64,
    v: &'a [f64],
}

/// `/wrench`: the commanded generalized force and the arm's reaction on the base (N, N m,
/// base axes; joint efforts), and whether a limit clipped the command.
#[derive(Serialize)]
struct WrenchMessage<'a> {
    arm_reaction_force_b: &'a [f64],
    arm_reaction_torque_b: &'a [f64],
    base_force_b: &'a [f64],
    base_torque_b: &'a [f64],
    joint_torques: &'a [f64],
    saturated: bool,
}

/// `/errors`: the tracking errors of the step (m, rad; frames in the names).
#[derive(Serialize)]
struct ErrorsMessage<'a> {
    base_attitude_error_b: &'a [f64],
    base_position_error_t: &'a [f64],
    end_effector_to_grasp_m: f64,
    joint_error: f64,
}

/// Logs one sample: frames, markers (grasp point, end-effector trail, wrench arrows) and
/// numeric topics.
fn log_sample(log: &mut McapLog, s: &StepSample) -> Result<(), McapLogError> {
    let qt = s.target_attitude.coords;
    let r_tl_l = s.target.map_or([0.0; 3], |b| b.position_t().into());
    log.log_frames(s.t, s.q, &TargetPose { r_TL_L: r_tl_l, q_TL_xyzw: [qt.x, qt.y, qt.z, qt.w] })?;
    if let Some(b) = &s.target {
        let r_gc_c = s.target_attitude.inverse_transform_vector(&(s.grasp_point_t - b.position_t()));
        let arrows = s.grasp_wrench.map(|w| GraspArrows {
            point_L_m: w.point_t.into(),
            force_L_n: w.force_t.into(),
            torque_L_nm: w.torque_t.into(),
        });
        log.log_free_target(s.t, r_gc_c.into(), arrows.as_ref())?;
    }
    let nv = s.v.len();
    let c = s.control;
    let wrench = |w: &[f64]| BaseWrench { force_B_n: [w[0], w[1], w[2]], torque_B_nm: [w[3], w[4], w[5]] };
    let markers = Markers {
        grasp_point_L: Some(s.grasp_point_t.into()),
        end_effector_L: Some(s.end_effector_t.into()),
        commanded_B: Some(wrench(&c.tau[..6])),
        arm_reaction_B: Some(wrench(&s.arm_reaction_b)),
    };
    log.log_markers(s.t, &markers)?;
    log.log_json("/state", s.t, &StateMessage { mode: s.mode, q: s.q, t: s.t, v: s.v })?;
    let wrench = WrenchMessage {
        arm_reaction_force_b: &s.arm_reaction_b[..3],
        arm_reaction_torque_b: &s.arm_reaction_b[3..],
        base_force_b: &c.tau[..3],
        base_torque_b: &c.tau[3..6],
        joint_torques: &c.tau[6..nv],
        saturated: c.saturated,
    };
    log.log_json("/wrench", s.t, &wrench)?;
    let errors = ErrorsMessage {
        base_attitude_error_b: c.base_attitude_error_b.as_slice(),
        base_position_error_t: c.base_position_error_t.as_slice(),
        end_effector_to_grasp_m: (s.grasp_point_t - s.end_effector_t).norm(),
        joint_error: c.joint_error,
    };
    log.log_json("/errors", s.t, &errors)
}

/// Wall-clock time between two flushes of the log to disk (what a killed run may lose).
const FLUSH_INTERVAL: Duration = Duration::from_millis(500);

/// The observer of [`run_logged`]: passes everything on to the caller's, logs each sample and
/// flushes the log every [`FLUSH_INTERVAL`]; keeps the series if the caller wants it.
struct Logger<'a> {
    log: McapLog,
    flushed: Instant,
    inner: &'a mut dyn RunObserver,
}

impl RunObserver for Logger<'_> {
    /// The caller's step callback, then a flush if one is due.
    fn step(&mut self, k: usize, steps: usize, t: f64) -> Result<(), MissionError> {
        self.inner.step(k, steps, t)?;
        if self.flushed.elapsed() >= FLUSH_INTERVAL {
            self.log.flush()?;
            self.flushed = Instant::now();
        }
        Ok(())
    }

    /// The caller's sample callback, then the sample into the log.
    fn sample(&mut self, s: &StepSample) -> Result<(), MissionError> {
        self.inner.sample(s)?;
        Ok(log_sample(&mut self.log, s)?)
    }

    /// The caller's poll, then a flush if one is due (a long step still flushes the log).
    fn poll(&mut self, t: f64) -> Result<(), MissionError> {
        self.inner.poll(t)?;
        if self.flushed.elapsed() >= FLUSH_INTERVAL {
            self.log.flush()?;
            self.flushed = Instant::now();
        }
        Ok(())
    }

    /// Whether the caller wants the series.
    fn wants_series(&self) -> bool {
        self.inner.wants_series()
    }
}

/// Force (N) and torque (N m) drawn 1 m long without a limit in the scenario.
const DEFAULT_ARROW_SCALE: ArrowScale = ArrowScale { force_n_per_m: 20.0, torque_nm_per_m: 5.0 };

/// Arrow lengths of a run: the base force and torque limits are drawn 1 m long.
fn arrow_scale(limits: &super::LimitsSpec) -> ArrowScale {
    ArrowScale {
        force_n_per_m: limits.base_force.unwrap_or(DEFAULT_ARROW_SCALE.force_n_per_m),
        torque_nm_per_m: limits.base_torque.unwrap_or(DEFAULT_ARROW_SCALE.torque_nm_per_m),
    }
}

/// Edges of the drawn target box (m): a free target's inertia box, else `target.size`.
pub fn target_size_m(target: &super::TargetSpec) -> [f64; 3] {
    let ([ixx, iyy, izz], [ixy, ixz, iyz]) = (target.inertia, target.inertia_products);
    let inertia = nalgebra::Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    let free = target.dynamics == TargetDynamics::Free;
    free.then(|| target_box_m(target.mass, &inertia)).flatten().unwrap_or(target.size)
}

/// Runs `scenario` (optionally forcing one mode), logging to `mcap` and reporting to
/// `observer` (progress, cancellation, samples). The log is finished (summary, index, footer)
/// and renamed into place also when the run stops on an error or the observer stops it; it is
/// flushed to disk at least twice a second while the run goes on. The per-step series is
/// returned if `observer` [wants it](RunObserver::wants_series).
pub fn run_logged(
    scenario: &Scenario,
    mcap: &Path,
    mode: Option<OperationMode>,
    observer: &mut dyn RunObserver,
) -> Result<(Summary, Option<Series>), MissionError> {
    let mission = Mission::new(scenario)?;
    let toml = scenario.to_toml();
    let setup = LogSetup {
        epoch_unix_ns: crate::mcap_log::epoch::parse_epoch_unix_ns(&scenario.orbit.epoch)
            .map_err(McapLogError::from)?,
        target_size_m: target_size_m(&scenario.target),
        arrow_scale: arrow_scale(&scenario.limits),
        scenario_toml: &toml,
        scenario_name: &scenario.name,
        urdf: scenario.robot.urdf.as_deref(),
    };
    let log = McapLog::create(mcap, mission.model(), &setup)?;
    let mut logger = Logger { log, flushed: Instant::now(), inner: observer };
    let result = mission.run_observed(mode, None, &mut logger);
    let mut log = logger.log;
    if let Ok((summary, _)) = &result {
        log.log_json("/metrics", summary.duration_s, summary)?;
    }
    // Finished either way: a run that stopped on an error still leaves a valid file.
    let finished = log.finish();
    let result = result?;
    finished?;
    Ok(result)
}

/// The summary as an aligned two-column table.
pub fn summary_table(s: &Summary) -> String {
    let rows: [(&str, String); 16] = [
        ("scenario", s.scenario.clone()),
        ("mode", s.mode.clone()),
        ("duration", format!("{:.2} s ({})", s.duration_s, s.stop)),
        ("final end-effector error", format!("{:.4} m", s.final_ee_error_m)),
        ("max error after reach", format!("{:.4} m", s.max_ee_error_after_reach_m)),
        ("base delta-v", format!("{:.4} m/s", s.base_delta_v_mps)),
        ("propellant", format!("{:.4} kg", s.propellant_kg)),
        ("base force impulse", format!("{:.3} N s", s.base_force_impulse_ns)),
        ("peak base force / torque", format!("{:.3} N / {:.3} N m", s.max_base_force_n, s.max_base_torque_nm)),
        ("peak joint torque", format!("{:.3} N m", s.max_joint_torque_nm)),
        ("joint torque impulse", format!("{:.3} N m s", s.joint_torque_impulse_nms)),
        (
            "base tracking error (peak)",
            format!("{:.2e} m / {:.2e} rad", s.max_base_position_error_m, s.max_base_attitude_error_rad),
        ),
        ("base displacement", format!("{:.3} m", s.base_displacement_m)),
        ("base attitude change", format!("{:.3} deg", s.base_attitude_change_rad.to_degrees())),
        (
            "peak arm reaction on base",
            format!("{:.3} N / {:.3} N m", s.max_arm_reaction_force_n, s.max_arm_reaction_torque_nm),
        ),
        ("saturated steps", format!("{:.1} %", 100.0 * s.saturated_fraction)),
    ];
    let mut rows = rows.to_vec();
    if s.thruster_firings > 0 {
        rows.push(("thruster firings", s.thruster_firings.to_string()));
    }
    if s.peak_wheel_speed_rad_s > 0.0 {
        let wheels = format!("{:.1} rad/s peak, {:.2} s at a limit", s.peak_wheel_speed_rad_s, s.wheel_saturated_s);
        rows.push(("reaction wheels", wheels));
    }
    rows.extend(s.capture.as_ref().map(super::capture::summary_rows).unwrap_or_default());
    let width = rows.iter().map(|(k, _)| k.len()).max().unwrap_or(0);
    rows.iter().map(|(k, v)| format!("{k:<width$}  {v}\n")).collect()
}

/// Runs the scenario once per mode (each reported to `observer`); returns the table and writes
/// the SVG plot to `plot`.
pub fn compare_modes(
    scenario: &Scenario,
    plot: &Path,
    observer: &mut dyn RunObserver,
) -> Result<(String, Vec<Summary>), MissionError> {
    let mission = Mission::new(scenario)?;
    let mut runs = Vec::new();
    let mut records = Vec::new();
    for mode in OperationMode::ALL {
        let mut recorder = super::Recorder { record: super::RunRecord::new(mission.model()), inner: &mut *observer };
        runs.push((mode, mission.run_observed(Some(mode), None, &mut recorder)?));
        records.push((mode, recorder.record));
    }
    let mut table = format!(
        "{:<20} {:>14} {:>14} {:>14} {:>12} {:>12} {:>12}\n",
        "mode", "final EE err m", "base displ. m", "base rot. deg", "delta-v m/s", "peak F N", "peak T N m"
    );
    for (mode, (s, _)) in &runs {
        table += &format!(
            "{:<20} {:>14.4} {:>14.4} {:>14.3} {:>12.5} {:>12.3} {:>12.3}\n",
            mode.name(),
            s.final_ee_error_m,
            s.base_displacement_m,
            s.base_attitude_change_rad.to_degrees(),
            s.base_delta_v_mps,
            s.max_base_force_n,
            s.max_base_torque_nm
        );
    }
    let records: Vec<(&str, &super::RunRecord)> = records.iter().map(|(m, r)| (m.name(), r)).collect();
    let figure = super::compare_figure(&format!("{}: the three operation modes", scenario.name), &records);
    crate::output_file::write_file(plot, figure.to_svg().as_bytes())?;
    Ok((table, runs.into_iter().map(|(_, (s, _))| s).collect()))
}
