//! Post-capture detumbling in controlled-floating mode (docs/capture.md#detumbling): the base
//! actuators bring the stack's velocity relative to the reference frame to rest while the arm
//! holds its joints, all through the hybrid dynamics and within the actuator limits.

use super::{joint_angle, ControlOutput, Limits, Pd};
use crate::{
    actuation::clamp_norm,
    config::check_vector,
    dynamics::{arm_reaction_on_base, hybrid_dynamics, ExternalForces, RootMotion},
    integrate::ForceProvider,
    kinematics::forward_kinematics,
    Data, Error, Model, Result, MAX_JOINTS, MAX_NV,
};

/// Largest wrench the arm may exert on the base (docs/capture.md#load-limit): force (N) and
/// moment about the base origin (N m), magnitudes in base axes; infinite: no limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadLimit {
    /// Largest force magnitude (N), > 0.
    pub force_n: f64,
    /// Largest moment magnitude (N m), > 0.
    pub torque_nm: f64,
}

impl Default for LoadLimit {
    fn default() -> Self {
        Self { force_n: f64::INFINITY, torque_nm: f64::INFINITY }
    }
}

/// Rate-damping detumble controller: base twist `ν̇_B = −k ν_B`, joints
/// `q̈ = kp (q_hold − q) − kd q̇`, computed torque saturated to `limits`, the whole motion
/// scaled down where it would load the arm's root beyond `load_limit`.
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
    /// Load limit of the arm on the base.
    pub load_limit: LoadLimit,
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
        Ok(Self { rate_gain, joints, joint_hold, limits, load_limit: LoadLimit::default() })
    }

    /// This detumble with the arm's reaction on the base kept within `limit` (each
    /// magnitude > 0, infinite for none).
    pub fn with_load_limit(self, limit: LoadLimit) -> Result<Self> {
        if !(limit.force_n > 0.0 && limit.torque_nm > 0.0) {
            return Err(Error::InvalidCapture { what: "load limit" });
        }
        Ok(Self { load_limit: limit, ..self })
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
        let (mut tau, saturated) = limited_command(model, data, (q, v), &accel, (&root, &fext), &self.limits)?;
        let mut ddq = [0.0; MAX_NV];
        ddq.iter_mut().zip(data.ddq.iter()).take(nv).for_each(|(x, &y)| *x = y);
        let mut load_limited = false;
        if self.load_limit.force_n.is_finite() || self.load_limit.torque_nm.is_finite() {
            load_limited = self.limit_load(model, data, (q, v), (&accel, &root, &fext), &mut tau, &mut ddq)?;
        }
        data.ddq.iter_mut().zip(ddq).take(nv).for_each(|(x, y)| *x = y);
        let mut out = ControlOutput {
            tau: [0.0; MAX_NV],
            base_position_error_t: nalgebra::Vector3::zeros(),
            base_attitude_error_b: nalgebra::Vector3::zeros(),
            grasp_error_t: None,
            joint_error,
            saturated: saturated || load_limited,
        };
        out.tau[..nv].copy_from_slice(&tau[..nv]);
        Ok(out)
    }

    /// Keeps the arm's reaction on the base within the load limit (docs/capture.md#load-limit)
    /// by moving along the path coast → hold → detumble of generalized forces as far as the
    /// limit allows: `b` (zero acceleration), the joint hold with the base thrusters and wheels
    /// off (`accel`'s joint part), then `tau` (realising `ddq`). At a fixed state the dynamics
    /// and the reaction are affine in the force, so each segment's point at `s` realises the
    /// same mix of its ends' accelerations, within the actuator limits of both ends. The joints
    /// are held before the base detumbles (holding them keeps the stack rigid), and the hold
    /// is slowed at most [`MIN_HOLD_SCALE`]-fold: where that still exceeds the limit it is
    /// flown and the summary reports the excess. True if it moved `tau`, `ddq`.
    fn limit_load(
        &self,
        model: &Model,
        data: &mut Data,
        (q, v): (&[f64], &[f64]),
        (accel, root, fext): (&[f64; MAX_NV], &RootMotion, &ExternalForces),
        tau: &mut [f64; MAX_NV],
        ddq: &mut [f64; MAX_NV],
    ) -> Result<bool> {
        let nv = model.nv();
        let limit = self.load_limit;
        let full = arm_reaction_on_base(model, data, q, v, &ddq[..nv], root, Some(fext))?;
        if within(&full, limit) {
            return Ok(false);
        }
        let hold_limits = Limits { base_force: 0.0, base_torque: 0.0, ..self.limits };
        let (tau_hold, _) = limited_command(model, data, (q, v), accel, (root, fext), &hold_limits)?;
        let mut ddq_hold = [0.0; MAX_NV];
        ddq_hold.iter_mut().zip(data.ddq.iter()).take(nv).for_each(|(x, &y)| *x = y);
        let hold = arm_reaction_on_base(model, data, q, v, &ddq_hold[..nv], root, Some(fext))?;
        let (from, to, from_tau, from_ddq, floor) = if within(&hold, limit) {
            (hold, full, tau_hold, ddq_hold, 0.0)
        } else {
            let zero = [0.0; MAX_NV];
            let rest = arm_reaction_on_base(model, data, q, v, &zero[..nv], root, Some(fext))?;
            let mut bias = [0.0; MAX_NV];
            bias.iter_mut().zip(data.tau.iter()).take(nv).for_each(|(x, &y)| *x = y);
            *tau = tau_hold;
            *ddq = ddq_hold;
            (rest, hold, bias, zero, MIN_HOLD_SCALE)
        };
        let s = largest_scale(&from[..3], &to[..3], limit.force_n)
            .min(largest_scale(&from[3..], &to[3..], limit.torque_nm))
            .max(floor);
        for (((x, a), &x0), &a0) in tau.iter_mut().zip(ddq.iter_mut()).zip(&from_tau).zip(&from_ddq).take(nv) {
            *x = x0 + s * (*x - x0);
            *a = a0 + s * (*a - a0);
        }
        Ok(true)
    }
}

/// Least fraction of the joint hold's acceleration that the load limit leaves
/// ([`Detumble`]): the hold is slowed at most tenfold, so that joints set moving by the
/// latch always come to rest.
pub const MIN_HOLD_SCALE: f64 = 0.1;

/// Whether `reaction` (`[f; n]`) is within `limit`.
fn within(reaction: &[f64; 6], limit: LoadLimit) -> bool {
    let norm = |x: &[f64]| crate::math::sqrt(x.iter().map(|a| a * a).sum::<f64>());
    norm(&reaction[..3]) <= limit.force_n && norm(&reaction[3..]) <= limit.torque_nm
}

/// Computed torque of the acceleration `accel` (nv) within `limits` (docs/capture.md#detumbling):
/// a coordinate whose force would exceed its limit gets the limited force and moves as it
/// drives it; the others keep their commanded acceleration, with forces computed against that
/// motion. (Computed against the unlimited motion, the held joints would act through the
/// stack's inertia against accelerations the saturated coordinates cannot make, multiplying the
/// hold loop's gain by that inertia ratio.) Each pass limits at least one more group of the
/// 2 + n (base force, base torque, joints) or ends. Returns the force and whether it limited;
/// the acceleration it realises is left in `data.ddq`.
fn limited_command(
    model: &Model,
    data: &mut Data,
    (q, v): (&[f64], &[f64]),
    accel: &[f64; MAX_NV],
    (root, fext): (&RootMotion, &ExternalForces),
    limits: &Limits,
) -> Result<([f64; MAX_NV], bool)> {
    let nv = model.nv();
    let mut prescribed = [true; MAX_NV];
    let mut tau = [0.0; MAX_NV];
    let mut saturated = false;
    for _ in 0..MAX_JOINTS + 3 {
        hybrid_dynamics(model, data, q, v, &prescribed[..nv], &accel[..nv], &tau[..nv], root, Some(fext))?;
        let mut limited = false;
        for (first, max) in [(0, limits.base_force), (3, limits.base_torque)] {
            if prescribed[first] {
                let mut w = [data.tau[first], data.tau[first + 1], data.tau[first + 2]];
                if clamp_norm(&mut w, max) {
                    tau[first..first + 3].copy_from_slice(&w);
                    prescribed[first..first + 3].fill(false);
                    limited = true;
                }
            }
        }
        for (k, joint) in model.joints().iter().enumerate() {
            let (i, cap) = (6 + k, limits.joint_torque.min(joint.limits.effort));
            if prescribed[i] && data.tau[i].abs() > cap {
                tau[i] = cap.copysign(data.tau[i]);
                prescribed[i] = false;
                limited = true;
            }
        }
        if !limited {
            break;
        }
        saturated = true;
    }
    for ((x, &p), &computed) in tau.iter_mut().zip(&prescribed).zip(data.tau.iter()).take(nv) {
        if p {
            *x = computed;
        }
    }
    Ok((tau, saturated))
}

/// The largest `s` in [0, 1] with `|r0 + s (r1 − r0)| ≤ max` (3-vectors); 0 if even `r0`
/// exceeds it.
fn largest_scale(r0: &[f64], r1: &[f64], max: f64) -> f64 {
    let (mut dd, mut rd, mut rr) = (0.0, 0.0, 0.0);
    for (&a, &b) in r0.iter().zip(r1) {
        dd += (b - a) * (b - a);
        rd += a * (b - a);
        rr += a * a;
    }
    let slack = max * max - rr;
    if slack < 0.0 {
        return 0.0;
    }
    if dd + rd * 2.0 + rr <= max * max {
        return 1.0;
    }
    // dd s² + 2 rd s − slack = 0, the positive root (dd > 0 here).
    let s = (-rd + crate::math::sqrt(rd * rd + dd * slack)) / dd;
    s.clamp(0.0, 1.0)
}
