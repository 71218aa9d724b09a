use nalgebra::{Dyn, MatrixView, U1};

use crate::{kinematics::update_placements, spatial::skew, Data, Model, Result, MAX_NV};

/// A view of the used `nv × nv` block of a [`crate::MatrixNv`].
pub type MatrixNvView<'a> = MatrixView<'a, f64, Dyn, Dyn, U1, nalgebra::Const<MAX_NV>>;

/// Composite-rigid-body algorithm (PHYSICS.md §8.3): the joint-space inertia `H(q)`
/// (public velocity order, full symmetric) in `data.mass_matrix`; the composite inertias of
/// every subtree in `data.composite_inertias`. Returns a view of the `nv × nv` block.
pub fn crba<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> Result<MatrixNvView<'d>> {
    update_placements(model, data, q)?;
    let nv = model.nv();
    for (i, b) in model.bodies().iter().enumerate() {
        data.composite_inertias[i] = b.inertia;
    }
    let joints = model.joints();
    for (k, joint) in joints.iter().enumerate().rev() {
        let child = data.composite_inertias[k + 1].act(&data.joint_placements[k + 1]);
        data.composite_inertias[joint.parent] += child;
    }
    let h = &mut data.mass_matrix;
    for (k, joint) in joints.iter().enumerate() {
        let i = k + 1;
        let col = 6 + k;
        let mut f = data.composite_inertias[i].mul_motion(&joint.motion_subspace());
        h[(col, col)] = joint.project_force(&f);
        let mut j = i;
        loop {
            f = data.joint_placements[j].act_force(&f);
            j = model.parent(j);
            if j == 0 {
                break;
            }
            let row = 6 + j - 1;
            let hij = joints[j - 1].project_force(&f);
            h[(row, col)] = hij;
            h[(col, row)] = hij;
        }
        for r in 0..3 {
            h[(r, col)] = f.linear[r];
            h[(col, r)] = f.linear[r];
            h[(3 + r, col)] = f.angular[r];
            h[(col, 3 + r)] = f.angular[r];
        }
    }
    // Base block in public order [linear; angular]: [[m E3, -[h]x], [[h]x, I_O]].
    let ic0 = data.composite_inertias[0];
    let hx = skew(&ic0.first_moment);
    for r in 0..3 {
        for c in 0..3 {
            h[(r, c)] = if r == c { ic0.mass } else { 0.0 };
            h[(r, 3 + c)] = -hx[(r, c)];
            h[(3 + r, c)] = hx[(r, c)];
            h[(3 + r, 3 + c)] = ic0.inertia_origin[(r, c)];
        }
    }
    Ok(data.mass_matrix.generic_view((0, 0), (Dyn(nv), Dyn(nv))))
}
