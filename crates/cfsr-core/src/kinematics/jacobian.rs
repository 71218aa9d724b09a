use nalgebra::Vector3;

use crate::{
    kinematics::{forward_kinematics, subspace_in},
    spatial::{Motion, Se3},
    Data, Error, Matrix6xNv, Model, Result,
};

/// Axes in which a Jacobian, velocity or acceleration of a frame is expressed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceFrame {
    /// Reference-frame axes, at the frame origin (Pinocchio's `LOCAL_WORLD_ALIGNED`).
    Aligned,
    /// The frame's own axes (Pinocchio's `LOCAL`).
    Local,
}

/// Forward kinematics plus the motion-subspace column of every velocity coordinate in
/// reference coordinates (`data.jacobian_columns`, spatial motions about the reference
/// origin): the base columns `X_{T←B} e_k` and each joint's `X_{T←i} S_i`.
pub fn compute_jacobian_columns(model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
    forward_kinematics(model, data, q)?;
    jacobian_columns_from_placements(model, data);
    Ok(())
}

/// The columns of [`compute_jacobian_columns`] from the `data.placements` of a forward
/// kinematics pass already run for the configuration.
fn jacobian_columns_from_placements(model: &Model, data: &mut Data) {
    let base = data.placements[0];
    for k in 0..3 {
        let axis = base.rotation.column(k).into_owned();
        data.jacobian_columns[k] = Motion::new(Vector3::zeros(), axis);
        data.jacobian_columns[3 + k] = Motion::new(axis, base.translation.cross(&axis));
    }
    for (k, (joint, &direction)) in model.joints().iter().zip(model.axis_directions()).enumerate() {
        data.jacobian_columns[6 + k] = subspace_in(joint, direction, &data.placements[k + 1]);
    }
}

/// Jacobian of a point rigidly attached to `body` whose placement (axes and origin) is
/// `placement` relative to the reference frame, into `out` (rows `[linear; angular]`,
/// docs/model.md#jacobians). Needs [`compute_jacobian_columns`].
pub(crate) fn point_jacobian(
    model: &Model,
    data: &Data,
    body: usize,
    placement: &Se3,
    rf: ReferenceFrame,
    out: &mut Matrix6xNv,
) {
    out.fill(0.0);
    let mut put = |col: usize, m: &Motion| {
        let lin = m.linear_at(&placement.translation);
        let (lin, ang) = match rf {
            ReferenceFrame::Aligned => (lin, m.angular),
            ReferenceFrame::Local => (placement.rotation.tr_mul(&lin), placement.rotation.tr_mul(&m.angular)),
        };
        out.fixed_view_mut::<3, 1>(0, col).copy_from(&lin);
        out.fixed_view_mut::<3, 1>(3, col).copy_from(&ang);
    };
    // A body of the model (callers check it): the bound only tells the optimiser.
    let mut b = body.min(crate::MAX_BODIES - 1);
    while b != 0 {
        put(6 + b - 1, &data.jacobian_columns[6 + b - 1]);
        b = model.parent(b);
    }
    for col in 0..6 {
        put(col, &data.jacobian_columns[col]);
    }
}

/// Jacobian of frame `frame` (rows `[linear; angular]`, columns the public `v`) in
/// `data.jacobian`: the frame origin's velocity and the frame's angular velocity relative to
/// the reference frame are `J v`. Computes the columns itself.
pub fn frame_jacobian<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    frame: usize,
    rf: ReferenceFrame,
) -> Result<&'d Matrix6xNv> {
    model.frames().get(frame).ok_or(Error::UnknownFrame { index: frame })?;
    forward_kinematics(model, data, q)?;
    frame_jacobian_from_placements(model, data, frame, rf)
}

/// The Jacobian of [`frame_jacobian`] from the forward kinematics already in `data` for the
/// configuration (`data.placements` and `data.frame_placements`): algorithms run back to back
/// on one `q` share that pass.
pub(crate) fn frame_jacobian_from_placements<'d>(
    model: &Model,
    data: &'d mut Data,
    frame: usize,
    rf: ReferenceFrame,
) -> Result<&'d Matrix6xNv> {
    let f = *model.frames().get(frame).ok_or(Error::UnknownFrame { index: frame })?;
    jacobian_columns_from_placements(model, data);
    let placement = data.frame_placements[frame];
    let mut jac = data.jacobian;
    point_jacobian(model, data, f.body, &placement, rf, &mut jac);
    data.jacobian = jac;
    Ok(&data.jacobian)
}

/// Jacobian of body `body`'s centre of mass (rows `[linear; angular]`, the angular rows are
/// the body's angular velocity), in reference axes (`Aligned`) or body axes (`Local`).
pub fn body_com_jacobian<'d>(
    model: &Model,
    data: &'d mut Data,
    q: &[f64],
    body: usize,
    rf: ReferenceFrame,
) -> Result<&'d Matrix6xNv> {
    let b = model.bodies().get(body).ok_or(Error::UnknownBody { index: body })?;
    compute_jacobian_columns(model, data, q)?;
    let oi = data.placements[body];
    let placement = Se3::new(oi.rotation, oi.act_point(&b.com()));
    let mut jac = data.jacobian;
    point_jacobian(model, data, body, &placement, rf, &mut jac);
    data.jacobian = jac;
    Ok(&data.jacobian)
}
