//! A joint's motion subspace mapped into another frame, its own twist and force projection,
//! specialised by joint kind and by the axis direction classified when the model was built.

use nalgebra::Vector3;

use crate::{
    model::AxisDirection,
    spatial::{Force, Motion, Se3},
    Joint, JointKind,
};

/// `X_{A←child} S` for the joint's motion subspace `S` (child coordinates) and `placement` the
/// child body relative to frame A: [`Se3::act_motion`] of [`Joint::motion_subspace`] without
/// the products by its zero half or, for a coordinate axis, by the zero entries of the axis
/// (equal values).
#[inline]
pub(crate) fn subspace_in(joint: &Joint, direction: AxisDirection, placement: &Se3) -> Motion {
    let w = direction.rotate(&placement.rotation, &joint.axis);
    match joint.kind {
        JointKind::Revolute | JointKind::Continuous => Motion::new(w, placement.translation.cross(&w)),
        JointKind::Prismatic => Motion::new(Vector3::zeros(), w),
    }
}

/// `S qd`: the joint's own twist (child coordinates), [`Joint::motion`] for the joint's axis
/// direction.
#[inline]
pub(crate) fn joint_motion(joint: &Joint, direction: AxisDirection, qd: f64) -> Motion {
    let w = direction.scale(&joint.axis, qd);
    match joint.kind {
        JointKind::Revolute | JointKind::Continuous => Motion::new(w, Vector3::zeros()),
        JointKind::Prismatic => Motion::new(Vector3::zeros(), w),
    }
}

/// `Sᵀ f`: [`Joint::project_force`] for the joint's axis direction (one component of `f` for a
/// coordinate axis).
#[inline]
pub(crate) fn project_force(joint: &Joint, direction: AxisDirection, f: &Force) -> f64 {
    match joint.kind {
        JointKind::Revolute | JointKind::Continuous => direction.dot(&joint.axis, &f.angular),
        JointKind::Prismatic => direction.dot(&joint.axis, &f.linear),
    }
}

/// `m × (S qd)`: the motion cross product of `m` with the joint's own twist `S qd` (child
/// coordinates), [`Motion::cross_motion`] without the products by its zero half (equal values).
#[inline]
pub(crate) fn cross_joint_motion(joint: &Joint, direction: AxisDirection, m: &Motion, qd: f64) -> Motion {
    match joint.kind {
        JointKind::Revolute | JointKind::Continuous => Motion::new(
            direction.cross_scaled(&joint.axis, &m.angular, qd),
            direction.cross_scaled(&joint.axis, &m.linear, qd),
        ),
        JointKind::Prismatic => Motion::new(Vector3::zeros(), direction.cross_scaled(&joint.axis, &m.angular, qd)),
    }
}
