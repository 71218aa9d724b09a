//! The `cfsr` command-line tool.

use std::io::Read;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use cfsr::core::{robots::default_servicer, Model};

#[derive(Parser)]
#[command(name = "cfsr", version, about = "Controlled-floating space robot simulator and model library")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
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

fn load(urdf: &Option<PathBuf>) -> Result<Model, String> {
    match urdf {
        Some(path) => cfsr::urdf::load_file(path).map_err(|e| e.to_string()),
        None => default_servicer().map_err(|e| e.to_string()),
    }
}

fn run(cli: Cli) -> Result<String, String> {
    match cli.command {
        Command::Eval { urdf, frame } => {
            let model = load(&urdf)?;
            let mut text = String::new();
            std::io::stdin().read_to_string(&mut text).map_err(|e| format!("cannot read stdin: {e}"))?;
            let states: cfsr::eval::States =
                serde_json::from_str(&text).map_err(|e| format!("invalid states JSON: {e}"))?;
            let frame = frame.unwrap_or_else(|| model.frames().last().map(|f| f.name.to_string()).unwrap_or_default());
            let results = cfsr::eval::evaluate(&model, &frame, &states)?;
            serde_json::to_string(&results).map_err(|e| e.to_string())
        }
        Command::ExportUrdf { urdf, output } => {
            let text = cfsr::urdf::to_urdf_string(&load(&urdf)?);
            match output {
                Some(path) => {
                    std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
                    Ok(String::new())
                }
                None => Ok(text),
            }
        }
        Command::Inspect { urdf, seed } => cfsr::inspect::report(&load(&urdf)?, seed).map_err(|e| e.to_string()),
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(out) => {
            if !out.is_empty() {
                println!("{}", out.trim_end());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("cfsr: {}", e.replace('\n', " "));
            ExitCode::FAILURE
        }
    }
}
