//! The local executor (`docs/campaigns.md#local-executor`): runs a campaign on this
//! machine's cores into its [`CampaignDir`]: `DIR/runs.parquet` (rows in run order),
//! `DIR/summary.json` and `DIR/report.html`. Finished rows are checkpointed every
//! [`PART_SECONDS`] s or [`MIN_PART_ROWS`] rows into complete parts under `DIR/.runs.parts/`,
//! so a killed campaign loses only its last seconds; `resume` skips every run found in
//! `runs.parquet` or a part of the same campaign.

use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

pub use super::directory::{Outcome, PARTS_DIR, REPORT_FILE, RUNS_FILE, SUMMARY_FILE};
use super::{Campaign, CampaignDir, CampaignError, RunRow, RunStatus};

/// Seconds between checkpoints of finished rows.
pub const PART_SECONDS: u64 = 20;
/// Fewest rows per checkpoint part (more for long campaigns: `runs / 256`, at most
/// [`MAX_PART_ROWS`]).
pub const MIN_PART_ROWS: usize = 256;
/// Most rows per checkpoint part.
pub const MAX_PART_ROWS: usize = 65_536;
/// Most worker threads of one executor.
pub const MAX_WORKERS: usize = 4096;

/// Options of a local campaign.
#[derive(Clone, Debug)]
pub struct LocalOptions {
    /// Output directory (created if missing).
    pub out_dir: PathBuf,
    /// Worker threads (1 to [`MAX_WORKERS`]).
    pub workers: usize,
    /// Keep the runs already written and skip them.
    pub resume: bool,
}

/// Where a campaign stands, reported after every finished run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Progress {
    /// Runs finished in this execution.
    pub done: u64,
    /// Of those, runs that failed or diverged.
    pub failures: u64,
    /// Runs to do in this execution (the campaign's runs less the skipped ones).
    pub todo: u64,
    /// Runs skipped because they were already written (`resume`).
    pub skipped: u64,
}

/// Runs `campaign` with `options`, calling `progress` after each finished run and stopping
/// (with finished files) as soon as `stop` returns true: a run in flight stops at its next
/// step and is not written.
pub fn run_local(
    campaign: &Campaign,
    options: &LocalOptions,
    stop: &(dyn Fn() -> bool + Sync),
    progress: &mut dyn FnMut(&Progress),
) -> Result<Outcome, CampaignError> {
    if !(1..=MAX_WORKERS).contains(&options.workers) {
        return Err(CampaignError::BadValue {
            key: "--workers".into(),
            value: options.workers.to_string(),
            expected: format!("a whole number in [1, {MAX_WORKERS}]"),
        });
    }
    let mut dir = CampaignDir::open(campaign, &options.out_dir, options.resume)?;
    let skipped = dir.written_count(campaign.runs());
    let part_rows = MIN_PART_ROWS.max((campaign.runs() / 256).min(MAX_PART_ROWS as u64) as usize);
    let mut state = Progress { done: 0, failures: 0, todo: campaign.runs() - skipped, skipped };
    let cursor = AtomicU64::new(0);
    let workers = options.workers;
    let (tx, rx) = mpsc::sync_channel::<RunRow>(workers * 4);
    let skip = dir.written_runs();
    let written = std::thread::scope(|scope| -> Result<(), CampaignError> {
        for _ in 0..workers {
            let tx = tx.clone();
            let (cursor, skip) = (&cursor, &skip);
            scope.spawn(move || loop {
                if stop() {
                    break;
                }
                let i = cursor.fetch_add(1, Ordering::Relaxed);
                if i >= campaign.runs() {
                    break;
                }
                if skip.has(i) {
                    continue;
                }
                let Some(row) = campaign.run_one(i, stop) else { break };
                if tx.send(row).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        let mut buffer = Vec::new();
        let mut flushed = Instant::now();
        let mut result = Ok(());
        for row in rx {
            state.done += 1;
            state.failures += u64::from(row.status != RunStatus::Ok);
            buffer.push(row);
            if result.is_ok() && (buffer.len() >= part_rows || flushed.elapsed() >= Duration::from_secs(PART_SECONDS)) {
                result = dir.write_part(campaign, &mut buffer);
                flushed = Instant::now();
            }
            progress(&state);
        }
        if result.is_ok() && !buffer.is_empty() {
            result = dir.write_part(campaign, &mut buffer);
        }
        result
    });
    written?;
    let interrupted = stop();
    dir.finish(campaign, interrupted)
}
