use nalgebra::{Dyn, MatrixView, Vector3, U1};

use crate::{kinematics::update_placements, spatial::Motion, Data, Model, Result, MAX_NV};

/// A view of the used `nv × nv` block of a [`crate::MatrixNv`].
pub type MatrixNvView<'a> = MatrixView<'a, f64, Dyn, Dyn, U1, nalgebra::Const<MAX_NV>>;

/// Composite-rigid-body algorithm (PHYSICS.md §8.3): the joint-space inertia `H(q)`
/// (public velocity order, full symmetric) in `data.mass_matrix`. Returns a view of the
/// `nv × nv` block. Also fills `data.composite_inertias` and `data.jacobian_columns`.
///
/// Evaluated in reference coordinates (as Pinocchio's CRBA): composite inertias accumulate
/// without transforms and `H[i, j] = S_jᵀ (I^c_i S_i)` with reference-frame motion subspaces.
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> Result<MatrixNvView<'d>> {
    let base = update_placements(model, data, q)?;
    let nv = model.nv();
    for (i, b) in model.bodies().iter().enumerate() {
        data.composite_inertias[i] = b.inertia.act(&data.placements[i]);
    }
    let joints = model.joints();
    for (k, joint) in joints.iter().enumerate() {
        data.jacobian_columns[6 + k] = data.placements[k + 1].act_motion(&joint.motion_subspace());
    }
    for (k, joint) in joints.iter().enumerate().rev() {
        let child = data.composite_inertias[k + 1];
        data.composite_inertias[joint.parent] += child;
    }
    for c in 0..3 {
        let axis = base.rotation.column(c).into_owned();
        data.jacobian_columns[c] = Motion::new(Vector3::zeros(), axis);
        data.jacobian_columns[3 + c] = Motion::new(axis, base.translation.cross(&axis));
    }
    let h = &mut data.mass_matrix;
    for k in 0..joints.len() {
        let col = 6 + k;
        let f = data.composite_inertias[k + 1].mul_motion(&data.jacobian_columns[col]);
        h[(col, col)] = data.jacobian_columns[col].dot(&f);
        let mut j = model.parent(k + 1);
        while j != 0 {
            let row = 6 + j - 1;
            let hij = data.jacobian_columns[row].dot(&f);
            h[(row, col)] = hij;
            h[(col, row)] = hij;
            j = model.parent(j);
        }
        let fb = base.act_inv_force(&f);
        for r in 0..3 {
            h[(r, col)] = fb.linear[r];
            h[(col, r)] = fb.linear[r];
            h[(3 + r, col)] = fb.angular[r];
            h[(col, 3 + r)] = fb.angular[r];
        }
    }
    // Base block in public order [linear; angular]: [[m E3, -[h]x], [[h]x, I_O]] in base axes.
    let ic0 = data.composite_inertias[0].act(&base.inverse());
    let hx = crate::spatial::skew(&ic0.first_moment);
    for r in 0..3 {
        for c in 0..3 {
            h[(r, c)] = if r == c { ic0.mass } else { 0.0 };
            h[(r, 3 + c)] = -hx[(r, c)];
            h[(3 + r, c)] = hx[(r, c)];
            // Symmetrised: the rotation R I Rᵀ is symmetric only to rounding.
            h[(3 + r, 3 + c)] = 0.5 * (ic0.inertia_origin[(r, c)] + ic0.inertia_origin[(c, r)]);
        }
    }
    Ok(data.mass_matrix.generic_view((0, 0), (Dyn(nv), Dyn(nv))))
}
