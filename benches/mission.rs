//! `cargo bench --bench mission`: the built-in scenario (150 s at 50 Hz, controlled-floating
//! approach and capture, orbital environment). Ids `mission/step` (one mission step:
//! controller evaluation, arm reaction and metrics, then one RK4 step; no log),
//! `mission/run` (the whole run, no log) and `mission/run_mcap` (the whole run with its MCAP
//! log, as `cfsr run --quiet`). Real-time factor = 150 s / the run's time.
use std::hint::black_box;

use cfsr::mission::{run_logged, Mission, MissionError, MissionRun, RunObserver, Scenario, StepSample};
use criterion::{criterion_group, criterion_main, Criterion};

/// Ignores progress and samples (the run's own work only).
struct Silent;

impl RunObserver for Silent {
    /// Nothing to report.
    fn step(&mut self, _k: usize, _steps: usize, _t: f64) -> Result<(), MissionError> {
        Ok(())
    }

    /// Nothing to record.
    fn sample(&mut self, _sample: &StepSample) -> Result<(), MissionError> {
        Ok(())
    }
}

/// The three mission benchmarks.
fn mission(c: &mut Criterion) {
    let scenario = Scenario::default();
    let mission = Mission::new(&scenario).unwrap();
    let mut group = c.benchmark_group("mission");
    // One step, cycling through the run (restarted at its end) so that every phase counts.
    let mut run = MissionRun::new(mission.clone(), None).unwrap();
    group.bench_function("step", |b| {
        b.iter(|| {
            if run.step_index() + 1 >= run.steps() {
                run = MissionRun::new(mission.clone(), None).unwrap();
            }
            run.evaluate(None).unwrap();
            run.advance(None).unwrap();
            black_box(run.q()[0])
        })
    });
    group.sample_size(10);
    group.bench_function("run", |b| {
        b.iter(|| black_box(mission.run_observed(None, None, &mut Silent).unwrap().0.final_ee_error_m))
    });
    let dir = std::env::temp_dir().join(format!("cfsr-bench-mission-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mcap = dir.join("run.mcap");
    group.bench_function("run_mcap", |b| {
        b.iter(|| black_box(run_logged(&scenario, &mcap, None, &mut Silent).unwrap().0.final_ee_error_m))
    });
    group.finish();
    std::fs::remove_dir_all(&dir).unwrap();
}

criterion_group!(benches, mission);
criterion_main!(benches);
