//! A joint's motion subspace mapped into another frame, specialised by joint kind.

use nalgebra::Vector3;

use crate::{
    spatial::{Motion, Se3},
    Joint, JointKind,
};

/// `X_{A←child} S` for the joint's motion subspace `S` (child coordinates) and `placement` the
/// child body relative to frame A: [`Se3::act_motion`] of [`Joint::motion_subspace`] without
/// the products by its zero half (equal values).
#[inline]
pub(crate) fn subspace_in(joint: &Joint, placement: &Se3) -> Motion {
    match joint.kind {
        JointKind::Revolute | JointKind::Continuous => placement.act_angular(&joint.axis),
        JointKind::Prismatic => placement.act_linear(&joint.axis),
    }
}

/// `m × (S qd)`: the motion cross product of `m` with the joint's own twist `S qd` (child
/// coordinates), [`Motion::cross_motion`] without the products by its zero half (equal values).
#[inline]
pub(crate) fn cross_joint_motion(joint: &Joint, m: &Motion, qd: f64) -> Motion {
    match joint.kind {
        JointKind::Revolute | JointKind::Continuous => {
            let w = joint.axis * qd;
            Motion::new(m.angular.cross(&w), m.linear.cross(&w))
        }
        JointKind::Prismatic => Motion::new(Vector3::zeros(), m.angular.cross(&(joint.axis * qd))),
    }
}
