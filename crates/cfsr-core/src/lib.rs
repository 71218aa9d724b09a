//! # cfsr-core
//!
//! Floating-base kinematics and dynamics of controlled-floating space robots — a spacecraft
//! base carrying a tree of arms — following docs/model.md (the model of
//! Seddaoui, Saaj & Nair 2021, Front. Robot. AI 8:725333, corrected as in docs/paper-differences.md).
//!
//! * `#![no_std]`, no `alloc`, no `unsafe`, no panics on bad input: every fallible call returns
//!   [`Result`] with a precise [`Error`]. Builds for `thumbv7em-none-eabihf`.
//! * Capacity is fixed at compile time: [`MAX_JOINTS`] joints (so [`MAX_BODIES`] bodies,
//!   [`MAX_NV`] velocities) and [`MAX_FRAMES`] frames.
//! * A [`Model`] describes the robot; a [`Data`] holds every intermediate and result of an
//!   evaluation, as in Pinocchio. Algorithms are free functions, one per module.
//! * Public layout (docs/model.md#state-layout, Pinocchio's free-flyer): see [`config`]. Quantities are
//!   SI. "Reference frame" is the frame `q` is given in (the target LVLH frame once an orbit is
//!   set, an inertial frame otherwise).
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

#[cfg(feature = "std")]
extern crate std;

pub mod actuation;
pub mod config;
pub mod control;
mod data;
pub mod dynamics;
mod error;
pub mod integrate;
pub mod kinematics;
mod math;
pub mod model;
mod name;
pub mod orbit;
pub mod parse;
pub mod report;
pub mod robots;
pub mod spatial;
pub mod target;

pub use data::{Data, Matrix6xNv, MatrixNv, VectorNv};
pub use error::{Error, InertiaDefect, Result};
pub use model::{Body, Frame, Joint, JointKind, JointLimits, Model};
pub use name::{Name, NameTooLong, NAME_CAPACITY};

/// Maximum number of moving joints of a [`Model`].
pub const MAX_JOINTS: usize = 32;
/// Maximum number of bodies (base included).
pub const MAX_BODIES: usize = MAX_JOINTS + 1;
/// Maximum velocity dimension `nv`.
pub const MAX_NV: usize = MAX_JOINTS + 6;
/// Maximum configuration dimension `nq`.
pub const MAX_NQ: usize = 2 * MAX_JOINTS + 7;
/// Maximum number of frames (body frames included).
pub const MAX_FRAMES: usize = 96;
/// Largest accepted deviation from 1 of the norm of a unit quaternion (the base attitude in
/// `q`) or of a continuous joint's `(cos θ, sin θ)` pair; within it the value is normalised
/// before use, beyond it the call fails.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;
