//! One control period integrated under a pulse train (docs/actuators.md#integration): the
//! period is split at the thrusters' switch-off times and each piece, over which the thruster
//! wrench is constant, gets one RK4 step. The force is integrated over its on-time, not
//! averaged over the period.

use super::{PulseTrain, ThrusterLayout, MAX_THRUSTERS};
use crate::{integrate::rk4_step, integrate::ForceProvider, Data, Model, Result, MAX_NQ, MAX_NV};

/// Integrates the period `[t, t + train.period_s]` from `(q, v)` into `(q_next, v_next)`:
/// `control(t, q, v, tau)` writes the rest of the generalized force (public layout; evaluated
/// at every stage time) and the thrusters of `layout` add their firing wrench to the base
/// entries (`tau[0..6]`, base axes) while `train` has them on. `environment` as
/// [`rk4_step`].
#[allow(clippy::too_many_arguments)]
pub fn rk4_pulsed_period<C>(
    model: &Model,
    data: &mut Data,
    environment: Option<&dyn ForceProvider>,
    (layout, train): (&ThrusterLayout, &PulseTrain),
    t: f64,
    (q, v): (&[f64], &[f64]),
    mut control: C,
    (q_next, v_next): (&mut [f64], &mut [f64]),
) -> Result<()>
where
    C: FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<()>,
{
    let (nq, nv) = (model.nq(), model.nv());
    let mut switches = [0.0; MAX_THRUSTERS];
    let m = train.switch_times_s(&mut switches);
    let (mut qa, mut va) = ([0.0; MAX_NQ], [0.0; MAX_NV]);
    crate::config::check_vector("q", q, nq)?;
    crate::config::check_vector("v", v, nv)?;
    qa[..nq].copy_from_slice(q);
    va[..nv].copy_from_slice(v);
    let mut start = 0.0;
    for &end in switches[..m].iter().chain(core::iter::once(&train.period_s)) {
        let wrench = train.wrench_b_at(layout, start);
        let (qb, vb) = (&mut q_next[..], &mut v_next[..]);
        let law = |ts: f64, qs: &[f64], vs: &[f64], tau: &mut [f64]| {
            control(ts, qs, vs, tau)?;
            tau.iter_mut().zip(wrench).for_each(|(x, w)| *x += w);
            Ok(())
        };
        rk4_step(model, data, environment, t + start, end - start, &qa[..nq], &va[..nv], law, qb, vb)?;
        qa[..nq].copy_from_slice(&q_next[..nq]);
        va[..nv].copy_from_slice(&v_next[..nv]);
        start = end;
    }
    Ok(())
}
