//! `cfsr campaign`: a Monte Carlo campaign on the local cores (`docs/campaigns.md#command-line`),
//! with a progress line (runs done, failures, ETA), or one run's scenario with `--materialize`.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::time::{Duration, Instant};

use super::{emit, paths, signals, CliError};
use crate::campaign::local::{self, LocalOptions, Progress};
use crate::campaign::Campaign;

/// Arguments of `cfsr campaign`.
#[derive(clap::Args)]
pub struct CampaignArgs {
    /// Campaign file (TOML, docs/campaigns.md).
    file: PathBuf,
    /// Output directory for runs.parquet, summary.json and report.html.
    #[arg(long, default_value = "campaign_out")]
    out: PathBuf,
    /// Worker threads, 1 to 4096 (default: every core).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=local::MAX_WORKERS as u64))]
    workers: Option<u64>,
    /// Keep the runs already in the output directory and run only the others.
    #[arg(long)]
    resume: bool,
    /// Print run I's complete scenario TOML instead of running the campaign.
    #[arg(long, value_name = "I")]
    materialize: Option<u64>,
    /// No progress line.
    #[arg(long)]
    quiet: bool,
}

/// Plain progress lines at most this often when stderr is not a terminal.
const PLAIN_EVERY: Duration = Duration::from_secs(10);
/// Redraws of the terminal progress bar at most this often.
const REDRAW: Duration = Duration::from_millis(200);

/// The progress display: a bar redrawn in place on a terminal, plain lines otherwise.
struct Bar {
    /// Off with `--quiet`.
    quiet: bool,
    /// Whether stderr is a terminal.
    terminal: bool,
    /// Start of the execution.
    start: Instant,
    /// Last output.
    drawn: Instant,
}

impl Bar {
    /// Reports `p`: `[#####-----] 120 / 1000 runs  3 failed  ETA 42 s`.
    fn show(&mut self, p: &Progress) {
        let last = p.done == p.todo;
        let every = if self.terminal { REDRAW } else { PLAIN_EVERY };
        if self.quiet || (!last && self.drawn.elapsed() < every) {
            return;
        }
        self.drawn = Instant::now();
        let elapsed = self.start.elapsed().as_secs_f64();
        let eta = if p.done == 0 { f64::NAN } else { elapsed / p.done as f64 * (p.todo - p.done) as f64 };
        let filled = (p.done * 25).checked_div(p.todo).map_or(25, |f| f as usize);
        let bar = "#".repeat(filled) + &"-".repeat(25 - filled);
        let skipped = if p.skipped > 0 { format!("  ({} already written)", p.skipped) } else { String::new() };
        let text = format!("[{bar}] {} / {} runs  {} failed  ETA {eta:.0} s{skipped}", p.done, p.todo, p.failures);
        let mut err = std::io::stderr().lock();
        let _ = if self.terminal { write!(err, "\r{text}") } else { writeln!(err, "{text}") };
        if last && self.terminal {
            let _ = writeln!(err);
        }
        let _ = err.flush();
    }
}

/// `cfsr campaign`.
pub fn campaign(args: CampaignArgs) -> Result<(), CliError> {
    let campaign = Campaign::from_file(&args.file).map_err(|e| e.to_string())?;
    if let Some(index) = args.materialize {
        return emit(&campaign.materialize(index).map_err(|e| e.to_string())?);
    }
    let files = [local::RUNS_FILE, local::SUMMARY_FILE, local::REPORT_FILE, crate::campaign::LOCK_FILE]
        .map(|f| args.out.join(f));
    let roles = ["runs.parquet", "summary.json", "report.html", "the campaign lock"];
    let outputs: Vec<paths::Named> = roles.iter().zip(&files).map(|(role, path)| paths::Named { role, path }).collect();
    let read = campaign.inputs();
    let inputs: Vec<paths::Named> =
        read.iter().map(|path| paths::Named { role: "an input of the campaign", path }).collect();
    paths::check_outputs(&inputs, &outputs)?;
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get()).min(local::MAX_WORKERS);
    let workers = args.workers.map_or(cores, |w| w as usize);
    signals::install()?;
    let options = LocalOptions { out_dir: args.out.clone(), workers, resume: args.resume };
    let now = Instant::now();
    let mut bar = Bar { quiet: args.quiet, terminal: std::io::stderr().is_terminal(), start: now, drawn: now };
    let stop = || signals::received().is_some();
    let outcome = local::run_local(&campaign, &options, &stop, &mut |p| bar.show(p)).map_err(|e| e.to_string())?;
    let text = format!(
        "{} runs, {} successes\nruns: {}\nsummary: {}\nreport: {}",
        outcome.rows,
        outcome.successes,
        outcome.runs_path.display(),
        outcome.summary_path.display(),
        outcome.report_path.display()
    );
    match signals::received() {
        Some(signal) if outcome.interrupted => Err(CliError::Interrupted {
            signal,
            message: format!(
                "interrupted by {}: {} of {} runs written ({}); --resume runs the rest",
                signals::name(signal),
                outcome.rows,
                campaign.runs(),
                outcome.runs_path.display()
            ),
        }),
        _ => emit(&text),
    }
}
