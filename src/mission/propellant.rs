//! The servicer's mass, for the Δv of its base force impulse; the propellant of that impulse
//! is the actuation stage's one formula (`cfsr_core::actuation::propellant_kg`,
//! docs/actuators.md#propellant).

use crate::core::Model;

/// Mass of `model` (kg): the servicer's, for which a run's Δv is computed.
pub(super) fn total_mass_kg(model: &Model) -> f64 {
    model.bodies().iter().map(|b| b.mass()).sum()
}
