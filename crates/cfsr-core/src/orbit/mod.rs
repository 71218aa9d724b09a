//! The target's orbit and the orbital environment acting on the robot relative to it
//! (PHYSICS.md §9): target propagation, the Hill LVLH frame and its rates, differential
//! gravity and gravity-gradient torques as per-body external forces.

mod constants;
mod environment;
mod frames;
mod gravity;
mod target;

pub use constants::{EARTH_MU, EARTH_RADIUS};
pub use environment::{Environment, RelativeGravity};
pub use frames::{ccsds_to_hill, hill_to_ccsds, HILL_TO_CCSDS};
pub use gravity::{differential_gravity, differential_gravity_linear, gravity_gradient_torque};
pub use target::{KeplerianElements, TargetOrbit, TargetState};
