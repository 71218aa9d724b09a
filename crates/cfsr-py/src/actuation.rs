//! Bindings of `cfsr_core::actuation` (docs/python.md#reaction-wheels): reaction wheels read
//! from dicts with the scenario's keys.

use cfsr_core::actuation::ReactionWheel;
use nalgebra::Vector3;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The keys of a wheel dict: the `[[actuators.reaction_wheel]]` keys of a scenario.
const WHEEL_KEYS: [&str; 6] = ["axis", "inertia", "max_torque", "max_speed", "viscous_friction", "coulomb_friction"];

/// A number of `wheel` (`None` if absent and `default` is given).
fn number(wheel: &Bound<'_, PyDict>, k: usize, key: &str, default: Option<f64>) -> PyResult<f64> {
    match (wheel.get_item(key)?, default) {
        (Some(x), _) => {
            x.extract::<f64>().map_err(|_| PyValueError::new_err(format!("wheels[{k}].{key} must be a number")))
        }
        (None, Some(d)) => Ok(d),
        (None, None) => Err(PyValueError::new_err(format!("wheels[{k}] needs `{key}`"))),
    }
}

/// The core wheels of `wheels` (dicts with the keys of [`WHEEL_KEYS`]; the frictions may be
/// absent), each checked by the core when added to a model.
pub fn reaction_wheels(wheels: &[Bound<'_, PyDict>]) -> PyResult<Vec<ReactionWheel>> {
    wheels
        .iter()
        .enumerate()
        .map(|(k, w)| {
            for key in w.keys() {
                let key: String = key.extract()?;
                if !WHEEL_KEYS.contains(&key.as_str()) {
                    return Err(PyValueError::new_err(format!(
                        "wheels[{k}]: unknown key `{key}` (keys: {})",
                        WHEEL_KEYS.join(", ")
                    )));
                }
            }
            let axis: [f64; 3] = w
                .get_item("axis")?
                .ok_or_else(|| PyValueError::new_err(format!("wheels[{k}] needs `axis`")))?
                .extract()
                .map_err(|_| PyValueError::new_err(format!("wheels[{k}].axis must be 3 numbers")))?;
            Ok(ReactionWheel {
                axis_b: Vector3::from(axis),
                inertia_kgm2: number(w, k, "inertia", None)?,
                max_torque_nm: number(w, k, "max_torque", None)?,
                max_speed_radps: number(w, k, "max_speed", None)?,
                viscous_friction_nms: number(w, k, "viscous_friction", Some(0.0))?,
                coulomb_friction_nm: number(w, k, "coulomb_friction", Some(0.0))?,
            })
        })
        .collect()
}
