//! Time integration of the equations of motion (docs/model.md#integrators), allocation-free.

mod dopri5;
mod rk4;
mod stage;
mod state_derivative;

pub use dopri5::{dopri5_advance, AdaptiveStats, Tolerances};
pub use rk4::{rk4_step, rk4_step_sharing};

pub(crate) use stage::stage_acceleration;

use crate::{
    dynamics::{ExternalForces, RootMotion},
    Data, Model, Result,
};

/// A source of the reference frame's motion and of external forces on the bodies (
/// docs/model.md#external-forces: providers return per-body forces, converted to body coordinates).
pub trait ForceProvider {
    /// The reference frame's motion at time `t`, adding each body's external force to `fext`
    /// (body coordinates). `data.placements` hold the forward kinematics of the state; `v` is
    /// its velocity (public layout) for velocity-dependent forces such as drag.
    fn forces(&self, model: &Model, data: &Data, t: f64, v: &[f64], fext: &mut ExternalForces) -> Result<RootMotion>;
}

/// The environment's action at one stage state `(t, q, v)`: the reference frame's motion and
/// each body's external force (body coordinates, moment about the body origin). A control law
/// that evaluates the environment at the stage state (as
/// [`crate::control::Controller::compute_sharing`] does) leaves it here, and the stage's ABA
/// uses it instead of evaluating the forward kinematics and the forces again
/// ([`rk4_step_sharing`], docs/model.md#integrators).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct StageForces {
    /// Motion of the reference frame (inertial without an environment).
    pub root: RootMotion,
    /// External force on each body, body coordinates.
    pub fext: ExternalForces,
}
pub use state_derivative::{configuration_rate, normalize_configuration};
