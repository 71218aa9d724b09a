//! Dynamics (docs/model.md#mass-properties-and-momenta, docs/model.md#equations-of-motion): one algorithm per module, as in Pinocchio.
//!
//! Equation of motion (docs/model.md#equations-of-motion), public layout:
//! `H(q) v̇ + b(q, v, t) = tau + Σ_i J_iᵀ f_i^ext`, where `b` includes every inertial term of a
//! non-inertial reference frame given as a [`RootMotion`].

mod aba;
mod centroidal;
mod coriolis;
mod crba;
mod energy;
mod external;
mod generalized_jacobian;
mod hybrid;
mod reaction;
mod rnea;

pub use aba::aba;
pub(crate) use aba::aba_from_joint_placements;
pub use centroidal::centroidal_momentum_matrix;
pub use coriolis::coriolis_matrix;
pub use crba::crba;
pub use energy::{kinetic_energy, momentum};
pub use external::{ExternalForces, RootMotion};
pub(crate) use generalized_jacobian::generalized_jacobian_from_placements;
pub use generalized_jacobian::{generalized_jacobian, GeneralizedJacobian};
pub use hybrid::hybrid_dynamics;
pub(crate) use hybrid::hybrid_dynamics_from_joint_placements;
pub use reaction::arm_reaction_on_base;
pub use rnea::{bias_forces, rnea};

use nalgebra::Vector3;

use crate::spatial::Force;

/// Public generalized force of the base, `[f; n]`, as a Featherstone force `[n; f]`.
#[inline]
pub(crate) fn base_wrench(tau: &[f64]) -> Force {
    Force::new(Vector3::new(tau[3], tau[4], tau[5]), Vector3::new(tau[0], tau[1], tau[2]))
}

/// Writes a Featherstone 6-vector `[angular; linear]` into public `[linear; angular]` order.
#[inline]
pub(crate) fn write_public6(out: &mut [f64], angular: &Vector3<f64>, linear: &Vector3<f64>) {
    out[..3].copy_from_slice(linear.as_slice());
    out[3..6].copy_from_slice(angular.as_slice());
}
