//! The compliant grasp (docs/capture.md#compliant-grasp): a spring–damper wrench between the
//! end-effector frame and the target's grasp frame, equal and opposite on the two bodies and
//! applied at one point, so it conserves the total momentum and only its damper dissipates.

use nalgebra::{Rotation3, UnitQuaternion, Vector3};

use super::{assess_contact, BodyState};
use crate::{Data, Error, Model, Result};

/// Where the target is grasped: the grasp frame in target body axes C.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GraspFixture {
    /// Grasp point from the target CoM, C axes (m).
    pub point_c: Vector3<f64>,
}

/// Spring–damper parameters and load limits of the compliant grasp (SI, finite, ≥ 0; the
/// limits > 0, +∞ for none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GraspSpring {
    /// Translational stiffness (N/m).
    pub stiffness_n_per_m: f64,
    /// Translational damping (N s/m).
    pub damping_n_s_per_m: f64,
    /// Rotational stiffness (N m/rad).
    pub angular_stiffness_nm_per_rad: f64,
    /// Rotational damping (N m s/rad).
    pub angular_damping_nm_s_per_rad: f64,
    /// Largest force the gripper holds (N); above it the grasp slips.
    pub max_force_n: f64,
    /// Largest torque the gripper holds (N m); above it the grasp slips.
    pub max_torque_nm: f64,
}

impl GraspSpring {
    /// Checks the parameters: gains finite and ≥ 0, limits > 0 (possibly +∞).
    pub fn validated(self) -> Result<Self> {
        let gain = |x: f64| x.is_finite() && x >= 0.0;
        let limit = |x: f64| !x.is_nan() && x > 0.0;
        let checks = [
            (gain(self.stiffness_n_per_m), "grasp stiffness"),
            (gain(self.damping_n_s_per_m), "grasp damping"),
            (gain(self.angular_stiffness_nm_per_rad), "grasp angular stiffness"),
            (gain(self.angular_damping_nm_s_per_rad), "grasp angular damping"),
            (limit(self.max_force_n), "grasp force limit"),
            (limit(self.max_torque_nm), "grasp torque limit"),
        ];
        match checks.iter().find(|(ok, _)| !ok) {
            Some(&(_, what)) => Err(Error::InvalidCapture { what }),
            None => Ok(self),
        }
    }
}

/// An engaged grasp: fixture, spring and the grasp frame's attitude relative to the end
/// effector at engagement (the rotational spring's rest attitude; the translational spring's
/// rest length is zero, so the gripper pulls the grasp point onto the end effector).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grasp {
    /// The grasp frame on the target.
    pub fixture: GraspFixture,
    /// Spring–damper and limits.
    pub spring: GraspSpring,
    /// Target attitude relative to the end-effector frame at engagement (C → E).
    pub rest_ec: UnitQuaternion<f64>,
}

/// The grasp wrench on the target (the servicer's end effector feels its opposite), T axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GraspWrench {
    /// Application point on both bodies: the end-effector origin (m, T).
    pub point_t: Vector3<f64>,
    /// Force on the target (N).
    pub force_t: Vector3<f64>,
    /// Moment on the target about `point_t` (N m).
    pub torque_t: Vector3<f64>,
    /// Potential energy stored in the springs (J).
    pub potential_j: f64,
}

impl GraspWrench {
    /// Whether the force or the torque exceeds the spring's limits (the grasp slips).
    pub fn exceeds(&self, spring: &GraspSpring) -> bool {
        self.force_t.norm() > spring.max_force_n || self.torque_t.norm() > spring.max_torque_nm
    }
}

impl Grasp {
    /// Engages `spring` on `fixture` with the servicer at `(q, v)` and the target in `target`:
    /// the rotational rest attitude is the present one.
    pub fn engage(
        model: &Model,
        data: &mut Data,
        q: &[f64],
        end_effector: usize,
        target: &BodyState,
        fixture: GraspFixture,
        spring: GraspSpring,
    ) -> Result<Self> {
        crate::kinematics::forward_kinematics(model, data, q)?;
        let q_te = end_effector_attitude(data, end_effector)?;
        Ok(Self { fixture, spring: spring.validated()?, rest_ec: q_te.inverse() * target.attitude_tc() })
    }
}

/// Attitude of frame `frame` (→ T) from `data.frame_placements`.
fn end_effector_attitude(data: &Data, frame: usize) -> Result<UnitQuaternion<f64>> {
    let r = data.frame_placements.get(frame).ok_or(Error::UnknownFrame { index: frame })?.rotation;
    Ok(UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r)))
}

/// The grasp wrench with the servicer at `(q, v)` and the target in `target`:
/// `f = −k d − c u` with `d` the grasp point minus the end-effector origin and `u` the target's
/// material-point velocity there minus the end effector's; `τ = −k_r θ − c_r (ω_C − ω_E)`
/// with `θ = 2 sign(w) vec(Q_rest⁻¹ ⊗ Q_EC)` in T axes. Potential `½ k |d|² + 4 k_r (1 − |w|)`.
pub fn grasp_wrench(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    end_effector: usize,
    target: &BodyState,
    grasp: &Grasp,
) -> Result<GraspWrench> {
    let contact = assess_contact(model, data, q, v, end_effector, target, &grasp.fixture)?;
    let q_te = end_effector_attitude(data, end_effector)?;
    let s = &grasp.spring;
    let error = grasp.rest_ec.inverse() * (q_te.inverse() * target.attitude_tc());
    let sign = if error.w < 0.0 { -1.0 } else { 1.0 };
    // The error's axis has the same components in the rest and the present grasp frame.
    let theta_t = (q_te * grasp.rest_ec) * (error.imag() * (2.0 * sign));
    let d = contact.offset_t;
    Ok(GraspWrench {
        point_t: data.frame_placements[end_effector].translation,
        force_t: -d * s.stiffness_n_per_m - contact.relative_velocity_t * s.damping_n_s_per_m,
        torque_t: -theta_t * s.angular_stiffness_nm_per_rad - contact.relative_rate_t * s.angular_damping_nm_s_per_rad,
        potential_j: 0.5 * s.stiffness_n_per_m * d.norm_squared()
            + 4.0 * s.angular_stiffness_nm_per_rad * (1.0 - error.w.abs()),
    })
}
