//! Time integration of the equations of motion (PHYSICS.md §11), allocation-free.

mod rk4;
mod state_derivative;

pub use rk4::rk4_step;
pub use state_derivative::{configuration_rate, normalize_configuration};
