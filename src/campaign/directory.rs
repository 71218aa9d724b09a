//! [`CampaignDir`]: the output directory of one campaign, owned by one writer at a time
//! (`docs/campaigns.md#identity-lock-and-checksums`). Opening it takes an exclusive advisory
//! lock, checks (on resume) that every table in it carries this campaign's identity and its
//! checksum, and only then changes anything; checkpoint parts are stored through it, and
//! [`CampaignDir::finish`] merges them into `runs.parquet` in run order and writes
//! `summary.json` and `report.html`.

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

use super::part::{write_table, VerifiedRows};
use super::report::{report_html, Collected};
use super::stats::{clopper_pearson, MetricStats};
use super::{encode_part, Campaign, CampaignError, RunRow, RunStatus, Value};
use crate::table::Column;

/// The results table in the output directory.
pub const RUNS_FILE: &str = "runs.parquet";
/// The summary in the output directory.
pub const SUMMARY_FILE: &str = "summary.json";
/// The report in the output directory.
pub const REPORT_FILE: &str = "report.html";
/// The checkpoint directory in the output directory.
pub const PARTS_DIR: &str = ".runs.parts";
/// The lock file in the output directory (holds `pid N` of its writer).
pub const LOCK_FILE: &str = ".cfsr-campaign.lock";

/// What a campaign wrote.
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

/// The runs already written, as disjoint ranges `start -> end` (exclusive): memory grows
/// with the gaps between written runs, not with the campaign's run count.
#[derive(Clone, Default)]
pub(super) struct WrittenRuns(BTreeMap<u64, u64>);

impl WrittenRuns {
    /// Whether run `i` is written.
    pub(super) fn has(&self, i: u64) -> bool {
        self.0.range(..=i).next_back().is_some_and(|(_, end)| i < *end)
    }

    /// Marks run `i`.
    fn mark(&mut self, i: u64) {
        if self.has(i) {
            return;
        }
        let end = i.saturating_add(1);
        let before = self.0.range(..i).next_back().filter(|(_, e)| **e == i).map(|(s, _)| *s);
        let after = self.0.remove(&end);
        let start = before.unwrap_or(i);
        self.0.insert(start, after.unwrap_or(end));
    }

    /// How many runs below `runs` are written.
    fn count_below(&self, runs: u64) -> u64 {
        self.0.iter().map(|(s, e)| (*e).min(runs).saturating_sub(*s)).sum()
    }
}

/// Takes the exclusive lock of `dir`: refused at once when another process (or another
/// handle in this one) holds it. A lock file left by a killed writer holds no lock (the
/// operating system releases it with the process) and is taken over.
fn lock(dir: &Path) -> Result<File, CampaignError> {
    let path = dir.join(LOCK_FILE);
    let mut file =
        OpenOptions::new().read(true).write(true).create(true).truncate(false).open(&path).map_err(io(&path))?;
    match file.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            let mut holder = String::new();
            let _ = file.read_to_string(&mut holder);
            return Err(CampaignError::Locked { dir: dir.to_owned(), holder: holder.trim().to_owned() });
        }
        Err(std::fs::TryLockError::Error(e)) => return Err(io(&path)(e)),
    }
    file.set_len(0).map_err(io(&path))?;
    file.rewind().map_err(io(&path))?;
    write!(file, "pid {}", std::process::id()).map_err(io(&path))?;
    file.flush().map_err(io(&path))?;
    Ok(file)
}

/// Fails if a file the campaign reads is one the directory's writer replaces or removes
/// (`runs.parquet`, `summary.json`, `report.html`, the lock, a checkpoint part).
fn check_inputs(campaign: &Campaign, dir: &Path, parts_dir: &Path) -> Result<(), CampaignError> {
    let managed = [RUNS_FILE, SUMMARY_FILE, REPORT_FILE, LOCK_FILE].map(|f| dir.join(f));
    let canonical_parts = parts_dir.canonicalize().ok();
    for input in campaign.inputs() {
        let Ok(canonical) = input.canonicalize() else { continue };
        let clash =
            managed.iter().find(|m| m.canonicalize().is_ok_and(|c| c == canonical)).cloned().or_else(|| {
                canonical_parts.as_ref().filter(|p| canonical.starts_with(p)).map(|_| parts_dir.to_owned())
            });
        if let Some(output) = clash {
            return Err(CampaignError::InputIsOutput { input, output });
        }
    }
    Ok(())
}

/// The output directory of one campaign, locked while this value lives.
pub struct CampaignDir {
    /// The directory.
    dir: PathBuf,
    /// Its checkpoint folder.
    parts_dir: PathBuf,
    /// Its results table.
    runs_path: PathBuf,
    /// The campaign's columns.
    columns: Vec<Column>,
    /// The campaign's identity.
    identity: String,
    /// Runs already in `runs.parquet` or a part.
    written: WrittenRuns,
    /// Number of the next part.
    seq: usize,
    /// The held lock (released when dropped).
    _lock: File,
}

impl CampaignDir {
    /// Opens `dir` (created if missing) for `campaign`. With `resume`, every table there
    /// must carry the campaign's identity and match its checksum (else nothing is changed
    /// and the error names the file); their runs count as written. Without, the tables of an
    /// earlier campaign there are removed.
    pub fn open(campaign: &Campaign, dir: &Path, resume: bool) -> Result<CampaignDir, CampaignError> {
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        let parts_dir = dir.join(PARTS_DIR);
        check_inputs(campaign, dir, &parts_dir)?;
        let lock = lock(dir)?;
        let runs_path = dir.join(RUNS_FILE);
        let columns = campaign.columns();
        let identity = campaign.identity().to_owned();
        let existing = parts(&parts_dir)?;
        let mut written = WrittenRuns::default();
        if resume {
            let summary_path = dir.join(SUMMARY_FILE);
            if let Ok(text) = std::fs::read_to_string(&summary_path) {
                let found = serde_json::from_str::<serde_json::Value>(&text)
                    .ok()
                    .and_then(|s| s.get("identity").and_then(|v| v.as_str().map(str::to_owned)));
                if found.as_deref() != Some(identity.as_str()) {
                    return Err(CampaignError::OtherCampaign { path: summary_path, found, expected: identity });
                }
            }
            let sources = runs_path
                .exists()
                .then(|| runs_path.clone())
                .into_iter()
                .chain(existing.iter().map(|(_, p)| p.clone()));
            let mut runs = Vec::new();
            for source in sources {
                runs.clear();
                for row in VerifiedRows::open(&source, &columns, &identity)? {
                    runs.push(run_of(&row?));
                }
                for i in &runs {
                    written.mark(*i);
                }
            }
        } else {
            // A fresh campaign replaces what the directory held: no row of an earlier
            // campaign (or of an earlier version of this file) is merged into its table.
            for (_, p) in &existing {
                std::fs::remove_file(p).map_err(io(p))?;
            }
            if runs_path.exists() {
                std::fs::remove_file(&runs_path).map_err(io(&runs_path))?;
            }
        }
        std::fs::create_dir_all(&parts_dir).map_err(io(&parts_dir))?;
        let seq = if resume { existing.len() } else { 0 };
        Ok(CampaignDir { dir: dir.to_owned(), parts_dir, runs_path, columns, identity, written, seq, _lock: lock })
    }

    /// Whether run `i` is already written.
    pub fn is_written(&self, i: u64) -> bool {
        self.written.has(i)
    }

    /// The runs written so far (a copy the executor's workers read while parts are added).
    pub(super) fn written_runs(&self) -> WrittenRuns {
        self.written.clone()
    }

    /// How many of the campaign's `runs` are already written.
    pub fn written_count(&self, runs: u64) -> u64 {
        self.written.count_below(runs)
    }

    /// Writes `rows` (sorted by run here) as the next checkpoint part and clears them.
    pub fn write_part(&mut self, campaign: &Campaign, rows: &mut Vec<RunRow>) -> Result<(), CampaignError> {
        rows.sort_by_key(|r| r.index);
        let bytes = encode_part(campaign, rows)?;
        self.add_part(&bytes)?;
        rows.clear();
        Ok(())
    }

    /// Stores the bytes of a part made by [`encode_part`] (a Dask task's result) as the next
    /// checkpoint part, then reads it back through the checks: a part of another campaign or
    /// with changed rows is refused, named and removed. Returns its number of rows.
    pub fn add_part(&mut self, bytes: &[u8]) -> Result<u64, CampaignError> {
        let staged = self.parts_dir.join(format!(".incoming-{:08}.parquet", self.seq));
        crate::output_file::write_file(&staged, bytes).map_err(crate::table::TableError::from)?;
        let mut runs = Vec::new();
        let checked = VerifiedRows::open(&staged, &self.columns, &self.identity)
            .and_then(|mut rows| rows.try_for_each(|r| r.map(|row| runs.push(run_of(&row)))));
        let first = runs.iter().copied().min();
        let renamed = checked.and_then(|()| {
            let path = self.parts_dir.join(format!("part-{:020}-{:08}.parquet", first.unwrap_or(0), self.seq));
            std::fs::rename(&staged, &path).map_err(io(&path))
        });
        if let Err(e) = renamed {
            let _ = std::fs::remove_file(&staged);
            return Err(e);
        }
        self.seq += 1;
        for i in &runs {
            self.written.mark(*i);
        }
        Ok(runs.len() as u64)
    }

    /// Merges `runs.parquet` and the parts into a new `runs.parquet` (each run once, in run
    /// order, identity and checksum in its footer; every source verified), removes the parts
    /// and writes `summary.json` and `report.html`.
    pub fn finish(self, campaign: &Campaign, interrupted: bool) -> Result<Outcome, CampaignError> {
        let mut data = Collected::new(campaign);
        let rows = merged_rows(&self.runs_path, &self.parts_dir, &self.columns, &self.identity)?;
        let rows = write_table(&self.runs_path, &self.columns, &self.identity, rows, |row| data.add(row))?;
        for (_, p) in parts(&self.parts_dir)? {
            std::fs::remove_file(&p).map_err(io(&p))?;
        }
        let _ = std::fs::remove_dir(&self.parts_dir);
        let successes = data.success.iter().filter(|s| **s).count() as u64;
        let summary = summary_json(campaign, &data, interrupted);
        let summary_path = self.dir.join(SUMMARY_FILE);
        let text = serde_json::to_string_pretty(&summary).unwrap_or_default();
        crate::output_file::write_file(&summary_path, text.as_bytes()).map_err(crate::table::TableError::from)?;
        let report_path = self.dir.join(REPORT_FILE);
        let html = report_html(campaign, &summary, &data);
        crate::output_file::write_file(&report_path, html.as_bytes()).map_err(crate::table::TableError::from)?;
        Ok(Outcome { rows, successes, interrupted, runs_path: self.runs_path, summary_path, report_path })
    }
}

/// A verified source of the merge and its next row.
type Head = (VerifiedRows, Option<Vec<Value>>);

/// The rows of `runs.parquet` and the parts in run order, each run once. Parts open only
/// once the merge reaches their first run and close when read: memory holds the parts that
/// overlap the current run, not all of them.
fn merged_rows(
    runs_path: &Path,
    parts_dir: &Path,
    columns: &[Column],
    identity: &str,
) -> Result<impl Iterator<Item = Result<Vec<Value>, CampaignError>>, CampaignError> {
    let mut pending: std::collections::VecDeque<(u64, PathBuf)> = parts(parts_dir)?.into();
    let mut sources: Vec<Head> = Vec::new();
    let open = |path: &Path| -> Result<Head, CampaignError> {
        let mut rows = VerifiedRows::open(path, columns, identity)?;
        let first = rows.next().transpose()?;
        Ok((rows, first))
    };
    if runs_path.exists() {
        sources.push(open(runs_path)?);
    }
    let (columns, identity) = (columns.to_vec(), identity.to_owned());
    let mut last: Option<u64> = None;
    let mut failed = false;
    Ok(std::iter::from_fn(move || loop {
        if failed {
            return None;
        }
        let mut step = || -> Result<Option<Option<Vec<Value>>>, CampaignError> {
            sources.retain(|(_, head)| head.is_some());
            while let Some((first, _)) = pending.front() {
                let head_min = sources.iter().filter_map(|(_, head)| head.as_deref().map(run_of)).min();
                if head_min.is_some_and(|m| m < *first) {
                    break;
                }
                let Some((_, path)) = pending.pop_front() else { break };
                let mut rows = VerifiedRows::open(&path, &columns, &identity)?;
                let first = rows.next().transpose()?;
                sources.push((rows, first));
            }
            let best =
                sources.iter().enumerate().filter_map(|(k, (_, head))| head.as_ref().map(|r| (run_of(r), k))).min();
            let Some((run, k)) = best else { return Ok(None) };
            let (rows, head) = &mut sources[k];
            let row = std::mem::replace(head, rows.next().transpose()?);
            if last == Some(run) {
                return Ok(Some(None));
            }
            last = Some(run);
            Ok(Some(row))
        };
        match step() {
            Ok(None) => return None,
            Ok(Some(None)) => continue,
            Ok(Some(Some(row))) => return Some(Ok(row)),
            Err(e) => {
                failed = true;
                return Some(Err(e));
            }
        }
    }))
}

/// The campaign summary: identity, runs, statuses, the success rate with its 95 %
/// Clopper–Pearson interval, and the statistics of every numeric metric.
pub fn summary_json(campaign: &Campaign, data: &Collected, interrupted: bool) -> serde_json::Value {
    let n = data.success.len() as u64;
    let successes = data.success.iter().filter(|s| **s).count() as u64;
    let (low, high) = clopper_pearson(successes, n, 0.05);
    let count = |s: RunStatus| data.status.iter().filter(|x| **x == s).count();
    let mut metrics = serde_json::Map::new();
    for (name, values) in campaign.metrics().iter().zip(&data.metrics) {
        metrics.insert(name.clone(), serde_json::to_value(MetricStats::of(values)).unwrap_or_default());
    }
    let mut texts = serde_json::Map::new();
    for (name, counts) in campaign.text_metrics().iter().zip(&data.texts) {
        texts.insert(name.clone(), serde_json::to_value(counts).unwrap_or_default());
    }
    serde_json::json!({
        "name": campaign.name(),
        "identity": campaign.identity(),
        "cfsr_version": env!("CARGO_PKG_VERSION"),
        "planned_runs": campaign.runs(),
        "runs": n,
        "interrupted": interrupted,
        "successes": successes,
        "success_rate": if n == 0 { f64::NAN } else { successes as f64 / n as f64 },
        "success_rate_ci95": [low, high],
        "ok": count(RunStatus::Ok),
        "failed": count(RunStatus::Failed),
        "diverged": count(RunStatus::Diverged),
        "conditions": campaign.success_conditions().iter().map(|c| if c.is_text() {
            serde_json::json!({ "metric": c.metric, "one_of": c.one_of })
        } else {
            serde_json::json!({ "metric": c.metric, "min": c.min, "max": c.max })
        }).collect::<Vec<_>>(),
        "metrics": metrics,
        "text_metrics": texts,
    })
}
