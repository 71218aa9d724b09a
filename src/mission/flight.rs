//! Flying a mission to its end: the step loop over [`MissionRun`] and what it reports to
//! its observer (every step for progress and cancellation, the logged samples).

use super::{ControlHook, Mission, MissionError, MissionRun, Series, StepSample, Summary};
use crate::core::control::OperationMode;

impl Mission {
    /// Runs the scenario (in `mode_override` for the whole run if given), calling `observer`
    /// on the initial state and every `log_every` steps (and the last). Returns the metrics;
    /// no per-step series is kept (`None`: memory does not grow with the steps).
    pub fn run(
        &self,
        mode_override: Option<OperationMode>,
        observer: &mut dyn FnMut(&StepSample) -> Result<(), MissionError>,
    ) -> Result<(Summary, Option<Series>), MissionError> {
        self.run_with_hook(mode_override, None, observer)
    }

    /// [`Mission::run`] with a user control law `hook(t, q, v, tau)` that receives the built-in
    /// controller's generalized force in `tau` and may change or replace it (evaluated at the
    /// stage times, and at each step start for the metrics).
    pub fn run_with_hook(
        &self,
        mode_override: Option<OperationMode>,
        hook: Option<&mut ControlHook<'_>>,
        observer: &mut dyn FnMut(&StepSample) -> Result<(), MissionError>,
    ) -> Result<(Summary, Option<Series>), MissionError> {
        self.run_observed(mode_override, hook, &mut SamplesOnly(observer))
    }

    /// [`Mission::run_with_hook`] reporting to a [`RunObserver`]: its `step` is called before
    /// every step (progress, cancellation: an error there stops the run), its `sample` on the
    /// logged steps. The per-step series is returned if the observer
    /// [wants it](RunObserver::wants_series).
    pub fn run_observed(
        &self,
        mode_override: Option<OperationMode>,
        mut hook: Option<&mut ControlHook<'_>>,
        observer: &mut dyn RunObserver,
    ) -> Result<(Summary, Option<Series>), MissionError> {
        let log_every = self.scenario.simulation.log_every;
        let mut run = if observer.wants_series() {
            MissionRun::with_series(self.clone(), mode_override)?
        } else {
            MissionRun::new(self.clone(), mode_override)?
        };
        loop {
            let k = run.step_index();
            let last = k == run.steps();
            observer.step(k, run.steps(), run.t())?;
            let sample = run.evaluate(hook.as_deref_mut())?;
            if k % log_every == 0 || last {
                observer.sample(&sample)?;
            }
            if run.is_finished() {
                break;
            }
            run.advance_polled(hook.as_deref_mut(), &mut |t| observer.poll(t))?;
            if run.is_finished() {
                break;
            }
        }
        Ok(run.finish())
    }
}

/// What a run reports as it goes ([`Mission::run_observed`]).
pub trait RunObserver {
    /// Called before step `k` of `steps` (k = 0 is the initial state) at time `t` (s); an
    /// error stops the run with that error.
    fn step(&mut self, k: usize, steps: usize, t: f64) -> Result<(), MissionError>;
    /// Called on the initial state, every `simulation.log_every` steps and the last.
    fn sample(&mut self, sample: &StepSample) -> Result<(), MissionError>;
    /// Called inside a step at time `t` (s) that has substeps: before every substep of the
    /// compliant grasp, which may take many (docs/reliability.md#signals); an error stops the
    /// run with that error. By default it does nothing: an observer that stops runs in
    /// [`step`](Self::step) should check the same condition here.
    fn poll(&mut self, _t: f64) -> Result<(), MissionError> {
        Ok(())
    }
    /// Whether the run keeps the per-step [`Series`] for this caller (about 32 bytes a step);
    /// by default it does not, and a run's memory is bounded by what the observer keeps of
    /// its samples.
    fn wants_series(&self) -> bool {
        false
    }
}

/// A sample callback as a [`RunObserver`] that ignores the steps.
struct SamplesOnly<'a>(&'a mut dyn FnMut(&StepSample) -> Result<(), MissionError>);

impl RunObserver for SamplesOnly<'_> {
    /// Steps are not reported.
    fn step(&mut self, _k: usize, _steps: usize, _t: f64) -> Result<(), MissionError> {
        Ok(())
    }

    /// Passes the sample on.
    fn sample(&mut self, sample: &StepSample) -> Result<(), MissionError> {
        (self.0)(sample)
    }
}
