//! Capture physics (docs/capture.md) against independent references: the torque-free Euler
//! closed form and the linearised gravity-gradient libration for the free target; momentum
//! conservation, dissipation and the momentum-conserving rigidification of the grasp; the
//! rigid stack against a model loaded from a URDF of servicer + target.

mod common;
mod free_target;
mod grasp;
mod limits;
mod loads;
mod mission;
mod stack_urdf;
