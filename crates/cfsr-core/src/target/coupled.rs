//! One RK4 step of the servicer and the target coupled by the compliant grasp
//! (docs/capture.md#compliant-grasp): the same stages as [`crate::integrate::rk4_step`] on the
//! joint state, with the grasp wrench added, equal and opposite, to both bodies.

use super::{grasp_wrench, BodyState, Grasp, GraspWrench, TargetBody};
use crate::{
    dynamics::{aba, ExternalForces, RootMotion},
    integrate::{configuration_rate, normalize_configuration, ForceProvider},
    kinematics::forward_kinematics,
    Data, Error, Model, Result, MAX_NQ, MAX_NV,
};

/// The two coupled bodies: the servicer (its model, environment and end-effector frame), the
/// target body, and the grasp between them.
#[derive(Clone, Copy)]
pub struct Coupling<'a> {
    /// The servicer.
    pub servicer: &'a Model,
    /// What acts on the servicer (`None`: inertial frame, free space).
    pub environment: Option<&'a dyn ForceProvider>,
    /// End-effector frame index of the servicer.
    pub end_effector: usize,
    /// The target body (its own environment inside).
    pub target: &'a TargetBody,
    /// The engaged grasp.
    pub grasp: &'a Grasp,
}

/// Servicer and target accelerations at one stage; returns the grasp wrench.
#[allow(clippy::too_many_arguments)]
fn stage<C>(
    c: &Coupling<'_>,
    data: &mut Data,
    data_t: &mut Data,
    t: f64,
    (q, v): (&[f64], &[f64]),
    target: &BodyState,
    control: &mut C,
    (accel, accel_t): (&mut [f64], &mut [f64]),
) -> Result<GraspWrench>
where
    C: FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<()>,
{
    let m = c.servicer;
    let ee_body = m.frames().get(c.end_effector).ok_or(Error::UnknownFrame { index: c.end_effector })?.body;
    let wrench = grasp_wrench(m, data, q, v, c.end_effector, target, c.grasp)?;
    let mut tau = [0.0; MAX_NV];
    control(t, q, v, &mut tau[..m.nv()])?;
    forward_kinematics(m, data, q)?;
    let mut fext = ExternalForces::zero();
    let root = match c.environment {
        Some(env) => env.forces(m, data, t, v, &mut fext)?,
        None => RootMotion::INERTIAL,
    };
    fext.add_in_reference_frame(m, data, ee_body, &wrench.point_t, &-wrench.force_t, &-wrench.torque_t)?;
    accel.copy_from_slice(aba(m, data, q, v, &tau[..m.nv()], &root, Some(&fext))?);

    let mt = c.target.model();
    forward_kinematics(mt, data_t, &target.q)?;
    let mut fext_t = ExternalForces::zero();
    let root_t = match c.target.environment() {
        Some(env) => env.forces(mt, data_t, t, &target.v, &mut fext_t)?,
        None => RootMotion::INERTIAL,
    };
    fext_t.add_in_reference_frame(mt, data_t, 0, &wrench.point_t, &wrench.force_t, &wrench.torque_t)?;
    accel_t.copy_from_slice(aba(mt, data_t, &target.q, &target.v, &[0.0; 6], &root_t, Some(&fext_t))?);
    Ok(wrench)
}

/// One classical RK4 step from `t` to `t + h` of the servicer `(q, v)` and the `target`
/// coupled by the grasp, into `q_next`, `v_next`; returns the target's next state and the
/// grasp wrench at the start of the step. `control(t, q, v, tau)` writes the servicer's
/// generalized force (public layout) at every stage. Quaternions are projected back to unit
/// norm after the step, as [`crate::integrate::rk4_step`] does.
#[allow(clippy::too_many_arguments)]
pub fn coupled_rk4_step<C>(
    coupling: &Coupling<'_>,
    data: &mut Data,
    data_t: &mut Data,
    t: f64,
    h: f64,
    (q, v): (&[f64], &[f64]),
    target: &BodyState,
    mut control: C,
    (q_next, v_next): (&mut [f64], &mut [f64]),
) -> Result<(BodyState, GraspWrench)>
where
    C: FnMut(f64, &[f64], &[f64], &mut [f64]) -> Result<()>,
{
    let m = coupling.servicer;
    let mt = coupling.target.model();
    let (nq, nv) = (m.nq(), m.nv());
    crate::config::check_vector("q", q, nq)?;
    crate::config::check_vector("v", v, nv)?;
    crate::config::check_vector("t, h", &[t, h], 2)?;
    for (what, x, n) in [("q_next", &*q_next, nq), ("v_next", &*v_next, nv)] {
        if x.len() != n {
            return Err(Error::WrongLength { what, expected: n, got: x.len() });
        }
    }
    let mut qd = [[0.0; MAX_NQ]; 4];
    let mut vd = [[0.0; MAX_NV]; 4];
    let mut qtd = [[0.0; 7]; 4];
    let mut vtd = [[0.0; 6]; 4];
    let mut qs = [0.0; MAX_NQ];
    let mut vs = [0.0; MAX_NV];
    let mut first = None;
    for (s, &a) in [0.0, 0.5, 0.5, 1.0].iter().enumerate() {
        let mut ts = *target;
        for i in 0..nq {
            qs[i] = q[i] + if s == 0 { 0.0 } else { a * h * qd[s - 1][i] };
        }
        for i in 0..nv {
            vs[i] = v[i] + if s == 0 { 0.0 } else { a * h * vd[s - 1][i] };
        }
        if s > 0 {
            ts.q.iter_mut().zip(&qtd[s - 1]).for_each(|(x, d)| *x += a * h * d);
            ts.v.iter_mut().zip(&vtd[s - 1]).for_each(|(x, d)| *x += a * h * d);
        }
        configuration_rate(m, &qs[..nq], &vs[..nv], &mut qd[s][..nq])?;
        normalize_configuration(m, &mut qs[..nq])?;
        configuration_rate(mt, &ts.q, &ts.v, &mut qtd[s])?;
        normalize_configuration(mt, &mut ts.q)?;
        let (vd_s, vtd_s) = (&mut vd[s][..nv], &mut vtd[s]);
        let w = stage(coupling, data, data_t, t + a * h, (&qs[..nq], &vs[..nv]), &ts, &mut control, (vd_s, vtd_s))?;
        first.get_or_insert(w);
    }
    for i in 0..nq {
        q_next[i] = q[i] + h / 6.0 * (qd[0][i] + 2.0 * qd[1][i] + 2.0 * qd[2][i] + qd[3][i]);
    }
    for i in 0..nv {
        v_next[i] = v[i] + h / 6.0 * (vd[0][i] + 2.0 * vd[1][i] + 2.0 * vd[2][i] + vd[3][i]);
    }
    normalize_configuration(m, q_next)?;
    let mut next = *target;
    for (i, x) in next.q.iter_mut().enumerate() {
        *x += h / 6.0 * (qtd[0][i] + 2.0 * qtd[1][i] + 2.0 * qtd[2][i] + qtd[3][i]);
    }
    for (i, x) in next.v.iter_mut().enumerate() {
        *x += h / 6.0 * (vtd[0][i] + 2.0 * vtd[1][i] + 2.0 * vtd[2][i] + vtd[3][i]);
    }
    normalize_configuration(mt, &mut next.q)?;
    let wrench = first.ok_or(Error::InvalidIntegrationSettings)?;
    Ok((next, wrench))
}
