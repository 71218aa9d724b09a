//! Pulse-width modulation of the allocated thrusts (docs/actuators.md#pulse-width-modulation):
//! over a control period `dt`, thruster `j` fires at full thrust from the start of the period
//! for `t_on = I_j / max_thrust`, where `I_j = u_j dt + c_j` is the impulse asked for plus the
//! impulse carried from earlier periods. An on-time below `min_on_time` is not fired and its
//! whole impulse carries to the next period; one above `dt` is cut to `dt` and the excess
//! carries (sigma-delta modulation: over many periods the delivered impulse follows the
//! commanded one, within one minimum impulse bit).

use super::{propellant_kg, ThrusterLayout, MAX_THRUSTERS};
use crate::{Error, Result};

/// The on-times of one control period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PulseTrain {
    /// Length of the period (s).
    pub period_s: f64,
    /// On-time of each thruster (s), 0 or in `[min_on_time, period]`; first `n` entries.
    pub on_time_s: [f64; MAX_THRUSTERS],
    /// Number of thrusters.
    pub len: usize,
}

impl PulseTrain {
    /// No thruster fires for `period_s`.
    pub fn off(len: usize, period_s: f64) -> Self {
        Self { period_s, on_time_s: [0.0; MAX_THRUSTERS], len: len.min(MAX_THRUSTERS) }
    }

    /// Number of thrusters that fire in the period.
    pub fn firings(&self) -> usize {
        self.on_time_s[..self.len].iter().filter(|&&t| t > 0.0).count()
    }

    /// Propellant (kg) the period burns: `Σ max_thrust · t_on / (Isp g0)`, with the thrust each
    /// thruster delivers (its magnitude error included).
    pub fn propellant_kg(&self, layout: &ThrusterLayout) -> f64 {
        let thrusters = layout.thrusters().iter().zip(&self.on_time_s[..self.len]);
        thrusters.map(|(t, &on)| propellant_kg(t.max_thrust_n * (1.0 + t.magnitude_error) * on, t.isp_s)).sum()
    }

    /// The base wrench (N; N m about the base origin, base axes) at `t_s` after the start of
    /// the period: the sum of the firing wrenches of the thrusters still on (`t_s < t_on`).
    pub fn wrench_b_at(&self, layout: &ThrusterLayout, t_s: f64) -> [f64; 6] {
        let mut w = [0.0; 6];
        for (t, _) in layout.thrusters().iter().zip(&self.on_time_s[..self.len]).filter(|(_, &on)| t_s < on) {
            for (x, f) in w.iter_mut().zip(t.firing_wrench_b()) {
                *x += f;
            }
        }
        w
    }

    /// The times within the period (s, ascending, each in `(0, period)`) at which a thruster
    /// switches off, written to the front of `times`; returns how many. Between two of them
    /// (and the period's ends) the base wrench is constant: integrate each piece separately.
    pub fn switch_times_s(&self, times: &mut [f64; MAX_THRUSTERS]) -> usize {
        let mut m = 0;
        for &on in &self.on_time_s[..self.len] {
            if on > 0.0 && on < self.period_s && !times[..m].contains(&on) {
                times[m] = on;
                m += 1;
            }
        }
        times[..m].sort_unstable_by(f64::total_cmp);
        m
    }
}

/// Pulse-width modulator of a layout, holding the impulse carried between periods.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PulseModulator {
    period_s: f64,
    carry_ns: [f64; MAX_THRUSTERS],
    len: usize,
}

impl PulseModulator {
    /// A modulator of period `period_s` (s, finite > 0) for `layout`; every thruster's
    /// `min_on_time` must not exceed the period.
    pub fn new(layout: &ThrusterLayout, period_s: f64) -> Result<Self> {
        if !(period_s.is_finite() && period_s > 0.0) {
            return Err(Error::NonFinite { what: "period_s", index: 0 });
        }
        if let Some(index) = layout.thrusters().iter().position(|t| t.min_on_time_s > period_s) {
            return Err(Error::InvalidThruster {
                index,
                key: "min_on_time",
                reason: "at most the control period dt (s)",
            });
        }
        Ok(Self { period_s, carry_ns: [0.0; MAX_THRUSTERS], len: layout.len() })
    }

    /// The impulse (N s) carried into the next period, per thruster.
    pub fn carry_ns(&self) -> &[f64] {
        &self.carry_ns[..self.len]
    }

    /// Forgets the carried impulse (thrusters switched off, as in free-floating).
    pub fn reset(&mut self) {
        self.carry_ns = [0.0; MAX_THRUSTERS];
    }

    /// The on-times of the next period for the thrusts `thrust_n` (N, one per thruster, each
    /// in `[0, max_thrust]`, as [`super::allocate`] gives), updating the carried impulse.
    pub fn modulate(&mut self, layout: &ThrusterLayout, thrust_n: &[f64]) -> Result<PulseTrain> {
        if thrust_n.len() != self.len || layout.len() != self.len {
            return Err(Error::WrongLength { what: "thrust_n", expected: self.len, got: thrust_n.len() });
        }
        if let Some(index) =
            thrust_n.iter().zip(layout.thrusters()).position(|(&u, t)| !(u >= 0.0 && u <= t.max_thrust_n))
        {
            return Err(Error::NonFinite { what: "thrust_n", index });
        }
        let dt = self.period_s;
        let mut train = PulseTrain::off(self.len, dt);
        for (j, (t, &u)) in layout.thrusters().iter().zip(thrust_n).enumerate() {
            let impulse = u * dt + self.carry_ns[j];
            let on = (impulse / t.max_thrust_n).min(dt);
            if on > 0.0 && on >= t.min_on_time_s {
                train.on_time_s[j] = on;
                self.carry_ns[j] = impulse - on * t.max_thrust_n;
            } else {
                self.carry_ns[j] = impulse;
            }
        }
        Ok(train)
    }
}
