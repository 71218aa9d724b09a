//! `[robot.bodies.<name>]`: per-body mass-property overrides applied to the robot model
//! before a run, and the physical check of the result (`docs/campaigns.md#mass-properties`).

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use super::ScenarioError;
use crate::core::{Body, Model};

/// The name that always addresses the free-flying base (body 0), whatever the model calls it.
pub const BASE_BODY_ALIAS: &str = "base";

/// Mass properties replacing a body's; an absent key keeps the model's value.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct BodyOverride {
    /// Mass (kg).
    pub mass: Option<f64>,
    /// Centre of mass in the body frame (m).
    pub com: Option<[f64; 3]>,
    /// Inertia about the centre of mass, body axes, `[ixx, iyy, izz, ixy, ixz, iyz]` (kg m²).
    pub inertia: Option<[f64; 6]>,
}

/// Applies `overrides` (body name or [`BASE_BODY_ALIAS`] → properties) to `model`; each
/// result must be physical (mass > 0, inertia positive definite with principal moments
/// obeying the triangle inequality). Errors name the key, e.g. `robot.bodies.bus.inertia`.
pub fn apply_body_overrides<'a>(
    model: &mut Model,
    overrides: impl IntoIterator<Item = (&'a String, &'a BodyOverride)>,
) -> Result<(), ScenarioError> {
    for (name, o) in overrides {
        let key = format!("robot.bodies.{name}");
        let index = if name == BASE_BODY_ALIAS { Ok(0) } else { model.body_index(name) };
        let index = index.map_err(|_| ScenarioError::OutOfRange {
            key: key.clone(),
            value: format!("\"{}\"", crate::input::quote_text(name)),
            expected: format!(
                "a body of the robot (`{BASE_BODY_ALIAS}` or one of {})",
                model.body_names().iter().map(|n| format!("`{}`", n.as_str())).collect::<Vec<_>>().join(", ")
            ),
        })?;
        let body = model.bodies()[index];
        let mass = o.mass.unwrap_or(body.mass());
        let com = o.com.map_or(body.com(), Vector3::from);
        let inertia = o
            .inertia
            .map_or(body.inertia_com(), |[xx, yy, zz, xy, xz, yz]| Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz));
        let leaf = if o.inertia.is_some() {
            "inertia"
        } else if o.mass.is_some() {
            "mass"
        } else {
            "com"
        };
        let refuse = |e: crate::core::Error| ScenarioError::OutOfRange {
            key: format!("{key}.{leaf}"),
            value: format!("mass {mass} kg, CoM {:?} m, inertia {:?} kg m²", com.as_slice(), inertia.as_slice()),
            expected: format!("physical mass properties ({e})"),
        };
        let name = model.body_names()[index];
        let new = Body::new(&name, mass, com, inertia).map_err(refuse)?;
        model.set_body(index, new).map_err(refuse)?;
    }
    Ok(())
}
