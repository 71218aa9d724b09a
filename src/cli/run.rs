//! `cfsr run` and `cfsr compare-modes`: checks before the run (paths, size), progress on
//! stderr, cancellation by SIGINT/SIGTERM, the summary and its files.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use super::{emit, paths, signals, CliError};
use crate::core::control::OperationMode;
use crate::mission::{Mission, MissionError, RunObserver, Scenario, StepSample, Summary};

/// Arguments of `cfsr run`.
#[derive(clap::Args)]
pub struct RunArgs {
    /// Scenario file (TOML) or built-in name (`capture-detumble`); `cfsr scenario` prints the default one.
    scenario: Option<PathBuf>,
    /// The scenario as an option (same as SCENARIO).
    #[arg(long = "scenario", value_name = "SCENARIO", conflicts_with = "scenario")]
    scenario_option: Option<PathBuf>,
    /// MCAP log to write (default: the scenario's output.mcap, else cfsr_run.mcap).
    #[arg(long)]
    mcap: Option<PathBuf>,
    /// Also write the summary as JSON here.
    #[arg(long)]
    summary: Option<PathBuf>,
    /// Force one mode for the whole run: controlled_floating, free_flying, free_floating.
    #[arg(long)]
    mode: Option<OperationMode>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Allow runs over the step and log-size limits (docs/reliability.md#limits).
    #[arg(long)]
    allow_large: bool,
    /// Allow absolute paths and paths outside the scenario's directory in the scenario file.
    #[arg(long)]
    allow_outside_paths: bool,
    /// Write an SVG figure of the run: base position and attitude, end-effector error (log
    /// axis), base force and torque, joint torques, with their limits.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Write every logged quantity per step as a table: Parquet (.parquet) or CSV (.csv).
    #[arg(long)]
    series: Option<PathBuf>,
    /// Render the run as a PNG sequence into this directory (frame_00000.png, ...).
    #[cfg(feature = "viz")]
    #[arg(long)]
    frames: Option<PathBuf>,
    /// Render the run as an animated GIF (480 x 360 pixels) here.
    #[cfg(feature = "viz")]
    #[arg(long)]
    gif: Option<PathBuf>,
    /// Frames per simulated second for --frames and --gif.
    #[cfg(feature = "viz")]
    #[arg(long, default_value_t = 2.0)]
    fps: f64,
}

/// Frame size of `cfsr run --gif` (pixels).
#[cfg(feature = "viz")]
const GIF_SIZE: (u32, u32) = (480, 360);

/// Arguments of `cfsr compare-modes`.
#[derive(clap::Args)]
pub struct CompareArgs {
    /// Scenario file (TOML); the built-in capture from stand-off if omitted.
    scenario: Option<PathBuf>,
    /// SVG plot to write.
    #[arg(long, default_value = "compare_modes.svg")]
    plot: PathBuf,
    /// Also write the table as JSON here (the summary of each mode's run).
    #[arg(long)]
    json: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Allow runs over the step limit (docs/reliability.md#limits).
    #[arg(long)]
    allow_large: bool,
    /// Allow absolute paths and paths outside the scenario's directory in the scenario file.
    #[arg(long)]
    allow_outside_paths: bool,
}

/// Redraw interval of the progress bar when the percentage does not change.
const REDRAW: Duration = Duration::from_millis(500);

/// Percentages at which progress is printed as a plain line when stderr is not a terminal.
const PLAIN_STEPS: i64 = 25;
/// Wall-clock time after which a plain progress line is printed anyway (long runs).
const PLAIN_INTERVAL: Duration = Duration::from_secs(10);

/// The command line's observer: progress bar, signal polling, samples kept for `--frames`,
/// `--gif`, `--plot` and `--series`.
struct Watch {
    quiet: bool,
    /// Whether stderr is a terminal: redraw one bar in place, else print a few plain lines.
    terminal: bool,
    percent: i64,
    drawn: Instant,
    t: f64,
    /// Every sample, for `--plot` and `--series`.
    record: Option<crate::mission::RunRecord>,
    #[cfg(feature = "viz")]
    samples: Option<Vec<super::render::RunSample>>,
}

impl Watch {
    /// A fresh observer that keeps no samples.
    fn new(quiet: bool) -> Self {
        use std::io::IsTerminal;
        Self {
            quiet,
            terminal: std::io::stderr().is_terminal(),
            percent: -1,
            drawn: Instant::now(),
            t: 0.0,
            record: None,
            #[cfg(feature = "viz")]
            samples: None,
        }
    }

    /// Reports progress: on a terminal a bar redrawn in place, else one plain line at 0, 25,
    /// 50, 75 and 100 % and after every 10 s of wall-clock time without one.
    fn progress(&mut self, k: usize, steps: usize, t: f64) {
        let percent = if steps == 0 { 100 } else { (k as f64 / steps as f64 * 100.0).floor() as i64 };
        let mut err = std::io::stderr().lock();
        if !self.terminal {
            let mark = percent / PLAIN_STEPS * PLAIN_STEPS;
            if mark > self.percent || self.drawn.elapsed() >= PLAIN_INTERVAL {
                self.percent = self.percent.max(mark);
                self.drawn = Instant::now();
                let _ = writeln!(err, "cfsr: {percent}%  step {k} / {steps}  t = {t:.1} s");
            }
            return;
        }
        if percent != self.percent || self.drawn.elapsed() >= REDRAW {
            self.percent = percent;
            self.drawn = Instant::now();
            let filled = (percent / 4).clamp(0, 25) as usize;
            let bar = "#".repeat(filled) + &"-".repeat(25 - filled);
            let _ = write!(err, "\r[{bar}] {percent:3}%  step {k} / {steps}  t = {t:.1} s");
            if k == steps {
                let _ = writeln!(err);
            }
            let _ = err.flush();
        }
    }
}

impl RunObserver for Watch {
    /// Stops on a signal; on a terminal redraws `[#####-----]  50%  step 3750 / 7500  t = 75.0 s`
    /// when the percentage changes or half a second passed, else prints a line every 25 %.
    fn step(&mut self, k: usize, steps: usize, t: f64) -> Result<(), MissionError> {
        self.t = t;
        if let Some(s) = signals::received() {
            return Err(MissionError::Stopped { by: signals::name(s).to_string() });
        }
        if !self.quiet {
            self.progress(k, steps, t);
        }
        Ok(())
    }

    /// Stops on a signal inside a step (the compliant grasp's substeps).
    fn poll(&mut self, t: f64) -> Result<(), MissionError> {
        self.t = t;
        match signals::received() {
            Some(s) => Err(MissionError::Stopped { by: signals::name(s).to_string() }),
            None => Ok(()),
        }
    }

    /// Keeps the sample for `--plot`, `--series`, `--frames` and `--gif`.
    fn sample(&mut self, s: &StepSample) -> Result<(), MissionError> {
        if let Some(record) = self.record.as_mut() {
            record.push(s);
        }
        #[cfg(feature = "viz")]
        if let Some(out) = self.samples.as_mut() {
            out.push(super::render::RunSample::of(s));
        }
        Ok(())
    }
}

/// The scenario of `path` (its paths resolved and checked), else `default()`.
fn scenario_or(path: &Option<PathBuf>, default: fn() -> Scenario, allow_outside: bool) -> Result<Scenario, String> {
    // A built-in scenario by name (`capture-detumble`) unless a file of that name exists.
    if let Some(s) = path.as_ref().filter(|p| !p.exists()).and_then(|p| Scenario::built_in(&p.to_string_lossy())) {
        return Ok(s);
    }
    match path {
        Some(p) => {
            let mut s = Scenario::from_file(p).map_err(|e| e.to_string())?;
            paths::resolve_scenario_paths(&mut s, p, allow_outside)?;
            Ok(s)
        }
        None => Ok(default()),
    }
}

/// The input files of a run: the scenario file, its URDF and the URDF's meshes.
fn input_files<'a>(file: &'a Option<PathBuf>, scenario: &'a Scenario) -> Vec<(&'a str, PathBuf)> {
    let mut v: Vec<(&str, PathBuf)> = file.iter().map(|p| ("the scenario file", p.clone())).collect();
    v.extend(scenario.robot.urdf.iter().flat_map(|p| paths::urdf_inputs("the scenario's robot.urdf", p)));
    v
}

/// [`input_files`] as named paths.
fn named<'a>(files: &'a [(&'a str, PathBuf)]) -> Vec<paths::Named<'a>> {
    files.iter().map(|(role, p)| paths::Named { role, path: p }).collect()
}

/// Refuses a run over the limits unless `allow_large`.
fn check_size(mission: &Mission, allow_large: bool) -> Result<(), String> {
    // No flag makes an uncountable step count runnable.
    crate::mission::step_count(&mission.scenario).map_err(|e| e.to_string())?;
    if allow_large {
        return Ok(());
    }
    crate::mission::check_run_size(&mission.scenario, mission.model()).map(|_| ()).map_err(|e| match e {
        // No flag makes an uncountable step count runnable.
        MissionError::UncountableSteps { .. } => e.to_string(),
        _ => format!("{e} (pass --allow-large to run it anyway)"),
    })
}

/// The error of a run that failed or was stopped (`log`: what was written).
fn run_error(e: MissionError, watch: &Watch, log: &str) -> CliError {
    match signals::received() {
        Some(signal) => CliError::Interrupted {
            signal,
            message: format!("interrupted by {} at t = {:.3} s; {log}", signals::name(signal), watch.t),
        },
        None => CliError::Failed(e.to_string()),
    }
}

/// A run that diverged is an error naming the time.
fn check_finite_run(summary: &Summary, log: &str) -> Result<(), CliError> {
    if summary.stop == crate::sim::Stop::NonFinite.name() {
        return Err(CliError::Failed(format!(
            "the state became non-finite at t = {:.3} s: the integration diverged (likely `simulation.dt` too large for the gains and dynamics, or unbounded `limits`); {log}",
            summary.duration_s
        )));
    }
    Ok(())
}

/// `cfsr run`.
pub fn run(mut args: RunArgs) -> Result<(), CliError> {
    args.scenario = args.scenario.take().or(args.scenario_option.take());
    let scenario = scenario_or(&args.scenario, Scenario::default, args.allow_outside_paths)?;
    let (mcap_role, mcap) = match (&args.mcap, &scenario.output.mcap) {
        (Some(p), _) => ("--mcap", p.clone()),
        (None, Some(p)) => ("the scenario's output.mcap", p.clone()),
        (None, None) => ("the MCAP log", PathBuf::from("cfsr_run.mcap")),
    };
    let mut outputs = vec![paths::Named { role: mcap_role, path: &mcap }];
    outputs.extend(args.summary.iter().map(|p| paths::Named { role: "--summary", path: p }));
    outputs.extend(args.plot.iter().map(|p| paths::Named { role: "--plot", path: p }));
    outputs.extend(args.series.iter().map(|p| paths::Named { role: "--series", path: p }));
    #[cfg(feature = "viz")]
    outputs.extend(args.gif.iter().map(|p| paths::Named { role: "--gif", path: p }));
    let inputs = input_files(&args.scenario, &scenario);
    paths::check_outputs(&named(&inputs), &outputs)?;
    paths::check_directories(&outputs)?;
    #[cfg(feature = "viz")]
    if let Some(dir) = args.frames.as_ref().filter(|d| d.exists() && !d.is_dir()) {
        return Err(format!("--frames: {} exists and is not a directory", dir.display()).into());
    }
    if let Some(series) = &args.series {
        crate::table::Format::from_path(series).map_err(|e| format!("--series: {e}"))?;
    }
    let mission = Mission::new(&scenario).map_err(|e| e.to_string())?;
    check_size(&mission, args.allow_large)?;
    let mut watch = Watch::new(args.quiet);
    if args.plot.is_some() || args.series.is_some() {
        watch.record = Some(crate::mission::RunRecord::new(mission.model()));
    }
    #[cfg(feature = "viz")]
    if args.frames.is_some() || args.gif.is_some() {
        watch.samples = Some(Vec::new());
    }
    signals::install()?;
    let log = format!("MCAP log finished: {}", mcap.display());
    let (summary, _) =
        crate::mission::run_logged(&scenario, &mcap, args.mode, &mut watch).map_err(|e| run_error(e, &watch, &log))?;
    check_finite_run(&summary, &log)?;
    if let Some(path) = &args.summary {
        let text = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?;
        crate::output_file::write_file(path, text.as_bytes()).map_err(|e| format!("--summary: {e}"))?;
    }
    let mut text =
        format!("{}MCAP log: {} (open in Foxglove)", crate::mission::summary_table(&summary), mcap.display());
    if let Some(record) = &watch.record {
        if let Some(path) = &args.plot {
            let title = format!("{}: {} run", scenario.name, summary.mode);
            let figure = crate::mission::run_figure(&title, mission.model(), &scenario.limits, record);
            crate::output_file::write_file(path, figure.to_svg().as_bytes()).map_err(|e| format!("--plot: {e}"))?;
            text += &format!("\nplot: {}", path.display());
        }
        if let Some(path) = &args.series {
            record.write_table(path).map_err(|e| match e {
                crate::table::TableError::Output(e) => format!("--series: {e}"),
                e => format!("--series: cannot write {}: {e}", path.display()),
            })?;
            text += &format!("\nseries: {} ({} steps)", path.display(), record.steps.len());
        }
    }
    #[cfg(feature = "viz")]
    if let Some(samples) = watch.samples.take() {
        use super::render::{write_frames, FramesOut};
        if let Some(dir) = &args.frames {
            text += &format!("\n{}", write_frames(&scenario, &samples, FramesOut::Pngs(dir), args.fps)?);
        }
        if let Some(gif) = &args.gif {
            let out = FramesOut::Gif(gif, GIF_SIZE.0, GIF_SIZE.1);
            let written = write_frames(&scenario, &samples, out, args.fps).map_err(|e| format!("--gif: {e}"))?;
            text += &format!("\n{written}");
        }
    }
    emit(&text)
}

/// `cfsr compare-modes`.
pub fn compare(args: CompareArgs) -> Result<(), CliError> {
    let scenario = scenario_or(&args.scenario, Scenario::default_capture, args.allow_outside_paths)?;
    let plot: &Path = &args.plot;
    let inputs = input_files(&args.scenario, &scenario);
    let mut outputs = vec![paths::Named { role: "--plot", path: plot }];
    outputs.extend(args.json.iter().map(|p| paths::Named { role: "--json", path: p }));
    paths::check_outputs(&named(&inputs), &outputs)?;
    paths::check_directories(&outputs)?;
    check_size(&Mission::new(&scenario).map_err(|e| e.to_string())?, args.allow_large)?;
    let mut watch = Watch::new(args.quiet);
    signals::install()?;
    let (table, summaries) = crate::mission::compare_modes(&scenario, plot, &mut watch)
        .map_err(|e| run_error(e, &watch, "no plot written"))?;
    for s in &summaries {
        check_finite_run(s, &format!("plot of the runs so far: {}", plot.display()))?;
    }
    let mut text = format!("{table}plot: {}", plot.display());
    if let Some(path) = &args.json {
        let doc = serde_json::json!({ "scenario": scenario.name, "modes": summaries });
        let json = serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())?;
        crate::output_file::write_file(path, json.as_bytes()).map_err(|e| format!("--json: {e}"))?;
        text += &format!("\ntable: {}", path.display());
    }
    emit(&text)
}
