use nalgebra::Vector3;

use crate::{
    config::{base_placement, check_vector},
    spatial::{Motion, Se3},
    Data, Model, Result, MAX_BODIES,
};

/// Base twist of the public `v` as a Featherstone motion `[ω; v]` (base coordinates).
#[inline]
pub(crate) fn base_twist(v: &[f64]) -> Motion {
    Motion::new(Vector3::new(v[3], v[4], v[5]), Vector3::new(v[0], v[1], v[2]))
}

/// Validates `q` and fills `data.joint_placements` (each body relative to its parent).
/// Returns the base placement.
pub(crate) fn update_joint_placements(model: &Model, data: &mut Data, q: &[f64]) -> Result<Se3> {
    let base = base_placement(model, q)?;
    data.joint_placements[0] = base;
    let joints = model.joints().iter().zip(model.axis_directions());
    for ((k, (joint, &direction)), x) in joints.enumerate().zip(data.joint_placements.iter_mut().skip(1)) {
        *x = joint.child_placement_along(direction, model.joint_q(k, q));
    }
    Ok(base)
}

/// Validates `q`, fills `data.joint_placements` and the placement of every body relative to
/// the base (`data.base_relative`, composed from the identity so that no large reference
/// translation enters: the ABA and CRBA work in these coordinates to stay well conditioned
/// wherever the base is). Returns the base placement.
pub(crate) fn update_base_relative_placements(model: &Model, data: &mut Data, q: &[f64]) -> Result<Se3> {
    let base = update_joint_placements(model, data, q)?;
    compose_base_relative(model, data);
    Ok(base)
}

/// Fills `data.base_relative` from the `data.joint_placements` already computed for the
/// configuration (by [`update_joint_placements`]): algorithms run back to back on one `q`
/// share that pass.
pub(crate) fn compose_base_relative(model: &Model, data: &mut Data) {
    data.base_relative[0] = Se3::identity();
    for k in 0..model.n_joints() {
        // A child of the base is placed relative to it as its joint places it (no product by
        // the identity).
        let parent = model.parent(k + 1);
        data.base_relative[k + 1] = if parent == 0 {
            data.joint_placements[k + 1]
        } else {
            data.base_relative[parent] * data.joint_placements[k + 1]
        };
    }
}

/// Validates `q` and fills `data.joint_placements` and `data.placements` (docs/model.md#forward-kinematics).
/// Returns the base placement.
pub(crate) fn update_placements(model: &Model, data: &mut Data, q: &[f64]) -> Result<Se3> {
    let base = update_joint_placements(model, data, q)?;
    data.placements[0] = base;
    for k in 0..model.n_joints() {
        data.placements[k + 1] = data.placements[model.parent(k + 1)] * data.joint_placements[k + 1];
    }
    Ok(base)
}

/// Forward kinematics (docs/model.md#forward-kinematics): placements of every body and frame relative to the
/// reference frame, in `data.placements` and `data.frame_placements`.
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
    update_placements(model, data, q)?;
    for (f, frame) in model.frames().iter().enumerate() {
        // Frames sit on existing bodies (the builder checks): the `min` states it to the optimiser.
        data.frame_placements[f] = data.placements[frame.body.min(MAX_BODIES - 1)] * frame.placement;
    }
    Ok(())
}

/// Forward kinematics with velocities: also the twist of every body relative to the
/// reference frame (`data.velocities`, body coordinates) and the drift acceleration `J̇ v` of
/// every body (`data.accelerations`: spatial acceleration at zero `v̇`, body coordinates).
pub fn forward_kinematics_velocity(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<()> {
    forward_kinematics(model, data, q)?;
    check_vector("v", v, model.nv())?;
    data.velocities[0] = base_twist(v);
    data.accelerations[0] = Motion::zero();
    for (k, (joint, &direction)) in model.joints().iter().zip(model.axis_directions()).enumerate() {
        let i = k + 1;
        let x = &data.joint_placements[i];
        let vj = super::joint_motion(joint, direction, v[6 + k]);
        let vi = x.act_inv_motion(&data.velocities[joint.parent]) + vj;
        data.accelerations[i] = x.act_inv_motion(&data.accelerations[joint.parent])
            + super::cross_joint_motion(joint, direction, &vi, v[6 + k]);
        data.velocities[i] = vi;
    }
    Ok(())
}
