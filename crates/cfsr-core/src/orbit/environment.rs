use nalgebra::Vector3;

use super::{differential_gravity, differential_gravity_linear, gravity_gradient_torque, TargetOrbit};
use crate::{
    dynamics::{ExternalForces, RootMotion},
    integrate::ForceProvider,
    Data, Model, Result,
};

/// Which differential-gravity model acts on every body (PHYSICS.md §9.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RelativeGravity {
    /// None: only the fictitious forces of the rotating frame (the paper's model, erratum E1).
    Off,
    /// Linearised, Clohessy–Wiltshire consistent; gravity gradient in its linear form
    /// `3n² x̂ × (I x̂)`.
    Linear,
    /// Exact two-body difference (Battin's cancellation-free form); exact gravity gradient.
    Nonlinear,
}

/// The orbital environment of a robot working relative to a target: the reference frame `q`
/// lives in is the target's Hill LVLH frame, rotating with the orbit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Environment {
    /// The target's orbit.
    pub orbit: TargetOrbit,
    /// Differential gravity per body.
    pub relative_gravity: RelativeGravity,
    /// Gravity-gradient torque per body (its model follows `relative_gravity`; exact when
    /// that is `Off`).
    pub gravity_gradient: bool,
}

impl ForceProvider for Environment {
    /// The motion of the LVLH frame at time `t` (`v_root = [Ω; 0]`, `a_root = [Ω̇; 0]`,
    /// PHYSICS.md §8.1) and the environmental force on every body, added to `fext` (body
    /// coordinates). Uses `data.placements`: call after the forward kinematics of the
    /// configuration.
    fn forces(&self, model: &Model, data: &Data, t: f64, fext: &mut ExternalForces) -> Result<RootMotion> {
        let target = self.orbit.state(t);
        let mu = self.orbit.mu();
        let r_t = Vector3::new(target.radius, 0.0, 0.0);
        let linear = self.relative_gravity == RelativeGravity::Linear;
        for (i, body) in model.bodies().iter().enumerate() {
            let placement = data.placements[i];
            let com = placement.act_point(&body.com());
            let force = match self.relative_gravity {
                RelativeGravity::Off => Vector3::zeros(),
                RelativeGravity::Linear => differential_gravity_linear(mu, &r_t, &com) * body.mass(),
                RelativeGravity::Nonlinear => differential_gravity(mu, &r_t, &com) * body.mass(),
            };
            let torque = if self.gravity_gradient {
                let inertia = placement.rotation * body.inertia_com() * placement.rotation.transpose();
                let at = if linear { r_t } else { r_t + com };
                gravity_gradient_torque(mu, &at, &inertia)
            } else {
                Vector3::zeros()
            };
            fext.add_in_reference_frame(model, data, i, &com, &force, &torque)?;
        }
        Ok(RootMotion::rotating(target.omega, target.omega_dot))
    }
}
