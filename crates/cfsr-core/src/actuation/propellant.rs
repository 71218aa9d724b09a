//! The one propellant formula (docs/actuators.md#propellant): a thruster of specific impulse
//! `Isp` burns `F t / (Isp g0)` for an impulse `F t`.

/// Standard gravity (m/s²), the `g0` of every specific impulse.
pub const G0_MPS2: f64 = 9.80665;

/// Propellant (kg) burnt for the impulse `impulse_ns` (N s) at specific impulse `isp_s` (s):
/// `impulse / (Isp g0)`. Exact whatever the vehicle's mass: the mass flow of a thrust `F` is
/// `F / (Isp g0)`.
pub fn propellant_kg(impulse_ns: f64, isp_s: f64) -> f64 {
    impulse_ns / (isp_s * G0_MPS2)
}

/// Propellant (kg) of the rocket equation for a velocity change `delta_v_mps` (m/s) of a
/// vehicle of initial mass `mass_kg` (kg) at specific impulse `isp_s` (s):
/// `m (1 − exp(−Δv / (Isp g0)))`. For the Δv `impulse / m` of a constant-mass model it is below
/// [`propellant_kg`] of that impulse by the fraction `≈ Δv / (2 Isp g0)`.
pub fn rocket_equation_propellant_kg(mass_kg: f64, isp_s: f64, delta_v_mps: f64) -> f64 {
    mass_kg * (1.0 - libm::exp(-delta_v_mps / (isp_s * G0_MPS2)))
}
