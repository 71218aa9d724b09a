//! Heap allocations per mission step after start-up (docs/performance.md#allocations): a
//! counting global allocator around the system one, the built-in scenario stepped with
//! [`MissionRun`] (evaluate then advance, no log), and the same scenario flown with its MCAP
//! log ([`cfsr::mission::run_logged`]).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use cfsr::mission::{Mission, MissionRun, Scenario};

/// The system allocator, counting every allocation and reallocation of the calling thread
/// (the test harness and the other tests run on other threads).
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// Allocations made so far by the calling thread.
fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

// SAFETY: forwards every call unchanged to `System`, which upholds the `GlobalAlloc` contract.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        // SAFETY: the caller's `layout` is passed through as received.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was allocated by `System` with `layout` (through this allocator).
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|n| n.set(n.get() + 1));
        // SAFETY: `ptr` and `layout` come from this allocator, as `System.realloc` requires.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by each mission step after the first `warm_up`, to the end of the run.
fn allocations_per_step(run: &mut MissionRun, warm_up: usize) -> Vec<usize> {
    for _ in 0..warm_up {
        run.evaluate(None).unwrap();
        run.advance(None).unwrap();
    }
    let mut counts = Vec::with_capacity(run.steps());
    loop {
        let before = allocations();
        run.evaluate(None).unwrap();
        if run.is_finished() {
            break;
        }
        run.advance(None).unwrap();
        counts.push(allocations() - before);
    }
    counts
}

#[test]
fn a_mission_step_allocates_nothing_after_start_up() {
    let mission = Mission::new(&Scenario::default()).unwrap();
    let mut run = MissionRun::new(mission, None).unwrap();
    // Every step of the built-in scenario after the first ten: approach, reach and capture.
    let counts = allocations_per_step(&mut run, 10);
    assert_eq!(counts.len(), run.steps() - 10);
    let allocating: Vec<(usize, usize)> = counts.iter().copied().enumerate().filter(|&(_, n)| n > 0).collect();
    let total: usize = counts.iter().sum();
    assert!(
        total == 0,
        "{total} allocations in {} steps; first (step, count): {:?}",
        allocating.len(),
        &allocating[..allocating.len().min(8)]
    );
}

/// The allocation counter at each `step` callback of a logged run, and at each `sample`
/// callback (made before the sample goes into the log).
struct LoggedRunCounts {
    at_step: Vec<usize>,
    at_sample: Vec<(usize, usize)>,
}

impl cfsr::mission::RunObserver for LoggedRunCounts {
    /// Reads the counter before step `k`.
    fn step(&mut self, _k: usize, _steps: usize, _t: f64) -> Result<(), cfsr::mission::MissionError> {
        self.at_step.push(allocations());
        Ok(())
    }

    /// Reads the counter before the sample is logged.
    fn sample(&mut self, _sample: &cfsr::mission::StepSample) -> Result<(), cfsr::mission::MissionError> {
        self.at_sample.push((self.at_step.len() - 1, allocations()));
        Ok(())
    }
}

#[test]
fn with_the_mcap_log_most_steps_allocate_nothing() {
    let scenario = Scenario::default();
    let dir = std::env::temp_dir().join(format!("cfsr_allocations_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Reserved for every step, so that the counts themselves do not allocate.
    let mut counts = LoggedRunCounts { at_step: Vec::with_capacity(8192), at_sample: Vec::with_capacity(2048) };
    let started = std::time::Instant::now();
    cfsr::mission::run_logged(&scenario, &dir.join("run.mcap"), None, &mut counts).unwrap();
    let elapsed_s = started.elapsed().as_secs_f64();
    std::fs::remove_dir_all(&dir).unwrap();
    let sampled: std::collections::BTreeMap<usize, usize> = counts.at_sample.iter().copied().collect();
    let (mut quiet_allocating, mut per_sample) = (Vec::new(), Vec::new());
    for (k, w) in counts.at_step.windows(2).enumerate().skip(10) {
        match sampled.get(&k) {
            // Evaluation (and a due flush of the log) before the sample; the sample and the RK4 step after.
            Some(&at) => per_sample.push((at - w[0], w[1] - at)),
            None if w[1] > w[0] => quiet_allocating.push((k, w[1] - w[0])),
            None => {}
        }
    }
    // Every `log_every`-th step from step 10 is sampled (the last step has no RK4 step after it).
    assert_eq!(per_sample.len(), (counts.at_step.len() - 11) / scenario.simulation.log_every);
    // The log is flushed (its chunk closed) every 500 ms of wall time: that step allocates.
    let flushes = (elapsed_s / 0.5) as usize + 1;
    let most = per_sample.iter().map(|&(_, after)| after).max().unwrap_or(0);
    let allocating_samples = per_sample.iter().filter(|&&(_, after)| after > 0).count();
    eprintln!(
        "unsampled steps allocating {quiet_allocating:?} (<= {flushes} flushes); {allocating_samples} of {} logged \
         samples allocate, at most {most}",
        per_sample.len()
    );
    assert!(quiet_allocating.len() <= flushes, "{quiet_allocating:?}");
    assert!(per_sample.iter().filter(|&&(before, _)| before > 0).count() <= flushes, "{per_sample:?}");
    // The marker messages are rewritten in place: most logged samples allocate nothing. What
    // remains is the mcap writer's (its per-chunk message indexes growing, a chunk closing:
    // 169 of 1498 samples, at most 38 allocations, when measured).
    assert!(
        allocating_samples * 4 <= per_sample.len(),
        "{allocating_samples} of {} samples allocate",
        per_sample.len()
    );
    assert!(most <= 64, "{most} allocations in one logged sample");
}
