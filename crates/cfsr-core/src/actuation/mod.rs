//! The actuation stage (docs/actuators.md): what stands between the commanded base wrench and
//! the dynamics. It owns the actuator limits, the one saturation ([`clamp_norm`]) and the one
//! propellant formula ([`propellant_kg`], one [`G0_MPS2`]).
//!
//! * [`thruster`]: a thruster and a layout of them, with their effectiveness matrix;
//! * [`allocation`]: the bounded allocation of a base wrench to thrusts `0 ≤ u ≤ max_thrust`;
//! * reaction wheels ([`ReactionWheel`], [`add_reaction_wheels`]): rotors on joints of the
//!   base, with their torque and speed limits and friction ([`WheelSet::apply`]);
//! * [`pulse`]: pulse-width modulation of the thrusts over a control period, with the impulse
//!   below the minimum on-time carried to the next period, and [`rk4_pulsed_period`] integrates
//!   a period with each firing over its on-time.

pub mod allocation;
mod propellant;
pub mod pulse;
mod pulsed_step;
mod saturation;
pub mod thruster;
mod wheel;

pub use allocation::{allocate, check_reachable, Allocation, AxisMask};
pub use propellant::{propellant_kg, rocket_equation_propellant_kg, G0_MPS2};
pub use pulse::{PulseModulator, PulseTrain};
pub use pulsed_step::rk4_pulsed_period;
pub use saturation::clamp_norm;
pub use thruster::{Thruster, ThrusterLayout};
pub use wheel::{add_reaction_wheels, ReactionWheel, WheelAllocation, WheelSet, MAX_WHEELS, ROTOR_MASS_FRACTION};

/// Largest number of thrusters of a [`ThrusterLayout`].
pub const MAX_THRUSTERS: usize = 24;
