//! Rigidification (docs/capture.md#rigidification): the target becomes part of the
//! end-effector body, and the stack's velocity is the momentum-conserving projection of the
//! two bodies' velocities (a perfectly inelastic impact).

use nalgebra::{Cholesky, Const, Matrix3, Matrix6};

use super::{BodyState, TargetBody, TARGET_FRAME};
use crate::{
    dynamics::crba,
    kinematics::{forward_kinematics, frame_jacobian, ReferenceFrame},
    spatial::{Se3, SpatialInertia},
    Data, Error, MatrixNv, Model, Result, VectorNv, MAX_NV,
};

/// The rigid stack after capture.
#[derive(Clone, Debug)]
pub struct Rigidified {
    /// The servicer with the target's mass properties merged into the end-effector body and a
    /// frame [`TARGET_FRAME`] at the target CoM (target axes). Same `q` layout as before.
    pub model: Model,
    /// The stack's velocity (public layout, first `nv` entries).
    pub v: [f64; MAX_NV],
    /// Index of the target frame in `model`.
    pub target_frame: usize,
    /// Placement of the target (CoM, axes C) in the end-effector body frame.
    pub placement: Se3,
    /// Kinetic energy lost in the projection (J, ≥ 0).
    pub energy_loss_j: f64,
}

/// Fixes `target` (in state `state`) to the body of frame `end_effector` of the servicer at
/// `(q, v)`. The new velocity `v⁺` solves `H⁺ v⁺ = H v + Jᵀ M_C ν_C` (`H⁺ = H + Jᵀ M_C J`, `J` the
/// target frame's Jacobian in target axes, `ν_C` the target's velocity, `M_C` its spatial
/// inertia): the total momentum is kept and the kinetic energy cannot increase.
pub fn rigidify(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    end_effector: usize,
    target: &TargetBody,
    state: &BodyState,
) -> Result<Rigidified> {
    crate::config::check_vector("v", v, model.nv())?;
    let body = model.frames().get(end_effector).ok_or(Error::UnknownFrame { index: end_effector })?.body;
    forward_kinematics(model, data, q)?;
    let placement = data.placements[body].inverse() * state.placement();
    let inertia_c =
        SpatialInertia::from_mass_com_inertia(target.mass_kg(), &nalgebra::Vector3::zeros(), &target.inertia_com_c());
    let mut stack = model.clone();
    stack.merge_inertia(body, &placement, &inertia_c)?;
    let target_frame = stack.add_frame(TARGET_FRAME, body, placement)?;

    let nv = model.nv();
    let mut v_old = VectorNv::zeros();
    v_old.as_mut_slice()[..nv].copy_from_slice(v);
    let h_old = mass_matrix(model, data, q)?;
    let mut rhs = h_old * v_old;
    let jac = *frame_jacobian(&stack, data, q, target_frame, ReferenceFrame::Local)?;
    let mut m_c = Matrix6::zeros();
    m_c.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * target.mass_kg()));
    m_c.fixed_view_mut::<3, 3>(3, 3).copy_from(&target.inertia_com_c());
    let nu_c = nalgebra::Vector6::from_column_slice(&state.v);
    rhs += jac.transpose() * (m_c * nu_c);
    let mut h_new = mass_matrix(&stack, data, q)?;
    for i in nv..MAX_NV {
        h_new[(i, i)] = 1.0;
    }
    let chol = Cholesky::<f64, Const<MAX_NV>>::new(h_new)
        .ok_or(Error::NotPositiveDefinite { what: "mass matrix of the rigid stack" })?;
    let v_new = chol.solve(&rhs);
    let energy_before = 0.5 * v_old.dot(&(h_old * v_old)) + 0.5 * nu_c.dot(&(m_c * nu_c));
    let energy_after = 0.5 * v_new.dot(&(h_new * v_new));
    let mut out = [0.0; MAX_NV];
    out[..nv].copy_from_slice(&v_new.as_slice()[..nv]);
    Ok(Rigidified { model: stack, v: out, target_frame, placement, energy_loss_j: energy_before - energy_after })
}

/// The joint-space inertia `H(q)` with every entry outside its `nv × nv` block zero.
fn mass_matrix(model: &Model, data: &mut Data, q: &[f64]) -> Result<MatrixNv> {
    crba(model, data, q)?;
    let nv = model.nv();
    let mut h = MatrixNv::zeros();
    h.view_mut((0, 0), (nv, nv)).copy_from(&data.mass_matrix.view((0, 0), (nv, nv)));
    Ok(h)
}
