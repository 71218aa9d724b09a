use crate::{
    config::check_vector,
    dynamics::{crba::crba_from_base_relative, rnea::rnea_from_joint_placements, ExternalForces, RootMotion},
    kinematics::{compose_base_relative, update_joint_placements},
    Data, Error, Model, Result, MAX_NV,
};

/// Hybrid dynamics (docs/model.md#hybrid-dynamics): coordinates with `prescribed[k] = true` have the
/// acceleration `accel[k]`, the others the generalized force `tau[k]` (public layout, nv
/// each). Solves `H a + b = tau` (b from the RNEA with `root` and `fext`, so every orbital
/// term enters) for the unknown accelerations `a_F = H_FF⁻¹ (tau_F − b_F − H_FP a_P)` and the
/// forces `tau_P = H_PP a_P + H_PF a_F + b_P` the prescribed motion needs. The full
/// acceleration is left in `data.ddq`, the full generalized force in `data.tau`.
///
/// All prescribed: inverse dynamics; none: forward dynamics (the ABA is cheaper there).
/// Controlled-floating base with a torque-driven arm: the base six prescribed.
#[allow(clippy::too_many_arguments)]
pub fn hybrid_dynamics(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    prescribed: &[bool],
    accel: &[f64],
    tau: &[f64],
    root: &RootMotion,
    fext: Option<&ExternalForces>,
) -> Result<()> {
    check_hybrid_arguments(model, prescribed, accel, tau)?;
    update_joint_placements(model, data, q)?;
    hybrid_dynamics_from_joint_placements(model, data, v, prescribed, accel, tau, root, fext)
}

/// Checks the lengths of the hybrid-dynamics inputs (nv each) and returns them sliced to
/// nv, so that the bound is visible to the optimiser where they are indexed.
fn check_hybrid_arguments<'a>(
    model: &Model,
    prescribed: &'a [bool],
    accel: &'a [f64],
    tau: &'a [f64],
) -> Result<(&'a [bool], &'a [f64], &'a [f64])> {
    let nv = model.nv();
    check_vector("accel", accel, nv)?;
    check_vector("tau", tau, nv)?;
    match (prescribed.get(..nv), accel.get(..nv), tau.get(..nv)) {
        (Some(p), Some(a), Some(t)) if prescribed.len() == nv => Ok((p, a, t)),
        _ => Err(Error::WrongLength { what: "prescribed", expected: nv, got: prescribed.len() }),
    }
}

/// The hybrid dynamics of [`hybrid_dynamics`] from the `data.joint_placements` of a
/// configuration already validated and placed (a forward kinematics pass on the same model
/// and `q`): the controller's algorithms share one placement pass.
#[allow(clippy::too_many_arguments)]
pub(crate) fn hybrid_dynamics_from_joint_placements(
    model: &Model,
    data: &mut Data,
    v: &[f64],
    prescribed: &[bool],
    accel: &[f64],
    tau: &[f64],
    root: &RootMotion,
    fext: Option<&ExternalForces>,
) -> Result<()> {
    let (prescribed, accel, tau) = check_hybrid_arguments(model, prescribed, accel, tau)?;
    let nv = model.nv();
    let zero = [0.0; MAX_NV];
    let mut b = [0.0; MAX_NV];
    for (bk, &x) in b.iter_mut().zip(rnea_from_joint_placements(model, data, v, Some(&zero[..nv]), root, fext)?) {
        *bk = x;
    }
    // The CRBA reuses the RNEA's joint placements.
    compose_base_relative(model, data);
    crba_from_base_relative(model, data);
    let (h, m) = (&data.mass_matrix, &mut data.hybrid_factor);
    // Free coordinates, compacted: H_FF a_F = tau_F − b_F − H_FP a_P. Enumerated afresh
    // rather than stored; the `min` states their bound (k < nv <= MAX_NV) to the optimiser.
    let free = || (0..nv).filter(|&k| !prescribed[k]).map(|k| k.min(MAX_NV - 1));
    let n_free = free().count();
    let mut a = [0.0; MAX_NV];
    for ((ak, &x), &p) in a.iter_mut().zip(accel).zip(prescribed) {
        if p {
            *ak = x;
        }
    }
    let mut rhs = [0.0; MAX_NV];
    for ((i, rhs_r), m_r) in free().zip(rhs.iter_mut()).zip(m.iter_mut()) {
        *rhs_r = tau.get(i).copied().unwrap_or(0.0)
            - b[i]
            - (0..nv).filter(|&k| prescribed[k]).map(|k| h[(i, k)] * a[k]).sum::<f64>();
        for (j, m_rc) in free().zip(m_r.iter_mut()) {
            *m_rc = h[(i, j)];
        }
    }
    cholesky_solve(m, n_free, &mut rhs)?;
    for (i, &x) in free().zip(&rhs) {
        a[i] = x;
    }
    for k in 0..nv {
        data.ddq[k] = a[k];
        data.tau[k] = if prescribed[k] { (0..nv).map(|j| h[(k, j)] * a[j]).sum::<f64>() + b[k] } else { tau[k] };
    }
    Ok(())
}

/// Solves `M x = rhs` in place for the symmetric positive-definite leading `n × n` block.
fn cholesky_solve(m: &mut [[f64; MAX_NV]; MAX_NV], n: usize, rhs: &mut [f64; MAX_NV]) -> Result<()> {
    // The block fits the storage (callers pass n <= nv): the `min` states it to the optimiser.
    let n = n.min(MAX_NV);
    for j in 0..n {
        let d = m[j][j] - (0..j).map(|k| m[j][k] * m[j][k]).sum::<f64>();
        if d.is_nan() || d <= 0.0 {
            return Err(Error::NotPositiveDefinite { what: "free-coordinate block H_FF of the mass matrix" });
        }
        let d = crate::math::sqrt(d);
        m[j][j] = d;
        for i in j + 1..n {
            m[i][j] = (m[i][j] - (0..j).map(|k| m[i][k] * m[j][k]).sum::<f64>()) / d;
        }
    }
    for i in 0..n {
        rhs[i] = (rhs[i] - (0..i).map(|k| m[i][k] * rhs[k]).sum::<f64>()) / m[i][i];
    }
    for i in (0..n).rev() {
        rhs[i] = (rhs[i] - (i + 1..n).map(|k| m[k][i] * rhs[k]).sum::<f64>()) / m[i][i];
    }
    Ok(())
}
