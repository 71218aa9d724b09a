//! The host side: the same calls, results on stdout; nothing to measure.

use std::io::Write;
use std::process::ExitCode;

use crate::line::{Line, Sink};
use crate::{Measured, Probe};

/// Buffered stdout.
struct Stdout(std::io::BufWriter<std::io::Stdout>);

impl Sink for Stdout {
    fn line(&mut self, line: &Line) {
        // A closed pipe shows as a short output, which the comparison refuses.
        let _ = self.0.write_all(line.as_bytes()).and_then(|()| self.0.write_all(b"\n"));
    }
}

/// Runs a call without measuring it.
struct Plain;

impl Probe for Plain {
    fn measure(&mut self, f: &mut dyn FnMut() -> cfsr_core::Result<()>) -> (cfsr_core::Result<()>, Measured) {
        (f(), Measured { stack_bytes: None, ticks: None })
    }
}

/// Prints every result; exit status 1 if a call failed.
pub fn main() -> ExitCode {
    let mut out = Stdout(std::io::BufWriter::new(std::io::stdout()));
    let result = crate::run(&mut out, &mut Plain);
    let flushed = out.0.flush();
    match (result, flushed) {
        (Ok(()), Ok(())) => ExitCode::SUCCESS,
        (Err(e), _) => {
            eprintln!("cfsr-firmware (host): {e}");
            ExitCode::FAILURE
        }
        (_, Err(e)) => {
            eprintln!("cfsr-firmware (host): stdout: {e}");
            ExitCode::FAILURE
        }
    }
}
