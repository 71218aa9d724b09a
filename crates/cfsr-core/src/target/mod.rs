//! The target as a rigid body and its capture (docs/capture.md): free 6-DoF motion relative
//! to LVLH under the servicer's environment, the capture envelope, the compliant grasp
//! (spring–damper wrench between the end-effector frame and the grasp frame) and the
//! rigidification that fixes the target to the end effector with momentum preserved.

mod body;
mod contact;
mod coupled;
mod grasp;
mod rigidify;

pub use body::{BodyState, TargetBody, TARGET_FRAME};
pub use contact::{assess_contact, CaptureEnvelope, Contact, ContactVerdict};
pub use coupled::{coupled_rk4_step, Coupling};
pub use grasp::{grasp_wrench, Grasp, GraspFixture, GraspSpring, GraspWrench};
pub use rigidify::{rigidify, Rigidified};
