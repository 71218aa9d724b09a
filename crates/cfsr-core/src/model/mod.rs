//! The robot description (docs/model.md#robot-description): a free-flying base body plus a kinematic tree of
//! one-degree-of-freedom joints, with named operational frames. Kept apart from the
//! per-evaluation workspace [`crate::Data`], as in Pinocchio.

mod blob;
mod body;
mod builder;
mod display;
mod frame;
mod joint;

pub use blob::MAX_BLOB_BYTES;
pub use body::Body;
pub use builder::Model;
pub use display::{inertia_box, link_radius_m, InertiaBox, MIN_EDGE_FRACTION, MIN_LINK_RADIUS_M};
pub use frame::Frame;
pub(crate) use joint::AxisDirection;
pub use joint::{Joint, JointKind, JointLimits};
