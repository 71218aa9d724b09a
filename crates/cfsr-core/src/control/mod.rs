//! Operation modes, references and control (docs/model.md#operation-modes): trajectories of the base and
//! the joints, the target's motion and grasp point, whole-body inverse kinematics, and the
//! model-based controller that produces the base wrench and joint torques of each mode.

mod controller;
mod detumble;
mod ik;
mod target_motion;
mod trajectory;

pub use controller::{
    joint_angle, ApproachStart, ArmTask, ControlOutput, Controller, Gains, GraspTask, Limits, Mode, OperationMode, Pd,
};
pub use detumble::{Detumble, LoadLimit};
pub use ik::{resolved_rates, IkColumns, IkWeights};
pub use target_motion::{GraspPoint, TumblingTarget};
pub use trajectory::{min_jerk, BaseReference, BaseTrajectory, JointTrajectory, Pose};
