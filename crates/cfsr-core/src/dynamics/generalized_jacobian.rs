use nalgebra::{Matrix6, SMatrix};

use crate::{
    dynamics::crba::crba_from_base_relative,
    kinematics::{compose_base_relative, forward_kinematics, frame_jacobian_from_placements, ReferenceFrame},
    Data, Error, Model, Result, MAX_JOINTS,
};

/// The generalized Jacobian `J*` of a frame: 6 × n, rows `[linear; angular]` in reference axes;
/// the first `n` columns are used.
pub type GeneralizedJacobian = SMatrix<f64, 6, MAX_JOINTS>;

/// Generalized Jacobian of a free-floating robot (Umetani & Yoshida; docs/model.md#generalized-jacobian):
/// `J* = J_m − J_b H_bb⁻¹ H_bm`, so that the frame twist is `J* θ̇` whenever the spatial
/// momentum is zero (`[H_bb H_bm] v = 0`) and no orbit terms act. Also leaves the CRBA and the
/// frame Jacobian in `data`.
pub fn generalized_jacobian(model: &Model, data: &mut Data, q: &[f64], frame: usize) -> Result<GeneralizedJacobian> {
    forward_kinematics(model, data, q)?;
    generalized_jacobian_from_placements(model, data, frame)
}

/// The generalized Jacobian of [`generalized_jacobian`] from the forward kinematics already in
/// `data` for the configuration (`data.joint_placements`, `placements`, `frame_placements`).
pub(crate) fn generalized_jacobian_from_placements(
    model: &Model,
    data: &mut Data,
    frame: usize,
) -> Result<GeneralizedJacobian> {
    compose_base_relative(model, data);
    crba_from_base_relative(model, data);
    frame_jacobian_from_placements(model, data, frame, ReferenceFrame::Aligned)?;
    let n = model.n_joints();
    let h_bb: Matrix6<f64> = data.mass_matrix.fixed_view::<6, 6>(0, 0).into_owned();
    let chol = h_bb.cholesky().ok_or(Error::NotPositiveDefinite { what: "base block H_bb of the mass matrix" })?;
    let j_b: Matrix6<f64> = data.jacobian.fixed_view::<6, 6>(0, 0).into_owned();
    let mut out = GeneralizedJacobian::zeros();
    for k in 0..n {
        let h_bm = data.mass_matrix.fixed_view::<6, 1>(0, 6 + k).into_owned();
        let col = data.jacobian.fixed_view::<6, 1>(0, 6 + k) - j_b * chol.solve(&h_bm);
        out.fixed_view_mut::<6, 1>(0, k).copy_from(&col);
    }
    Ok(out)
}
