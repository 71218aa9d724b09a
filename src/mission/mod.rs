//! Missions (PHYSICS.md §10): scenario files, the runner that flies them in any operation
//! mode with the model-based controller of cfsr-core, and the per-run metrics.

mod metrics;
mod output;
mod runner;
mod scenario;
mod stepper;

pub use metrics::{Metrics, Series, Summary};
pub use output::{compare_modes, run_logged, summary_table, RunSample};
pub use runner::{Mission, StepSample};
pub use scenario::*;
pub use stepper::{ControlHook, MissionRun};
