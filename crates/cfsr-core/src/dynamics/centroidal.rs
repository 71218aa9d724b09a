use nalgebra::Vector3;

use crate::{dynamics::crba, kinematics::com::com_from_placements, Data, Matrix6xNv, Model, Result};

/// Centroidal momentum matrix `A_G` (Orin & Goswami; Pinocchio's `computeCentroidalMap`):
/// `h_G = A_G v`, rows `[linear (kg m/s); angular about the system CoM (kg m²/s)]` in
/// reference axes: column j is the momentum of the subtree moved by coordinate j,
/// `I^c_j S_j`, about the CoM. In `data.centroidal_matrix`; also leaves the CRBA results in
/// `data`.
pub fn centroidal_momentum_matrix<'d>(model: &Model, data: &'d mut Data, q: &[f64]) -> Result<&'d Matrix6xNv> {
    crba(model, data, q)?;
    let com = com_from_placements(model, data);
    let put = |out: &mut Matrix6xNv, col: usize, f: crate::spatial::Force| {
        let ang: Vector3<f64> = f.moment_about(&com);
        out.fixed_view_mut::<3, 1>(0, col).copy_from(&f.linear);
        out.fixed_view_mut::<3, 1>(3, col).copy_from(&ang);
    };
    let mut out = data.centroidal_matrix;
    out.fill(0.0);
    for col in 0..6 {
        put(&mut out, col, data.composite_inertias[0].mul_motion(&data.jacobian_columns[col]));
    }
    for k in 0..model.n_joints() {
        put(&mut out, 6 + k, data.composite_inertias[k + 1].mul_motion(&data.jacobian_columns[6 + k]));
    }
    data.centroidal_matrix = out;
    Ok(&data.centroidal_matrix)
}
