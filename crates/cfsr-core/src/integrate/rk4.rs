use super::{configuration_rate, normalize_configuration, stage_acceleration, ForceProvider, StageForces};
use crate::{config::check_vector, Data, Error, Model, Result, MAX_NQ, MAX_NV};

/// One fixed-step classical RK4 step of the equations of motion (docs/model.md#integrators) on
/// `x = (q, v)`, from time `t` to `t + h`, into `q_next`, `v_next`.
///
/// `environment`: what moves the reference frame and pushes on the bodies, for example an
/// [`crate::orbit::Environment`] (`None`: inertial reference frame, free space).
/// `control(t, q, v, tau)` writes the generalized force (public layout) and is evaluated at
/// every stage time; a zero-order hold is a closure that ignores its arguments. Inside the
/// stages `R` is built from `Q/|Q|`; after the step the quaternion (and every continuous
/// joint's `(cos, sin)` pair) is projected back to unit norm.
#[allow(clippy::too_many_arguments)]
pub fn rk4_step<C>(
    model: &Model,
    data: &mut Data,
    environment: Option<&dyn ForceProvider>,
    t: f64,
    h: f64,
    q: &[f64],
    v: &[f64],
    mut control: C,
    q_next: &mut [f64],
    v_next: &mut [f64],
) -> Result<()>
where
    C: FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<()>,
{
    let sharing =
        |t: f64, q: &[f64], v: &[f64], tau: &mut [f64], _: &mut StageForces| control(t, q, v, tau).map(|()| false);
    rk4_step_sharing(model, data, environment, t, h, q, v, sharing, q_next, v_next)
}

/// [`rk4_step`] with a control law `control(t, q, v, tau, forces)` that may hand the stage the
/// environment's action at the stage state: when it returns `true` it has written into
/// `forces` what `environment` gives at `(t, q, v)` (as
/// [`crate::control::Controller::compute_sharing`] does with the same provider), and the stage
/// runs the ABA with it instead of evaluating the forward kinematics and the forces again;
/// `false` leaves them to the stage. Same result as [`rk4_step`], bit for bit, when the law
/// keeps that contract.
#[allow(clippy::too_many_arguments)]
pub fn rk4_step_sharing<C>(
    model: &Model,
    data: &mut Data,
    environment: Option<&dyn ForceProvider>,
    t: f64,
    h: f64,
    q: &[f64],
    v: &[f64],
    mut control: C,
    q_next: &mut [f64],
    v_next: &mut [f64],
) -> Result<()>
where
    C: FnMut(f64, &[f64], &[f64], &mut [f64], &mut StageForces) -> Result<bool>,
{
    let (nq, nv) = (model.nq(), model.nv());
    check_vector("q", q, nq)?;
    check_vector("v", v, nv)?;
    check_vector("t, h", &[t, h], 2)?;
    for (what, x, n) in [("q_next", &*q_next, nq), ("v_next", &*v_next, nv)] {
        if x.len() != n {
            return Err(Error::WrongLength { what, expected: n, got: x.len() });
        }
    }
    let mut qd = [[0.0; MAX_NQ]; 4];
    let mut vd = [[0.0; MAX_NV]; 4];
    let mut qs = [0.0; MAX_NQ];
    let mut vs = [0.0; MAX_NV];
    let mut forces = StageForces::default();
    let stages = [(0.0, 0.0), (0.5, 0.5), (0.5, 0.5), (1.0, 1.0)];
    for (s, &(c, a)) in stages.iter().enumerate() {
        for i in 0..nq {
            qs[i] = q[i] + if s == 0 { 0.0 } else { a * h * qd[s - 1][i] };
        }
        for i in 0..nv {
            vs[i] = v[i] + if s == 0 { 0.0 } else { a * h * vd[s - 1][i] };
        }
        let (qs_used, vs_used) = (&mut qs[..nq], &vs[..nv]);
        configuration_rate(model, qs_used, vs_used, &mut qd[s][..nq])?;
        normalize_configuration(model, qs_used)?;
        let accel =
            stage_acceleration(model, data, environment, t + c * h, qs_used, vs_used, &mut control, &mut forces)?;
        // `accel` holds nv entries: zipped, the copy has no length check to fail.
        for (d, &x) in vd[s].iter_mut().zip(accel) {
            *d = x;
        }
    }
    for i in 0..nq {
        q_next[i] = q[i] + h / 6.0 * (qd[0][i] + 2.0 * qd[1][i] + 2.0 * qd[2][i] + qd[3][i]);
    }
    for i in 0..nv {
        v_next[i] = v[i] + h / 6.0 * (vd[0][i] + 2.0 * vd[1][i] + 2.0 * vd[2][i] + vd[3][i]);
    }
    normalize_configuration(model, q_next)
}
