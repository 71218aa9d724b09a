//! The `cfsr` command line (feature `cli`): argument parsing, progress, printing and exit
//! statuses. The library reports to it through return values and observers; nothing else in
//! the crate prints.
//!
//! Exit statuses: 0 success; 1 an error (one line on stderr); 2 a usage error; 130 / 143 a run
//! stopped by SIGINT / SIGTERM (its log finished); 141 standard output closed by its reader
//! (nothing printed, as a process ended by SIGPIPE reports in a shell).

#[cfg(feature = "campaign")]
mod campaign;
mod paths;
#[cfg(feature = "viz")]
mod render;
mod robot;
mod run;
mod signals;

use std::ffi::OsString;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Exit status when the reader of standard output went away (128 + SIGPIPE).
const EXIT_CLOSED_PIPE: u8 = 141;

#[derive(Parser)]
#[command(name = "cfsr", version, about = "Controlled-floating space robot simulator and model library")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Fly a scenario (the built-in controlled-floating approach and capture if omitted):
    /// progress, summary table, MCAP log for Foxglove.
    Run(run::RunArgs),
    /// Fly the same task in the three operation modes; print a table and write a plot.
    CompareModes(run::CompareArgs),
    /// Run a Monte Carlo campaign of dispersed scenarios on every core: runs.parquet,
    /// summary.json, report.html (docs/campaigns.md).
    #[cfg(feature = "campaign")]
    Campaign(campaign::CampaignArgs),
    /// Print a built-in scenario as TOML (every key, a starting point for files).
    Scenario {
        /// `default` (the approach and capture) or `capture-detumble` (docs/capture.md).
        #[arg(default_value = "default")]
        name: String,
    },
    /// Evaluate dynamics quantities for the states on stdin (JSON), write JSON to stdout.
    Eval {
        /// URDF of the robot (free-flyer root added); the built-in servicer if omitted.
        #[arg(long)]
        urdf: Option<PathBuf>,
        /// Frame whose pose and Jacobian are reported (default: the model's last frame).
        #[arg(long)]
        frame: Option<String>,
    },
    /// Write a robot as URDF (the built-in default servicer unless --urdf is given).
    ExportUrdf {
        /// Robot to re-export instead of the built-in servicer.
        #[arg(long)]
        urdf: Option<PathBuf>,
        /// Output file (stdout if omitted).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Render one configuration of a robot to a PNG image (headless; lavapipe without a GPU).
    #[cfg(feature = "viz")]
    Render(render::RenderArgs),
    /// Render the paper's Figure 4 (six configurations of the default servicer) to a PNG.
    #[cfg(feature = "viz")]
    Figure4(render::Figure4Args),
    /// Describe a robot and its dynamics at a sample state (the built-in servicer by default).
    Inspect {
        /// URDF of the robot.
        #[arg(long)]
        urdf: Option<PathBuf>,
        /// Seed of the sample configuration.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
}

/// Why a command did not succeed.
#[derive(Debug)]
enum CliError {
    /// An error, reported as one line on stderr.
    Failed(String),
    /// Standard output was closed by its reader.
    ClosedPipe,
    /// A run stopped by a signal (`message` says when and what was written).
    Interrupted {
        /// The signal number.
        signal: i32,
        /// What to report.
        message: String,
    },
}

impl From<String> for CliError {
    /// A failure with this message.
    fn from(message: String) -> Self {
        CliError::Failed(message)
    }
}

/// The error of a failed write to standard output.
fn stdout_error(e: std::io::Error) -> CliError {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        CliError::ClosedPipe
    } else {
        CliError::Failed(format!("cannot write to standard output: {e}"))
    }
}

/// Prints `text` (with one final newline) to standard output and flushes it.
fn emit(text: &str) -> Result<(), CliError> {
    if text.is_empty() {
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    writeln!(out, "{}", text.trim_end()).and_then(|()| out.flush()).map_err(stdout_error)
}

/// A note on stderr (errors writing it are ignored: nothing else could report them).
fn note(text: &str) {
    let _ = writeln!(std::io::stderr(), "{text}");
}

/// Runs one parsed command.
fn dispatch(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Run(args) => run::run(args),
        Command::CompareModes(args) => run::compare(args),
        #[cfg(feature = "campaign")]
        Command::Campaign(args) => campaign::campaign(args),
        Command::Scenario { name } => match crate::mission::Scenario::built_in(&name) {
            Some(s) => emit(&s.to_toml()),
            None => Err(format!("scenario: no built-in scenario `{name}` (default, capture-detumble)").into()),
        },
        Command::Eval { urdf, frame } => robot::eval(urdf, frame),
        Command::ExportUrdf { urdf, output } => robot::export(urdf, output),
        #[cfg(feature = "viz")]
        Command::Render(args) => render::render(&args),
        #[cfg(feature = "viz")]
        Command::Figure4(args) => render::figure4(&args),
        Command::Inspect { urdf, seed } => robot::inspect(urdf, seed),
    }
}

/// The `cfsr` program: parses `args` (the program name first), runs the command, reports
/// errors on stderr and returns the exit status.
pub fn main<I: IntoIterator<Item = OsString>>(args: I) -> ExitCode {
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            let code = u8::try_from(e.exit_code()).unwrap_or(2);
            return match e.print() {
                Err(io) if io.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::from(EXIT_CLOSED_PIPE),
                Err(io) => {
                    note(&format!("cfsr: cannot write to standard output: {io}"));
                    ExitCode::FAILURE
                }
                Ok(()) => ExitCode::from(code),
            };
        }
    };
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::ClosedPipe) => ExitCode::from(EXIT_CLOSED_PIPE),
        Err(CliError::Failed(message)) => {
            note(&format!("cfsr: {}", message.replace('\n', " ")));
            ExitCode::FAILURE
        }
        Err(CliError::Interrupted { signal, message }) => {
            note(&format!("cfsr: {message}"));
            ExitCode::from(128 + signal as u8)
        }
    }
}
