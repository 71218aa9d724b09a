use nalgebra::{Dyn, MatrixView, U1};

use crate::{
    kinematics::{subspace_in, update_base_relative_placements},
    Data, Model, Result, MAX_NV,
};

/// A view of the used `nv × nv` block of a [`crate::MatrixNv`].
pub type MatrixNvView<'a> = MatrixView<'a, f64, Dyn, Dyn, U1, nalgebra::Const<MAX_NV>>;

/// Composite-rigid-body algorithm (docs/model.md#crba): the joint-space inertia `H(q)`
/// (public velocity order, full symmetric) in `data.mass_matrix`. Returns a view of the
/// `nv × nv` block. Also fills `data.composite_inertias` (base coordinates).
///
/// Evaluated in base coordinates: composite inertias accumulate without transforms and
/// `H[i, j] = S_jᵀ (I^c_i S_i)` with base-frame motion subspaces; the base rows are the
/// composite momenta themselves. No reference-frame translation enters, so H is as accurate
/// far from the reference origin as near it.
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> Result<MatrixNvView<'d>> {
    update_base_relative_placements(model, data, q)?;
    crba_from_base_relative(model, data);
    Ok(data.mass_matrix.generic_view((0, 0), (Dyn(model.nv()), Dyn(model.nv()))))
}

/// The CRBA of [`crba`] from the `data.base_relative` placements already computed for the
/// configuration, into `data.mass_matrix`.
pub(crate) fn crba_from_base_relative(model: &Model, data: &mut Data) {
    data.composite_inertias[0] = model.bodies()[0].inertia;
    let bodies = data.composite_inertias.iter_mut().zip(model.bodies()).zip(&data.base_relative);
    for ((composite, b), x) in bodies.skip(1) {
        *composite = b.inertia.act(x);
    }
    let joints = model.joints();
    for (k, (joint, &direction)) in joints.iter().zip(model.axis_directions()).enumerate() {
        data.base_columns[6 + k] = subspace_in(joint, direction, &data.base_relative[k + 1]);
    }
    for k in (0..joints.len()).rev() {
        let child = data.composite_inertias[k + 1];
        data.composite_inertias[model.parent(k + 1)] += child;
    }
    let h = &mut data.mass_matrix;
    for k in 0..joints.len() {
        let col = 6 + k;
        let f = data.composite_inertias[k + 1].mul_motion(&data.base_columns[col]);
        h[(col, col)] = data.base_columns[col].dot(&f);
        let mut j = model.parent(k + 1);
        while j != 0 {
            let row = 6 + j - 1;
            let hij = data.base_columns[row].dot(&f);
            h[(row, col)] = hij;
            h[(col, row)] = hij;
            j = model.parent(j);
        }
        for r in 0..3 {
            h[(r, col)] = f.linear[r];
            h[(col, r)] = f.linear[r];
            h[(3 + r, col)] = f.angular[r];
            h[(col, 3 + r)] = f.angular[r];
        }
    }
    // Base block in public order [linear; angular]: [[m E3, -[h]x], [[h]x, I_O]] in base axes.
    let ic0 = data.composite_inertias[0];
    let hx = crate::spatial::skew(&ic0.first_moment);
    for r in 0..3 {
        for c in 0..3 {
            h[(r, c)] = if r == c { ic0.mass } else { 0.0 };
            h[(r, 3 + c)] = -hx[(r, c)];
            h[(3 + r, c)] = hx[(r, c)];
            h[(3 + r, 3 + c)] = ic0.inertia_origin[(r, c)];
        }
    }
}
