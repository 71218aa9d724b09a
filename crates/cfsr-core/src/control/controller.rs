//! The operation modes of docs/model.md#operation-modes as one model-based controller: computed torque of
//! base and arm together through the hybrid dynamics (docs/model.md#hybrid-dynamics) with PD feedback (docs/model.md#controller),
//! resolved-motion-rate inverse kinematics for the grasp task, and actuator saturation.

use nalgebra::Vector3;

use super::{
    ik::{resolved_rates_from_placements, IkColumns, IkWeights},
    min_jerk, BaseReference, BaseTrajectory, JointTrajectory, Pose, TumblingTarget,
};
use crate::{
    actuation::clamp_norm,
    config::{base_rotation, check_vector},
    dynamics::{hybrid_dynamics_from_joint_placements, ExternalForces, RootMotion},
    integrate::{ForceProvider, StageForces},
    kinematics::forward_kinematics,
    Data, Error, JointKind, Model, Result, MAX_NV,
};

/// How the base wrench is produced (docs/model.md#operation-modes); the equations of motion are the same.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mode {
    /// No base wrench: the base reacts freely to the arm.
    FreeFloating,
    /// The base pose is regulated to a constant reference.
    FreeFlying(Pose),
    /// The base tracks the controller's time-varying base trajectory while the arm moves.
    ControlledFloating,
}

impl Mode {
    /// Which operation mode this is.
    pub fn operation_mode(&self) -> OperationMode {
        match self {
            Mode::FreeFloating => OperationMode::FreeFloating,
            Mode::FreeFlying(_) => OperationMode::FreeFlying,
            Mode::ControlledFloating => OperationMode::ControlledFloating,
        }
    }

    /// `"free_floating"`, `"free_flying"` or `"controlled_floating"`.
    pub fn name(&self) -> &'static str {
        self.operation_mode().name()
    }
}

/// An operation mode by name, without its data (docs/model.md#operation-modes): what a
/// scenario, the CLI and the bindings select.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum OperationMode {
    /// The base tracks its trajectory while the arm moves.
    ControlledFloating,
    /// The base holds the pose it has when the mode starts.
    FreeFlying,
    /// No base wrench.
    FreeFloating,
}

impl OperationMode {
    /// Every mode, in the order of [`OperationMode::NAMES`].
    pub const ALL: [OperationMode; 3] =
        [OperationMode::ControlledFloating, OperationMode::FreeFlying, OperationMode::FreeFloating];
    /// The accepted names: `"controlled_floating"`, `"free_flying"`, `"free_floating"`.
    pub const NAMES: [&'static str; 3] = ["controlled_floating", "free_flying", "free_floating"];

    /// Snake-case name, as accepted by [`str::parse`] and used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            OperationMode::ControlledFloating => "controlled_floating",
            OperationMode::FreeFlying => "free_flying",
            OperationMode::FreeFloating => "free_floating",
        }
    }

    /// The controller's mode; `hold` is the base pose a free-flying phase keeps.
    pub fn with_hold(self, hold: Pose) -> Mode {
        match self {
            OperationMode::ControlledFloating => Mode::ControlledFloating,
            OperationMode::FreeFlying => Mode::FreeFlying(hold),
            OperationMode::FreeFloating => Mode::FreeFloating,
        }
    }
}

crate::named_variants!(OperationMode, "operation mode");

/// What the arm does. (Variants are stored inline: no heap in cfsr-core.)
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum ArmTask {
    /// Torque-driven by the caller's joint torques (free coordinates of the hybrid dynamics).
    Torque,
    /// Computed-torque tracking of a joint trajectory.
    Joints(JointTrajectory),
    /// Bring a frame (the end effector) to the grasp point by resolved-motion-rate control.
    Grasp(GraspTask),
}

/// Where the approach of a [`GraspTask`] starts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ApproachStart {
    /// A fixed point (m, T).
    Fixed(Vector3<f64>),
    /// A point fixed to the base (m, base frame), carried by the base's actual motion: the
    /// end effector's position at the start of the reach, so that the reference starts with
    /// the motion the end effector has with its arm still (docs/missions.md#handovers).
    OnBase(Vector3<f64>),
}

/// The end effector's task: from its approach start `x₀` it follows a minimum-jerk blend onto
/// the moving grasp point over `[approach_start, approach_end]`, then tracks it:
/// `x_d = (1 − s) x₀ + s g(t)`, `ẋ_d = ṡ (g − x₀) + (1 − s) ẋ₀ + s ġ`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GraspTask {
    /// Target motion and grasp point.
    pub target: TumblingTarget,
    /// End-effector frame index.
    pub frame: usize,
    /// Where the approach starts.
    pub approach_from: ApproachStart,
    /// Start of the approach (s).
    pub approach_start: f64,
    /// End of the approach (s); the grasp point is tracked from then on.
    pub approach_end: f64,
}

impl GraspTask {
    /// Desired end-effector position and velocity (T, SI) at `t`, with the base at `base`:
    /// its pose (origin `r_bt_t`, m, T; attitude `q_tb`) and velocity `v_b` (m/s) and
    /// `omega_b` (rad/s), base axes, relative to T.
    pub fn reference(&self, t: f64, base: (&Pose, &Vector3<f64>, &Vector3<f64>)) -> (Vector3<f64>, Vector3<f64>) {
        let (pose, v_b, omega_b) = base;
        let (x0, x0_dot) = match self.approach_from {
            ApproachStart::Fixed(x) => (x, Vector3::zeros()),
            ApproachStart::OnBase(r_b) => (pose.r_bt_t + pose.q_tb * r_b, pose.q_tb * (v_b + omega_b.cross(&r_b))),
        };
        let g = self.target.grasp_point(t);
        let (s, sd, _) = min_jerk(t, self.approach_start, self.approach_end);
        (x0 * (1.0 - s) + g.position_t * s, (g.position_t - x0) * sd + x0_dot * (1.0 - s) + g.velocity_t * s)
    }
}

/// Proportional and derivative gains of a second-order error `ë + kd ė + kp e = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pd {
    /// Stiffness (1/s²).
    pub kp: f64,
    /// Damping (1/s).
    pub kd: f64,
}

impl Pd {
    /// Critically damped gains of natural frequency `wn` (rad/s): `kp = wn²`, `kd = 2 wn`.
    pub fn critical(wn: f64) -> Self {
        Self { kp: wn * wn, kd: 2.0 * wn }
    }
}

/// Feedback gains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// Base position (T frame).
    pub base_position: Pd,
    /// Base attitude (`e = 2 sign(q_e,w) vec(q_e)`, `q_e = Q_d* ⊗ Q`, base axes).
    pub base_attitude: Pd,
    /// Joint trajectory tracking.
    pub joints: Pd,
    /// Velocity loop of resolved-rate control (1/s): `a = k (v_des − v)`.
    pub velocity: f64,
    /// Task-space position gain of the inverse kinematics (1/s).
    pub task: f64,
    /// Joint-limit avoidance gain (rad/s per unit normalised offset from mid-range).
    pub joint_limit: f64,
}

impl Default for Gains {
    fn default() -> Self {
        Self {
            base_position: Pd::critical(0.5),
            base_attitude: Pd::critical(0.5),
            joints: Pd::critical(4.0),
            velocity: 5.0,
            task: 0.5,
            joint_limit: 0.2,
        }
    }
}

/// Actuator limits (+∞ = none). Joint limits are the smaller of these and each joint's own
/// URDF effort / velocity limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Largest base force magnitude (N), thrusters.
    pub base_force: f64,
    /// Largest base torque magnitude (N m), reaction wheels / thrusters.
    pub base_torque: f64,
    /// Largest joint effort (N m or N).
    pub joint_torque: f64,
    /// Largest commanded joint rate (rad/s or m/s).
    pub joint_rate: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            base_force: f64::INFINITY,
            base_torque: f64::INFINITY,
            joint_torque: f64::INFINITY,
            joint_rate: f64::INFINITY,
        }
    }
}

/// What one evaluation produced (SI; errors are desired − actual unless stated).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlOutput {
    /// Generalized force to apply, public layout (base force and moment about the base origin
    /// in base axes, then joint efforts), after saturation; first nv entries.
    pub tau: [f64; MAX_NV],
    /// Base position error `p_d − p` (m, T); zero when free-floating.
    pub base_position_error_t: Vector3<f64>,
    /// Base attitude error `2 sign(q_e,w) vec(q_e)` (rad, base axes); zero when free-floating.
    pub base_attitude_error_b: Vector3<f64>,
    /// Grasp point minus end-effector position (m, T) with a grasp task (during the approach
    /// too, not the blended reference).
    pub grasp_error_t: Option<Vector3<f64>>,
    /// Largest joint tracking error (rad or m) with a joint trajectory.
    pub joint_error: f64,
    /// Whether any actuator limit clipped the command.
    pub saturated: bool,
}

/// The model-based controller of base and arm (docs/model.md#operation-modes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Controller {
    /// Operation mode.
    pub mode: Mode,
    /// Base reference of the controlled-floating mode.
    pub base: BaseTrajectory,
    /// Arm task.
    pub arm: ArmTask,
    /// Feedback gains.
    pub gains: Gains,
    /// Actuator limits.
    pub limits: Limits,
    /// Inverse-kinematics weights.
    pub ik: IkWeights,
}

impl Controller {
    /// The base reference the current mode regulates to (`None` when free-floating).
    pub fn base_reference(&self, t: f64) -> Option<BaseReference> {
        match self.mode {
            Mode::FreeFloating => None,
            Mode::FreeFlying(pose) => Some(BaseTrajectory::hold(pose).reference(t)),
            Mode::ControlledFloating => Some(self.base.reference(t)),
        }
    }

    /// The generalized force at `(t, q, v)`. `environment` supplies the reference-frame motion
    /// and the per-body forces used in the feed-forward (the same provider the simulation
    /// uses, so the model is exact); `joint_torque` (n joints) drives the joints of a
    /// [`ArmTask::Torque`] arm. Stateless: safe to evaluate at integrator stage times.
    #[allow(clippy::too_many_arguments)]
    pub fn compute(
        &self,
        model: &Model,
        data: &mut Data,
        environment: Option<&dyn ForceProvider>,
        t: f64,
        q: &[f64],
        v: &[f64],
        joint_torque: &[f64],
    ) -> Result<ControlOutput> {
        let mut forces = StageForces::default();
        self.compute_sharing(model, data, environment, t, q, v, joint_torque, &mut forces)
    }

    /// [`Self::compute`], leaving in `forces` the environment's action at `(t, q, v)` that the
    /// feed-forward used (an inertial frame and no forces without an environment), for an
    /// integrator stage at the same state to reuse ([`crate::integrate::rk4_step_sharing`]).
    #[allow(clippy::too_many_arguments)]
    pub fn compute_sharing(
        &self,
        model: &Model,
        data: &mut Data,
        environment: Option<&dyn ForceProvider>,
        t: f64,
        q: &[f64],
        v: &[f64],
        joint_torque: &[f64],
        forces: &mut StageForces,
    ) -> Result<ControlOutput> {
        let (nv, n) = (model.nv(), model.n_joints());
        check_vector("v", v, nv)?;
        check_vector("joint_torque", joint_torque, n)?;
        forward_kinematics(model, data, q)?;
        forces.fext = ExternalForces::zero();
        forces.root = match environment {
            Some(env) => env.forces(model, data, t, v, &mut forces.fext)?,
            None => RootMotion::INERTIAL,
        };
        let (root, fext) = (&forces.root, &forces.fext);
        // One placement pass for the whole evaluation: the IK and the hybrid dynamics below
        // read the forward kinematics of `q` left in `data` (the force provider only reads it).
        let base = data.placements[0];
        let r = base.rotation;
        let q_tb = base_rotation(q)?;
        let (v_b, w_b) = (Vector3::new(v[0], v[1], v[2]), Vector3::new(v[3], v[4], v[5]));
        let mut out = ControlOutput {
            tau: [0.0; MAX_NV],
            base_position_error_t: Vector3::zeros(),
            base_attitude_error_b: Vector3::zeros(),
            grasp_error_t: None,
            joint_error: 0.0,
            saturated: false,
        };
        let mut prescribed = [false; MAX_NV];
        let mut accel = [0.0; MAX_NV];
        let mut tau = [0.0; MAX_NV];
        tau[6..nv].copy_from_slice(joint_torque);

        // Base: exact computed-torque tracking, p̈ = R (v̇ + ω × v), d/dt (Rᵀ ω_d) = Rᵀ ω̇_d − ω × Rᵀ ω_d.
        let reference = self.base_reference(t);
        if let Some(d) = &reference {
            let e_p = d.pose.r_bt_t - base.translation;
            let e_v = d.velocity_t - r * v_b;
            let q_e = d.pose.q_tb.inverse() * q_tb;
            let sign = if q_e.w < 0.0 { -1.0 } else { 1.0 };
            let e_att = q_e.imag() * (2.0 * sign);
            let w_d_b = r.transpose() * d.omega_t;
            let g = &self.gains;
            let p_ddot = d.acceleration_t + e_v * g.base_position.kd + e_p * g.base_position.kp;
            let v_dot = r.transpose() * p_ddot - w_b.cross(&v_b);
            let w_dot = r.transpose() * d.omega_dot_t
                - w_b.cross(&w_d_b)
                - (w_b - w_d_b) * g.base_attitude.kd
                - e_att * g.base_attitude.kp;
            accel[..3].copy_from_slice(v_dot.as_slice());
            accel[3..6].copy_from_slice(w_dot.as_slice());
            prescribed[..6].fill(true);
            out.base_position_error_t = e_p;
            out.base_attitude_error_b = -e_att;
        }

        match self.arm {
            ArmTask::Torque => {}
            ArmTask::Joints(trajectory) => {
                if trajectory.len() != n {
                    return Err(Error::WrongLength { what: "joint trajectory", expected: n, got: trajectory.len() });
                }
                for (k, &rate) in v.iter().skip(6).take(n).enumerate() {
                    let (x, xd, xdd) = trajectory.sample(t, k);
                    let e = x - joint_angle(model, q, k);
                    accel[6 + k] = xdd + self.gains.joints.kd * (xd - rate) + self.gains.joints.kp * e;
                    prescribed[6 + k] = true;
                    out.joint_error = out.joint_error.max(e.abs());
                }
            }
            ArmTask::Grasp(task) => {
                let base_pose = Pose { r_bt_t: base.translation, q_tb };
                let (x_d, x_d_dot) = task.reference(t, (&base_pose, &v_b, &w_b));
                let columns = match self.mode {
                    Mode::FreeFloating => IkColumns::JointsFreeFloating,
                    Mode::FreeFlying(_) => IkColumns::Joints,
                    Mode::ControlledFloating => IkColumns::BaseAndJoints,
                };
                // Secondary motion: the base follows its reference, the joints drift to
                // mid-range (joint-limit avoidance).
                let mut secondary = [0.0; MAX_NV];
                if let (Some(d), IkColumns::BaseAndJoints) = (&reference, columns) {
                    let lin = r.transpose() * (d.velocity_t + out.base_position_error_t * self.gains.task);
                    let ang = r.transpose() * d.omega_t + out.base_attitude_error_b * self.gains.task;
                    secondary[..3].copy_from_slice(lin.as_slice());
                    secondary[3..6].copy_from_slice(ang.as_slice());
                }
                for (k, joint) in model.joints().iter().enumerate() {
                    if joint.is_bounded() {
                        let mid = 0.5 * (joint.limits.lower + joint.limits.upper);
                        let half = 0.5 * (joint.limits.upper - joint.limits.lower);
                        secondary[6 + k] = -self.gains.joint_limit * (joint_angle(model, q, k) - mid) / half;
                    }
                }
                let mut v_des = [0.0; MAX_NV];
                let error = resolved_rates_from_placements(
                    model,
                    data,
                    task.frame,
                    &x_d,
                    &x_d_dot,
                    self.gains.task,
                    columns,
                    &self.ik,
                    &secondary[..nv],
                    &mut v_des[..nv],
                )?;
                out.grasp_error_t = Some(task.target.grasp_point(t).position_t - (x_d - error));
                for (k, joint) in model.joints().iter().enumerate() {
                    let cap = self.limits.joint_rate.min(joint.limits.velocity);
                    if v_des[6 + k].abs() > cap {
                        v_des[6 + k] = cap.copysign(v_des[6 + k]);
                        out.saturated = true;
                    }
                }
                let first = if columns == IkColumns::BaseAndJoints { 0 } else { 6 };
                for k in first..nv {
                    accel[k] = self.gains.velocity * (v_des[k] - v[k]);
                    prescribed[k] = true;
                }
            }
        }

        hybrid_dynamics_from_joint_placements(
            model,
            data,
            v,
            &prescribed[..nv],
            &accel[..nv],
            &tau[..nv],
            root,
            Some(fext),
        )?;
        out.tau[..nv].copy_from_slice(&data.tau.as_slice()[..nv]);
        if self.base_reference(t).is_none() {
            out.tau[..6].fill(0.0);
        }
        out.saturated |= clamp_norm(&mut out.tau[..3], self.limits.base_force);
        out.saturated |= clamp_norm(&mut out.tau[3..6], self.limits.base_torque);
        for (k, joint) in model.joints().iter().enumerate() {
            let cap = self.limits.joint_torque.min(joint.limits.effort);
            if out.tau[6 + k].abs() > cap {
                out.tau[6 + k] = cap.copysign(out.tau[6 + k]);
                out.saturated = true;
            }
        }
        Ok(out)
    }
}

/// Joint `k`'s position (rad or m) in `q`: `atan2(sin, cos)` for continuous joints; NaN when
/// the model has no joint `k` or `q` is too short to hold it.
pub fn joint_angle(model: &Model, q: &[f64], k: usize) -> f64 {
    let i = model.q_index(k);
    match (model.joints().get(k).map(|j| j.kind), q.get(i), q.get(i + 1)) {
        (Some(JointKind::Continuous), Some(&c), Some(&s)) => libm::atan2(s, c),
        (Some(JointKind::Continuous), _, _) | (None, _, _) | (_, None, _) => f64::NAN,
        (Some(_), Some(&x), _) => x,
    }
}
