//! The static 3-D scene: one frame-locked entity per body (in the body's own frame) and one
//! for the target (in the `target` frame). A body whose URDF visuals all convert is drawn from
//! them ([`super::visuals`]: meshes as embedded models); any other body from the model's mass
//! properties:
//!
//! * Base: its inertia-equivalent box ([`crate::core::model::inertia_box`], the box the PNG
//!   renderer and the browser draw too: edges `a = √(6 (I_yy + I_zz − I_xx) / m)` and
//!   cyclically along the body axes) centred at the CoM and drawn translucent, with a sphere at
//!   the CoM.
//! * Links: a cylinder from the body origin to each child joint origin and to each operational
//!   frame on the body (e.g. `end_effector`), of the radius
//!   [`crate::core::model::link_radius_m`] (the uniform cylinder with the body's inertia about
//!   the cylinder's axis), and a sphere at the CoM.
//! * Target: a box of the given size centred at the `target` frame origin.

use std::path::Path;

use nalgebra::{UnitQuaternion, Vector3 as NVector3};

use super::foxglove::{
    Color, CubePrimitive, CylinderPrimitive, KeyValuePair, Pose, Quaternion, SceneEntity, SpherePrimitive, Time,
    Vector3,
};
use super::visuals::{body_visuals, MeshFile};
use crate::core::{
    model::{inertia_box, link_radius_m, MIN_LINK_RADIUS_M},
    Body, Model,
};

/// Colour of the base body (translucent slate blue).
pub const BASE_COLOR: Color = Color { r: 0.35, g: 0.45, b: 0.62, a: 0.55 };
/// Colour of the arm links (orange).
pub const LINK_COLOR: Color = Color { r: 0.95, g: 0.55, b: 0.15, a: 1.0 };
/// Colour of the centre-of-mass spheres (near black).
pub const COM_COLOR: Color = Color { r: 0.1, g: 0.1, b: 0.1, a: 1.0 };
/// Colour of the target (translucent gold).
pub const TARGET_COLOR: Color = Color { r: 0.85, g: 0.7, b: 0.2, a: 0.8 };

/// Segments shorter than this are not drawn (m).
const MIN_SEGMENT: f64 = 1e-6;

/// A cylinder of radius `r` from `a` to `b` (body frame); `None` if they coincide.
fn segment(a: &NVector3<f64>, b: &NVector3<f64>, r: f64, color: Color) -> Option<CylinderPrimitive> {
    let d = b - a;
    let length = d.norm();
    if length < MIN_SEGMENT {
        return None;
    }
    let align = UnitQuaternion::rotation_between(&NVector3::z(), &d)
        .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&NVector3::x_axis(), std::f64::consts::PI));
    Some(CylinderPrimitive {
        pose: Pose {
            position: Vector3::from(&((a + b) * 0.5)),
            orientation: Quaternion::from_rotation(align.to_rotation_matrix().matrix()),
        },
        size: Vector3 { x: 2.0 * r, y: 2.0 * r, z: length },
        bottom_scale: 1.0,
        top_scale: 1.0,
        color,
    })
}

fn sphere(center: &NVector3<f64>, diameter: f64, color: Color) -> SpherePrimitive {
    SpherePrimitive {
        pose: Pose::at(Vector3::from(center)),
        size: Vector3 { x: diameter, y: diameter, z: diameter },
        color,
    }
}

fn mass_metadata(body: &Body) -> Vec<KeyValuePair> {
    let c = body.com();
    vec![
        KeyValuePair { key: "mass_kg".into(), value: format!("{}", body.mass()) },
        KeyValuePair { key: "com_m".into(), value: format!("[{}, {}, {}]", c.x, c.y, c.z) },
    ]
}

/// Entity id of body `name`'s primitives.
pub fn body_entity_id(name: &str) -> String {
    format!("body/{name}")
}

/// The frame-locked entities of every body, each in the body's own frame, from the mass
/// properties.
pub fn body_entities(model: &Model, timestamp: Time) -> Vec<SceneEntity> {
    body_entities_with_visuals(model, None, timestamp).0
}

/// The frame-locked entities of every body, each in the body's own frame, and the mesh files
/// they embed. `urdf`: the file `model` was loaded from (its visuals), `None` for a model
/// without one.
pub fn body_entities_with_visuals(
    model: &Model,
    urdf: Option<&Path>,
    timestamp: Time,
) -> (Vec<SceneEntity>, Vec<MeshFile>) {
    let names = model.body_names();
    let links = urdf.and_then(|p| crate::urdf::load_file_with_geometry(p).ok()).map(|(_, l)| l).unwrap_or_default();
    let dir = urdf.and_then(Path::parent);
    let mut meshes = Vec::new();
    let entities = model
        .bodies()
        .iter()
        .enumerate()
        .map(|(i, body)| {
            let name = names[i].as_str();
            let mut e = SceneEntity::new(timestamp, name, &body_entity_id(name));
            e.metadata = mass_metadata(body);
            let color = if i == 0 { BASE_COLOR } else { LINK_COLOR };
            if let Some(v) = body_visuals(&links, i, dir, color) {
                meshes.extend(v.meshes.iter().cloned());
                v.fill(&mut e);
                return e;
            }
            let com = body.com();
            if i == 0 {
                if let Some(bx) = inertia_box(body) {
                    e.cubes.push(CubePrimitive {
                        pose: Pose::at(Vector3::from(&bx.center_b)),
                        size: Vector3::from(&bx.edges_m),
                        color: BASE_COLOR,
                    });
                    e.spheres.push(sphere(&com, 0.1 * bx.edges_m.min().max(0.1), COM_COLOR));
                }
            } else {
                let joint_origins = model.joints().iter().filter(|j| j.parent == i).map(|j| j.placement.translation);
                let frame_origins = model
                    .frames()
                    .iter()
                    .filter(|f| f.body == i && f.name != names[i])
                    .map(|f| f.placement.translation);
                let origin = NVector3::zeros();
                let ends: Vec<NVector3<f64>> = joint_origins.chain(frame_origins).collect();
                e.cylinders.extend(ends.iter().filter_map(|p| segment(&origin, p, link_radius_m(body, p), LINK_COLOR)));
                let r = ends.iter().map(|p| link_radius_m(body, p)).fold(MIN_LINK_RADIUS_M, f64::max);
                e.spheres.push(sphere(&com, 2.6 * r, COM_COLOR));
            }
            e
        })
        .collect();
    (entities, meshes)
}

/// Entity id of the target box.
pub const TARGET_ENTITY_ID: &str = "target";

/// The target box (`size_m` edges along the target axes), centred at the `target` frame.
pub fn target_entity(frame: &str, size_m: [f64; 3], timestamp: Time) -> SceneEntity {
    let mut e = SceneEntity::new(timestamp, frame, TARGET_ENTITY_ID);
    e.cubes.push(CubePrimitive {
        pose: Pose::at(Vector3 { x: 0.0, y: 0.0, z: 0.0 }),
        size: Vector3::from(size_m),
        color: TARGET_COLOR,
    });
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_points_local_z_from_a_to_b() {
        let (a, b) = (NVector3::new(1.0, 0.0, 0.0), NVector3::new(1.0, 2.0, 0.0));
        let c = segment(&a, &b, 0.1, LINK_COLOR).unwrap();
        let q = c.pose.orientation;
        let rot = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z));
        let z = rot * NVector3::z();
        assert!((z - NVector3::y()).norm() < 1e-12);
        assert_eq!((c.pose.position.x, c.pose.position.y, c.size.z), (1.0, 1.0, 2.0));
        assert!(segment(&a, &a, 0.1, LINK_COLOR).is_none());
        // Antiparallel to z: still a valid rotation.
        let down = segment(&NVector3::zeros(), &NVector3::new(0.0, 0.0, -1.0), 0.1, LINK_COLOR).unwrap();
        let q = down.pose.orientation;
        assert!(((q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w) - 1.0).abs() < 1e-12);
    }
}
