//! The scenario's named choices that are not core types: each an enum parsed once, by its
//! names (`cfsr_core::named_variants!`: `FromStr` and serde).

/// `target.dynamics`: how the target moves (docs/capture.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TargetDynamics {
    /// A constant tumble about a CoM fixed at the LVLH origin.
    Prescribed,
    /// A rigid body under the environment, which the servicer can capture.
    Free,
}

impl TargetDynamics {
    /// Every variant, in the order of [`TargetDynamics::NAMES`].
    pub const ALL: [TargetDynamics; 2] = [TargetDynamics::Prescribed, TargetDynamics::Free];
    /// The accepted names: `"prescribed"`, `"free"`.
    pub const NAMES: [&'static str; 2] = ["prescribed", "free"];

    /// Snake-case name, as used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            TargetDynamics::Prescribed => "prescribed",
            TargetDynamics::Free => "free",
        }
    }
}

cfsr_core::named_variants!(TargetDynamics, "target dynamics");

/// `arm.task`: what the arm does (docs/scenario.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ArmTaskKind {
    /// Reach the grasp point by whole-body inverse kinematics over the reach window, then track it.
    Grasp,
    /// Keep the initial joints.
    Hold,
    /// A quintic to `arm.joint_targets` over the reach window.
    Joints,
}

impl ArmTaskKind {
    /// Every variant, in the order of [`ArmTaskKind::NAMES`].
    pub const ALL: [ArmTaskKind; 3] = [ArmTaskKind::Grasp, ArmTaskKind::Hold, ArmTaskKind::Joints];
    /// The accepted names: `"grasp"`, `"hold"`, `"joints"`.
    pub const NAMES: [&'static str; 3] = ["grasp", "hold", "joints"];

    /// Snake-case name, as used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            ArmTaskKind::Grasp => "grasp",
            ArmTaskKind::Hold => "hold",
            ArmTaskKind::Joints => "joints",
        }
    }
}

cfsr_core::named_variants!(ArmTaskKind, "arm task");

/// `actuators.model`: what drives the base (docs/actuators.md#missions).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ActuatorModel {
    /// The commanded base wrench itself, its force and moment clipped by `limits.base_force`
    /// and `limits.base_torque`.
    Ideal,
    /// The `[[actuators.thruster]]` and `[[actuators.reaction_wheel]]` layout: the wheels make
    /// the moment, the thrusters the force (and the moment the wheels cannot).
    Layout,
}

impl ActuatorModel {
    /// Every variant, in the order of [`ActuatorModel::NAMES`].
    pub const ALL: [ActuatorModel; 2] = [ActuatorModel::Ideal, ActuatorModel::Layout];
    /// The accepted names: `"ideal"`, `"layout"`.
    pub const NAMES: [&'static str; 2] = ["ideal", "layout"];

    /// Snake-case name, as used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            ActuatorModel::Ideal => "ideal",
            ActuatorModel::Layout => "layout",
        }
    }
}

cfsr_core::named_variants!(ActuatorModel, "actuator model");
