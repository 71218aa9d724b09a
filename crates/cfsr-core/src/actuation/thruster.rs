//! A thruster and a layout of them (docs/actuators.md#thrusters): thruster `j` at `p_j` (base
//! axes) pushes the base along the unit direction `d_j` with a force `0 ≤ u_j ≤ max_thrust`;
//! its base wrench is `[u_j d_j ; p_j × u_j d_j]` (force; moment about the base origin).

use nalgebra::{UnitQuaternion, Vector3};

use super::MAX_THRUSTERS;
use crate::{Error, Result};

/// Largest accepted deviation from 1 of the norm of a thruster direction.
pub const DIRECTION_NORM_TOLERANCE: f64 = 1e-6;

/// One thruster, fixed to the base.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thruster {
    /// Point of application (m, base frame).
    pub position_b_m: Vector3<f64>,
    /// Unit direction of the force on the base (base axes).
    pub direction_b: Vector3<f64>,
    /// Thrust when firing (N), > 0.
    pub max_thrust_n: f64,
    /// Shortest firing (s), ≥ 0; a control period's on-time is 0 or at least this.
    pub min_on_time_s: f64,
    /// Specific impulse (s), > 0.
    pub isp_s: f64,
    /// Relative thrust error: the thruster delivers `(1 + magnitude_error) · max_thrust`
    /// (> −1; 0 for a nominal thruster). The allocation does not know it.
    pub magnitude_error: f64,
    /// Misalignment: the delivered direction is `direction_b` rotated by this rotation vector
    /// (rad, base axes; its norm below π/2). The allocation does not know it.
    pub misalignment_b_rad: Vector3<f64>,
}

impl Thruster {
    /// A nominal thruster (no magnitude error, no misalignment).
    pub fn new(
        position_b_m: Vector3<f64>,
        direction_b: Vector3<f64>,
        max_thrust_n: f64,
        min_on_time_s: f64,
        isp_s: f64,
    ) -> Self {
        Self {
            position_b_m,
            direction_b,
            max_thrust_n,
            min_on_time_s,
            isp_s,
            magnitude_error: 0.0,
            misalignment_b_rad: Vector3::zeros(),
        }
    }

    /// Checks every key of thruster `index`.
    pub fn validate(&self, index: usize) -> Result<()> {
        let bad = |key, reason| Err(Error::InvalidThruster { index, key, reason });
        if !self.position_b_m.iter().all(|x| x.is_finite()) {
            return bad("position", "finite (m, base frame)");
        }
        let norm = self.direction_b.norm();
        if !(norm.is_finite() && (norm - 1.0).abs() <= DIRECTION_NORM_TOLERANCE) {
            return bad("direction", "a unit vector (norm 1 within 1e-6)");
        }
        if !(self.max_thrust_n.is_finite() && self.max_thrust_n > 0.0) {
            return bad("max_thrust", "finite and > 0 (N)");
        }
        if !(self.min_on_time_s.is_finite() && self.min_on_time_s >= 0.0) {
            return bad("min_on_time", "finite and >= 0 (s)");
        }
        if !(self.isp_s.is_finite() && self.isp_s > 0.0) {
            return bad("isp", "finite and > 0 (s)");
        }
        if !(self.magnitude_error.is_finite() && self.magnitude_error > -1.0) {
            return bad("magnitude_error", "finite and > -1");
        }
        let angle = self.misalignment_b_rad.norm();
        if !(angle.is_finite() && angle < core::f64::consts::FRAC_PI_2) {
            return bad("misalignment", "finite with a norm below pi/2 (rad)");
        }
        Ok(())
    }

    /// Base wrench per newton of commanded thrust as the allocation sees it (nominal):
    /// `[d ; p × d]`.
    pub fn nominal_wrench_per_newton_b(&self) -> [f64; 6] {
        wrench(&self.position_b_m, &self.direction_b, 1.0)
    }

    /// Base wrench (N; N m about the base origin, base axes) while the thruster fires, with
    /// its magnitude error and misalignment.
    pub fn firing_wrench_b(&self) -> [f64; 6] {
        let d = UnitQuaternion::from_scaled_axis(self.misalignment_b_rad) * self.direction_b;
        wrench(&self.position_b_m, &d, self.max_thrust_n * (1.0 + self.magnitude_error))
    }
}

/// `[f d ; p × f d]`.
fn wrench(p: &Vector3<f64>, d: &Vector3<f64>, f: f64) -> [f64; 6] {
    let force = d * f;
    let moment = p.cross(&force);
    [force.x, force.y, force.z, moment.x, moment.y, moment.z]
}

/// Up to [`MAX_THRUSTERS`] validated thrusters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThrusterLayout {
    thrusters: [Thruster; MAX_THRUSTERS],
    len: usize,
}

impl ThrusterLayout {
    /// A layout of `thrusters` (each validated; at most [`MAX_THRUSTERS`]).
    pub fn new(thrusters: &[Thruster]) -> Result<Self> {
        if thrusters.len() > MAX_THRUSTERS {
            return Err(Error::CapacityExceeded { what: "thrusters", max: MAX_THRUSTERS });
        }
        let blank = Thruster::new(Vector3::zeros(), Vector3::x(), 1.0, 0.0, 1.0);
        let mut all = [blank; MAX_THRUSTERS];
        for (j, t) in thrusters.iter().enumerate() {
            t.validate(j)?;
            all[j] = *t;
        }
        Ok(Self { thrusters: all, len: thrusters.len() })
    }

    /// Number of thrusters.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the layout has no thruster.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The thrusters, in layout order.
    pub fn thrusters(&self) -> &[Thruster] {
        &self.thrusters[..self.len]
    }
}
