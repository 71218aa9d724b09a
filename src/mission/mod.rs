//! Missions (docs/model.md#operation-modes): scenario files, the runner that flies them in any operation
//! mode with the model-based controller of cfsr-core, and the per-run metrics.

mod capture;
mod error;
mod figures;
mod flight;
mod grasp_stability;
mod limits;
mod metrics;
mod output;
mod propellant;
mod record;
mod runner;
mod scenario;
mod stepper;

pub use capture::CaptureSummary;
pub use error::{Divergence, GraspFailure, MissionError};
pub use figures::{compare_figure, run_figure};
pub use flight::RunObserver;
pub use limits::{
    check_run_size, compliant_steps, compliant_substeps, integration_steps, run_size, step_count, RunSize,
    MAX_BASE_DISTANCE_M, MAX_BASE_RATE_RADPS, MAX_BASE_SPEED_MPS, MAX_JOINT_RATE, MAX_LOG_BYTES, MAX_STEPS,
};
pub use metrics::{Metrics, Series, Summary};
pub use output::{compare_modes, run_logged, summary_table, target_size_m};
pub use record::{RecordedStep, Recorder, RunRecord};
pub use runner::Mission;
pub use scenario::*;
pub use stepper::{ControlHook, MissionRun, StepSample};
