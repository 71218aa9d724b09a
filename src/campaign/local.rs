//! The local executor (`docs/campaigns.md#local-executor`): runs a campaign on this
//! machine's cores and writes `DIR/runs.parquet` (rows in run order), `DIR/summary.json` and
//! `DIR/report.html`. Finished rows are checkpointed every [`PART_SECONDS`] s or
//! [`MIN_PART_ROWS`] rows into complete Parquet parts under `DIR/.runs.parts/`, so a killed
//! campaign loses only its last seconds; `resume` skips every run found in `runs.parquet` or
//! a part. The final table is a merge of the parts (memory bounded by one row per part).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use super::report::{report_html, Collected};
use super::stats::{clopper_pearson, MetricStats};
use super::{Campaign, CampaignError, RunRow, RunStatus, Value};
use crate::table::{read_parquet, Column, Format, TableFile};

/// Seconds between checkpoints of finished rows.
pub const PART_SECONDS: u64 = 20;
/// Fewest rows per checkpoint part (more for long campaigns: `runs / 256`).
pub const MIN_PART_ROWS: usize = 256;
/// The results table in the output directory.
pub const RUNS_FILE: &str = "runs.parquet";
/// The summary in the output directory.
pub const SUMMARY_FILE: &str = "summary.json";
/// The report in the output directory.
pub const REPORT_FILE: &str = "report.html";
/// The checkpoint directory in the output directory.
pub const PARTS_DIR: &str = ".runs.parts";

/// Options of a local campaign.
#[derive(Clone, Debug)]
pub struct LocalOptions {
    /// Output directory (created if missing).
    pub out_dir: PathBuf,
    /// Worker threads (at least 1).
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

/// What a local campaign wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Rows in `runs.parquet` (all executions together).
    pub rows: u64,
    /// Of those, successes.
    pub successes: u64,
    /// Whether it stopped early on request (the files hold the runs done).
    pub interrupted: bool,
    /// The results table.
    pub runs_path: PathBuf,
    /// The summary.
    pub summary_path: PathBuf,
    /// The report.
    pub report_path: PathBuf,
}

/// An I/O error on `path`.
fn io(path: &Path) -> impl Fn(std::io::Error) -> CampaignError + '_ {
    move |source| CampaignError::Io { path: path.to_owned(), source }
}

/// The checkpoint parts in `dir` with their first run, in run order (the name
/// `part-FIRST-SEQ.parquet` carries the first run).
fn parts(dir: &Path) -> Result<Vec<(u64, PathBuf)>, CampaignError> {
    let mut v = Vec::new();
    match std::fs::read_dir(dir) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(v),
        Err(e) => return Err(io(dir)(e)),
        Ok(entries) => {
            for e in entries {
                let p = e.map_err(io(dir))?.path();
                let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
                let first = name.strip_prefix("part-").and_then(|n| n.split('-').next()?.parse::<u64>().ok());
                if let (Some(first), true) = (first, name.ends_with(".parquet")) {
                    v.push((first, p));
                }
            }
        }
    }
    v.sort();
    Ok(v)
}

/// The run index of a table row (its first column).
fn run_of(row: &[Value]) -> u64 {
    match row.first() {
        Some(Value::U64(i)) => *i,
        _ => u64::MAX,
    }
}

/// Opens a results table, checking it has `columns`.
fn open(path: &Path, columns: &[Column]) -> Result<crate::table::ParquetRows, CampaignError> {
    let rows = read_parquet(path)?;
    if rows.columns() != columns {
        return Err(CampaignError::ForeignTable { path: path.to_owned() });
    }
    Ok(rows)
}

/// Writes `rows` (sorted by run) as the complete part number `seq` in `dir`.
fn write_part(dir: &Path, seq: usize, columns: &[Column], rows: &mut Vec<RunRow>) -> Result<(), CampaignError> {
    rows.sort_by_key(|r| r.index);
    let first = rows.first().map_or(0, |r| r.index);
    let path = dir.join(format!("part-{first:020}-{seq:08}.parquet"));
    let mut file = TableFile::create(&path, Format::Parquet, columns)?;
    for r in rows.iter() {
        file.push_row(&r.values)?;
    }
    file.finish()?;
    rows.clear();
    Ok(())
}

/// A bit per run: written already.
struct Done(Vec<u64>);

impl Done {
    /// Whether run `i` is marked.
    fn has(&self, i: u64) -> bool {
        self.0.get((i / 64) as usize).is_some_and(|w| w >> (i % 64) & 1 == 1)
    }
    /// Marks run `i`; false if it already was.
    fn mark(&mut self, i: u64) -> bool {
        let Some(w) = self.0.get_mut((i / 64) as usize) else { return false };
        let was = *w >> (i % 64) & 1 == 1;
        *w |= 1 << (i % 64);
        !was
    }
}

/// Runs `campaign` with `options`, calling `progress` after each finished run and stopping
/// (with finished files) as soon as `stop` returns true.
pub fn run_local(
    campaign: &Campaign,
    options: &LocalOptions,
    stop: &(dyn Fn() -> bool + Sync),
    progress: &mut dyn FnMut(&Progress),
) -> Result<Outcome, CampaignError> {
    let dir = &options.out_dir;
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let parts_dir = dir.join(PARTS_DIR);
    let runs_path = dir.join(RUNS_FILE);
    let columns = campaign.columns();
    let mut done = Done(vec![0; campaign.runs().div_ceil(64) as usize]);
    let mut existing = parts(&parts_dir)?;
    let mut sources = Vec::new();
    if options.resume {
        if runs_path.exists() {
            sources.push(runs_path.clone());
        }
        sources.extend(existing.iter().map(|(_, p)| p.clone()));
    } else {
        // A fresh campaign replaces what the directory held: no row of an earlier campaign
        // (or of an earlier version of this file) is merged into its table.
        for (_, p) in existing.drain(..) {
            std::fs::remove_file(&p).map_err(io(&p))?;
        }
        if runs_path.exists() {
            std::fs::remove_file(&runs_path).map_err(io(&runs_path))?;
        }
    }
    for s in &sources {
        for row in open(s, &columns)? {
            done.mark(run_of(&row?));
        }
    }
    let skipped = (0..campaign.runs()).filter(|i| done.has(*i)).count() as u64;
    std::fs::create_dir_all(&parts_dir).map_err(io(&parts_dir))?;
    let mut seq = existing.len();
    let part_rows = MIN_PART_ROWS.max((campaign.runs() / 256) as usize);
    let mut state = Progress { done: 0, failures: 0, todo: campaign.runs() - skipped, skipped };
    let cursor = AtomicU64::new(0);
    let workers = options.workers.max(1);
    let (tx, rx) = mpsc::sync_channel::<RunRow>(workers * 4);
    let done_ref = &done;
    let written = std::thread::scope(|scope| -> Result<(), CampaignError> {
        for _ in 0..workers {
            let tx = tx.clone();
            let cursor = &cursor;
            scope.spawn(move || loop {
                if stop() {
                    break;
                }
                let i = cursor.fetch_add(1, Ordering::Relaxed);
                if i >= campaign.runs() {
                    break;
                }
                if done_ref.has(i) {
                    continue;
                }
                if tx.send(campaign.run_one(i)).is_err() {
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
                result = write_part(&parts_dir, seq, &columns, &mut buffer);
                seq += 1;
                flushed = Instant::now();
            }
            progress(&state);
        }
        if result.is_ok() && !buffer.is_empty() {
            result = write_part(&parts_dir, seq, &columns, &mut buffer);
        }
        result
    });
    written?;
    let interrupted = stop();
    let (rows, data) = merge(campaign, &runs_path, &parts_dir, &columns)?;
    for (_, p) in parts(&parts_dir)? {
        std::fs::remove_file(&p).map_err(io(&p))?;
    }
    let _ = std::fs::remove_dir(&parts_dir);
    let successes = data.success.iter().filter(|s| **s).count() as u64;
    let summary = summary_json(campaign, &data, interrupted);
    let summary_path = dir.join(super::local::SUMMARY_FILE);
    let text = serde_json::to_string_pretty(&summary).unwrap_or_default();
    crate::output_file::write_file(&summary_path, text.as_bytes()).map_err(crate::table::TableError::from)?;
    let report_path = dir.join(REPORT_FILE);
    let html = report_html(campaign, &summary, &data);
    crate::output_file::write_file(&report_path, html.as_bytes()).map_err(crate::table::TableError::from)?;
    Ok(Outcome { rows, successes, interrupted, runs_path, summary_path, report_path })
}

/// Merges `runs.parquet` and the parts into a new `runs.parquet` in run order (each run
/// once), collecting what the summary and report need.
fn merge(
    campaign: &Campaign,
    runs_path: &Path,
    parts_dir: &Path,
    columns: &[Column],
) -> Result<(u64, Collected), CampaignError> {
    // Parts open only once the merge reaches their first run and close when read: memory
    // holds the parts that overlap the current run, not all of them.
    let mut pending: std::collections::VecDeque<(u64, PathBuf)> = parts(parts_dir)?.into();
    let mut sources = Vec::new();
    if runs_path.exists() {
        let mut rows = open(runs_path, columns)?;
        let first = rows.next().transpose()?;
        sources.push((rows, first));
    }
    let mut out = TableFile::create(runs_path, Format::Parquet, columns)?;
    let mut data = Collected::new(campaign);
    let mut last: Option<u64> = None;
    let mut n = 0;
    loop {
        sources.retain(|(_, head)| head.is_some());
        let head_min = |sources: &[(crate::table::ParquetRows, Option<Vec<Value>>)]| {
            sources.iter().filter_map(|(_, head)| head.as_deref().map(run_of)).min()
        };
        while let Some((first, _)) = pending.front() {
            if head_min(&sources).is_some_and(|m| m < *first) {
                break;
            }
            let Some((_, path)) = pending.pop_front() else { break };
            let mut rows = open(&path, columns)?;
            let first = rows.next().transpose()?;
            sources.push((rows, first));
        }
        let best = sources.iter().enumerate().filter_map(|(k, (_, head))| head.as_ref().map(|r| (run_of(r), k))).min();
        let Some((run, k)) = best else { break };
        let (rows, head) = &mut sources[k];
        let row = std::mem::replace(head, rows.next().transpose()?);
        let Some(row) = row else { continue };
        if last == Some(run) {
            continue;
        }
        last = Some(run);
        out.push_row(&row)?;
        data.add(&row);
        n += 1;
    }
    drop(sources);
    out.finish()?;
    Ok((n, data))
}

/// The campaign summary: runs, statuses, the success rate with its 95 % Clopper–Pearson
/// interval, and the statistics of every metric.
pub fn summary_json(campaign: &Campaign, data: &Collected, interrupted: bool) -> serde_json::Value {
    let n = data.success.len() as u64;
    let successes = data.success.iter().filter(|s| **s).count() as u64;
    let (low, high) = clopper_pearson(successes, n, 0.05);
    let count = |s: RunStatus| data.status.iter().filter(|x| **x == s).count();
    let mut metrics = serde_json::Map::new();
    for (name, values) in campaign.metrics().iter().zip(&data.metrics) {
        metrics.insert(name.clone(), serde_json::to_value(MetricStats::of(values)).unwrap_or_default());
    }
    serde_json::json!({
        "name": campaign.name(),
        "planned_runs": campaign.runs(),
        "runs": n,
        "interrupted": interrupted,
        "successes": successes,
        "success_rate": if n == 0 { f64::NAN } else { successes as f64 / n as f64 },
        "success_rate_ci95": [low, high],
        "ok": count(RunStatus::Ok),
        "failed": count(RunStatus::Failed),
        "diverged": count(RunStatus::Diverged),
        "conditions": campaign.success_conditions().iter().map(|c| serde_json::json!({
            "metric": c.metric, "min": c.min, "max": c.max,
        })).collect::<Vec<_>>(),
        "metrics": metrics,
    })
}
