use nalgebra::Vector3;

use crate::{
    dynamics::crba,
    spatial::{Force, Motion},
    Data, Matrix6xNv, Model, Result,
};

/// Centroidal momentum matrix `A_G` (Orin & Goswami; Pinocchio's `computeCentroidalMap`):
/// `h_G = A_G v`, rows `[linear (kg m/s); angular about the system CoM (kg m²/s)]` in
/// reference axes: column j is the momentum of the subtree moved by coordinate j,
/// `I^c_j S_j`, about the CoM. Built from the CRBA's base-frame composite inertias (the CoM is
/// the whole robot's composite first moment over its mass), then rotated to reference axes.
/// In `data.centroidal_matrix`; also leaves the CRBA results in `data`.
pub fn centroidal_momentum_matrix<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> Result<&'d Matrix6xNv> {
    crba(model, data, q)?;
    let rotation = data.joint_placements[0].rotation;
    let com_b = data.composite_inertias[0].com();
    let put = |out: &mut Matrix6xNv, col: usize, f: Force| {
        let lin = rotation * f.linear;
        let ang = rotation * f.moment_about(&com_b);
        out.fixed_view_mut::<3, 1>(0, col).copy_from(&lin);
        out.fixed_view_mut::<3, 1>(3, col).copy_from(&ang);
    };
    let mut out = data.centroidal_matrix;
    out.fill(0.0);
    for k in 0..3 {
        let e = Vector3::ith(k, 1.0);
        put(&mut out, k, data.composite_inertias[0].mul_motion(&Motion::new(Vector3::zeros(), e)));
        put(&mut out, 3 + k, data.composite_inertias[0].mul_motion(&Motion::new(e, Vector3::zeros())));
    }
    for k in 0..model.n_joints() {
        put(&mut out, 6 + k, data.composite_inertias[k + 1].mul_motion(&data.base_columns[6 + k]));
    }
    data.centroidal_matrix = out;
    Ok(&data.centroidal_matrix)
}
