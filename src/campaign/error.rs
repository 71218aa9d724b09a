//! [`CampaignError`]: why a campaign file was rejected or a campaign could not be written,
//! as one line naming the key.

use std::fmt;
use std::path::PathBuf;

use crate::input::FileProblem;
use crate::mission::{MissionError, ScenarioError};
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
    /// Run 0 of the campaign cannot be prepared or flown, or is over the run limits.
    Mission {
        /// The campaign key responsible (`campaign.scenario`, or the dispersed keys of run 0).
        key: String,
        /// The mission error.
        source: MissionError,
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
    /// A table of the output directory could not be read (truncated, not Parquet, ...).
    Read {
        /// The table.
        path: PathBuf,
        /// Why.
        source: TableError,
    },
    /// A table's rows do not match the checksum written with them: it changed on disk.
    Checksum {
        /// The table.
        path: PathBuf,
        /// The checksum in its footer (`ROWS:SHA256`; empty when it has none).
        expected: String,
        /// The checksum of the rows read.
        found: String,
    },
    /// A table or summary of the output directory was written by another campaign (another
    /// identity, or none).
    OtherCampaign {
        /// The file.
        path: PathBuf,
        /// The identity it carries (`None`: it carries none).
        found: Option<String>,
        /// This campaign's identity.
        expected: String,
    },
    /// Another process is writing a campaign into the output directory.
    Locked {
        /// The output directory.
        dir: PathBuf,
        /// What the lock file says of its holder (`pid N`), if readable.
        holder: String,
    },
    /// A file the campaign reads is one its output directory's writer replaces.
    InputIsOutput {
        /// The input (campaign file, scenario file, robot URDF).
        input: PathBuf,
        /// The output it would be.
        output: PathBuf,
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
            CampaignError::Mission { key, source } => write!(f, "campaign: `{key}`: {source}"),
            CampaignError::RunIndex { index, runs } => {
                write!(f, "campaign: run {index} does not exist (runs are 0 to {})", runs.saturating_sub(1))
            }
            CampaignError::ForeignTable { path } => write!(
                f,
                "{} has other columns than this campaign writes: it holds another campaign's runs (remove it or choose another --out)",
                path.display()
            ),
            CampaignError::Read { path, source } => {
                write!(f, "{}: cannot be read as a campaign table ({source}); remove it or choose another --out", path.display())
            }
            CampaignError::Checksum { path, expected, found } => write!(
                f,
                "{}: its rows do not match the checksum written with them (expected {}, read {found}): the file changed on disk; remove it and --resume flies its runs again",
                path.display(),
                if expected.is_empty() { "a checksum, found none" } else { expected }
            ),
            CampaignError::OtherCampaign { path, found, expected } => write!(
                f,
                "{} belongs to {}, not to this campaign (identity {expected}); the directory is left as it is: choose another --out, or run without --resume to replace it",
                path.display(),
                match found {
                    Some(id) => format!("campaign identity {id}"),
                    None => "no campaign identity (another program or version)".to_owned(),
                }
            ),
            CampaignError::Locked { dir, holder } => write!(
                f,
                "{} is being written by another campaign ({}); wait for it to finish or choose another --out",
                dir.display(),
                if holder.is_empty() { "holder unknown" } else { holder }
            ),
            CampaignError::InputIsOutput { input, output } => write!(
                f,
                "{} is an input of the campaign and would be replaced by its output {}: choose another --out",
                input.display(),
                output.display()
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
            CampaignError::Mission { source, .. } => Some(source),
            CampaignError::Read { source, .. } => Some(source),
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
            | CampaignError::Scenario { key, .. }
            | CampaignError::Mission { key, .. } => Some(key),
            _ => None,
        }
    }
}
