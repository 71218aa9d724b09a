//! # cfsr-wasm
//!
//! WebAssembly bindings (wasm-bindgen) of cfsr, for the browser page in `web/` and for Node.
//! Thin wrappers only: every quantity is computed by `cfsr-core`, URDF loading by
//! `cfsr::urdf` and the simulation by `cfsr::sim`; this crate converts arguments, picks the
//! used block of the core's fixed-size results and turns errors into thrown JavaScript
//! `Error`s carrying the core's one-line message.
//!
//! The calls and their names mirror the Python package (`crates/cfsr-py`): [`Robot`],
//! [`Orbit`], [`Environment`], [`Simulator`] and its [`Recording`]; [`Mission`] flies a
//! scenario live in any operation mode (the facade's `cfsr::mission::MissionRun`). Layout everywhere is the
//! public one of the README (docs/model.md#state-layout): `q = [p (m), quaternion x y z w (base →
//! reference), joints]`, `v = [base linear (m/s), angular (rad/s) velocity in base axes, joint
//! rates]`, `tau = [base force (N), moment about the base origin (N m) in base axes, joint
//! efforts]`. Vectors cross as `Float64Array` (a plain `Array` of numbers is accepted as an
//! argument); matrices as flat `Float64Array`s in row-major order.

mod drawing;
mod mesh;
mod mission;
mod orbit;
mod robot;
mod sim;
mod workspace;

pub use mesh::{mesh_triangles, urdf_mesh_visuals};
pub use mission::Mission;
pub use orbit::{Environment, Orbit};
pub use robot::Robot;
pub use sim::{Recording, Simulator};
pub use workspace::DynamicsWorkspace;
