//! Smooth references (docs/model.md#operation-modes): minimum-jerk (quintic) base position, attitude by
//! quaternion interpolation about a fixed axis with the same time scaling (continuous rates
//! and accelerations), and quintic joint-space trajectories.

use nalgebra::{UnitQuaternion, Vector3};

use crate::{Error, Result, MAX_JOINTS};

/// Minimum-jerk time scaling on `[t0, t1]`: `s = 10τ³ − 15τ⁴ + 6τ⁵`, τ = (t − t0)/(t1 − t0),
/// clamped outside; returns `(s, ṡ, s̈)` (1, 1/s, 1/s²). Zero rate and acceleration at both ends.
pub fn min_jerk(t: f64, t0: f64, t1: f64) -> (f64, f64, f64) {
    let span = t1 - t0;
    if span <= 0.0 || t >= t1 {
        return (1.0, 0.0, 0.0);
    }
    if t <= t0 {
        return (0.0, 0.0, 0.0);
    }
    let x = (t - t0) / span;
    let (x2, x3) = (x * x, x * x * x);
    (
        10.0 * x3 - 15.0 * x2 * x2 + 6.0 * x3 * x2,
        (30.0 * x2 - 60.0 * x3 + 30.0 * x2 * x2) / span,
        (60.0 * x - 180.0 * x2 + 120.0 * x3) / (span * span),
    )
}

/// A base pose in the reference (LVLH, T) frame: origin position `r_BT_T` (m) and attitude
/// `q_TB` (base → T; stored as a unit quaternion, public order `[x, y, z, w]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Base origin in T (m).
    pub r_bt_t: Vector3<f64>,
    /// Rotation base → T.
    pub q_tb: UnitQuaternion<f64>,
}

/// Desired base motion at one time, T frame: pose, `ṗ_d`, `ω_d`, `p̈_d`, `ω̇_d` (SI, T
/// components; ω of the base relative to T).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseReference {
    /// Desired pose.
    pub pose: Pose,
    /// Desired origin velocity (m/s, T).
    pub velocity_t: Vector3<f64>,
    /// Desired angular velocity (rad/s, T).
    pub omega_t: Vector3<f64>,
    /// Desired origin acceleration (m/s², T).
    pub acceleration_t: Vector3<f64>,
    /// Desired angular acceleration (rad/s², T).
    pub omega_dot_t: Vector3<f64>,
}

/// Rest-to-rest base trajectory from `start` to `end` over `[t0, t1]`: minimum-jerk position,
/// attitude `Q0 ⊗ exp(u φ s(t))` about the fixed start-frame axis `u` of `Q0⁻¹ Q1`, so
/// `ω_T = R0 u φ ṡ`, `ω̇_T = R0 u φ s̈`. Holds `start` before `t0` and `end` after `t1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseTrajectory {
    start: Pose,
    end: Pose,
    t0: f64,
    t1: f64,
    /// Rotation axis times angle, T components (`R0 u φ`).
    rotation_t: Vector3<f64>,
    /// Rotation axis times angle in the start frame (`u φ`).
    rotation_start: Vector3<f64>,
}

impl BaseTrajectory {
    /// A trajectory between two poses; `t1 ≥ t0` (a zero span jumps to `end`).
    pub fn new(start: Pose, end: Pose, t0: f64, t1: f64) -> Result<Self> {
        let values = [t0, t1, start.r_bt_t.x, start.r_bt_t.y, start.r_bt_t.z, end.r_bt_t.x, end.r_bt_t.y, end.r_bt_t.z];
        if let Some(index) = values.iter().position(|x| !x.is_finite()) {
            return Err(Error::NonFinite { what: "base trajectory (t0, t1, start, end)", index });
        }
        if t1 < t0 {
            return Err(Error::InvalidTrajectory { what: "base trajectory ends before it starts" });
        }
        let rotation_start = (start.q_tb.inverse() * end.q_tb).scaled_axis();
        Ok(Self { start, end, t0, t1, rotation_t: start.q_tb * rotation_start, rotation_start })
    }

    /// A constant reference (free-flying station keeping).
    pub fn hold(pose: Pose) -> Self {
        Self {
            start: pose,
            end: pose,
            t0: 0.0,
            t1: 0.0,
            rotation_t: Vector3::zeros(),
            rotation_start: Vector3::zeros(),
        }
    }

    /// Start and end poses.
    pub fn endpoints(&self) -> (Pose, Pose) {
        (self.start, self.end)
    }

    /// The desired motion at time `t` (s).
    pub fn reference(&self, t: f64) -> BaseReference {
        let (s, sd, sdd) = min_jerk(t, self.t0, self.t1);
        let dp = self.end.r_bt_t - self.start.r_bt_t;
        let q_tb = if s >= 1.0 {
            self.end.q_tb
        } else {
            self.start.q_tb * UnitQuaternion::from_scaled_axis(self.rotation_start * s)
        };
        BaseReference {
            pose: Pose { r_bt_t: self.start.r_bt_t + dp * s, q_tb },
            velocity_t: dp * sd,
            omega_t: self.rotation_t * sd,
            acceleration_t: dp * sdd,
            omega_dot_t: self.rotation_t * sdd,
        }
    }
}

/// Quintic (minimum-jerk) joint-space trajectory between two joint vectors (rad or m, one per
/// joint) over `[t0, t1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointTrajectory {
    start: [f64; MAX_JOINTS],
    end: [f64; MAX_JOINTS],
    n: usize,
    t0: f64,
    t1: f64,
}

impl JointTrajectory {
    /// From `start` to `end` (same length ≤ MAX_JOINTS) over `[t0, t1]`.
    pub fn new(start: &[f64], end: &[f64], t0: f64, t1: f64) -> Result<Self> {
        if start.len() != end.len() {
            return Err(Error::WrongLength { what: "joint trajectory end", expected: start.len(), got: end.len() });
        }
        if start.len() > MAX_JOINTS {
            return Err(Error::CapacityExceeded { what: "joints", max: MAX_JOINTS });
        }
        if let Some(index) = start.iter().chain(end).chain(&[t0, t1]).position(|x| !x.is_finite()) {
            return Err(Error::NonFinite { what: "joint trajectory (start, end, t0, t1)", index });
        }
        if t1 < t0 {
            return Err(Error::InvalidTrajectory { what: "joint trajectory ends before it starts" });
        }
        let (mut a, mut b) = ([0.0; MAX_JOINTS], [0.0; MAX_JOINTS]);
        a[..start.len()].copy_from_slice(start);
        b[..end.len()].copy_from_slice(end);
        Ok(Self { start: a, end: b, n: start.len(), t0, t1 })
    }

    /// Number of joints.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether it has no joints.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Writes joint `k`'s `(θ, θ̇, θ̈)` at time `t` (NaN for a joint past the trajectory).
    pub fn sample(&self, t: f64, k: usize) -> (f64, f64, f64) {
        let (s, sd, sdd) = min_jerk(t, self.t0, self.t1);
        let (start, end) = match (self.start.get(k), self.end.get(k)) {
            (Some(&a), Some(&b)) if k < self.n => (a, b),
            _ => return (f64::NAN, f64::NAN, f64::NAN),
        };
        let d = end - start;
        (start + d * s, d * sd, d * sdd)
    }
}
