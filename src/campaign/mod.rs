//! Monte Carlo campaigns (feature `campaign`, `docs/campaigns.md`): a campaign file disperses
//! keys of a scenario over many runs; run *i* draws from a counter-based generator keyed by
//! (campaign seed, *i*), so it is the same whatever the executor, worker count or order.
//! [`Campaign::run_one`] flies one run into a [`RunRow`]; [`local`] runs them all on this
//! machine's cores into `runs.parquet`, `summary.json` and `report.html`.

mod dispersion;
mod error;
mod file;
pub mod local;
mod report;
mod sampling;
pub mod stats;

use std::path::{Path, PathBuf};
use std::time::Instant;

use toml::Table;

pub use dispersion::{Dispersion, Distribution, DISTRIBUTION_NAMES};
pub use error::CampaignError;
pub use file::{Condition, MAX_CAMPAIGN_BYTES, MAX_RUNS};
pub use sampling::{normal_cdf, normal_quantile};

use crate::mission::{Metrics, Mission, MissionError, Scenario, Summary};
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
    /// The nominal scenario as a TOML table.
    nominal: Table,
    /// The dispersions, in file order (their draw order).
    dispersions: Vec<Dispersion>,
    /// Success conditions.
    success: Vec<Condition>,
    /// The numeric summary metrics, in row order.
    metrics: Vec<String>,
}

/// The numeric metrics of a summary, in its serialisation order.
fn summary_metrics(summary: &Summary) -> Vec<(String, f64)> {
    match serde_json::to_value(summary) {
        Ok(serde_json::Value::Object(map)) => map.into_iter().filter_map(|(k, v)| v.as_f64().map(|x| (k, x))).collect(),
        _ => Vec::new(),
    }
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
        let scenario = match Scenario::built_in(&f.scenario) {
            Some(built_in) => built_in,
            None => Scenario::from_file(&base_dir.join(&f.scenario)).map_err(scenario_err)?,
        };
        let mission = Mission::new(&scenario).map_err(|e| match e {
            MissionError::Scenario(source) => scenario_err(source),
            other => CampaignError::BadValue {
                key: "campaign.scenario".into(),
                value: format!("\"{}\"", f.scenario),
                expected: format!("a scenario that can be flown ({other})"),
            },
        })?;
        let (summary, _) = Metrics::new(mission.model(), &scenario.mode.initial, scenario.propulsion.isp)
            .finish(&scenario, crate::sim::Stop::Duration);
        let metrics: Vec<String> = summary_metrics(&summary).into_iter().map(|(k, _)| k).collect();
        for c in &f.success {
            if !metrics.contains(&c.metric) {
                return Err(CampaignError::BadValue {
                    key: format!("campaign.success.{}", c.metric),
                    value: format!("\"{}\"", c.metric),
                    expected: format!("a metric of `cfsr run --summary`: {}", metrics.join(", ")),
                });
            }
        }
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
        let c = Campaign {
            name: f.name,
            runs: f.runs,
            seed: f.seed,
            file: None,
            nominal,
            dispersions,
            success: f.success,
            metrics,
        };
        // Run 0's scenario must be valid: a dispersion of a key into a wrong type shows now.
        c.materialize(0)?;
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

    /// The dispersions, in draw order.
    pub fn dispersions(&self) -> &[Dispersion] {
        &self.dispersions
    }

    /// The success conditions.
    pub fn success_conditions(&self) -> &[Condition] {
        &self.success
    }

    /// The summary metric names (columns after the dispersed values).
    pub fn metrics(&self) -> &[String] {
        &self.metrics
    }

    /// The dispersed value columns (`key`, or `key[0]`, `key[1]`, … for arrays).
    pub fn dispersed_columns(&self) -> Vec<String> {
        self.dispersions.iter().flat_map(Dispersion::columns).collect()
    }

    /// Every column in row order: `run`, `seed`, `status`, `error`, `success`, `wall_s`,
    /// the dispersed values, the summary metrics.
    pub fn columns(&self) -> Vec<Column> {
        let fixed = FIXED_COLUMNS.iter().map(|(n, t)| Column::new(*n, *t));
        let dispersed = self.dispersed_columns().into_iter().map(|n| Column::new(n, ColumnType::F64));
        let metrics = self.metrics.iter().map(|n| Column::new(n.clone(), ColumnType::F64));
        fixed.chain(dispersed).chain(metrics).collect()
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

    /// Run `index`'s validated scenario and its TOML text.
    fn scenario_of(&self, index: u64, values: &[f64]) -> Result<(Scenario, String), CampaignError> {
        if index >= self.runs {
            return Err(CampaignError::RunIndex { index, runs: self.runs });
        }
        let text = self.scenario_text(index, values);
        let keys = self.dispersions.iter().map(|d| d.key.as_str()).collect::<Vec<_>>().join("`, `");
        let scenario = Scenario::from_toml(&text, None)
            .map_err(|source| CampaignError::Scenario { key: format!("dispersion ({keys}) of run {index}"), source })?;
        Ok((scenario, text))
    }

    /// Run `index`'s complete scenario as TOML: `cfsr run` of it flies that run.
    pub fn materialize(&self, index: u64) -> Result<String, CampaignError> {
        self.scenario_of(index, &self.sample(index)).map(|(_, text)| text)
    }

    /// Flies run `index` (never fails: a run that cannot be prepared is `failed`, one that
    /// diverges `diverged`, with the error text; metrics of a run without a summary are NaN).
    pub fn run_one(&self, index: u64) -> RunRow {
        let start = Instant::now();
        let dispersed = self.sample(index);
        let flown = self.scenario_of(index, &dispersed).map_err(|e| (RunStatus::Failed, e.to_string())).and_then(
            |(scenario, _)| {
                let mission = Mission::new(&scenario).map_err(|e| (RunStatus::Failed, e.to_string()))?;
                mission.run(None, &mut |_| Ok(())).map(|(s, _)| s).map_err(|e| match e {
                    MissionError::Diverged { .. } => (RunStatus::Diverged, e.to_string()),
                    other => (RunStatus::Failed, other.to_string()),
                })
            },
        );
        let (status, error, metrics) = match flown {
            Ok(summary) => {
                let metrics: Vec<f64> = summary_metrics(&summary).into_iter().map(|(_, x)| x).collect();
                if summary.stop == crate::sim::Stop::NonFinite.name() {
                    let text = format!("the state became non-finite at t = {} s", summary.duration_s);
                    (RunStatus::Diverged, text, metrics)
                } else {
                    (RunStatus::Ok, String::new(), metrics)
                }
            }
            Err((status, error)) => (status, error, vec![f64::NAN; self.metrics.len()]),
        };
        let success = status == RunStatus::Ok
            && self
                .success
                .iter()
                .all(|c| self.metrics.iter().position(|m| *m == c.metric).is_some_and(|k| c.holds(metrics[k])));
        let mut values = vec![
            Value::U64(index),
            Value::U64(self.seed),
            Value::Str(status.name().into()),
            Value::Str(error),
            Value::Bool(success),
            Value::F64(start.elapsed().as_secs_f64()),
        ];
        values.extend(dispersed.into_iter().map(Value::F64));
        values.extend(metrics.into_iter().map(Value::F64));
        RunRow { values, index, status, success }
    }
}
