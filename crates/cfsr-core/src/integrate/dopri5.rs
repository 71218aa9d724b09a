use super::{configuration_rate, normalize_configuration, stage_acceleration, ForceProvider, StageForces};
use crate::{config::check_vector, Data, Error, Model, Result, MAX_NQ, MAX_NV};

/// Error tolerances of the adaptive integrator: a component is accurate enough when its
/// local error estimate is below `absolute + relative · |x|`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub relative: f64,
    /// Absolute tolerance (state units: m, rad, m/s, rad/s).
    pub absolute: f64,
}

/// What an adaptive integration did.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct AdaptiveStats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected (retried) steps.
    pub rejected: usize,
    /// Last accepted step size (s): a good first step for a continuation.
    pub last_step: f64,
}

// Dormand & Prince (1980) RK5(4)7M coefficients.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// Fifth-order weights (the last stage row of `A`, so stage 7 is the new point).
const B5: [f64; 7] = [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0];
/// Fifth minus embedded fourth-order weights: the local error estimate.
const E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];

/// Adaptive Dormand–Prince 5(4) integration of the equations of motion from `t0` to `t1`, in
/// place on `(q, v)`, for long coasts (docs/model.md#dp54). Same embedding, stage
/// projection and control evaluation as [`super::rk4_step`]; the step size follows the usual
/// error-per-step controller (safety 0.9, growth within [0.2, 5]), starting from `h0`.
/// Fails with [`Error::StepSizeUnderflow`] when the step would fall below 1e-12 (t1 − t0)
/// or after `max_steps` attempts.
#[allow(clippy::too_many_arguments)]
pub fn dopri5_advance<C>(
    model: &Model,
    data: &mut Data,
    environment: Option<&dyn ForceProvider>,
    t0: f64,
    t1: f64,
    q: &mut [f64],
    v: &mut [f64],
    mut control: C,
    tolerances: Tolerances,
    h0: f64,
    max_steps: usize,
) -> Result<AdaptiveStats>
where
    C: FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<()>,
{
    let (nq, nv) = (model.nq(), model.nv());
    check_vector("q", q, nq)?;
    check_vector("v", v, nv)?;
    check_vector("t0, t1, h0, tolerances", &[t0, t1, h0, tolerances.relative, tolerances.absolute], 5)?;
    if !(t1 > t0 && h0 > 0.0 && tolerances.relative >= 0.0 && tolerances.absolute >= 0.0)
        || tolerances.relative + tolerances.absolute <= 0.0
    {
        return Err(Error::InvalidIntegrationSettings);
    }
    let mut kq = [[0.0; MAX_NQ]; 7];
    let mut kv = [[0.0; MAX_NV]; 7];
    let mut qs = [0.0; MAX_NQ];
    let mut vs = [0.0; MAX_NV];
    let mut stats = AdaptiveStats::default();
    let mut forces = StageForces::default();
    let mut sharing =
        |t: f64, q: &[f64], v: &[f64], tau: &mut [f64], _: &mut StageForces| control(t, q, v, tau).map(|()| false);
    let (mut t, mut h) = (t0, h0.min(t1 - t0));
    let h_min = 1e-12 * (t1 - t0);
    while t < t1 {
        if stats.accepted + stats.rejected >= max_steps || h < h_min {
            return Err(Error::StepSizeUnderflow { t });
        }
        let h_step = h.min(t1 - t);
        for s in 0..7 {
            for i in 0..nq {
                qs[i] = q[i] + h_step * (0..s).map(|j| A[s][j] * kq[j][i]).sum::<f64>();
            }
            for i in 0..nv {
                vs[i] = v[i] + h_step * (0..s).map(|j| A[s][j] * kv[j][i]).sum::<f64>();
            }
            configuration_rate(model, &qs[..nq], &vs[..nv], &mut kq[s][..nq])?;
            normalize_configuration(model, &mut qs[..nq])?;
            let (t_s, q_s, v_s) = (t + C[s] * h_step, &qs[..nq], &vs[..nv]);
            let accel = stage_acceleration(model, data, environment, t_s, q_s, v_s, &mut sharing, &mut forces)?;
            kv[s][..nv].copy_from_slice(accel);
        }
        // Error norm (RMS of the scaled estimates) over q and v.
        let mut sum = 0.0;
        let mut scaled = |x: f64, k: &dyn Fn(usize) -> f64| {
            let err = h_step * (0..7).map(|s| E[s] * k(s)).sum::<f64>();
            let tol = tolerances.absolute + tolerances.relative * x.abs();
            sum += (err / tol) * (err / tol);
        };
        for i in 0..nq {
            scaled(q[i], &|s| kq[s][i]);
        }
        for i in 0..nv {
            scaled(v[i], &|s| kv[s][i]);
        }
        let err = crate::math::sqrt(sum / (nq + nv) as f64);
        if !err.is_finite() {
            return Err(Error::NonFinite { what: "integration error estimate", index: 0 });
        }
        let factor = if err == 0.0 { 5.0 } else { (0.9 * libm::pow(err, -0.2)).clamp(0.2, 5.0) };
        if err <= 1.0 {
            for i in 0..nq {
                q[i] += h_step * (0..7).map(|s| B5[s] * kq[s][i]).sum::<f64>();
            }
            for i in 0..nv {
                v[i] += h_step * (0..7).map(|s| B5[s] * kv[s][i]).sum::<f64>();
            }
            normalize_configuration(model, q)?;
            t += h_step;
            stats.accepted += 1;
            stats.last_step = h_step;
        } else {
            stats.rejected += 1;
        }
        h = h_step * factor;
    }
    Ok(stats)
}
