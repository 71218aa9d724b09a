//! The campaign file (TOML): `[campaign]` (name, scenario, runs, seed), `[campaign.success]`
//! conditions and `[[dispersion]]` entries, read key by key so every error names its key.

use toml::{Table, Value};

use super::CampaignError;
use crate::input::{quote_number, quote_text};

/// Largest campaign file accepted, in bytes.
pub const MAX_CAMPAIGN_BYTES: u64 = 1 << 20;

/// Largest number of runs of one campaign.
pub const MAX_RUNS: u64 = 1 << 40;

/// A success condition on one metric of the run summary: `min <= metric <= max` for a number
/// (a boolean is 1 or 0), or membership of `one_of` for a text metric.
#[derive(Clone, Debug, PartialEq)]
pub struct Condition {
    /// The metric (a key of `cfsr run --summary`).
    pub metric: String,
    /// Smallest value that succeeds.
    pub min: Option<f64>,
    /// Largest value that succeeds.
    pub max: Option<f64>,
    /// The accepted values of a text metric (empty for a numeric condition).
    pub one_of: Vec<String>,
}

impl Condition {
    /// Whether the metric's table value satisfies the condition (NaN never does).
    pub fn holds(&self, value: &crate::table::Value) -> bool {
        match value {
            crate::table::Value::F64(x) => {
                self.one_of.is_empty()
                    && !x.is_nan()
                    && self.min.is_none_or(|m| *x >= m)
                    && self.max.is_none_or(|m| *x <= m)
            }
            crate::table::Value::Str(s) => self.one_of.iter().any(|o| o == s),
            _ => false,
        }
    }

    /// Whether this is a condition on a text metric.
    pub fn is_text(&self) -> bool {
        !self.one_of.is_empty()
    }
}

/// The condition on `metric` written as `cond`: `{ min, max }`, a boolean, a string or an
/// array of strings.
fn condition(metric: &str, cond: &Value) -> Result<Condition, CampaignError> {
    let key = format!("campaign.success.{metric}");
    let expected =
        "`{ min = .., max = .. }`, `true`/`false` (a boolean metric), a string or an array of strings (a text metric)";
    let (min, max, one_of) = match cond {
        Value::Boolean(b) => {
            let x = f64::from(u8::from(*b));
            (Some(x), Some(x), Vec::new())
        }
        Value::String(s) => (None, None, vec![s.clone()]),
        Value::Array(items) => {
            let texts: Option<Vec<String>> = items.iter().map(|v| v.as_str().map(str::to_owned)).collect();
            match texts {
                Some(t) if !t.is_empty() => (None, None, t),
                _ => return Err(bad(&key, cond, expected)),
            }
        }
        Value::Table(t) => {
            only_keys(t, &format!("{key}."), &["min", "max"])?;
            let min = t.get("min").map(|v| number(&format!("{key}.min"), v)).transpose()?;
            let max = t.get("max").map(|v| number(&format!("{key}.max"), v)).transpose()?;
            if min.is_none() && max.is_none() {
                return Err(bad(&key, cond, "a table with `min`, `max` or both"));
            }
            if let (Some(lo), Some(hi)) = (min, max) {
                if lo > hi {
                    return Err(bad(&format!("{key}.max"), &Value::Float(hi), format!("at least `min` = {lo}")));
                }
            }
            (min, max, Vec::new())
        }
        _ => return Err(bad(&key, cond, expected)),
    };
    Ok(Condition { metric: metric.to_owned(), min, max, one_of })
}

/// One `[[dispersion]]` entry before it is checked against the scenario.
pub(super) struct RawDispersion {
    /// `dispersion[k]`.
    pub prefix: String,
    /// The scenario key.
    pub key: String,
    /// The distribution name.
    pub distribution: String,
    /// The entry (key and distribution included).
    pub table: Table,
}

/// The parsed campaign file.
pub(super) struct CampaignFile {
    /// Free-text name.
    pub name: String,
    /// A built-in scenario name (`default`, `capture-detumble`) or a scenario file (relative
    /// to the campaign file).
    pub scenario: String,
    /// Number of runs.
    pub runs: u64,
    /// Campaign seed.
    pub seed: u64,
    /// Success conditions, in file order.
    pub success: Vec<Condition>,
    /// Dispersions, in file order.
    pub dispersions: Vec<RawDispersion>,
    /// The file's content in canonical TOML (keys sorted, no comments or layout): what the
    /// campaign identity hashes.
    pub canonical: String,
}

/// A TOML value on one short line.
pub(super) fn show(value: &Value) -> String {
    let text = match value {
        Value::Float(x) => quote_number(*x),
        Value::String(s) => format!("\"{}\"", quote_text(s)),
        Value::Table(_) => "a table".to_owned(),
        other => other.to_string(),
    };
    if text.chars().count() > 80 {
        format!("{}…", text.chars().take(80).collect::<String>())
    } else {
        text
    }
}

/// A bad-value error for `key`.
pub(super) fn bad(key: &str, value: &Value, expected: impl Into<String>) -> CampaignError {
    CampaignError::BadValue { key: key.to_owned(), value: show(value), expected: expected.into() }
}

/// A finite number (integers accepted).
pub(super) fn number(key: &str, value: &Value) -> Result<f64, CampaignError> {
    let x = match value {
        Value::Float(x) => *x,
        Value::Integer(i) => *i as f64,
        _ => return Err(bad(key, value, "a number")),
    };
    if x.is_finite() {
        Ok(x)
    } else {
        Err(bad(key, value, "a finite number"))
    }
}

/// A string.
fn string<'v>(key: &str, value: &'v Value) -> Result<&'v str, CampaignError> {
    value.as_str().ok_or_else(|| bad(key, value, "a string"))
}

/// A table.
fn table<'v>(key: &str, value: &'v Value) -> Result<&'v Table, CampaignError> {
    value.as_table().ok_or_else(|| bad(key, value, "a table"))
}

/// A whole number in `[min, max]`.
fn count(key: &str, value: &Value, min: u64, max: u64) -> Result<u64, CampaignError> {
    match value {
        Value::Integer(i) if *i >= 0 && (min..=max).contains(&(*i as u64)) => Ok(*i as u64),
        _ => Err(bad(key, value, format!("a whole number in [{min}, {max}]"))),
    }
}

/// Fails on the first key of `t` (under `prefix`) not in `known`.
pub(super) fn only_keys(t: &Table, prefix: &str, known: &[&str]) -> Result<(), CampaignError> {
    match t.keys().find(|k| !known.contains(&k.as_str())) {
        Some(k) => Err(CampaignError::UnknownKey { key: format!("{prefix}{k}") }),
        None => Ok(()),
    }
}

/// Parses campaign TOML text (structure and types; the dispersions are checked against the
/// scenario later).
pub(super) fn parse(text: &str) -> Result<CampaignFile, CampaignError> {
    if text.len() as u64 > MAX_CAMPAIGN_BYTES {
        return Err(CampaignError::Syntax {
            line: None,
            message: format!("the text is {} bytes, more than the limit of {MAX_CAMPAIGN_BYTES}", text.len()),
        });
    }
    let root: Table = toml::from_str(text).map_err(|e| CampaignError::Syntax {
        line: e.span().map(|span| text[..span.start.min(text.len())].matches('\n').count() + 1),
        message: e.message().split_whitespace().collect::<Vec<_>>().join(" "),
    })?;
    only_keys(&root, "", &["campaign", "dispersion"])?;
    let c = table("campaign", root.get("campaign").ok_or(CampaignError::Missing { key: "campaign".into() })?)?;
    only_keys(c, "campaign.", &["name", "scenario", "runs", "seed", "success"])?;
    let name = match c.get("name") {
        Some(v) => string("campaign.name", v)?.to_owned(),
        None => String::from("campaign"),
    };
    let scenario = match c.get("scenario") {
        Some(v) => string("campaign.scenario", v)?.to_owned(),
        None => String::from("default"),
    };
    let runs = count(
        "campaign.runs",
        c.get("runs").ok_or(CampaignError::Missing { key: "campaign.runs".into() })?,
        1,
        MAX_RUNS,
    )?;
    let seed = match c.get("seed") {
        Some(v) => count("campaign.seed", v, 0, i64::MAX as u64)?,
        None => 0,
    };
    let mut success = Vec::new();
    if let Some(v) = c.get("success") {
        for (metric, cond) in table("campaign.success", v)? {
            success.push(condition(metric, cond)?);
        }
    }
    let mut dispersions = Vec::new();
    if let Some(v) = root.get("dispersion") {
        let items = v.as_array().ok_or_else(|| bad("dispersion", v, "an array of tables ([[dispersion]])"))?;
        for (k, item) in items.iter().enumerate() {
            let prefix = format!("dispersion[{k}]");
            let t = table(&prefix, item)?;
            let field =
                |name: &str| t.get(name).ok_or_else(|| CampaignError::Missing { key: format!("{prefix}.{name}") });
            let key = string(&format!("{prefix}.key"), field("key")?)?.to_owned();
            let distribution = string(&format!("{prefix}.distribution"), field("distribution")?)?.to_owned();
            dispersions.push(RawDispersion { prefix, key, distribution, table: t.clone() });
        }
    }
    let canonical = toml::to_string(&root).unwrap_or_default();
    Ok(CampaignFile { name, scenario, runs, seed, success, dispersions, canonical })
}
