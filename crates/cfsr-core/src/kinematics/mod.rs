//! Kinematics (docs/model.md#forward-kinematics to docs/model.md#mass-properties-and-momenta): placements, velocities, Jacobians, centre of mass, and the
//! paper's Euler-rate Jacobians.

pub(crate) mod com;
mod euler;
mod forward;
mod frame;
mod jacobian;
mod subspace;

pub use com::{center_of_mass, com_jacobian};
pub use euler::{
    base_rate_jacobian, euler_rate_to_body_rate, euler_rate_to_reference_rate, euler_zyx_from_rotation,
    rotation_from_euler_zyx, BaseRates,
};
pub use forward::{forward_kinematics, forward_kinematics_velocity};
pub use frame::{frame_acceleration_drift, frame_velocity};
pub use jacobian::{body_com_jacobian, compute_jacobian_columns, frame_jacobian, ReferenceFrame};

pub(crate) use forward::{base_twist, compose_base_relative, update_base_relative_placements, update_joint_placements};
pub(crate) use jacobian::frame_jacobian_from_placements;
pub(crate) use subspace::{cross_joint_motion, joint_motion, project_force, subspace_in};
