//! [`CampaignError`]: why a campaign file was rejected or a campaign could not be written,
//! as one line naming the key.

use std::fmt;
use std::path::PathBuf;

use crate::input::FileProblem;
use crate::mission::ScenarioError;
use crate::table::TableError;

/// Why a campaign could not be read, prepared or written.
#[derive(Debug)]
pub enum CampaignError {
    /// The campaign file could not be read.
    File {
        /// The file.
        path: PathBuf,
        /// Why.
        problem: FileProblem,
    },
    /// The text is not TOML.
    Syntax {
        /// 1-based line, when known.
        line: Option<usize>,
        /// The TOML parser's message.
        message: String,
    },
    /// A key that campaign files do not have.
    UnknownKey {
        /// Dotted key, e.g. `dispersion[1].sigma`.
        key: String,
    },
    /// A required key is absent.
    Missing {
        /// Dotted key.
        key: String,
    },
    /// A value of the wrong type, length or range.
    BadValue {
        /// Dotted key.
        key: String,
        /// The value found, shortened.
        value: String,
        /// What is accepted.
        expected: String,
    },
    /// The scenario (nominal, or a run's after its dispersions) is invalid.
    Scenario {
        /// The campaign key responsible (`campaign.scenario`, or the dispersed keys of a run).
        key: String,
        /// The scenario error.
        source: ScenarioError,
    },
    /// A run index past the campaign's runs.
    RunIndex {
        /// The index asked for.
        index: u64,
        /// The number of runs.
        runs: u64,
    },
    /// An existing results table does not belong to this campaign (its columns differ).
    ForeignTable {
        /// The table.
        path: PathBuf,
    },
    /// Creating the output directory.
    Io {
        /// The path.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Writing or reading a results table, the summary or the report.
    Table(TableError),
}

impl fmt::Display for CampaignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CampaignError::File { path, problem } => write!(f, "campaign file {}: {problem}", path.display()),
            CampaignError::Syntax { line: Some(line), message } => write!(f, "campaign: line {line}: {message}"),
            CampaignError::Syntax { line: None, message } => write!(f, "campaign: {message}"),
            CampaignError::UnknownKey { key } => write!(f, "campaign: unknown key `{key}`"),
            CampaignError::Missing { key } => write!(f, "campaign: `{key}` is required"),
            CampaignError::BadValue { key, value, expected } => {
                write!(f, "campaign: `{key}` = {value}: expected {expected}")
            }
            CampaignError::Scenario { key, source } => write!(f, "campaign: `{key}`: {source}"),
            CampaignError::RunIndex { index, runs } => {
                write!(f, "campaign: run {index} does not exist (runs are 0 to {})", runs.saturating_sub(1))
            }
            CampaignError::ForeignTable { path } => write!(
                f,
                "{} has other columns than this campaign writes: it holds another campaign's runs (remove it or choose another --out)",
                path.display()
            ),
            CampaignError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            CampaignError::Table(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for CampaignError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            CampaignError::Scenario { source, .. } => Some(source),
            CampaignError::Io { source, .. } => Some(source),
            CampaignError::Table(e) => Some(e),
            _ => None,
        }
    }
}

impl From<TableError> for CampaignError {
    /// A table error.
    fn from(e: TableError) -> Self {
        CampaignError::Table(e)
    }
}

impl CampaignError {
    /// The campaign key the error names, if any.
    pub fn key(&self) -> Option<&str> {
        match self {
            CampaignError::UnknownKey { key }
            | CampaignError::Missing { key }
            | CampaignError::BadValue { key, .. }
            | CampaignError::Scenario { key, .. } => Some(key),
            _ => None,
        }
    }
}
