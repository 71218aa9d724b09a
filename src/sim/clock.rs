//! The simulation clock: time is `t0 + k · dt` from an integer step count `k`, never a running
//! sum, so that every part of a run (the simulator, the mission runner, the capture) reads the
//! same time at the same step.

/// `t0 + k · dt` (s) at step `k` since `t0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clock {
    /// Time of step 0 (s).
    t0_s: f64,
    /// Step (s), > 0.
    dt_s: f64,
    /// Steps since `t0_s`.
    step: u64,
}

impl Clock {
    /// Step 0 at `t0_s`, steps of `dt_s` (the caller checks both finite, `dt_s > 0`).
    pub fn new(t0_s: f64, dt_s: f64) -> Self {
        Self { t0_s, dt_s, step: 0 }
    }

    /// The time (s): `t0 + k · dt`.
    pub fn t(&self) -> f64 {
        self.t0_s + self.step as f64 * self.dt_s
    }

    /// The step `dt` (s).
    pub fn dt(&self) -> f64 {
        self.dt_s
    }

    /// Steps since `t0`.
    pub fn step(&self) -> u64 {
        self.step
    }

    /// The clock one step on.
    pub fn next(self) -> Self {
        Self { step: self.step + 1, ..self }
    }
}
