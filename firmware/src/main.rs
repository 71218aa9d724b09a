//! cfsr-core onboard (docs/onboard.md): the same fixed calls on the firmware target
//! (thumbv7em-none-eabihf, QEMU mps2-an386, output by semihosting) and on the host (stdout).
//! Each result line is `value <model> <call> <index> <f64 bits>`; tests/onboard/run.sh
//! compares the two runs. The firmware adds the stack high-water mark, the SysTick count and
//! the static memory of each call.
#![cfg_attr(target_os = "none", no_std, no_main)]

mod calls;
mod line;

#[cfg(target_os = "none")]
mod board;
#[cfg(not(target_os = "none"))]
mod host;

use calls::{Call, Case, Workspace};
use line::{Line, Sink};

/// Measures one run of a call: returns the call's result, the stack it used (bytes) and the
/// timer ticks it took, where the platform can measure them.
pub trait Probe {
    /// Runs `f` once and measures it.
    fn measure(&mut self, f: &mut dyn FnMut() -> cfsr_core::Result<()>) -> (cfsr_core::Result<()>, Measured);
}

/// What a [`Probe`] measured (`None` where the platform cannot).
#[derive(Clone, Copy)]
pub struct Measured {
    /// Stack used below the caller's stack pointer (bytes).
    pub stack_bytes: Option<u64>,
    /// Timer ticks (SysTick, core clock).
    pub ticks: Option<u64>,
}

/// Prints `<key> <case> <call> <number>`.
fn figure(sink: &mut impl Sink, key: &str, case: &Case, call: Call, x: u64) {
    let mut line = Line::new();
    line.str(key).str(" ").str(case.label).str(" ").str(call.name()).str(" ").decimal(x);
    sink.line(&line);
}

/// Runs every call of `case`, printing its numbers and figures; the first error stops it.
fn run_case(case: &Case, ws: &mut Workspace, sink: &mut impl Sink, probe: &mut impl Probe) -> cfsr_core::Result<()> {
    calls::reset(case, ws)?;
    for call in Call::ALL {
        let (mut stack_max, mut ticks_total) = (None::<u64>, None::<u64>);
        for _ in 0..call.repeats() {
            let (result, m) = probe.measure(&mut || calls::evaluate(call, case, ws));
            if let Err(e) = result {
                let mut line = Line::new();
                line.str("error ").str(case.label).str(" ").str(call.name());
                sink.line(&line);
                return Err(e);
            }
            stack_max = m.stack_bytes.map(|s| stack_max.map_or(s, |t| t.max(s)));
            ticks_total = m.ticks.map(|t| ticks_total.unwrap_or(0) + t);
        }
        calls::emit(call, case, ws, sink);
        if let Some(s) = stack_max {
            figure(sink, "stack_bytes", case, call, s);
        }
        if let Some(t) = ticks_total {
            figure(sink, "ticks", case, call, t / call.repeats() as u64);
        }
    }
    Ok(())
}

/// Builds both models and runs their calls.
fn run(sink: &mut impl Sink, probe: &mut impl Probe) -> cfsr_core::Result<()> {
    let mut ws = Workspace::new();
    for build in [calls::servicer as fn() -> cfsr_core::Result<Case>, calls::ur5] {
        let case = build()?;
        run_case(&case, &mut ws, sink, probe)?;
    }
    let mut line = Line::new();
    line.str("sizes model ").decimal(core::mem::size_of::<cfsr_core::Model>() as u64);
    line.str(" data ").decimal(core::mem::size_of::<cfsr_core::Data>() as u64);
    line.str(" workspace ").decimal(core::mem::size_of::<Workspace>() as u64);
    line.str(" blob ").decimal(calls::UR5_BLOB.len() as u64);
    sink.line(&line);
    sink.line(Line::new().str("end"));
    Ok(())
}

/// The host entry point.
#[cfg(not(target_os = "none"))]
fn main() -> std::process::ExitCode {
    host::main()
}
