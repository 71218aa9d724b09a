//! Monte Carlo campaigns (feature `campaign`, `docs/campaigns.md`): a campaign file disperses
//! keys of a scenario over many runs; run *i* draws from a counter-based generator keyed by
//! (campaign seed, *i*), so it is the same whatever the executor, worker count or order.
//! [`Campaign::run_one`] flies one run into a [`RunRow`]; [`local`] runs them all on this
//! machine's cores into `runs.parquet`, `summary.json` and `report.html`.

mod directory;
mod dispersion;
mod error;
mod file;
mod identity;
pub mod local;
mod part;
mod report;
mod sampling;
pub mod stats;

use std::path::{Path, PathBuf};
use std::time::Instant;

use toml::Table;

pub use directory::{CampaignDir, Outcome, LOCK_FILE, PARTS_DIR, REPORT_FILE, RUNS_FILE, SUMMARY_FILE};
pub use dispersion::{Dispersion, Distribution, DISTRIBUTION_NAMES};
pub use error::CampaignError;
pub use file::{Condition, MAX_CAMPAIGN_BYTES, MAX_RUNS};
pub use identity::{campaign_identity, RowDigest, CHECKSUM_KEY, IDENTITY_KEY};
pub use part::encode_part;
pub use sampling::{normal_cdf, normal_quantile};

use crate::mission::{Mission, MissionError, RunObserver, Scenario, StepSample, Summary};
pub use crate::table::{Column, ColumnType, Value};

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunStatus {
    /// The run flew its whole duration.
    Ok,
    /// The run could not be prepared or flown (invalid dispersed scenario, a model error).
    Failed,
    /// The state became non-finite or left its physical envelope.
    Diverged,
}

impl RunStatus {
    /// The name written in the `status` column: `ok`, `failed`, `diverged`.
    pub fn name(self) -> &'static str {
        match self {
            RunStatus::Ok => "ok",
            RunStatus::Failed => "failed",
            RunStatus::Diverged => "diverged",
        }
    }
}

/// The fixed columns before the dispersed values, in row order.
pub const FIXED_COLUMNS: [(&str, ColumnType); 6] = [
    ("run", ColumnType::U64),
    ("seed", ColumnType::U64),
    ("status", ColumnType::Str),
    ("error", ColumnType::Str),
    ("success", ColumnType::Bool),
    ("wall_s", ColumnType::F64),
];

/// One run's results, aligned with [`Campaign::columns`].
#[derive(Clone, Debug, PartialEq)]
pub struct RunRow {
    /// One value per column.
    pub values: Vec<Value>,
    /// The run index.
    pub index: u64,
    /// How it ended.
    pub status: RunStatus,
    /// Whether every success condition held.
    pub success: bool,
}

/// A parsed and checked campaign.
#[derive(Clone, Debug)]
pub struct Campaign {
    /// Free-text name.
    name: String,
    /// Number of runs.
    runs: u64,
    /// Campaign seed.
    seed: u64,
    /// The campaign file, when read from one (for the `--materialize` commands of the report).
    file: Option<PathBuf>,
    /// The scenario file, when the campaign names one (not a built-in scenario).
    scenario_file: Option<PathBuf>,
    /// The nominal scenario as a TOML table.
    nominal: Table,
    /// The dispersions, in file order (their draw order).
    dispersions: Vec<Dispersion>,
    /// Success conditions.
    success: Vec<Condition>,
    /// The numeric summary metrics (numbers and booleans), in row order.
    metrics: Vec<String>,
    /// The text summary metrics, in row order after the numeric ones.
    text_metrics: Vec<String>,
    /// [`campaign_identity`] of the file and its resolved scenario.
    identity: String,
}

/// The fields of a summary as table values, in its serialisation order: numbers as floats,
/// booleans as 1 or 0, absent values (`null`) as NaN, text as strings.
fn summary_fields(summary: &Summary) -> Vec<(String, Value)> {
    let Ok(serde_json::Value::Object(map)) = serde_json::to_value(summary) else { return Vec::new() };
    map.into_iter()
        .filter_map(|(k, v)| {
            let value = match v {
                serde_json::Value::Number(x) => Value::F64(x.as_f64().unwrap_or(f64::NAN)),
                serde_json::Value::Bool(b) => Value::F64(f64::from(u8::from(b))),
                serde_json::Value::Null => Value::F64(f64::NAN),
                serde_json::Value::String(s) => Value::Str(s),
                _ => return None,
            };
            Some((k, value))
        })
        .collect()
}

/// Stops a run when `stop` returns true (polled before every step).
struct StopPoll<'a>(&'a dyn Fn() -> bool);

impl RunObserver for StopPoll<'_> {
    /// An error (`Stopped`) as soon as a stop is requested.
    fn step(&mut self, _k: usize, _steps: usize, _t: f64) -> Result<(), MissionError> {
        if (self.0)() {
            return Err(MissionError::Stopped { by: "a stop request".into() });
        }
        Ok(())
    }

    /// Samples are not needed.
    fn sample(&mut self, _sample: &StepSample) -> Result<(), MissionError> {
        Ok(())
    }

    /// The same stop inside a step (the compliant grasp's substeps).
    fn poll(&mut self, t: f64) -> Result<(), MissionError> {
        self.step(0, 0, t)
    }
}

/// Flies `scenario` as a campaign run: the limits of `cfsr run` (steps, log size) apply.
fn fly(scenario: &Scenario, stop: &dyn Fn() -> bool) -> Result<Summary, MissionError> {
    let mission = Mission::new(scenario)?;
    crate::mission::check_run_size(&mission.scenario, mission.model())?;
    mission.run_observed(None, None, &mut StopPoll(stop)).map(|(s, _)| s)
}

impl Campaign {
    /// Reads a campaign file; a scenario file it names is relative to its directory.
    pub fn from_file(path: &Path) -> Result<Campaign, CampaignError> {
        let text = crate::input::read_text_file(path, MAX_CAMPAIGN_BYTES)
            .map_err(|problem| CampaignError::File { path: path.to_owned(), problem })?;
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let mut c = Self::from_toml_str(&text, dir)?;
        c.file = Some(path.to_owned());
        Ok(c)
    }

    /// Parses campaign TOML text; `base_dir` resolves a relative `campaign.scenario` file.
    pub fn from_toml_str(text: &str, base_dir: &Path) -> Result<Campaign, CampaignError> {
        let f = file::parse(text)?;
        let scenario_err = |source| CampaignError::Scenario { key: "campaign.scenario".into(), source };
        let (scenario, scenario_file) = match Scenario::built_in(&f.scenario) {
            Some(built_in) => (built_in, None),
            None => {
                let path = base_dir.join(&f.scenario);
                (Scenario::from_file(&path).map_err(scenario_err)?, Some(path))
            }
        };
        let nominal = Table::try_from(&scenario).map_err(|e| CampaignError::BadValue {
            key: "campaign.scenario".into(),
            value: format!("\"{}\"", f.scenario),
            expected: format!("a scenario that serialises to TOML ({e})"),
        })?;
        let mut dispersions: Vec<Dispersion> = Vec::new();
        for raw in &f.dispersions {
            if dispersions.iter().any(|d| d.key == raw.key) {
                return Err(file::bad(
                    &format!("{}.key", raw.prefix),
                    &toml::Value::String(raw.key.clone()),
                    "a key no other dispersion names",
                ));
            }
            dispersions.push(Dispersion::resolve(raw, &nominal)?);
        }
        let identity = campaign_identity(&f.canonical, &toml::to_string(&nominal).unwrap_or_default());
        let mut c = Campaign {
            name: f.name,
            runs: f.runs,
            seed: f.seed,
            file: None,
            scenario_file,
            nominal,
            dispersions,
            success: f.success,
            metrics: Vec::new(),
            text_metrics: Vec::new(),
            identity,
        };
        // Run 0 is prepared now: a dispersion of a key into a wrong type or onto a body the
        // robot lacks, or a run over the limits, shows at load. The nominal scenario flown
        // for one step names the metrics (a free target's capture metrics included).
        let (run0, _) = c.scenario_of(0, &c.sample(0))?;
        let run0_err = |source| CampaignError::Mission { key: c.run_key(0), source };
        let mission0 = Mission::new(&run0).map_err(run0_err)?;
        crate::mission::check_run_size(&mission0.scenario, mission0.model()).map_err(run0_err)?;
        let nominal_err = |source| CampaignError::Mission { key: "campaign.scenario".into(), source };
        let mut trial = Mission::new(&scenario).map_err(nominal_err)?;
        trial.scenario.simulation.duration = trial.scenario.simulation.dt;
        let summary = trial.run_observed(None, None, &mut StopPoll(&|| false)).map_err(nominal_err)?.0;
        for (name, value) in summary_fields(&summary) {
            match value {
                Value::Str(_) => c.text_metrics.push(name),
                _ => c.metrics.push(name),
            }
        }
        for cond in &c.success {
            let numeric = c.metrics.contains(&cond.metric);
            let text = c.text_metrics.contains(&cond.metric);
            if (!numeric && !text) || (text != cond.is_text()) {
                let all: Vec<&str> = c.metrics.iter().chain(&c.text_metrics).map(String::as_str).collect();
                return Err(CampaignError::BadValue {
                    key: format!("campaign.success.{}", cond.metric),
                    value: format!("\"{}\"", cond.metric),
                    expected: if numeric || text {
                        format!(
                            "a condition of the metric's kind ({})",
                            if text { "a string or strings" } else { "`{ min, max }` or a boolean" }
                        )
                    } else {
                        format!("a metric of `cfsr run --summary`: {}", all.join(", "))
                    },
                });
            }
        }
        Ok(c)
    }

    /// The campaign's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The number of runs.
    pub fn runs(&self) -> u64 {
        self.runs
    }

    /// The campaign seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The campaign file, when read from one.
    pub fn file(&self) -> Option<&Path> {
        self.file.as_deref()
    }

    /// The files the campaign reads: its file, its scenario file and the scenario's robot
    /// URDF, those that apply. No output may be one of them.
    pub fn inputs(&self) -> Vec<PathBuf> {
        let urdf = self.nominal.get("robot").and_then(|r| r.get("urdf")).and_then(|u| u.as_str()).map(PathBuf::from);
        self.file.iter().cloned().chain(self.scenario_file.iter().cloned()).chain(urdf).collect()
    }

    /// The dispersions, in draw order.
    pub fn dispersions(&self) -> &[Dispersion] {
        &self.dispersions
    }

    /// The success conditions.
    pub fn success_conditions(&self) -> &[Condition] {
        &self.success
    }

    /// The numeric summary metric names (columns after the dispersed values; booleans are
    /// 1 or 0, an absent value NaN).
    pub fn metrics(&self) -> &[String] {
        &self.metrics
    }

    /// The text summary metric names (the last columns).
    pub fn text_metrics(&self) -> &[String] {
        &self.text_metrics
    }

    /// The campaign identity (hex SHA-256 of the cfsr version, the campaign's content and
    /// its resolved scenario): written into every table and the summary of its directory.
    pub fn identity(&self) -> &str {
        &self.identity
    }

    /// The dispersed value columns (`key`, or `key[0]`, `key[1]`, … for arrays).
    pub fn dispersed_columns(&self) -> Vec<String> {
        self.dispersions.iter().flat_map(Dispersion::columns).collect()
    }

    /// Every column in row order: `run`, `seed`, `status`, `error`, `success`, `wall_s`,
    /// the dispersed values, the numeric summary metrics, the text summary metrics.
    pub fn columns(&self) -> Vec<Column> {
        let fixed = FIXED_COLUMNS.iter().map(|(n, t)| Column::new(*n, *t));
        let dispersed = self.dispersed_columns().into_iter().map(|n| Column::new(n, ColumnType::F64));
        let metrics = self.metrics.iter().map(|n| Column::new(n.clone(), ColumnType::F64));
        let texts = self.text_metrics.iter().map(|n| Column::new(n.clone(), ColumnType::Str));
        fixed.chain(dispersed).chain(metrics).chain(texts).collect()
    }

    /// The dispersed values of run `index` (aligned with [`Campaign::dispersed_columns`]),
    /// drawn without flying it: dispersions in file order, components in index order.
    pub fn sample(&self, index: u64) -> Vec<f64> {
        let mut rng = sampling::run_stream(self.seed, index);
        self.dispersions.iter().flat_map(|d| d.sample(&mut rng)).collect()
    }

    /// The scenario TOML of run `index` with its drawn `values`.
    fn scenario_text(&self, index: u64, values: &[f64]) -> String {
        let mut table = self.nominal.clone();
        let mut at = 0;
        for d in &self.dispersions {
            let n = d.columns().len();
            dispersion::set(&mut table, &d.key, d.value(&values[at..at + n]));
            at += n;
        }
        let command = match &self.file {
            Some(f) => format!("cfsr campaign {} --materialize {index}", f.display()),
            None => format!("run {index}"),
        };
        format!(
            "# Campaign \"{}\", run {index} of {} (seed {}): {command}\n{}",
            self.name.replace('\n', " "),
            self.runs,
            self.seed,
            toml::to_string(&table).unwrap_or_default()
        )
    }

    /// The campaign keys responsible for run `index`'s scenario: its dispersions, or the
    /// nominal scenario when nothing is dispersed.
    fn run_key(&self, index: u64) -> String {
        if self.dispersions.is_empty() {
            return "campaign.scenario".into();
        }
        let keys = self.dispersions.iter().map(|d| d.key.as_str()).collect::<Vec<_>>().join("`, `");
        format!("dispersion ({keys}) of run {index}")
    }

    /// Run `index`'s validated scenario and its TOML text.
    fn scenario_of(&self, index: u64, values: &[f64]) -> Result<(Scenario, String), CampaignError> {
        if index >= self.runs {
            return Err(CampaignError::RunIndex { index, runs: self.runs });
        }
        let text = self.scenario_text(index, values);
        let scenario = Scenario::from_toml(&text, None)
            .map_err(|source| CampaignError::Scenario { key: self.run_key(index), source })?;
        Ok((scenario, text))
    }

    /// Run `index`'s complete scenario as TOML: `cfsr run` of it flies that run.
    pub fn materialize(&self, index: u64) -> Result<String, CampaignError> {
        self.scenario_of(index, &self.sample(index)).map(|(_, text)| text)
    }

    /// Flies run `index`, polling `stop` before every step: `None` when it was stopped (its
    /// row is not written), else its row. A run that cannot be prepared or is over the limits
    /// of `cfsr run` is `failed`, one that diverges `diverged`, with the error text; the
    /// metrics of a run without a summary are NaN (text metrics empty).
    pub fn run_one(&self, index: u64, stop: &dyn Fn() -> bool) -> Option<RunRow> {
        let start = Instant::now();
        let dispersed = self.sample(index);
        let flown = self.scenario_of(index, &dispersed).map_err(|e| (RunStatus::Failed, e.to_string())).and_then(
            |(scenario, _)| {
                fly(&scenario, stop).map_err(|e| match e {
                    MissionError::Diverged { .. } => (RunStatus::Diverged, e.to_string()),
                    other => (RunStatus::Failed, other.to_string()),
                })
            },
        );
        if stop() {
            return None;
        }
        let (status, error, fields) = match flown {
            Ok(summary) => {
                let fields = summary_fields(&summary);
                if summary.stop == crate::sim::Stop::NonFinite.name() {
                    let text = format!("the state became non-finite at t = {} s", summary.duration_s);
                    (RunStatus::Diverged, text, fields)
                } else {
                    (RunStatus::Ok, String::new(), fields)
                }
            }
            Err((status, error)) => (status, error, Vec::new()),
        };
        let field =
            |name: &String, absent: Value| fields.iter().find(|(k, _)| k == name).map_or(absent, |(_, v)| v.clone());
        let metrics: Vec<Value> = self.metrics.iter().map(|n| field(n, Value::F64(f64::NAN))).collect();
        let texts: Vec<Value> = self.text_metrics.iter().map(|n| field(n, Value::Str(String::new()))).collect();
        let success = status == RunStatus::Ok
            && self.success.iter().all(|c| {
                let value = self
                    .metrics
                    .iter()
                    .zip(&metrics)
                    .chain(self.text_metrics.iter().zip(&texts))
                    .find(|(m, _)| **m == c.metric);
                value.is_some_and(|(_, v)| c.holds(v))
            });
        let mut values = vec![
            Value::U64(index),
            Value::U64(self.seed),
            Value::Str(status.name().into()),
            Value::Str(error),
            Value::Bool(success),
            Value::F64(start.elapsed().as_secs_f64()),
        ];
        values.extend(dispersed.into_iter().map(Value::F64));
        values.extend(metrics);
        values.extend(texts);
        Some(RunRow { values, index, status, success })
    }
}
