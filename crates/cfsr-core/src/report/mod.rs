//! Reporting views in the paper's notation (PHYSICS.md §8.6). Derived from the primary
//! equations, never used for integration.

mod paper_model;

pub use paper_model::{paper_model, PaperModel};
