//! The capture envelope: how far and how fast the end effector may be from the grasp frame
//! when the gripper closes (docs/capture.md#capture-envelope).

use nalgebra::Vector3;

use super::{BodyState, GraspFixture};
use crate::{
    kinematics::{frame_velocity, ReferenceFrame},
    Data, Error, Model, Result,
};

/// Tolerances of the capture envelope (SI, all > 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CaptureEnvelope {
    /// Largest distance from the end-effector origin to the grasp point (m).
    pub position_m: f64,
    /// Largest relative speed of the target's material point at the end effector (m/s).
    pub speed_mps: f64,
    /// Largest relative angular rate between target and end effector (rad/s).
    pub rate_radps: f64,
}

impl CaptureEnvelope {
    /// Checks that every tolerance is finite and > 0.
    pub fn validated(self) -> Result<Self> {
        let ok = |x: f64| x.is_finite() && x > 0.0;
        if !ok(self.position_m) {
            return Err(Error::InvalidCapture { what: "capture envelope position tolerance" });
        }
        if !ok(self.speed_mps) {
            return Err(Error::InvalidCapture { what: "capture envelope speed tolerance" });
        }
        if !ok(self.rate_radps) {
            return Err(Error::InvalidCapture { what: "capture envelope rate tolerance" });
        }
        Ok(self)
    }
}

/// The relative motion of the end effector and the grasp frame at one instant (T axes, SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Grasp point minus end-effector origin (m).
    pub offset_t: Vector3<f64>,
    /// Velocity of the target's material point at the end-effector origin minus the
    /// end-effector velocity (m/s).
    pub relative_velocity_t: Vector3<f64>,
    /// Target angular velocity minus end-effector angular velocity (rad/s).
    pub relative_rate_t: Vector3<f64>,
}

/// Whether a contact may engage the grasp.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ContactVerdict {
    /// Within every tolerance: the grasp engages.
    Accepted,
    /// The grasp point is out of reach of the closing gripper.
    TooFar,
    /// The relative speed exceeds the envelope: refused.
    TooFast,
    /// The relative angular rate exceeds the envelope: refused.
    RotatingTooFast,
}

impl Contact {
    /// The envelope's verdict on this contact (distance first, then speed, then rate).
    pub fn verdict(&self, envelope: &CaptureEnvelope) -> ContactVerdict {
        if self.offset_t.norm() > envelope.position_m {
            ContactVerdict::TooFar
        } else if self.relative_velocity_t.norm() > envelope.speed_mps {
            ContactVerdict::TooFast
        } else if self.relative_rate_t.norm() > envelope.rate_radps {
            ContactVerdict::RotatingTooFast
        } else {
            ContactVerdict::Accepted
        }
    }
}

/// The contact between the servicer's end-effector frame `end_effector` at `(q, v)` and the
/// grasp frame `fixture` of the target in `target`. Leaves the servicer's velocity
/// kinematics in `data`.
pub fn assess_contact(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    end_effector: usize,
    target: &BodyState,
    fixture: &GraspFixture,
) -> Result<Contact> {
    let ee = frame_velocity(model, data, q, v, end_effector, ReferenceFrame::Aligned)?;
    let p_e = data.frame_placements[end_effector].translation;
    let p_g = target.placement().act_point(&fixture.point_c);
    Ok(Contact {
        offset_t: p_g - p_e,
        relative_velocity_t: target.point_velocity_t(&p_e) - Vector3::new(ee[0], ee[1], ee[2]),
        relative_rate_t: target.angular_velocity_t() - Vector3::new(ee[3], ee[4], ee[5]),
    })
}
