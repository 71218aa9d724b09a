//! `[actuators]`: what drives the base, the thruster and reaction-wheel layout and the
//! momentum dumping (docs/actuators.md#missions).

use serde::{Deserialize, Serialize};

use super::{ActuatorModel, ScenarioError};
use crate::core::actuation::{
    add_reaction_wheels, check_reachable, AxisMask, PulseModulator, ReactionWheel, Thruster, ThrusterLayout, WheelSet,
};
use crate::core::Error;
use crate::core::Model;
use nalgebra::Vector3;

/// `[actuators]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ActuatorsSpec {
    /// What drives the base.
    pub model: ActuatorModel,
    /// Wheel momentum (N m s) above which the thrusters unload the wheels; absent: half the
    /// largest wheel's `inertia · max_speed`.
    pub dump_threshold_nms: Option<f64>,
    /// Rate (1/s) at which the thrusters unload the wheels above the threshold.
    pub dump_gain_per_s: f64,
    /// `[[actuators.thruster]]`, in layout order.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub thruster: Vec<ThrusterSpec>,
    /// `[[actuators.reaction_wheel]]`, in layout order.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub reaction_wheel: Vec<ReactionWheelSpec>,
}

impl Default for ActuatorsSpec {
    fn default() -> Self {
        Self {
            model: ActuatorModel::Ideal,
            dump_threshold_nms: None,
            dump_gain_per_s: 0.02,
            thruster: Vec::new(),
            reaction_wheel: Vec::new(),
        }
    }
}

/// One `[[actuators.reaction_wheel]]` (base frame, SI): `axis`, `inertia`, `max_torque` and
/// `max_speed` are required.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ReactionWheelSpec {
    /// Spin axis, unit vector in base axes.
    pub axis: [f64; 3],
    /// Rotor inertia about the spin axis (kg m²).
    pub inertia: f64,
    /// Largest motor torque (N m).
    pub max_torque: f64,
    /// Largest speed relative to the base (rad/s).
    pub max_speed: f64,
    /// Viscous friction (N m s/rad); 0 if absent.
    #[serde(default)]
    pub viscous_friction: f64,
    /// Coulomb friction (N m); 0 if absent.
    #[serde(default)]
    pub coulomb_friction: f64,
}

/// The momentum dumping of a layout with wheels and thrusters (docs/actuators.md#missions).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MomentumDump {
    /// Wheel momentum magnitude above which the thrusters unload (N m s).
    pub threshold_nms: f64,
    /// Unloading rate (1/s).
    pub gain_per_s: f64,
}

/// One `[[actuators.thruster]]` (base frame, SI): `position`, `direction` and `max_thrust`
/// are required.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ThrusterSpec {
    /// Point of application (m, base frame).
    pub position: [f64; 3],
    /// Unit direction of the force on the base (base axes).
    pub direction: [f64; 3],
    /// Thrust while firing (N).
    pub max_thrust: f64,
    /// Shortest firing (s); 0 if absent.
    #[serde(default)]
    pub min_on_time: f64,
    /// Specific impulse (s); 220 s if absent.
    #[serde(default = "default_isp")]
    pub isp: f64,
    /// Relative thrust error (the allocation does not know it); 0 if absent.
    #[serde(default)]
    pub magnitude_error: f64,
    /// Misalignment rotation vector (rad, base axes; the allocation does not know it); zero
    /// if absent.
    #[serde(default)]
    pub misalignment: [f64; 3],
}

/// A thruster's specific impulse when absent (s).
fn default_isp() -> f64 {
    220.0
}

impl ActuatorsSpec {
    /// The reaction wheels of `model = "layout"` (none for `"ideal"`), checked when the mission
    /// adds them to the robot.
    pub fn wheels(&self) -> Vec<ReactionWheel> {
        if self.model == ActuatorModel::Ideal {
            return Vec::new();
        }
        self.reaction_wheel
            .iter()
            .map(|w| ReactionWheel {
                viscous_friction_nms: w.viscous_friction,
                coulomb_friction_nm: w.coulomb_friction,
                ..ReactionWheel::new(w.axis.into(), w.inertia, w.max_torque, w.max_speed)
            })
            .collect()
    }

    /// Adds the reaction wheels of `model = "layout"` to `robot` (`None` without wheels): each
    /// wheel checked, its error naming `actuators.reaction_wheel[k].KEY`.
    pub fn add_wheels(&self, robot: &mut Model) -> Result<Option<WheelSet>, ScenarioError> {
        let wheels = self.wheels();
        if wheels.is_empty() {
            return Ok(None);
        }
        add_reaction_wheels(robot, &wheels).map(Some).map_err(|e| match e {
            Error::InvalidWheel { index, key, reason } => ScenarioError::OutOfRange {
                key: format!("actuators.reaction_wheel[{index}].{key}"),
                value: self.reaction_wheel.get(index).map_or_else(String::new, |w| wheel_value(w, key)),
                expected: reason.to_owned(),
            },
            other => ScenarioError::Inconsistent { keys: vec!["actuators.reaction_wheel"], message: other.to_string() },
        })
    }

    /// The momentum dumping of a layout with wheels and thrusters (`None` otherwise).
    pub fn momentum_dump(&self) -> Option<MomentumDump> {
        if self.model == ActuatorModel::Ideal || self.thruster.is_empty() || self.reaction_wheel.is_empty() {
            return None;
        }
        let largest = self.reaction_wheel.iter().map(|w| w.inertia * w.max_speed).fold(0.0, f64::max);
        let threshold_nms = self.dump_threshold_nms.unwrap_or(0.5 * largest);
        Some(MomentumDump { threshold_nms, gain_per_s: self.dump_gain_per_s })
    }

    /// Checks that `model` and the lists agree: `"ideal"` lists no actuator, `"layout"` at
    /// least one.
    fn check_model(&self) -> Result<(), ScenarioError> {
        let listed = !(self.thruster.is_empty() && self.reaction_wheel.is_empty());
        let inconsistent = |keys, message: &str| Err(ScenarioError::Inconsistent { keys, message: message.into() });
        match (self.model, listed) {
            (ActuatorModel::Ideal, true) => inconsistent(
                vec!["actuators.model", "actuators.thruster"],
                "thrusters or reaction wheels are listed but `actuators.model` = \"ideal\": set it to \"layout\" to fly them",
            ),
            (ActuatorModel::Layout, false) => inconsistent(
                vec!["actuators.thruster", "actuators.model"],
                "`actuators.model` = \"layout\" needs an `[[actuators.thruster]]` or an `[[actuators.reaction_wheel]]`",
            ),
            _ => Ok(()),
        }
    }

    /// The thruster layout of `model = "layout"` (`None` without thrusters), each thruster
    /// checked (its error names `actuators.thruster[j].KEY`), its minimum on-time within the
    /// step `dt_s`, and able to produce every base force, and every moment too without wheels
    /// (the controlled modes command all six axes).
    pub fn thruster_layout(&self, dt_s: f64) -> Result<Option<ThrusterLayout>, ScenarioError> {
        self.check_model()?;
        if self.model == ActuatorModel::Ideal || self.thruster.is_empty() {
            return Ok(None);
        }
        let thrusters: Vec<Thruster> = self
            .thruster
            .iter()
            .map(|t| Thruster {
                magnitude_error: t.magnitude_error,
                misalignment_b_rad: Vector3::from(t.misalignment),
                ..Thruster::new(t.position.into(), t.direction.into(), t.max_thrust, t.min_on_time, t.isp)
            })
            .collect();
        let refuse = |e: Error| match e {
            Error::InvalidThruster { index, key, reason } => ScenarioError::OutOfRange {
                key: format!("actuators.thruster[{index}].{key}"),
                value: self.thruster.get(index).map_or_else(String::new, |t| thruster_value(t, key)),
                expected: reason.to_owned(),
            },
            Error::UnreachableAxis { .. } => ScenarioError::Inconsistent {
                keys: vec!["actuators.thruster"],
                message: format!(
                    "{e}: the modes flown control the base in every axis (the moments may come from reaction wheels)"
                ),
            },
            other => ScenarioError::Inconsistent { keys: vec!["actuators.thruster"], message: other.to_string() },
        };
        let layout = ThrusterLayout::new(&thrusters).map_err(refuse)?;
        PulseModulator::new(&layout, dt_s).map_err(refuse)?;
        let axes = if self.reaction_wheel.is_empty() { AxisMask::ALL } else { AxisMask::FORCE };
        check_reachable(&layout, axes).map_err(refuse)?;
        Ok(Some(layout))
    }
}

/// The value of `key` of `t`, as the error shows it.
fn thruster_value(t: &ThrusterSpec, key: &str) -> String {
    match key {
        "position" => format!("{:?}", t.position),
        "direction" => format!("{:?}", t.direction),
        "max_thrust" => t.max_thrust.to_string(),
        "min_on_time" => t.min_on_time.to_string(),
        "isp" => t.isp.to_string(),
        "magnitude_error" => t.magnitude_error.to_string(),
        _ => format!("{:?}", t.misalignment),
    }
}

/// The value of `key` of `w`, as the error shows it.
fn wheel_value(w: &ReactionWheelSpec, key: &str) -> String {
    match key {
        "axis" => format!("{:?}", w.axis),
        "inertia" => w.inertia.to_string(),
        "max_torque" => w.max_torque.to_string(),
        "max_speed" => w.max_speed.to_string(),
        "viscous_friction" => w.viscous_friction.to_string(),
        _ => w.coulomb_friction.to_string(),
    }
}
