//! `[actuators]`: what drives the base, and the thruster layout (docs/actuators.md#missions).

use serde::{Deserialize, Serialize};

use super::{ActuatorModel, ScenarioError};
use crate::core::actuation::{check_reachable, AxisMask, PulseModulator, Thruster, ThrusterLayout};
use crate::core::Error;
use nalgebra::Vector3;

/// `[actuators]`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct ActuatorsSpec {
    /// What drives the base.
    pub model: ActuatorModel,
    /// `[[actuators.thruster]]`, in layout order.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub thruster: Vec<ThrusterSpec>,
}

impl Default for ActuatorsSpec {
    fn default() -> Self {
        Self { model: ActuatorModel::Ideal, thruster: Vec::new() }
    }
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
    /// The thruster layout of `model = "thrusters"` (`None` for `"ideal"`), each thruster
    /// checked (its error names `actuators.thruster[j].KEY`), its minimum on-time within the
    /// step `dt_s`, and able to produce every base axis (the controlled modes command all six).
    pub fn thruster_layout(&self, dt_s: f64) -> Result<Option<ThrusterLayout>, ScenarioError> {
        let inconsistent = |keys, message: &str| Err(ScenarioError::Inconsistent { keys, message: message.into() });
        match (self.model, self.thruster.is_empty()) {
            (ActuatorModel::Ideal, true) => return Ok(None),
            (ActuatorModel::Ideal, false) => return inconsistent(
                vec!["actuators.model", "actuators.thruster"],
                "`actuators.thruster` is given but `actuators.model` = \"ideal\": set it to \"thrusters\" to fly them",
            ),
            (ActuatorModel::Thrusters, true) => {
                return inconsistent(
                    vec!["actuators.thruster", "actuators.model"],
                    "`actuators.model` = \"thrusters\" needs at least one `[[actuators.thruster]]`",
                )
            }
            (ActuatorModel::Thrusters, false) => {}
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
                message: format!("{e}: the modes flown control the base in every axis"),
            },
            other => ScenarioError::Inconsistent { keys: vec!["actuators.thruster"], message: other.to_string() },
        };
        let layout = ThrusterLayout::new(&thrusters).map_err(refuse)?;
        PulseModulator::new(&layout, dt_s).map_err(refuse)?;
        check_reachable(&layout, AxisMask::ALL).map_err(refuse)?;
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
