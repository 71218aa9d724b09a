//! Spatial (6-D) algebra in Featherstone's convention (docs/model.md#spatial-algebra).
//!
//! Motion vectors are `[angular; linear]`, force vectors `[moment; force]`. Every type stores
//! the two 3-vectors as named fields, so the order only matters where a 6-vector is flattened,
//! and the public API flattens to Pinocchio's `[linear; angular]` at its boundary.

mod force;
mod inertia;
mod motion;
mod quaternion;
mod se3;
mod skew;
mod symmetric;

pub use force::Force;
pub use inertia::{ArticulatedInertia, SpatialInertia};
pub use motion::Motion;
pub use quaternion::unit_quaternion_xyzw;
pub use se3::Se3;
pub use skew::skew;
pub use symmetric::Symmetric3;
