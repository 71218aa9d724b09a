//! # cfsr
//!
//! The std facade of the controlled-floating space robot library: URDF loading and export,
//! the `cfsr` command-line tool, and re-exports of the allocation-free [`cfsr_core`].

pub use cfsr_core as core;

#[cfg(feature = "campaign")]
pub mod campaign;
#[cfg(feature = "cli")]
pub mod cli;
pub mod eval;
pub mod input;
pub mod inspect;
pub mod mcap_log;
pub mod mesh;
pub mod mission;
pub mod output_file;
pub mod plot;
#[cfg(feature = "viz")]
pub mod render;
pub mod sim;
#[cfg(feature = "table")]
pub mod table;
pub mod urdf;
