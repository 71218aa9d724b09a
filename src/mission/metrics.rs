//! Per-run metrics: tracking errors, end-effector-to-grasp error, base control effort,
//! Δv and propellant, peak wrenches and the arm's reaction on the base.

use nalgebra::{UnitQuaternion, Vector3};
use serde::Serialize;

use super::capture::CaptureSummary;
use super::propellant::total_mass_kg;
use super::Scenario;
use crate::core::actuation::{propellant_kg, PulseTrain, ThrusterLayout};
use crate::core::{
    control::{BaseReference, ControlOutput},
    Model,
};
use crate::sim::Stop;

/// What a run achieved (SI units; angles in rad).
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Mode at t = 0.
    pub mode: String,
    /// Simulated time (s).
    pub duration_s: f64,
    /// Why the run ended: `duration` or `non_finite`.
    pub stop: String,
    /// |grasp point − end effector| at the end (m).
    pub final_ee_error_m: f64,
    /// Largest end-effector error after the reach window ended (m).
    pub max_ee_error_after_reach_m: f64,
    /// Base Δv, ∫|F_b| dt / m (m/s).
    pub base_delta_v_mps: f64,
    /// Propellant (kg): the thrusters' `Σ F t_on / (Isp g0)` with a thruster layout, else
    /// `∫|F_b| dt / (Isp g0)` at `propulsion.isp` (docs/actuators.md#propellant).
    pub propellant_kg: f64,
    /// Thruster firings: (thruster, step) pairs with a non-zero on-time (0 for the ideal wrench).
    pub thruster_firings: u64,
    /// Largest reaction-wheel speed relative to the base (rad/s; 0 without wheels).
    pub peak_wheel_speed_rad_s: f64,
    /// Time with a wheel limit (torque or speed) keeping the wheels from the moment asked (s).
    pub wheel_saturated_s: f64,
    /// ∫|F_b| dt (N s).
    pub base_force_impulse_ns: f64,
    /// ∫|τ_b| dt (N m s).
    pub base_torque_impulse_nms: f64,
    /// ∫ Σ|τ_j| dt (N m s).
    pub joint_torque_impulse_nms: f64,
    /// Peak |F_b| (N).
    pub max_base_force_n: f64,
    /// Peak |τ_b| (N m).
    pub max_base_torque_nm: f64,
    /// Peak |τ_j| over joints (N m).
    pub max_joint_torque_nm: f64,
    /// Peak base position tracking error (m; 0 when free-floating).
    pub max_base_position_error_m: f64,
    /// Peak base attitude tracking error (rad).
    pub max_base_attitude_error_rad: f64,
    /// |p(T) − p(0)| of the base origin (m).
    pub base_displacement_m: f64,
    /// Rotation angle between the initial and final base attitudes (rad).
    pub base_attitude_change_rad: f64,
    /// Peak force of the arm on the base (N).
    pub max_arm_reaction_force_n: f64,
    /// Peak moment of the arm on the base about its origin (N m).
    pub max_arm_reaction_torque_nm: f64,
    /// Fraction of steps with an actuator limit clipping the command.
    pub saturated_fraction: f64,
    /// Capture metrics of a run with a free target (docs/capture.md#summary).
    #[serde(flatten)]
    pub capture: Option<CaptureSummary>,
}

impl Summary {
    /// Puts a capture's metrics into the summary, whose total propellant is then the sum of
    /// the three phases (equal to the total impulse's propellant to rounding).
    pub(super) fn set_capture(&mut self, capture: CaptureSummary) {
        self.propellant_kg =
            capture.propellant_approach_kg + capture.propellant_capture_kg + capture.propellant_detumble_kg;
        self.capture = Some(capture);
    }
}

/// Per-step time series: time (s), end-effector error (m), base displacement (m), base force
/// magnitude (N), and the free target's state. Kept only for a caller that asks for it
/// ([`super::RunObserver::wants_series`], [`Metrics::keep_series`]): it grows with every step.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct Series {
    /// Time (s).
    pub t: Vec<f64>,
    /// End-effector error (m).
    pub ee_error_m: Vec<f64>,
    /// Base displacement from the start (m).
    pub base_displacement_m: Vec<f64>,
    /// |F_b| (N).
    pub base_force_n: Vec<f64>,
    /// Free target's CoM position (m, LVLH) per step; empty with a prescribed target.
    pub target_position_m: Vec<[f64; 3]>,
    /// Free target's attitude, target body → LVLH, `[x, y, z, w]`.
    pub target_quaternion_xyzw: Vec<[f64; 4]>,
    /// Free target's CoM velocity relative to LVLH, LVLH axes (m/s).
    pub target_velocity_mps: Vec<[f64; 3]>,
    /// Free target's angular velocity relative to LVLH, LVLH axes (rad/s).
    pub target_angular_velocity_radps: Vec<[f64; 3]>,
    /// Compliant-grasp force on the target, LVLH axes (N; zero when not engaged).
    pub grasp_force_n: Vec<[f64; 3]>,
    /// Compliant-grasp moment on the target about the end-effector origin, LVLH axes (N m).
    pub grasp_torque_nm: Vec<[f64; 3]>,
}

/// Accumulates the metrics step by step.
#[derive(Clone)]
pub struct Metrics {
    mass: f64,
    isp: f64,
    mode: String,
    start: Option<(Vector3<f64>, UnitQuaternion<f64>)>,
    summary: Summary,
    saturated_steps: usize,
    steps: usize,
    /// Propellant of the thrusters' firings so far (kg), with a thruster layout.
    thruster_propellant_kg: Option<f64>,
    /// The per-step series, when kept ([`Metrics::keep_series`]).
    pub series: Option<Series>,
}

fn norm3(x: &[f64]) -> f64 {
    (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt()
}

impl Metrics {
    /// Metrics of a run of `model` starting in `mode`, thrusters of specific impulse `isp` (s).
    pub fn new(model: &Model, mode: &str, isp: f64) -> Self {
        Self {
            mass: total_mass_kg(model),
            isp,
            mode: mode.to_owned(),
            start: None,
            summary: Summary {
                scenario: String::new(),
                mode: mode.to_owned(),
                duration_s: 0.0,
                stop: String::new(),
                final_ee_error_m: 0.0,
                max_ee_error_after_reach_m: 0.0,
                base_delta_v_mps: 0.0,
                propellant_kg: 0.0,
                thruster_firings: 0,
                peak_wheel_speed_rad_s: 0.0,
                wheel_saturated_s: 0.0,
                base_force_impulse_ns: 0.0,
                base_torque_impulse_nms: 0.0,
                joint_torque_impulse_nms: 0.0,
                max_base_force_n: 0.0,
                max_base_torque_nm: 0.0,
                max_joint_torque_nm: 0.0,
                max_base_position_error_m: 0.0,
                max_base_attitude_error_rad: 0.0,
                base_displacement_m: 0.0,
                base_attitude_change_rad: 0.0,
                max_arm_reaction_force_n: 0.0,
                max_arm_reaction_torque_nm: 0.0,
                saturated_fraction: 0.0,
                capture: None,
            },
            saturated_steps: 0,
            steps: 0,
            thruster_propellant_kg: None,
            series: None,
        }
    }

    /// Keeps the per-step [`Series`] from now on, reserved for `steps` steps so that no step
    /// allocates (docs/performance.md#allocations). Without it the metrics take the same
    /// memory however long the run.
    pub fn keep_series(&mut self, steps: usize) {
        let mut series = Series::default();
        for s in [&mut series.t, &mut series.ee_error_m, &mut series.base_displacement_m, &mut series.base_force_n] {
            s.reserve(steps + 1);
        }
        self.series = Some(series);
    }

    /// Adds the step starting at `t` (the command is held over `dt` for the integrals; the
    /// last sample adds no interval); `after_reach`: `t` is past the end of the reach window.
    #[allow(clippy::too_many_arguments)]
    pub fn add(
        &mut self,
        t: f64,
        dt: f64,
        q: &[f64],
        out: &ControlOutput,
        ee: &Vector3<f64>,
        grasp: &Vector3<f64>,
        reference: Option<&BaseReference>,
        reaction: &[f64; 6],
        after_reach: bool,
        last: bool,
    ) -> Result<(), crate::core::Error> {
        let att = crate::core::config::base_rotation(q)?;
        let m = &mut self.summary;
        let p = Vector3::new(q[0], q[1], q[2]);
        let (p0, att0) = *self.start.get_or_insert((p, att));
        let force = norm3(&out.tau[..3]);
        let torque = norm3(&out.tau[3..6]);
        let joints = &out.tau[6..6 + q.len() - 7];
        let ee_error = (grasp - ee).norm();
        if !last {
            m.base_force_impulse_ns += force * dt;
            m.base_torque_impulse_nms += torque * dt;
            m.joint_torque_impulse_nms += joints.iter().map(|x| x.abs()).sum::<f64>() * dt;
            self.steps += 1;
            self.saturated_steps += usize::from(out.saturated);
        }
        m.max_base_force_n = m.max_base_force_n.max(force);
        m.max_base_torque_nm = m.max_base_torque_nm.max(torque);
        m.max_joint_torque_nm = joints.iter().fold(m.max_joint_torque_nm, |a, x| a.max(x.abs()));
        if reference.is_some() {
            m.max_base_position_error_m = m.max_base_position_error_m.max(out.base_position_error_t.norm());
            m.max_base_attitude_error_rad = m.max_base_attitude_error_rad.max(out.base_attitude_error_b.norm());
        }
        m.max_arm_reaction_force_n = m.max_arm_reaction_force_n.max(norm3(&reaction[..3]));
        m.max_arm_reaction_torque_nm = m.max_arm_reaction_torque_nm.max(norm3(&reaction[3..]));
        if after_reach {
            m.max_ee_error_after_reach_m = m.max_ee_error_after_reach_m.max(ee_error);
        }
        m.final_ee_error_m = ee_error;
        m.base_displacement_m = (p - p0).norm();
        m.base_attitude_change_rad = att.angle_to(&att0);
        m.duration_s = t;
        if let Some(series) = self.series.as_mut() {
            series.t.push(t);
            series.ee_error_m.push(ee_error);
            series.base_displacement_m.push((p - p0).norm());
            series.base_force_n.push(force);
        }
        Ok(())
    }

    /// Adds the firings of a step flown on the thrusters of `layout` (its propellant and
    /// count; the step's averaged wrench went to [`Metrics::add`]).
    pub fn add_firings(&mut self, train: &PulseTrain, layout: &ThrusterLayout) {
        *self.thruster_propellant_kg.get_or_insert(0.0) += train.propellant_kg(layout);
        self.summary.thruster_firings += train.firings() as u64;
    }

    /// Adds the reaction wheels of a step of `dt_s` (s; 0 for the last sample): their speeds
    /// (rad/s) at its start and whether a limit kept them from the moment asked.
    pub fn add_wheels(&mut self, speeds_radps: &[f64], limited: bool, dt_s: f64) {
        let m = &mut self.summary;
        m.peak_wheel_speed_rad_s = speeds_radps.iter().fold(m.peak_wheel_speed_rad_s, |a, s| a.max(s.abs()));
        if limited {
            m.wheel_saturated_s += dt_s;
        }
    }

    /// The summary (Δv, propellant) and the series, if kept, once the run ended.
    pub fn finish(mut self, scenario: &Scenario, stop: Stop) -> (Summary, Option<Series>) {
        let m = &mut self.summary;
        m.scenario = scenario.name.clone();
        m.mode = self.mode.clone();
        m.stop = stop.name().into();
        m.base_delta_v_mps = m.base_force_impulse_ns / self.mass;
        m.propellant_kg =
            self.thruster_propellant_kg.unwrap_or_else(|| propellant_kg(m.base_force_impulse_ns, self.isp));
        m.saturated_fraction = if self.steps == 0 { 0.0 } else { self.saturated_steps as f64 / self.steps as f64 };
        (self.summary, self.series)
    }
}
