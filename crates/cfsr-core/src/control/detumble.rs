//! Post-capture detumbling in controlled-floating mode (docs/capture.md#detumbling): the base
//! actuators bring the stack's velocity relative to the reference frame to rest while the arm
//! holds its joints, all through the hybrid dynamics and within the actuator limits.

use super::{joint_angle, ControlOutput, Limits, Pd};
use crate::{
    config::check_vector,
    dynamics::{hybrid_dynamics, ExternalForces, RootMotion},
    integrate::ForceProvider,
    kinematics::forward_kinematics,
    Data, Error, Model, Result, MAX_JOINTS, MAX_NV,
};

/// Rate-damping detumble controller: base twist `ν̇_B = −k ν_B`, joints
/// `q̈ = kp (q_hold − q) − kd q̇`, computed torque saturated to `limits`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Detumble {
    /// Base velocity gain k (1/s), > 0.
    pub rate_gain: f64,
    /// Joint hold loop.
    pub joints: Pd,
    /// Joint positions held (rad or m), first n entries.
    pub joint_hold: [f64; MAX_JOINTS],
    /// Actuator limits.
    pub limits: Limits,
}

impl Detumble {
    /// A detumble holding the joints of `q` with gain `rate_gain` (1/s, finite, > 0).
    pub fn holding(model: &Model, q: &[f64], rate_gain: f64, joints: Pd, limits: Limits) -> Result<Self> {
        if !(rate_gain.is_finite() && rate_gain > 0.0) {
            return Err(Error::InvalidCapture { what: "detumble rate gain" });
        }
        check_vector("q", q, model.nq())?;
        let mut joint_hold = [0.0; MAX_JOINTS];
        for (k, x) in joint_hold.iter_mut().enumerate().take(model.n_joints()) {
            *x = joint_angle(model, q, k);
        }
        Ok(Self { rate_gain, joints, joint_hold, limits })
    }

    /// The generalized force at `(t, q, v)` with the environment's feed-forward (as
    /// [`super::Controller::compute`]). Stateless: safe at integrator stage times.
    pub fn compute(
        &self,
        model: &Model,
        data: &mut Data,
        environment: Option<&dyn ForceProvider>,
        t: f64,
        q: &[f64],
        v: &[f64],
    ) -> Result<ControlOutput> {
        let nv = model.nv();
        check_vector("v", v, nv)?;
        forward_kinematics(model, data, q)?;
        let mut fext = ExternalForces::zero();
        let root = match environment {
            Some(env) => env.forces(model, data, t, v, &mut fext)?,
            None => RootMotion::INERTIAL,
        };
        let mut accel = [0.0; MAX_NV];
        for k in 0..6 {
            accel[k] = -self.rate_gain * v[k];
        }
        let mut joint_error = 0.0f64;
        for k in 0..model.n_joints() {
            let e = self.joint_hold[k] - joint_angle(model, q, k);
            accel[6 + k] = self.joints.kp * e - self.joints.kd * v[6 + k];
            joint_error = joint_error.max(e.abs());
        }
        let prescribed = [true; MAX_NV];
        let zero = [0.0; MAX_NV];
        hybrid_dynamics(model, data, q, v, &prescribed[..nv], &accel[..nv], &zero[..nv], &root, Some(&fext))?;
        let mut out = ControlOutput {
            tau: [0.0; MAX_NV],
            base_position_error_t: nalgebra::Vector3::zeros(),
            base_attitude_error_b: nalgebra::Vector3::zeros(),
            grasp_error_t: None,
            joint_error,
            saturated: false,
        };
        out.tau[..nv].copy_from_slice(&data.tau.as_slice()[..nv]);
        out.saturated |= scale_to(&mut out.tau[..3], self.limits.base_force);
        out.saturated |= scale_to(&mut out.tau[3..6], self.limits.base_torque);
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

/// Scales a 3-vector down to magnitude `max`; true if it did.
fn scale_to(x: &mut [f64], max: f64) -> bool {
    let norm = crate::math::sqrt(x.iter().map(|a| a * a).sum::<f64>());
    if norm > max {
        x.iter_mut().for_each(|a| *a *= max / norm);
        return true;
    }
    false
}
