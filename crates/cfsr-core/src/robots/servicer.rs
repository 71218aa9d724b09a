//! The built-in default servicer: a 7-DoF arm on a 500 kg spacecraft bus.
//!
//! Representative of the 500-kg-class servicers of on-orbit-servicing studies (a small bus with
//! a ~2.5 m arm, arm/base mass ratio ≈ 0.1, as in the paper's setting): a 1.2 × 1.2 × 1.5 m bus
//! of 500 kg whose CoM is offset 5.5 cm from its geometric centre, and an S-R-S
//! (shoulder–elbow–wrist, z-y-z-y-z-y-z axes, the KUKA-LWR/iiwa layout) arm of 50 kg mounted on
//! the bus's +z face. Links are modelled as uniform cylinders (radius 6 cm for the booms and
//! 5 cm for the joints). The numbers are chosen to be typical, not copied from one spacecraft.
//!
//! | link | mass (kg) | length (m) | joint axis | limits (deg) |
//! |---|---|---|---|---|
//! | bus | 500 | 1.2 × 1.2 × 1.5 | — (free flyer) | — |
//! | arm_link1 (shoulder roll) | 6 | 0.20 | z | ±170 |
//! | arm_link2 (shoulder pitch) | 6 | 0.20 | y | ±120 |
//! | arm_link3 (upper boom) | 12 | 1.00 | z | ±170 |
//! | arm_link4 (elbow pitch) | 10 | 0.90 | y | ±150 |
//! | arm_link5 (forearm roll) | 6 | 0.15 | z | ±170 |
//! | arm_link6 (wrist pitch) | 5 | 0.12 | y | ±120 |
//! | arm_link7 (wrist roll) | 5 | 0.15 | z | ±175 |
//!
//! Joint limits: 0.5 rad/s, 150 N m (shoulder and elbow) or 60 N m (wrist), damping
//! 0.5 N m s/rad. Frames: `arm_mount` on the bus, `end_effector` 0.15 m beyond joint 7.

use nalgebra::{Matrix3, Vector3};

use crate::{spatial::Se3, Body, Joint, JointKind, JointLimits, Model, Name, Result};

/// Inertia about the CoM of a uniform cylinder along z (kg m²).
fn cylinder_z(mass: f64, radius: f64, length: f64) -> Matrix3<f64> {
    let transverse = mass * (3.0 * radius * radius + length * length) / 12.0;
    Matrix3::from_diagonal(&Vector3::new(transverse, transverse, 0.5 * mass * radius * radius))
}

/// One arm segment: (axis, offset of the joint from the previous one along z (m), mass (kg),
/// link length (m), radius (m), position limit (deg), effort limit (N m)).
type Segment = ([f64; 3], f64, f64, f64, f64, f64, f64);

const SEGMENTS: [Segment; 7] = [
    ([0.0, 0.0, 1.0], 0.00, 6.0, 0.20, 0.05, 170.0, 150.0),
    ([0.0, 1.0, 0.0], 0.20, 6.0, 0.20, 0.05, 120.0, 150.0),
    ([0.0, 0.0, 1.0], 0.20, 12.0, 1.00, 0.06, 170.0, 150.0),
    ([0.0, 1.0, 0.0], 1.00, 10.0, 0.90, 0.06, 150.0, 150.0),
    ([0.0, 0.0, 1.0], 0.90, 6.0, 0.15, 0.05, 170.0, 60.0),
    ([0.0, 1.0, 0.0], 0.15, 5.0, 0.12, 0.05, 120.0, 60.0),
    ([0.0, 0.0, 1.0], 0.12, 5.0, 0.15, 0.05, 175.0, 60.0),
];

const JOINT_NAMES: [&str; 7] =
    ["arm_joint1", "arm_joint2", "arm_joint3", "arm_joint4", "arm_joint5", "arm_joint6", "arm_joint7"];
const LINK_NAMES: [&str; 7] =
    ["arm_link1", "arm_link2", "arm_link3", "arm_link4", "arm_link5", "arm_link6", "arm_link7"];

/// Position of the arm's first joint on the bus (m, bus frame): centre of the +z face, offset
/// 0.4 m towards +x.
const ARM_MOUNT: [f64; 3] = [0.4, 0.0, 0.75];

/// The default servicer (see the module documentation for its parameters and their origin).
pub fn default_servicer() -> Result<Model> {
    let bus_mass = 500.0;
    let (a, b, c) = (1.2, 1.2, 1.5);
    let mut bus_inertia = Matrix3::from_diagonal(&Vector3::new(
        bus_mass * (b * b + c * c) / 12.0,
        bus_mass * (a * a + c * c) / 12.0,
        bus_mass * (a * a + b * b) / 12.0,
    ));
    // Products of inertia from asymmetric equipment placement.
    bus_inertia[(0, 1)] = 2.5;
    bus_inertia[(1, 0)] = 2.5;
    bus_inertia[(0, 2)] = -1.8;
    bus_inertia[(2, 0)] = -1.8;
    bus_inertia[(1, 2)] = 1.2;
    bus_inertia[(2, 1)] = 1.2;
    let bus = Body::new(&Name::new("bus")?, bus_mass, Vector3::new(0.02, -0.01, 0.05), bus_inertia)?;
    let mut model = Model::new("cfsr_default_servicer", "bus", bus)?;
    let mount = Vector3::from(ARM_MOUNT);
    model.add_frame("arm_mount", 0, Se3::new(Matrix3::identity(), mount))?;

    let mut parent = 0;
    for (k, &(axis, offset, mass, length, radius, limit_deg, effort)) in SEGMENTS.iter().enumerate() {
        let origin = if k == 0 { mount } else { Vector3::new(0.0, 0.0, offset) };
        let limit = limit_deg.to_radians();
        let joint = Joint {
            kind: JointKind::Revolute,
            parent,
            placement: Se3::new(Matrix3::identity(), origin),
            axis: Vector3::from(axis),
            limits: JointLimits { lower: -limit, upper: limit, velocity: 0.5, effort },
            damping: 0.5,
        };
        let body = Body::new(
            &Name::new(LINK_NAMES[k])?,
            mass,
            Vector3::new(0.0, 0.0, 0.5 * length),
            cylinder_z(mass, radius, length),
        )?;
        parent = model.add_joint(JOINT_NAMES[k], joint, LINK_NAMES[k], body)?;
    }
    model.add_frame("end_effector", parent, Se3::new(Matrix3::identity(), Vector3::new(0.0, 0.0, 0.15)))?;
    Ok(model)
}
