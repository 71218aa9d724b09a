//! The servicer's propellant: the rocket equation of the base force impulse at the
//! thrusters' specific impulse (docs/missions.md).

use crate::core::Model;

/// Standard gravity for the rocket equation (m/s²).
const G0: f64 = 9.80665;

/// Mass of `model` (kg): the servicer's, for which a run's Δv and propellant are computed.
pub(super) fn total_mass_kg(model: &Model) -> f64 {
    model.bodies().iter().map(|b| b.mass()).sum()
}

/// Propellant (kg) for the base force impulse `impulse_ns` (N s) of a servicer of `mass_kg`
/// (kg) at specific impulse `isp` (s): `m (1 − exp(−Δv / (Isp g0)))` with `Δv = impulse / m`.
pub(super) fn propellant_kg(mass_kg: f64, isp: f64, impulse_ns: f64) -> f64 {
    let delta_v = impulse_ns / mass_kg;
    mass_kg * (1.0 - (-delta_v / (isp * G0)).exp())
}
